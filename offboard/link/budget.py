"""What a link can carry, and the telemetry the companion asks for on it (docs/COMPANION.md,
"Serial links").

A serial line (8N1) carries baud/10 bytes/s each way. PX4 sends at most its MAVLink instance's
data rate there: MAV_x_RATE, or baud/20 when that is 0 (half the line; PX4 scales every stream
down, the ones asked for with SET_MESSAGE_INTERVAL too, when their sum exceeds it). The companion
asks its state stream at the rate that fits `STATE_SHARE` of that data rate, from ODOMETRY when
it fits at `MIN_STATE_HZ` or more (one coherent sample, ~230 bytes), else from LOCAL_POSITION_NED
+ ATTITUDE_QUATERNION (~90 bytes a sample). UDP links are not budgeted (PX4 SITL: 4 MB/s).
Frame sizes are MAVLink 2's largest (header 10 + payload + CRC 2, unsigned).
"""
from __future__ import annotations

from dataclasses import dataclass

from mavlink_px4 import dialect as mv

STATE_HZ = 250.0          # asked on an unbudgeted link (PX4 v1.16 SIH delivers ~120 Hz of ODOMETRY)
STATE_SHARE = 0.6         # of PX4's data rate, for the state stream
MIN_STATE_HZ = 40.0       # ODOMETRY only if it fits at least this often
UPLINK_WARN, UPLINK_REFUSE = 0.5, 0.8     # setpoint stream as a share of the line, companion -> PX4
# Trimming (serial lines only): when the state stream is asked, if what PX4 already sends plus the
# state asked exceeds TRIM_AT_ASK of PX4's data rate; then once a second, if the state stream
# arrives below TRIM_ARRIVED of what was asked, or PX4 sends more than TRIM_RX_SHARE of the line:
# every stream the companion does not read that comes at TRIM_MIN_HZ or more is switched off
# (SET_MESSAGE_INTERVAL -1), once. A GCS sharing this very line through a router loses them too:
# give it its own port.
TRIM_ARRIVED, TRIM_RX_SHARE, TRIM_MIN_HZ, TRIM_AT_ASK = 0.8, 0.7, 0.9, 0.9
ASK_MORE_MAX = 2.0        # then, still short of the target with room on the line: ask up to 2x it
# every message the link reads (mavlink_link.py's dispatch; tests/link/test_link_units.py checks it)
USED = frozenset({"HEARTBEAT", "ODOMETRY", "LOCAL_POSITION_NED", "ATTITUDE_QUATERNION", "EXTENDED_SYS_STATE",
                  "DISTANCE_SENSOR", "GPS_GLOBAL_ORIGIN", "COMMAND_ACK", "EVENT", "CURRENT_EVENT_SEQUENCE",
                  "RESPONSE_EVENT_ERROR", "STATUSTEXT", "TIMESYNC", "PARAM_VALUE", "SYS_STATUS"})


def unused_streams(rates_hz: dict[str, float], asked_hz: dict[str, float], used=USED) -> list[str]:
    """Periodic streams the companion does not read, biggest (bytes/s) first."""
    unused = [n for n, hz in rates_hz.items() if n not in used and n not in asked_hz and hz >= TRIM_MIN_HZ
              and n in MSG_IDS]
    return sorted(unused, key=lambda n: -rates_hz[n] * frame_bytes(MSG_IDS[n]))


def state_Bps(asked_hz: dict[str, float]) -> float:
    return sum(hz * frame_bytes(MSG_IDS[n]) for n, hz in asked_hz.items() if n in MSG_IDS)


def to_trim(rates_hz: dict[str, float], asked_hz: dict[str, float], arrived_hz: dict[str, float],
            rx_Bps: float, line_Bps: float, used=USED) -> list[str]:
    """The streams to switch off now (see TRIM_*): names of unused messages, biggest first."""
    state = [n for n in asked_hz if n in ("ODOMETRY", "LOCAL_POSITION_NED", "ATTITUDE_QUATERNION")
             and asked_hz[n] > 0]
    starved = any(arrived_hz.get(n, 0.0) < TRIM_ARRIVED * asked_hz[n] for n in state)
    if not (starved or rx_Bps > TRIM_RX_SHARE * line_Bps):
        return []
    return unused_streams(rates_hz, asked_hz, used)


MSG_IDS = {cls.msgname: mid for mid, cls in mv.mavlink_map.items()}


def frame_bytes(msg_id: int) -> int:
    """Largest MAVLink 2 frame of a message id (unsigned)."""
    return 12 + int(mv.mavlink_map[msg_id].unpacker.size)


ODOMETRY_B = frame_bytes(mv.MAVLINK_MSG_ID_ODOMETRY)
PAIR_B = frame_bytes(mv.MAVLINK_MSG_ID_LOCAL_POSITION_NED) + frame_bytes(mv.MAVLINK_MSG_ID_ATTITUDE_QUATERNION)
SETPOINT_B = frame_bytes(mv.MAVLINK_MSG_ID_SET_ATTITUDE_TARGET)


@dataclass(frozen=True)
class Budget:
    line_Bps: float | None          # bytes/s each way (None: not a serial line)
    px4_rate_Bps: float | None      # what PX4 sends at most (MAV_x_RATE or baud/20)
    state: str                      # "odometry" | "local_position+attitude"
    state_hz: float

    def as_dict(self) -> dict:
        return {"line_Bps": self.line_Bps, "px4_data_rate_Bps": self.px4_rate_Bps, "state_source_asked": self.state,
                "state_hz_asked": round(self.state_hz, 1)}


def for_link(baud: int | None, px4_rate_Bps: float | None = None) -> Budget:
    """The state stream a link of `baud` (None: UDP) has room for; px4_rate_Bps: MAV_x_RATE if known (> 0)."""
    if not baud:
        return Budget(None, None, "odometry", STATE_HZ)
    line = baud / 10.0
    rate = float(px4_rate_Bps) if px4_rate_Bps else baud / 20.0
    room = STATE_SHARE * min(rate, line)
    odo_hz = room / ODOMETRY_B
    if odo_hz >= MIN_STATE_HZ:
        return Budget(line, rate, "odometry", min(STATE_HZ, odo_hz))
    return Budget(line, rate, "local_position+attitude", min(STATE_HZ, room / PAIR_B))


def uplink_share(baud: int | None, rate_hz: float) -> float | None:
    """The share of the line (companion -> PX4) that setpoints at rate_hz take (None on UDP)."""
    if not baud:
        return None
    return rate_hz * SETPOINT_B / (baud / 10.0)


def uplink_problem(baud: int | None, rate_hz: float) -> tuple[str, str] | None:
    """('refuse'|'warn', text) when the setpoint stream does not fit the line comfortably."""
    share = uplink_share(baud, rate_hz)
    if share is None or share <= UPLINK_WARN:
        return None
    most = int(UPLINK_WARN * baud / 10.0 / SETPOINT_B)
    text = (f"--rate {rate_hz:g} Hz of setpoints needs {rate_hz * SETPOINT_B:,.0f} B/s, {share:.0%} of the "
            f"{baud}-baud line ({baud / 10:,.0f} B/s); use --rate {most} or less")
    return ("refuse" if share > UPLINK_REFUSE else "warn", text)
