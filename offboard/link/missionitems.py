"""The mission PX4 holds, downloaded as a ground station does (MAVLink's mission protocol), and
where its local frame is (EKF2's origin, home). docs/ROUTE.md, "PX4 missions".

  MISSION_REQUEST_LIST -> MISSION_COUNT -> (MISSION_REQUEST_INT i -> MISSION_ITEM_INT i)* -> MISSION_ACK
  MAV_CMD_REQUEST_MESSAGE GPS_GLOBAL_ORIGIN (49), HOME_POSITION (242)

Each request is re-sent up to `retries` times (`timeout_s` apart); an item is asked for until its
sequence number answers. Run on its own short-lived connection before the flight's link is opened
(one UDP port, one socket). Raises LinkError naming what did not answer.
"""
from __future__ import annotations

import os
import time
from dataclasses import dataclass

os.environ.setdefault("MAVLINK20", "1")
from mavlink_px4 import adapter, dialect  # noqa: E402

from .url import LinkError, parse_url  # noqa: E402

mv = dialect
MISSION_TYPE_MISSION = 0


@dataclass(frozen=True)
class MissionItem:
    seq: int
    frame: int          # MAV_FRAME_*
    command: int        # MAV_CMD_*
    param1: float
    param2: float
    param3: float
    param4: float
    x: int              # lat deg * 1e7 (global frames), or x m * 1e4 (local frames: MISSION_ITEM_INT)
    y: int
    z: float            # altitude m (frame-dependent) or local z
    autocontinue: int

    @property
    def name(self) -> str:
        enum = mv.enums["MAV_CMD"].get(self.command)
        return enum.name if enum is not None else f"MAV_CMD {self.command}"


@dataclass(frozen=True)
class Downloaded:
    items: list
    origin: tuple | None        # (lat deg, lon deg, alt m AMSL) of EKF2's local frame
    home: tuple | None          # (lat, lon, alt AMSL, x, y, z local NED)


class _Session:
    def __init__(self, url: str, sysid: int, compid: int):
        u = parse_url(url)
        try:
            self.conn = adapter.Connection(u.pymavlink_device(), baud=u.baud or 57600, source_system=sysid,
                                           source_component=compid)
        except (OSError, ValueError) as exc:
            raise LinkError(f"cannot open {u.text!r}: {exc}") from None
        self.mav = self.conn.mav
        self.target = None
        self.origin = self.home = None

    def recv(self, timeout_s: float):
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            msgs = self.conn.recv_messages()
            if msgs:
                for m in msgs:
                    kind = m.get_type()
                    if kind == "HEARTBEAT" and self.target is None and m.get_srcComponent() == 1:
                        self.target = (m.get_srcSystem(), m.get_srcComponent())
                    elif kind == "GPS_GLOBAL_ORIGIN":
                        self.origin = (m.latitude * 1e-7, m.longitude * 1e-7, m.altitude * 1e-3)
                    elif kind == "HOME_POSITION":
                        self.home = (m.latitude * 1e-7, m.longitude * 1e-7, m.altitude * 1e-3, m.x, m.y, m.z)
                    yield m
            else:
                time.sleep(0.005)

    def heartbeat(self) -> None:
        self.mav.heartbeat_send(mv.MAV_TYPE_ONBOARD_CONTROLLER, mv.MAV_AUTOPILOT_INVALID, 0, 0, mv.MAV_STATE_ACTIVE)

    def close(self) -> None:
        self.conn.close()


def download_mission(url: str, *, timeout_s: float = 1.0, retries: int = 5, wait_heartbeat_s: float = 10.0,
                     sysid: int = 1, compid: int = mv.MAV_COMP_ID_ONBOARD_COMPUTER) -> Downloaded:
    """The autopilot's mission items, its EKF origin and home (None where it did not answer)."""
    s = _Session(url, sysid, compid)
    try:
        t_end = time.monotonic() + wait_heartbeat_s
        while s.target is None and time.monotonic() < t_end:
            s.heartbeat()
            for _ in s.recv(0.2):
                if s.target is not None:
                    break
        if s.target is None:
            raise LinkError(f"no autopilot heartbeat on {url!r} within {wait_heartbeat_s:g} s")
        if hasattr(s.conn, "lock_peer"):
            s.conn.lock_peer()
        ts, tc = s.target
        count = None
        for _ in range(retries):
            s.mav.mission_request_list_send(ts, tc, MISSION_TYPE_MISSION)
            for m in s.recv(timeout_s):
                if m.get_type() == "MISSION_COUNT" and m.mission_type == MISSION_TYPE_MISSION:
                    count = int(m.count)
                    break
            if count is not None:
                break
        if count is None:
            raise LinkError(f"the autopilot did not answer MISSION_REQUEST_LIST ({retries} tries)")
        items = []
        for seq in range(count):
            item = None
            for _ in range(retries):
                s.mav.mission_request_int_send(ts, tc, seq, MISSION_TYPE_MISSION)
                for m in s.recv(timeout_s):
                    if m.get_type() == "MISSION_ITEM_INT" and m.seq == seq:
                        item = MissionItem(int(m.seq), int(m.frame), int(m.command), float(m.param1),
                                           float(m.param2), float(m.param3), float(m.param4), int(m.x), int(m.y),
                                           float(m.z), int(m.autocontinue))
                        break
                if item is not None:
                    break
            if item is None:
                raise LinkError(f"mission item {seq} of {count} not received ({retries} tries)")
            items.append(item)
        s.mav.mission_ack_send(ts, tc, mv.MAV_MISSION_ACCEPTED, MISSION_TYPE_MISSION, 0)
        for msg_id in (mv.MAVLINK_MSG_ID_GPS_GLOBAL_ORIGIN, mv.MAVLINK_MSG_ID_HOME_POSITION):
            for _ in range(retries):
                s.mav.command_long_send(ts, tc, mv.MAV_CMD_REQUEST_MESSAGE, 0, msg_id, 0, 0, 0, 0, 0, 0)
                got = False
                for m in s.recv(timeout_s):
                    if m.get_msgId() == msg_id:
                        got = True
                        break
                if got:
                    break
        return Downloaded(items, s.origin, s.home)
    finally:
        s.close()
