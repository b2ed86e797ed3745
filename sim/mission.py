"""The vehicle's mission store and PX4's MAVLink mission protocol, as a ground station sees it.

Upload: MISSION_COUNT, then the vehicle asks for each item with MISSION_REQUEST_INT and ends with
MISSION_ACK (ACCEPTED; ERROR on an item out of order is answered by asking again, as PX4 does).
Download: MISSION_REQUEST_LIST -> MISSION_COUNT, MISSION_REQUEST(_INT) -> MISSION_ITEM_INT.
MISSION_CLEAR_ALL -> MISSION_ACK. Only the mission plan (mission_type 0) is kept; fence and rally
uploads are refused with MAV_MISSION_UNSUPPORTED. Items are stored as received and not flown:
the bundled vehicle has no AUTO.MISSION mode (docs/SIMULATOR.md).
"""
from __future__ import annotations

from sim.transport import mavlink2 as mv

MISSION = mv.MAV_MISSION_TYPE_MISSION


class MissionStore:
    def __init__(self):
        self.items: list = []                 # MAVLink_mission_item_int_message, seq 0..n-1
        self._incoming: list | None = None    # an upload under way
        self._count = 0
        self._peer = None

    def on_count(self, msg, send) -> None:
        peer = (msg.get_srcSystem(), msg.get_srcComponent())
        mtype = getattr(msg, "mission_type", MISSION)
        if mtype != MISSION:
            send(mv.MAVLink_mission_ack_message(*peer, mv.MAV_MISSION_UNSUPPORTED, mtype))
            return
        if msg.count == 0:
            self.items, self._incoming = [], None
            send(mv.MAVLink_mission_ack_message(*peer, mv.MAV_MISSION_ACCEPTED, MISSION))
            return
        if self._incoming is None or peer != self._peer or msg.count != self._count:
            self._incoming, self._count, self._peer = [], int(msg.count), peer
        self._request(len(self._incoming), send)          # a repeated COUNT: ask again for the next

    def on_item(self, msg, send) -> None:
        if self._incoming is None or getattr(msg, "mission_type", MISSION) != MISSION:
            return
        if (msg.get_srcSystem(), msg.get_srcComponent()) != self._peer:
            return
        expected = len(self._incoming)
        if msg.seq != expected:
            self._request(expected, send)
            return
        self._incoming.append(msg)
        if len(self._incoming) < self._count:
            self._request(len(self._incoming), send)
            return
        self.items, self._incoming = self._incoming, None
        send(mv.MAVLink_mission_ack_message(*self._peer, mv.MAV_MISSION_ACCEPTED, MISSION))

    def _request(self, seq: int, send) -> None:
        send(mv.MAVLink_mission_request_int_message(*self._peer, seq, MISSION))

    def on_request_list(self, msg, send) -> None:
        mtype = getattr(msg, "mission_type", MISSION)
        n = len(self.items) if mtype == MISSION else 0
        send(mv.MAVLink_mission_count_message(msg.get_srcSystem(), msg.get_srcComponent(), n, mtype))

    def on_request(self, msg, send) -> None:
        peer = (msg.get_srcSystem(), msg.get_srcComponent())
        if getattr(msg, "mission_type", MISSION) != MISSION or not 0 <= msg.seq < len(self.items):
            send(mv.MAVLink_mission_ack_message(*peer, mv.MAV_MISSION_INVALID_SEQUENCE,
                                                getattr(msg, "mission_type", MISSION)))
            return
        it = self.items[msg.seq]
        send(mv.MAVLink_mission_item_int_message(
            *peer, it.seq, it.frame, it.command, 1 if it.seq == 0 else 0, it.autocontinue, it.param1, it.param2,
            it.param3, it.param4, it.x, it.y, it.z, MISSION))

    def on_clear_all(self, msg, send) -> None:
        peer = (msg.get_srcSystem(), msg.get_srcComponent())
        self.items, self._incoming = [], None
        send(mv.MAVLink_mission_ack_message(*peer, mv.MAV_MISSION_ACCEPTED,
                                            getattr(msg, "mission_type", MISSION)))
