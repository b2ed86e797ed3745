"""pymavlink link to one PX4 autopilot: heartbeat wait, stream requests, state, commands, setpoints.

The companion's pymavlink backend; pymavlink's internals are mavlink_px4.adapter's. Non-blocking: `poll()` drains what arrived;
commands return at once and their COMMAND_ACKs are collected for the caller to inspect (PX4
acknowledges DO_SET_MODE twice, so a mode is confirmed from the HEARTBEAT, never from an ACK).
"""
from __future__ import annotations

import math
import os
import select
import struct
import time
from dataclasses import dataclass

import numpy as np

os.environ.setdefault("MAVLINK20", "1")
import mavlink_px4  # noqa: E402
from mavlink_px4 import (
    adapter,  # noqa: E402
    events as px4_events,  # noqa: E402
)

from .. import frames, px4  # noqa: E402
from . import budget as link_budget, filters  # noqa: E402
from .events import HIDDEN_LEVELS, STATUSTEXT_SEVERITY, EventSequence, LinkEvent  # noqa: E402
from .state import VehicleState  # noqa: E402
from .url import LinkError, parse_url  # noqa: E402

mavlink = mavlink_px4.mavlink      # pymavlink common + the events protocol (EVENT 410..413)

# Telemetry the law needs, and the rates asked for (Hz); PX4 may deliver less (v1.16 SIH: ODOMETRY
# ~120 Hz for 250). The state comes from ODOMETRY (one coherent sample); a vehicle that does not
# send it within FALLBACK_S of the request (or refuses it) gets the fallback pair asked instead.
# On a serial line the rates are those that fit it (budget.py), and the pair may be asked first.
STATE_HZ = link_budget.STATE_HZ
DEFAULT_STREAMS_HZ = {
    mavlink.MAVLINK_MSG_ID_ODOMETRY: STATE_HZ,
    mavlink.MAVLINK_MSG_ID_EXTENDED_SYS_STATE: 5.0,
}
FALLBACK_STREAMS = (mavlink.MAVLINK_MSG_ID_LOCAL_POSITION_NED, mavlink.MAVLINK_MSG_ID_ATTITUDE_QUATERNION)
FALLBACK_S = 1.0
ODOMETRY_FRESH_S = 0.3      # while ODOMETRY is this recent, LOCAL_POSITION_NED/ATTITUDE_QUATERNION are ignored
_NOT_AUTOPILOTS = {mavlink.MAV_TYPE_GCS, mavlink.MAV_TYPE_ONBOARD_CONTROLLER}
TYPE_MASK_BODY_RATES = mavlink.ATTITUDE_TARGET_TYPEMASK_ATTITUDE_IGNORE   # 128
COMPANION_LINK_ID = 3            # MAVLink 2 signing link id of the companion's stream
TIMESYNC_PERIOD_S = 1.0          # the companion's TIMESYNC requests (the first few faster)
TIMESYNC_KEEP = 30               # the offset: a line through the last 30 samples (TimeSync)
TIMESYNC_HISTORY = 7200          # every sample of the first 2 hours goes in the summary
_INT_PARAM_TYPES = {mavlink.MAV_PARAM_TYPE_UINT8: "<B", mavlink.MAV_PARAM_TYPE_INT8: "<b",
                    mavlink.MAV_PARAM_TYPE_UINT16: "<H", mavlink.MAV_PARAM_TYPE_INT16: "<h",
                    mavlink.MAV_PARAM_TYPE_UINT32: "<I", mavlink.MAV_PARAM_TYPE_INT32: "<i"}


def decode_param(value: float, param_type: int) -> float | int:
    """PARAM_VALUE.param_value as PX4 sends it: integer types bytewise in the float's 4 bytes
    (MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_BYTEWISE), REAL32 as the float."""
    fmt = _INT_PARAM_TYPES.get(int(param_type))
    if fmt is None:
        return float(value)
    return int(struct.unpack(fmt, struct.pack("<f", float(value))[:struct.calcsize(fmt)])[0])


class TimeSync:
    """TIMESYNC (MAVLink's time synchronisation) with the autopilot on the companion's monotonic
    clock (ns). Our requests (tc1 = 0, ts1 = our time) come back with tc1 = PX4's time: a sample
    offset = tc1 - (ts1 + t_rx) / 2 (PX4 minus ours), good to half its round trip. PX4's clock runs
    at its own rate (SITL's follows the simulation: 0.5 % off the wall clock was seen), so the
    estimate is a line through the last TIMESYNC_KEEP samples whose round trip is near the
    shortest: offset(t) = offset_ns + skew * (t - t_ref). PX4's own requests are answered with our
    time, so PX4 estimates the same offset itself (its ULog's timesync_status.estimated_offset, us).
    A companion log row at monotonic time t (s) is at PX4 time t * 1e6 + offset(t) / 1000 us, with
    offset(t) the line near the end, or over a whole flight interpolated in `history` (every
    sample: t_s, offset_ns, rtt_ns; take those of short round trip).
    """

    def __init__(self):
        self.samples: list[tuple[int, int, int]] = []    # (t_rx_ns, rtt_ns, offset_ns), the last TIMESYNC_KEEP
        self.history: list[tuple[int, int, int]] = []    # every sample (at most TIMESYNC_HISTORY)
        self.answered = 0
        self.sent = 0
        self._next = 0.0

    def due(self, now_s: float) -> bool:
        if now_s < self._next:
            return False
        self._next = now_s + (0.2 if self.sent < 5 else TIMESYNC_PERIOD_S)
        self.sent += 1
        return True

    def on_reply(self, tc1: int, ts1: int, t_rx_ns: int) -> None:
        rtt = t_rx_ns - ts1
        if rtt < 0 or rtt > 5_000_000_000:
            return
        self.samples.append((t_rx_ns, rtt, int(tc1 - (ts1 + t_rx_ns) // 2)))
        del self.samples[:-TIMESYNC_KEEP]
        if len(self.history) < TIMESYNC_HISTORY:
            self.history.append(self.samples[-1])

    def fit(self):
        """(t_ref_ns, offset_ns at t_ref, skew, rtt_ns used) or None."""
        if not self.samples:
            return None
        rmin = min(s[1] for s in self.samples)
        good = [s for s in self.samples if s[1] <= max(1.5 * rmin, rmin + 1_000_000)]
        t_ref = good[-1][0]
        if len(good) < 3 or good[-1][0] - good[0][0] < 2_000_000_000:
            b = min(good, key=lambda s: s[1])
            return t_ref, b[2], 0.0, b[1]
        ts = np.array([(g[0] - t_ref) * 1e-9 for g in good])
        off = np.array([g[2] - good[-1][2] for g in good], float)
        skew, icpt = np.polyfit(ts, off, 1)
        return t_ref, int(good[-1][2] + icpt), float(skew) * 1e-9, int(np.median([g[1] for g in good]))

    def offset_ns(self, t_ns: int | None = None) -> int | None:
        f = self.fit()
        if f is None:
            return None
        t_ref, off, skew, _ = f
        return int(off + skew * ((t_ns if t_ns is not None else t_ref) - t_ref))

    def summary(self) -> dict | None:
        f = self.fit()
        if f is None:
            return {"samples": 0, "requests_sent": self.sent, "px4_requests_answered": self.answered}
        t_ref, off, skew, rtt = f
        rtts = sorted(s[1] for s in self.samples)
        return {"offset_ns": off, "t_ref_s": round(t_ref * 1e-9, 6), "skew_ppm": round(skew * 1e6, 1),
                "rtt_ms": round(rtt / 1e6, 3), "rtt_min_ms": round(rtts[0] / 1e6, 3),
                "samples": len(self.samples), "requests_sent": self.sent, "px4_requests_answered": self.answered,
                "clock": "companion CLOCK_MONOTONIC; PX4 time (ns) = t + offset_ns + skew_ppm * 1e-6 * (t - t_ref)",
                "history": [[round(t * 1e-9, 6), o, r] for t, r, o in self.history]}   # [t_s, offset_ns, rtt_ns]


@dataclass(frozen=True)
class Ack:
    t_wall: float
    command: int
    result: int


class MavlinkLink:
    """One MAVLink connection to one autopilot (pymavlink backend)."""

    backend = "pymavlink"

    def __init__(self, url: str, *, sysid: int = 1, compid: int = 191,
                 target_sysid: int | None = None, target_compid: int | None = None,
                 signing_key: bytes | None = None, require_signing: bool = False):
        self.url = parse_url(url)
        self.sysid, self.compid = int(sysid), int(compid)
        self.target_sysid, self.target_compid = target_sysid, target_compid
        self.state = VehicleState()
        self.acks: list[Ack] = []
        self.events: list[LinkEvent] = []        # see events.py; EVENTs decoded with PX4's metadata
        self.event_seq = EventSequence()
        self.setpoints_sent = 0
        self.obstacle_distance_sent = 0
        self._conn = None
        self._t0 = time.monotonic()
        self._next_heartbeat = 0.0
        self.signing_key, self.require_signing = signing_key, require_signing   # see mavlink_px4/signing.py
        self.retry = None                                                      # see filters.py
        self.implausible = 0
        self.state_source: str | None = None     # "odometry" | "local_position+attitude", once heard
        self.bad_frames = 0                      # ODOMETRY in frames offboard.frames does not convert
        self._t_odometry = -1e9
        self._fallback_at: float | None = None   # wall time to ask for the fallback pair
        self._state_hz = STATE_HZ
        self.budget = link_budget.for_link(self.url.baud or None)   # what the line has room for
        self.rx_counts: dict[str, int] = {}      # messages of the target by type, since open
        self.streams_asked: dict[str, float] = {}
        self.params: dict[str, tuple[float | int, int]] = {}   # PARAM_VALUE heard: name -> (value, type)
        self.timesync = TimeSync()
        self.id_clash: tuple[int, int] | None = None     # another node heard with our sysid/compid
        self.rc_healthy: bool | None = None     # SYS_STATUS: RC receiver present and healthy
        self._t_open = None
        self.streams_switched_off: list[str] = []   # budget.to_trim's, on a serial line
        self._trim_at, self._trim_counts = None, {}
        self._use_odometry = True                    # False: the budget asked the pair instead
        self.adapt_streams = True    # trim / ask more on a serial line (off in lockstep: rates follow the steps)
        self.origin: tuple[float, float, float] | None = None   # GPS_GLOBAL_ORIGIN: lat, lon deg, alt m AMSL

    # -- connection -------------------------------------------------------------------------
    def open(self) -> "MavlinkLink":
        if self.url.scheme == "serial" and not os.path.exists(self.url.device):
            raise LinkError(f"cannot open {self.url.text!r}: no such device {self.url.device}")
        try:
            self._conn = adapter.Connection(self.url.pymavlink_device(), baud=self.url.baud or 57600,
                                            source_system=self.sysid, source_component=self.compid)
        except (OSError, ValueError) as exc:
            raise LinkError(f"cannot open {self.url.text!r}: {exc}") from None
        self._mav = self._conn.mav
        self._t_open = time.monotonic()
        self.retry = filters.CommandRetry(self._send_command)
        if self.signing_key is not None:
            self._conn.setup_signing(self.signing_key, self.require_signing, COMPANION_LINK_ID)
        return self

    def robustness_stats(self) -> dict:
        """Peer filter, command retries and signing counts (docs/ROBUSTNESS.md)."""
        out = {"state_source": self.state_source, "odometry_frames_refused": self.bad_frames,
               "foreign_datagrams_dropped": self._conn.dropped if self._conn else 0,
               "commands_resent": self.retry.resent if self.retry else 0,
               "commands_unacknowledged": self.retry.given_up if self.retry else 0,
               "implausible_telemetry_dropped": self.implausible}
        if self.signing_key is not None and self._conn is not None:
            out["signing"] = self._conn.signing_counts()
        out.update(self.link_stats())
        return out

    def link_stats(self) -> dict:
        """Bytes and messages through the link since it opened, line errors (serial: CRC failures,
        bytes skipped to resync), what was asked (SET_MESSAGE_INTERVAL) and what arrived."""
        if self._conn is None or self._t_open is None:
            return {}
        secs = max(1e-6, time.monotonic() - self._t_open)
        rx, tx = self._conn.byte_counts()
        errs = dict(self._conn.line_errors)
        doc = {"scheme": self.url.scheme, "seconds": round(secs, 2), "bytes_rx": rx, "bytes_tx": tx,
               "state_hz_target": round(self.budget.state_hz, 2),
               "rx_Bps": round(rx / secs, 1), "tx_Bps": round(tx / secs, 1),
               "messages_rx": sum(self.rx_counts.values()),
               "messages_rx_hz": {k: round(v / secs, 2) for k, v in sorted(self.rx_counts.items())},
               "streams_asked_hz": dict(self.streams_asked),
               "crc_errors": errs.get("crc", 0), "resync_skips": errs.get("resync", 0),
               "unknown_message_ids": errs.get("unknown_id", 0), "other_bad_data": errs.get("other", 0),
               "timesync": self.timesync.summary(), "id_clash": self.id_clash}
        if self.url.scheme == "serial":
            w = self._conn.serial_writer
            doc.update(baud=self.url.baud, line_Bps=self.url.baud / 10.0,
                       rx_line_share=round(rx / secs / (self.url.baud / 10.0), 3),
                       tx_line_share=round(tx / secs / (self.url.baud / 10.0), 3),
                       tx_frames_dropped=w.dropped_frames if w else 0, budget=self.budget.as_dict(),
                       streams_switched_off=list(self.streams_switched_off))
        return doc

    @property
    def local_port(self) -> int:
        """UDP port this link is bound to (useful with udpin://127.0.0.1:0)."""
        return self._conn.local_port

    def uptime_ms(self) -> int:
        return int((time.monotonic() - self._t0) * 1000.0) & 0xFFFFFFFF

    def close(self) -> None:
        if self._conn is not None:
            self._conn.close()
            self._conn = None

    def wait_heartbeat(self, timeout_s: float) -> tuple[int, int]:
        """Block until the autopilot's HEARTBEAT; returns its (sysid, compid)."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            self.send_heartbeat_if_due()
            self.poll(min(0.1, max(0.0, deadline - time.monotonic())))
            if self.target_compid is not None and np.isfinite(self.state.t_heartbeat_wall):
                return self.target_sysid, self.target_compid
        raise LinkError(f"no autopilot heartbeat on {self.url.text!r} within {timeout_s:g} s")

    # -- receive ----------------------------------------------------------------------------
    def poll(self, timeout_s: float = 0.0) -> int:
        """Handle every message that has arrived; wait up to timeout_s for the first. Returns count."""
        n = 0
        deadline = time.monotonic() + timeout_s
        recv, handle = self._conn.recv_messages, self._handle
        while True:
            msgs = recv()
            if msgs is not None:
                for msg in msgs:
                    handle(msg)
                n += len(msgs)
                continue
            if self.retry is not None:
                self.retry.poll()
            if self._fallback_at is not None and time.monotonic() >= self._fallback_at:
                self._check_fallback(time.monotonic())
            if self._trim_at is not None and self.adapt_streams and time.monotonic() >= self._trim_at:
                self._trim_streams(time.monotonic())
            remaining = deadline - time.monotonic()
            if n or remaining <= 0:
                return n
            try:
                select.select([self._conn.fileno()], [], [], remaining)
            except (OSError, ValueError):
                return n

    def _is_target(self, msg) -> bool:
        return msg.get_srcSystem() == self.target_sysid and msg.get_srcComponent() == self.target_compid

    def _handle(self, msg) -> None:
        kind = msg.get_type()
        now = time.monotonic()
        if kind == "HEARTBEAT":
            self._on_heartbeat(msg, now)
            return
        if kind == "BAD_DATA" or self.target_compid is None or not self._is_target(msg):
            return
        self.rx_counts[kind] = self.rx_counts.get(kind, 0) + 1
        if kind in filters.STATE_MESSAGES and not filters.plausible(msg):
            self.implausible += 1            # see filters.plausible
            return
        if kind == "ODOMETRY":
            if self._use_odometry:
                self._on_odometry(msg, now)
        elif kind in ("LOCAL_POSITION_NED", "ATTITUDE_QUATERNION") and now - self._t_odometry < ODOMETRY_FRESH_S:
            return                           # ODOMETRY is the state: one coherent sample
        elif kind == "LOCAL_POSITION_NED":
            self.state = self.state.updated(
                p_ned=np.array([msg.x, msg.y, msg.z], float), v_ned=np.array([msg.vx, msg.vy, msg.vz], float),
                t_pos_wall=now, t_pos_vehicle=msg.time_boot_ms / 1000.0)
        elif kind == "ATTITUDE_QUATERNION":
            self.state = self.state.updated(
                q_wxyz=np.array([msg.q1, msg.q2, msg.q3, msg.q4], float),
                omega_frd=np.array([msg.rollspeed, msg.pitchspeed, msg.yawspeed], float),
                t_att_wall=now, t_att_vehicle=msg.time_boot_ms / 1000.0)
        elif kind == "EXTENDED_SYS_STATE":
            self.state = self.state.updated(landed_state=int(msg.landed_state))
        elif kind == "DISTANCE_SENSOR":
            if msg.orientation == mavlink.MAV_SENSOR_ROTATION_PITCH_270:   # facing down (see link/rangefinder.py)
                self.state = self.state.updated(
                    range_down_m=msg.current_distance / 100.0, range_min_m=msg.min_distance / 100.0,
                    range_max_m=msg.max_distance / 100.0, t_range_wall=now, t_range_vehicle=msg.time_boot_ms / 1000.0)
        elif kind == "GPS_GLOBAL_ORIGIN":        # EKF2's origin: where PX4's local NED frame is
            self.origin = (msg.latitude * 1e-7, msg.longitude * 1e-7, msg.altitude * 1e-3)
        elif kind == "COMMAND_ACK":
            self.acks.append(Ack(now, int(msg.command), int(msg.result)))
            if (self._fallback_at is not None and msg.command == mavlink.MAV_CMD_SET_MESSAGE_INTERVAL
                    and msg.result not in (mavlink.MAV_RESULT_ACCEPTED, mavlink.MAV_RESULT_IN_PROGRESS)):
                self._fallback_at = now      # ODOMETRY (asked first) refused
            if self.retry is not None:
                self.retry.acked(msg.command)
        elif kind == "EVENT":
            self._on_event(msg, now)
        elif kind == "CURRENT_EVENT_SEQUENCE":
            self._request_events(self.event_seq.on_current(int(msg.sequence), bool(msg.flags & 1)))
        elif kind == "RESPONSE_EVENT_ERROR":
            if msg.target_system == self.sysid and msg.target_component == self.compid:
                self.event_seq.on_error()
        elif kind == "TIMESYNC":
            self._on_timesync(msg)
        elif kind == "PARAM_VALUE":
            name = msg.param_id.decode("ascii", "replace") if isinstance(msg.param_id, bytes) else str(msg.param_id)
            name = name.split("\x00")[0]
            self.params[name] = (decode_param(msg.param_value, msg.param_type), int(msg.param_type))
        elif kind == "SYS_STATUS":
            rc = mavlink.MAV_SYS_STATUS_SENSOR_RC_RECEIVER
            self.rc_healthy = bool(msg.onboard_control_sensors_present & rc and msg.onboard_control_sensors_health & rc)
        elif kind == "STATUSTEXT":
            sev = STATUSTEXT_SEVERITY[min(int(msg.severity), 7)]
            self.events.append(LinkEvent(now, str(msg.text), "statustext", severity=sev,
                                         t_link_s=now - self._t0))

    def _on_odometry(self, msg, now: float) -> None:
        try:
            p, v, q, w = frames.odometry_to_ned(msg.frame_id, msg.child_frame_id, (msg.x, msg.y, msg.z), msg.q,
                                                (msg.vx, msg.vy, msg.vz), (msg.rollspeed, msg.pitchspeed, msg.yawspeed))
        except frames.FrameError:
            self.bad_frames += 1
            return
        t = msg.time_usec * 1e-6
        self._t_odometry = now
        self._fallback_at = None
        if self.state_source != "odometry":
            self.state_source = "odometry"
        self.state = self.state.updated(p_ned=p, v_ned=v, q_wxyz=q, omega_frd=w, t_pos_wall=now, t_att_wall=now,
                                        t_pos_vehicle=t, t_att_vehicle=t)

    def _check_fallback(self, now: float) -> None:
        """No ODOMETRY within FALLBACK_S of asking (or refused): ask LOCAL_POSITION_NED + ATTITUDE_QUATERNION."""
        self._fallback_at = None
        for msg_id in FALLBACK_STREAMS:
            self.streams_asked[mavlink.mavlink_map[msg_id].msgname] = round(self._state_hz, 2)
            self.command_long(mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, msg_id, 1e6 / self._state_hz)
        self.state_source = "local_position+attitude"

    def _on_event(self, msg, now: float) -> None:
        """A libevents EVENT: decoded, recorded once per sequence number; a gap is re-requested."""
        if msg.destination_system not in (0, self.sysid) or msg.destination_component not in (0, self.compid):
            return
        new, gap = self.event_seq.on_event(int(msg.sequence))
        self._request_events(gap)
        if not new:
            return
        d = px4_events.decode_message(msg)
        if d.severity in HIDDEN_LEVELS:
            return
        self.events.append(LinkEvent(now, d.text, "event", d.id, d.name, d.severity,
                                     msg.event_time_boot_ms / 1000.0, now - self._t0,
                                     int(msg.sequence), d.args))

    def _request_events(self, span) -> None:
        if span is not None and self._conn is not None:
            self._mav.request_event_send(self.target_sysid, self.target_compid, span[0], span[1])

    def _on_timesync(self, msg) -> None:
        now_ns = time.monotonic_ns()
        if msg.tc1 == 0:                 # PX4 asks: answer with our clock (PX4 then knows the offset too)
            self._mav.timesync_send(now_ns, msg.ts1)
            self.timesync.answered += 1
        else:
            self.timesync.on_reply(int(msg.tc1), int(msg.ts1), now_ns)

    def _on_heartbeat(self, msg, now: float) -> None:
        if (msg.get_srcSystem(), msg.get_srcComponent()) == (self.sysid, self.compid) and self.id_clash is None:
            self.id_clash = (self.sysid, self.compid)     # another node (or an echo) uses our ids
            self.events.append(LinkEvent(now, f"another node on this link uses the companion's ids "
                                              f"(sysid {self.sysid}, compid {self.compid}): ids clash",
                                         "note", t_link_s=now - self._t0))
        if msg.autopilot == mavlink.MAV_AUTOPILOT_INVALID or msg.type in _NOT_AUTOPILOTS:
            return
        if self.target_compid is None:
            if self.target_sysid not in (None, msg.get_srcSystem()):
                return
            self.target_sysid, self.target_compid = msg.get_srcSystem(), msg.get_srcComponent()
        if not self._is_target(msg):
            return
        self._conn.lock_peer()
        self.state = self.state.updated(
            custom_mode=int(msg.custom_mode), mode=px4.mode_name(msg.custom_mode),
            armed=bool(msg.base_mode & mavlink.MAV_MODE_FLAG_SAFETY_ARMED), t_heartbeat_wall=now)

    # -- send -------------------------------------------------------------------------------
    def send_heartbeat_if_due(self) -> None:
        now = time.monotonic()
        if now >= self._next_heartbeat:
            self._next_heartbeat = now + 1.0
            self._mav.heartbeat_send(mavlink.MAV_TYPE_ONBOARD_CONTROLLER, mavlink.MAV_AUTOPILOT_INVALID,
                                          0, 0, mavlink.MAV_STATE_ACTIVE)
        if self.target_compid is not None and self.timesync.due(now):
            self._mav.timesync_send(0, time.monotonic_ns())

    # -- parameters -------------------------------------------------------------------------
    def read_params(self, names, timeout_s: float = 3.0, retries: int = 3) -> dict:
        """PARAM_REQUEST_READ each name (all at once), re-asking the missing ones after a wait
        that follows the link's round trip (0.1..0.5 s), at most `retries` times and within
        timeout_s in all. Returns {name: value} for those PARAM_VALUE answered (ints decoded)."""
        names = [str(n) for n in names]
        t_end = time.monotonic() + timeout_s
        for n in names:
            self.params.pop(n, None)
        wait = 0.5
        for attempt in range(retries + 1):
            missing = [n for n in names if n not in self.params]
            if not missing or time.monotonic() >= t_end:
                break
            t_ask = time.monotonic()
            for n in missing:
                self._mav.param_request_read_send(self.target_sysid, self.target_compid, n.encode(), -1)
            t_wait = min(t_end, t_ask + wait)
            first = None
            while time.monotonic() < t_wait and any(n not in self.params for n in missing):
                self.send_heartbeat_if_due()
                self.poll(min(0.02, max(0.0, t_wait - time.monotonic())))
                if first is None and any(n in self.params for n in missing):
                    first = time.monotonic() - t_ask
                    wait = min(0.5, max(0.1, 4.0 * first))
                    t_wait = min(t_end, t_ask + wait)
        return {n: self.params[n][0] for n in names if n in self.params}

    def command_long(self, command: int, *params: float) -> None:
        p = [float(x) for x in params] + [0.0] * (7 - len(params))
        if self.retry is not None:
            self.retry.submit(command, p)       # sent now, or after the one in flight with its id
        else:
            self._mav.command_long_send(self.target_sysid, self.target_compid, command, 0, *p)

    def _send_command(self, command: int, confirmation: int, p: list) -> None:
        """filters.CommandRetry's sender (a re-send: same command, confirmation + 1)."""
        if self._conn is not None:
            self._mav.command_long_send(self.target_sysid, self.target_compid, command,
                                             confirmation, *p)

    def wait_streams(self, timeout_s: float = 6.0, share: float = 0.5, window_s: float = 1.0) -> dict:
        """Until every state stream asked arrives at `share` of its rate over `window_s` (PX4
        scales its streams to the line and takes a moment to give room to the ones asked), at
        most timeout_s. Returns {"seconds", "settled", "hz"}."""
        names = [n for n in self.streams_asked if n in ("ODOMETRY", "LOCAL_POSITION_NED", "ATTITUDE_QUATERNION")]
        t0 = time.monotonic()
        marks = [(t0, {n: self.rx_counts.get(n, 0) for n in names})]
        hz: dict = {}
        while time.monotonic() - t0 < timeout_s:
            self.send_heartbeat_if_due()
            self.poll(0.05)
            now = time.monotonic()
            marks.append((now, {n: self.rx_counts.get(n, 0) for n in names}))
            while len(marks) > 2 and now - marks[1][0] >= window_s:
                marks.pop(0)
            t_a, c_a = marks[0]
            if now - t_a >= window_s:
                hz = {n: (self.rx_counts.get(n, 0) - c_a[n]) / (now - t_a) for n in names}
                if all(hz[n] >= share * self.streams_asked[n] for n in names):
                    return {"seconds": round(now - t0, 2), "settled": True, "hz": {k: round(v, 1) for k, v in hz.items()}}
        return {"seconds": round(time.monotonic() - t0, 2), "settled": False, "hz": {k: round(v, 1) for k, v in hz.items()}}

    def set_budget(self, px4_rate_Bps: float | None) -> None:
        """PX4's data rate on this link (MAV_x_RATE, from the preflight) replaces baud/20."""
        self.budget = link_budget.for_link(self.url.baud or None, px4_rate_Bps)

    def _trim_now(self) -> None:
        """At the stream request: what PX4 sends already plus the state asked, against PX4's rate."""
        secs = max(1e-3, time.monotonic() - self._t_open)
        rates = {k: v / secs for k, v in self.rx_counts.items()}
        need = self._conn.byte_counts()[0] / secs + link_budget.state_Bps(self.streams_asked)
        if secs < 0.5 or need <= link_budget.TRIM_AT_ASK * self.budget.px4_rate_Bps:
            return
        used = link_budget.USED if self._use_odometry else link_budget.USED - {"ODOMETRY"}
        self._switch_off(link_budget.unused_streams(rates, self.streams_asked, used))

    def _switch_off(self, names) -> None:
        for name in names:
            if name not in self.streams_switched_off:
                self.streams_switched_off.append(name)
                self.command_long(mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, link_budget.MSG_IDS[name], -1)

    def _trim_streams(self, now: float) -> None:
        """Once a second on a serial line: switch off what the companion does not read when the
        line is too full for its state stream (budget.to_trim)."""
        secs = now - self._trim_at + 1.0
        self._trim_at = now + 1.0
        counts, self._trim_counts = self._trim_counts, dict(self.rx_counts)
        rates = {k: (v - counts.get(k, 0)) / secs for k, v in self.rx_counts.items()}
        rx = self._conn.byte_counts()[0]
        rx_Bps = (rx - counts.get("__bytes", rx)) / secs
        self._trim_counts["__bytes"] = rx
        if "__bytes" not in counts:
            return                      # the first second only sets the counters
        used = link_budget.USED if self._use_odometry else link_budget.USED - {"ODOMETRY"}
        trim = [n for n in link_budget.to_trim(rates, self.streams_asked, rates, rx_Bps, self.budget.line_Bps, used)
                if n not in self.streams_switched_off]
        if trim:
            self._switch_off(trim)
        else:
            self._ask_more(rates, rx_Bps)

    def _ask_more(self, rates: dict, rx_Bps: float) -> None:
        """PX4 scales every stream by one multiplier (bandwidth, and its TX errors: on a 57600 port
        it gave ~65 % of what was asked with half its data rate unused): when the state still
        arrives below budget.TRIM_ARRIVED of its target and PX4 sends less than its data rate
        allows, ask proportionally more, up to budget.ASK_MORE_MAX of the target."""
        target = self.budget.state_hz
        for name in [n for n in ("ODOMETRY", "LOCAL_POSITION_NED", "ATTITUDE_QUATERNION") if n in self.streams_asked]:
            got, asked = rates.get(name, 0.0), self.streams_asked[name]
            if got <= 0 or got >= link_budget.TRIM_ARRIVED * target or rx_Bps > 0.8 * self.budget.px4_rate_Bps:
                continue
            hz = round(min(link_budget.ASK_MORE_MAX * target, asked * target / got), 2)
            if hz > asked * 1.05:
                self.streams_asked[name] = hz
                self.command_long(mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, link_budget.MSG_IDS[name], 1e6 / hz)

    def default_streams(self) -> dict[int, float]:
        """The telemetry asked for: ODOMETRY at the state rate, or (a serial line without room for
        it) the pair, as budget.py decides."""
        b = self.budget
        if b.state == "odometry":
            return {mavlink.MAVLINK_MSG_ID_ODOMETRY: b.state_hz, mavlink.MAVLINK_MSG_ID_EXTENDED_SYS_STATE: 5.0}
        return {**{m: b.state_hz for m in FALLBACK_STREAMS}, mavlink.MAVLINK_MSG_ID_EXTENDED_SYS_STATE: 2.0}

    def request_streams(self, rates_hz: dict[int, float] | None = None) -> None:
        """SET_MESSAGE_INTERVAL for each telemetry message the companion needs (ODOMETRY first: its
        refusal, or its absence for FALLBACK_S, asks the fallback pair at the same rate)."""
        rates = rates_hz or self.default_streams()
        if mavlink.MAVLINK_MSG_ID_ODOMETRY not in rates and FALLBACK_STREAMS[0] in rates:
            self.state_source = "local_position+attitude"
            self._use_odometry = False
        for msg_id, hz in rates.items():
            self.streams_asked[mavlink.mavlink_map[msg_id].msgname] = round(float(hz), 2)
            self.command_long(mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, msg_id, 1e6 / hz)
        if self.url.scheme == "serial" and self.budget.line_Bps and self.adapt_streams:
            self._trim_at = time.monotonic() + 1.0
            self._trim_now()
        if mavlink.MAVLINK_MSG_ID_ODOMETRY in rates and self.state_source != "odometry":
            self._state_hz = rates[mavlink.MAVLINK_MSG_ID_ODOMETRY]
            self._fallback_at = time.monotonic() + FALLBACK_S

    def set_mode(self, name: str) -> None:
        self.command_long(mavlink.MAV_CMD_DO_SET_MODE, *px4.do_set_mode_params(name))

    def arm(self, arm: bool = True) -> None:
        self.command_long(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1.0 if arm else 0.0)

    def request_origin(self) -> None:
        """Ask for GPS_GLOBAL_ORIGIN (the frame `reposition` needs)."""
        self.command_long(mavlink.MAV_CMD_REQUEST_MESSAGE, mavlink.MAVLINK_MSG_ID_GPS_GLOBAL_ORIGIN)

    def reposition(self, p_ned, speed_mps: float) -> bool:
        """PX4 Hold at a point: MAV_CMD_DO_REPOSITION with its change-mode flag, as COMMAND_INT
        (lat/lon as 1e7 integers: COMMAND_LONG's float32 would place it ~0.4 m off), altitude and
        yaw NaN (kept), at speed_mps. The point's north/east in PX4's local NED frame, through
        EKF2's origin. False without an origin (nothing sent)."""
        if self.origin is None or self._conn is None:
            return False
        lat, lon, _ = frames.ned_to_geodetic(p_ned, *self.origin)
        self._mav.command_int_send(self.target_sysid, self.target_compid, mavlink.MAV_FRAME_GLOBAL,
                                   mavlink.MAV_CMD_DO_REPOSITION, 0, 0, float(speed_mps),
                                   float(mavlink.MAV_DO_REPOSITION_FLAGS_CHANGE_MODE), 0.0, math.nan,
                                   int(round(lat * 1e7)), int(round(lon * 1e7)), math.nan)
        return True

    def send_rates_thrust(self, omega_frd: np.ndarray, thrust: float, time_boot_ms: int) -> None:
        """SET_ATTITUDE_TARGET, body rates rad/s FRD + normalized thrust (setpoint.py made them safe)."""
        self._mav.set_attitude_target_send(
            int(time_boot_ms) & 0xFFFFFFFF, self.target_sysid, self.target_compid, TYPE_MASK_BODY_RATES,
            [1.0, 0.0, 0.0, 0.0], float(omega_frd[0]), float(omega_frd[1]), float(omega_frd[2]),
            float(thrust))
        self.setpoints_sent += 1

    def send_obstacle_distance(self, msg) -> None:
        """OBSTACLE_DISTANCE (offboard/sense/px4out.py made it: finite, in PX4's units) for PX4's
        Collision Prevention and log."""
        self._mav.send(msg)
        self.obstacle_distance_sent += 1

    def stop_streaming(self) -> None:
        """Nothing resends behind our back with pymavlink: stopping is not calling send."""
