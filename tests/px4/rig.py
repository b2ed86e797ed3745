"""What a flight on real PX4 SITL needs around the companion, run inside px4_sitl/run's namespace.

- `Truth`: SIH's ground truth (HIL_STATE_QUATERNION, sent to 19410 at ~25 Hz), kept as lat/lon/alt
  and converted to PX4's local NED about EKF2's origin (GPS_GLOBAL_ORIGIN) afterwards.
- `Gcs`: a ground station on PX4's GCS link (PX4 sends to 14550, listens on 18570): modes, arming,
  landed state, EKF origin, the estimate (LOCAL_POSITION_NED) and raw EVENT frames; it can change
  modes as a pilot would.
- `Relay`: a UDP relay between PX4's offboard link (PX4 sends to 14540, listens on 14580) and the
  companion, which records every setpoint the companion sent (decoded with pymavlink's codec) and
  can freeze PX4 -> companion traffic (stale telemetry).
Inside the namespace PX4's default ports are PX4's own: nothing else may use them.
"""
from __future__ import annotations

import os
import select
import socket
import threading
import time

os.environ.setdefault("MAVLINK20", "1")
from pymavlink import mavutil  # noqa: E402

from mavlink_px4 import adapter  # noqa: E402

mavlink = mavutil.mavlink
PX4_API_PORT, PX4_API_LISTEN = 14540, 14580
PX4_GCS_PORT, PX4_GCS_LISTEN = 14550, 18570
SIH_TRUTH_PORT = 19410
PX4_CUSTOM_MAIN = {1: "MANUAL", 2: "ALTCTL", 3: "POSCTL", 4: "AUTO", 5: "ACRO", 6: "OFFBOARD",
                   7: "STABILIZED", 8: "RATTITUDE"}
PX4_CUSTOM_AUTO = {1: "READY", 2: "TAKEOFF", 3: "LOITER", 4: "MISSION", 5: "RTL", 6: "LAND",
                   8: "FOLLOW_TARGET", 9: "PRECLAND"}


def px4_mode_name(custom_mode: int) -> str:
    main, sub = (custom_mode >> 16) & 0xFF, (custom_mode >> 24) & 0xFF
    name = PX4_CUSTOM_MAIN.get(main, f"MAIN{main}")
    return f"AUTO.{PX4_CUSTOM_AUTO.get(sub, sub)}" if main == 4 else name


class _Listener(threading.Thread):
    """A pymavlink udpin endpoint drained on its own thread until stop()."""

    def __init__(self, port: int, sysid: int = 255, compid: int = 190):
        super().__init__(daemon=True)
        self.conn = mavutil.mavlink_connection(f"udpin:127.0.0.1:{port}", source_system=sysid,
                                               source_component=compid, dialect="common")
        self._halt = threading.Event()
        self.lock = threading.Lock()

    def stop(self) -> None:
        self._halt.set()
        self.join(timeout=2.0)
        self.conn.close()

    def run(self) -> None:
        while not self._halt.is_set():
            try:
                msg = self.conn.recv_match(blocking=True, timeout=0.1)
            except OSError:
                return
            if msg is not None:
                with self.lock:
                    self.handle(msg, time.time())

    def handle(self, msg, t_wall: float) -> None:
        raise NotImplementedError


class Truth(_Listener):
    """HIL_STATE_QUATERNION rows: t_wall, time_usec, lat/lon (deg), alt (m AMSL), v (m/s NED), q_wxyz."""

    def __init__(self):
        super().__init__(SIH_TRUTH_PORT)
        self.rows: list[tuple] = []
        self.forward_to: int | None = None     # a port that gets every truth message too (the sensor emulator)
        self._fwd = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)

    def handle(self, msg, t_wall: float) -> None:
        if msg.get_type() == "HIL_STATE_QUATERNION":
            if self.forward_to:
                self._fwd.sendto(msg.get_msgbuf(), ("127.0.0.1", self.forward_to))
            q = msg.attitude_quaternion
            self.rows.append((t_wall, msg.time_usec * 1e-6, msg.lat * 1e-7, msg.lon * 1e-7, msg.alt * 1e-3,
                              msg.vx * 0.01, msg.vy * 0.01, msg.vz * 0.01, q[0], q[1], q[2], q[3],
                              msg.rollspeed, msg.pitchspeed, msg.yawspeed))


class Gcs(_Listener):
    """PX4's GCS link, as QGroundControl would use it."""

    def __init__(self):
        super().__init__(PX4_GCS_PORT, sysid=255, compid=190)
        self.modes: list[tuple[float, str, bool]] = []      # (t_wall, mode, armed) on change
        self.landed: list[tuple[float, int]] = []
        self.origin: tuple[float, float, float] | None = None
        self.estimate: list[tuple] = []                      # (t_wall, x, y, z, vx, vy, vz)
        self.attitude: list[tuple] = []                      # (t_wall, qw, qx, qy, qz)
        self.events: list[tuple[float, int]] = []            # (t_wall, raw EVENT frames seen)
        self.acks: list[tuple[float, int, int]] = []
        self.statustext: list[tuple[float, str]] = []
        self.px4_sysid = self.px4_compid = None
        self._next_hb = 0.0
        self.mission_items: list[tuple] = []                 # what upload_mission serves, MISSION_ITEM_INT fields
        self.mission_requests: list[int] = []
        self.mission_ack: int | None = None

    @property
    def mode(self) -> str | None:
        return self.modes[-1][1] if self.modes else None

    @property
    def armed(self) -> bool:
        return bool(self.modes and self.modes[-1][2])

    def handle(self, msg, t_wall: float) -> None:
        kind = msg.get_type()
        if t_wall >= self._next_hb:
            self._next_hb = t_wall + 1.0
            self.conn.mav.heartbeat_send(mavlink.MAV_TYPE_GCS, mavlink.MAV_AUTOPILOT_INVALID, 0, 0,
                                         mavlink.MAV_STATE_ACTIVE)
        if kind == "HEARTBEAT" and msg.autopilot == mavlink.MAV_AUTOPILOT_PX4:
            self.px4_sysid, self.px4_compid = msg.get_srcSystem(), msg.get_srcComponent()
            entry = (px4_mode_name(msg.custom_mode), bool(msg.base_mode & mavlink.MAV_MODE_FLAG_SAFETY_ARMED))
            if not self.modes or self.modes[-1][1:] != entry:
                self.modes.append((t_wall, *entry))
        elif kind == "EXTENDED_SYS_STATE":
            if not self.landed or self.landed[-1][1] != msg.landed_state:
                self.landed.append((t_wall, int(msg.landed_state)))
        elif kind == "GPS_GLOBAL_ORIGIN":
            self.origin = (msg.latitude * 1e-7, msg.longitude * 1e-7, msg.altitude * 1e-3)
        elif kind == "LOCAL_POSITION_NED":
            self.estimate.append((t_wall, msg.x, msg.y, msg.z, msg.vx, msg.vy, msg.vz))
        elif kind == "ATTITUDE_QUATERNION":
            self.attitude.append((t_wall, msg.q1, msg.q2, msg.q3, msg.q4))
        elif kind == "COMMAND_ACK":
            self.acks.append((t_wall, int(msg.command), int(msg.result)))
        elif kind == "STATUSTEXT":
            self.statustext.append((t_wall, msg.text))
        elif kind == "BAD_DATA" and "ID 410" in str(getattr(msg, "reason", "")):
            self.events.append((t_wall, 410))
        elif kind == "EVENT":
            self.events.append((t_wall, int(msg.id)))
        elif kind in ("MISSION_REQUEST_INT", "MISSION_REQUEST") and msg.mission_type == 0:
            seq = int(msg.seq)
            self.mission_requests.append(seq)
            if 0 <= seq < len(self.mission_items):
                frame, command, p1, p2, p3, p4, x, y, z = self.mission_items[seq]
                self.conn.mav.mission_item_int_send(msg.get_srcSystem(), msg.get_srcComponent(), seq, frame, command,
                                                    int(seq == 0), 1, p1, p2, p3, p4, x, y, z, 0)
        elif kind == "MISSION_ACK" and msg.mission_type == 0:
            self.mission_ack = int(msg.type)

    def command(self, command: int, *params: float) -> None:
        p = [float(x) for x in params] + [0.0] * (7 - len(params))
        with self.lock:
            self.conn.mav.command_long_send(self.px4_sysid or 1, self.px4_compid or 1, command, 0, *p)

    def set_mode_hold(self) -> None:
        """DO_SET_MODE AUTO.LOITER (PX4 Hold), as a pilot on the GCS link would."""
        self.command(mavlink.MAV_CMD_DO_SET_MODE, mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, 4, 3)

    def upload_mission(self, items: list[tuple], timeout_s: float = 15.0) -> int | None:
        """Upload a mission as QGroundControl does (MISSION_COUNT, then each item as PX4 asks for
        it, until its MISSION_ACK): items are (frame, command, p1..p4, x, y, z) of MISSION_ITEM_INT.
        Returns the ACK's type (MAV_MISSION_ACCEPTED 0), None without one."""
        with self.lock:
            self.mission_items, self.mission_requests, self.mission_ack = list(items), [], None
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            with self.lock:
                if not self.mission_requests:
                    self.conn.mav.mission_count_send(self.px4_sysid or 1, self.px4_compid or 1, len(items), 0, 0)
            if self.wait(lambda g: g.mission_ack is not None, 1.0):
                return self.mission_ack
        return None

    def request_origin(self) -> None:
        self.command(mavlink.MAV_CMD_REQUEST_MESSAGE, mavlink.MAVLINK_MSG_ID_GPS_GLOBAL_ORIGIN)

    def wait(self, predicate, timeout_s: float, poll_s: float = 0.05) -> bool:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            with self.lock:
                if predicate(self):
                    return True
            time.sleep(poll_s)
        return False


STATE_MESSAGES = {"LOCAL_POSITION_NED", "ATTITUDE_QUATERNION", "ATTITUDE", "ODOMETRY"}


class Relay(threading.Thread):
    """PX4 offboard link <-> companion, datagram for datagram. Records each SET_ATTITUDE_TARGET the
    companion sends (t_wall, type_mask, body rates, thrust). `freeze_telemetry` drops everything
    PX4 sends (a dead link); `freeze_state` drops only the state messages and passes the rest
    (HEARTBEAT, ACKs...) as their original frames: stale telemetry on a live link."""

    def __init__(self, companion_port: int):
        super().__init__(daemon=True)
        self.px4_side = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.px4_side.bind(("127.0.0.1", PX4_API_PORT))
        self.comp_side = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.comp_side.bind(("127.0.0.1", 0))
        self.companion = ("127.0.0.1", int(companion_port))
        self.px4_addr = ("127.0.0.1", PX4_API_LISTEN)
        self.freeze_telemetry = False
        self.freeze_state = False
        self._px4_parser = adapter.robust(mavlink.MAVLink(None))
        self.setpoints: list[tuple] = []
        self.to_companion = 0
        self.dropped_while_frozen = 0
        self._parser = adapter.robust(mavlink.MAVLink(None))
        self._halt = threading.Event()

    def stop(self) -> None:
        self._halt.set()
        self.join(timeout=2.0)
        self.px4_side.close()
        self.comp_side.close()

    def run(self) -> None:
        socks = [self.px4_side, self.comp_side]
        while not self._halt.is_set():
            ready, _, _ = select.select(socks, [], [], 0.1)
            for s in ready:
                try:
                    data, addr = s.recvfrom(65535)
                except OSError:
                    continue
                if s is self.px4_side:
                    self.px4_addr = addr
                    if self.freeze_state:
                        data = self._without_state(data)
                    if self.freeze_telemetry or not data:
                        self.dropped_while_frozen += 1
                    else:
                        self.comp_side.sendto(data, self.companion)
                        self.to_companion += 1
                else:
                    self.px4_side.sendto(data, self.px4_addr)
                    self._record(data)

    def _without_state(self, data: bytes) -> bytes:
        """The datagram's frames minus the state messages (PX4 packs several frames a datagram)."""
        try:
            msgs = self._px4_parser.parse_buffer(data) or []
        except Exception:
            return b""
        return b"".join(bytes(m.get_msgbuf()) for m in msgs
                        if m.get_type() not in STATE_MESSAGES and m.get_type() != "BAD_DATA")

    def _record(self, data: bytes) -> None:
        t = time.time()
        try:
            msgs = self._parser.parse_buffer(data) or []
        except Exception:        # a frame pymavlink cannot parse is not a setpoint: keep relaying
            return
        for m in msgs:
            if m.get_type() == "SET_ATTITUDE_TARGET":
                self.setpoints.append((t, int(m.type_mask), m.body_roll_rate, m.body_pitch_rate,
                                       m.body_yaw_rate, m.thrust))


def free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])
