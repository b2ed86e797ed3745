"""Incoming MAVLink: commands (COMMAND_LONG/INT, each ACKed to its sender), setpoints, parameters,
PING/TIMESYNC, the mission protocol (sim/mission.py). Messages for other systems/components are ignored.

What the handlers see is `HandlerParts`, never the Simulator: the commander, the vehicle part
(`flight`: clock, estimate, home, grounded), the parameters, the telemetry part (streams on
request, their intervals), the links (replies to a sender), the notices (STATUSTEXT, the commander's
queued EVENTs), the mission store, the truth log, and three functions it is handed: the
setpoint input (sim/lockstep.py), the sender check (sim/robustness.py), what a parameter change re-applies.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

from mavlink_px4 import obstacle_distance as od
from offboard import px4
from sim import commander as cmdr, telemetry
from sim.params import ParamError
from sim.transport import COMPID, SYSID, mavlink2 as mv

CMD_NAV_LOITER_UNLIM, CMD_NAV_RTL, CMD_NAV_LAND, CMD_NAV_TAKEOFF = (
    mv.MAV_CMD_NAV_LOITER_UNLIM, mv.MAV_CMD_NAV_RETURN_TO_LAUNCH, mv.MAV_CMD_NAV_LAND, mv.MAV_CMD_NAV_TAKEOFF)
CMD_DO_SET_MODE, CMD_ARM_DISARM = mv.MAV_CMD_DO_SET_MODE, mv.MAV_CMD_COMPONENT_ARM_DISARM
CMD_DO_REPOSITION = mv.MAV_CMD_DO_REPOSITION
CMD_SET_MESSAGE_INTERVAL, CMD_REQUEST_MESSAGE, CMD_REQUEST_AUTOPILOT_CAPABILITIES = (
    mv.MAV_CMD_SET_MESSAGE_INTERVAL, mv.MAV_CMD_REQUEST_MESSAGE, mv.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES)
# Messages that command the vehicle: accepted only from the expected senders (--accept-sysid/-compid).
CONTROL_MESSAGES = {"SET_ATTITUDE_TARGET", "COMMAND_LONG", "COMMAND_INT", "SET_MODE", "PARAM_SET"}


def _num(x) -> float:
    try:
        return float(x)
    except (TypeError, ValueError):
        return float("nan")


@dataclass
class HandlerParts:
    commander: object                      # sim/commander.py's Commander
    flight: object                         # sim/flight.py's Flight: t_sim, estimate(), home_ned, grounded
    params: object                         # sim/params.py's Params
    telemetry: object                      # sim/telemetry.py's Streams
    links: dict                            # name -> sim/transport.py's Link
    notices: object                        # sim/notices.py's Notices
    mission: object                        # sim/mission.py's MissionStore
    log: object                            # sim/truthlog.py's TruthLog
    obstacle_distance: object              # sim/shown.py's ObstacleDistanceSeen
    navigator: object                      # sim/navigator.py's Navigator (DO_REPOSITION's Hold point)
    on_setpoint: Callable[[object, str], None]
    sender_ok: Callable[[object], bool] = lambda msg: True
    param_changed: Callable[[str], None] = lambda name: None


class Handlers:
    def __init__(self, parts: HandlerParts):
        self.p = parts

    def handle(self, msg, link: str, addr) -> None:
        t = msg.get_type()
        fn = getattr(self, "on_" + t.lower(), None)
        if fn is None:
            return
        tgt = getattr(msg, "target_system", 0)
        if t not in ("PING",) and tgt not in (0, SYSID):
            return
        if t in CONTROL_MESSAGES and not self.p.sender_ok(msg):
            return                 # not from an expected sender: counted, logged, no answer
        fn(msg, link, addr)

    # --- helpers -------------------------------------------------------------------------------
    def ack(self, msg, link, addr, command: int, result: int) -> None:
        a = mv.MAVLink_command_ack_message(command, result, 0, 0, msg.get_srcSystem(), msg.get_srcComponent())
        self.p.links[link].send(a, addr)

    def _param_value(self, name: str):
        p = self.p.params
        return mv.MAVLink_param_value_message(name.encode(), p.wire_value(name), p.spec(name).ptype,
                                              len(p.names), p.index(name))

    # --- setpoints -------------------------------------------------------------------------------
    def on_set_attitude_target(self, msg, link, addr) -> None:
        if msg.target_component not in (0, COMPID):
            return
        self.p.on_setpoint(msg, link)

    def on_obstacle_distance(self, msg, link, addr) -> None:
        """PX4 publishes it for Collision Prevention (uORB obstacle_distance); here it is kept
        as PX4 would log it: counted, its nearest return, and whether it could be read."""
        try:
            _, r = od.decode(msg)
        except ValueError:
            self.p.obstacle_distance.invalid += 1
            return
        self.p.obstacle_distance.seen(self.p.flight.t_sim, r, int(msg.frame))

    # --- commands ---------------------------------------------------------------------------------
    def on_command_long(self, msg, link, addr) -> None:
        if msg.target_component not in (0, COMPID):
            return
        p = [_num(getattr(msg, f"param{i}")) for i in range(1, 8)]
        self.command(msg, link, addr, msg.command, p)

    def on_command_int(self, msg, link, addr) -> None:
        if msg.target_component not in (0, COMPID):
            return
        p = [_num(msg.param1), _num(msg.param2), _num(msg.param3), _num(msg.param4),
             msg.x * 1e-7, msg.y * 1e-7, _num(msg.z)]
        self.command(msg, link, addr, msg.command, p)

    def command(self, msg, link, addr, command: int, p: list) -> None:
        parts, c = self.p, self.p.commander
        t = parts.flight.t_sim
        parts.log.event(f"command {command} from {msg.get_srcSystem()}/{msg.get_srcComponent()} on {link}")
        if command == CMD_ARM_DISARM:
            force = abs(p[1] - px4.FORCE_MAGIC) < 0.5
            res = c.arm(t, force) if p[0] >= 0.5 else c.disarm(t, force)
            if res == cmdr.ACCEPTED and c.armed and p[0] >= 0.5:
                f = parts.flight
                est = f.estimate()                   # PX4 sets home from its estimate
                f.home_ned[:2] = est.p_ned[:2]
                if f.is_multicopter and f.grounded:
                    f.home_ned[2] = est.p_ned[2]
        elif command == CMD_DO_SET_MODE:
            self.ack(msg, link, addr, command, cmdr.ACCEPTED)  # the MAVLink layer's immediate ACK
            res = self._set_mode(p)
        elif command == CMD_NAV_TAKEOFF:
            res = self._takeoff(p[6])
        elif command == CMD_NAV_LAND:
            res = c.request_mode("AUTO.LAND", t)
        elif command == CMD_NAV_RTL:
            res = c.request_mode("AUTO.RTL", t)
        elif command == CMD_NAV_LOITER_UNLIM:
            res = c.request_mode("AUTO.LOITER", t)
        elif command == CMD_DO_REPOSITION:
            res = self._reposition(p)
        elif command == CMD_SET_MESSAGE_INTERVAL:
            res = self._set_interval(link, p[0], p[1])
        elif command in (CMD_REQUEST_MESSAGE, CMD_REQUEST_AUTOPILOT_CAPABILITIES):
            mid = mv.MAVLINK_MSG_ID_AUTOPILOT_VERSION if command == CMD_REQUEST_AUTOPILOT_CAPABILITIES else p[0]
            name = telemetry.NAMES.get(int(mid)) if math.isfinite(mid) else None
            name = name if name and parts.telemetry.has(name) else None
            res = cmdr.ACCEPTED if name or (math.isfinite(mid) and int(mid) == 0) else cmdr.UNSUPPORTED
            self.ack(msg, link, addr, command, res)
            if name:
                parts.telemetry.send_stream(link, name, addr)
            elif res == cmdr.ACCEPTED:
                parts.links[link].send(parts.telemetry.heartbeat(), addr)
            return
        else:
            res = cmdr.UNSUPPORTED
        parts.notices.flush(c.events, t)
        parts.log.event(f"ack {command} result {res}")
        self.ack(msg, link, addr, command, res)

    def _set_mode(self, p: list) -> int:
        if not all(math.isfinite(x) for x in p[:3]) or not (int(p[0]) & px4.MODE_FLAG_CUSTOM_MODE_ENABLED):
            return cmdr.DENIED
        name = px4.mode_name(px4.encode_custom_mode(int(p[1]) & 0xFF, int(p[2]) & 0xFF))
        return self.p.commander.request_mode(name, self.p.flight.t_sim)

    def _reposition(self, p: list) -> int:
        """MAV_CMD_DO_REPOSITION as PX4 v1.16 takes it: armed only; with the change-mode flag
        (param2 bit 0) it switches to Hold (AUTO.LOITER), which then flies to the point at param1
        m/s (> 0; else MPC_XY_CRUISE) and holds there; NaN latitude/longitude/altitude keep the
        current one. Without the flag, a vehicle already in Hold moves its Hold point."""
        parts, c = self.p, self.p.commander
        if not c.armed or not parts.flight.is_multicopter:
            return cmdr.DENIED
        flags = int(p[1]) if math.isfinite(p[1]) else 0
        if flags & 1:
            res = c.request_mode("AUTO.LOITER", parts.flight.t_sim)
            if res != cmdr.ACCEPTED:
                return res
        elif c.nav != "AUTO.LOITER":
            return cmdr.TEMPORARILY_REJECTED
        here = parts.flight.estimate().p_ned
        n, e, d = telemetry.geodetic_to_ned(p[4], p[5], p[6])
        target = [n if math.isfinite(p[4]) else here[0], e if math.isfinite(p[5]) else here[1],
                  d if math.isfinite(p[6]) else here[2]]
        parts.navigator.reposition(target, p[0] if math.isfinite(p[0]) and p[0] > 0 else None)
        return cmdr.ACCEPTED

    def _takeoff(self, alt_amsl: float) -> int:
        parts = self.p
        if not parts.flight.is_multicopter:
            return cmdr.DENIED
        default_alt = True
        if math.isfinite(alt_amsl):
            rel = alt_amsl - (telemetry.ALT0_M - parts.flight.home_ned[2])
            if rel > 0.5:
                parts.params.set("MIS_TAKEOFF_ALT", round(rel, 3))
                default_alt = False
        res = parts.commander.request_mode("AUTO.TAKEOFF", parts.flight.t_sim)
        if res == cmdr.ACCEPTED and default_alt:
            parts.commander.event("navigator_takeoff_default_alt", float(parts.params["MIS_TAKEOFF_ALT"]))
        return res

    def _set_interval(self, link: str, mid: float, interval_us: float) -> int:
        if not (math.isfinite(mid) and math.isfinite(interval_us)):
            return cmdr.DENIED
        if int(mid) == 0:  # HEARTBEAT stays at 1 Hz, as PX4's
            return cmdr.ACCEPTED
        name = telemetry.NAMES.get(int(mid))
        if name is None or name in telemetry.REQUEST_ONLY or not self.p.telemetry.has(name):
            return cmdr.UNSUPPORTED
        self.p.telemetry.sched[link].set_interval(name, interval_us, self.p.flight.t_sim)
        return cmdr.ACCEPTED

    def on_set_mode(self, msg, link, addr) -> None:
        """The legacy SET_MODE message (MAVProxy): answered with one COMMAND_ACK for DO_SET_MODE."""
        res = self._set_mode([float(msg.base_mode), float((msg.custom_mode >> 16) & 0xFF),
                              float((msg.custom_mode >> 24) & 0xFF)])
        self.ack(msg, link, addr, CMD_DO_SET_MODE, res)

    # --- parameters -------------------------------------------------------------------------------
    def on_param_request_list(self, msg, link, addr) -> None:
        for name in self.p.params.names:
            self.p.links[link].send(self._param_value(name), addr)

    def _param_name(self, raw) -> str:
        if isinstance(raw, bytes):
            raw = raw.decode("ascii", "replace")
        return str(raw).split("\x00")[0]

    def on_param_request_read(self, msg, link, addr) -> None:
        p = self.p.params
        if msg.param_index >= 0:
            if msg.param_index >= len(p.names):
                return
            name = p.names[msg.param_index]
        else:
            name = self._param_name(msg.param_id)
            if name not in p:
                return
        self.p.links[link].send(self._param_value(name), addr)

    def on_param_set(self, msg, link, addr) -> None:
        p, name = self.p.params, self._param_name(msg.param_id)
        if name not in p:
            return
        try:
            p.set(name, p.from_wire(name, msg.param_value, msg.param_type))
            self.p.param_changed(name)
            self.p.log.event(f"param {name}={p[name]}")
        except ParamError as exc:
            self.p.notices.statustext(4, f"param set rejected: {exc}")
        for lk in self.p.links.values():  # PX4 broadcasts the new value
            lk.send(self._param_value(name))

    # --- misc ---------------------------------------------------------------------------------------
    def on_ping(self, msg, link, addr) -> None:
        if msg.target_system == 0:
            reply = mv.MAVLink_ping_message(msg.time_usec, msg.seq, msg.get_srcSystem(), msg.get_srcComponent())
            self.p.links[link].send(reply, addr)

    def on_timesync(self, msg, link, addr) -> None:
        if msg.tc1 == 0:
            now_ns = int(self.p.flight.t_sim * 1e9)
            self.p.links[link].send(mv.MAVLink_timesync_message(now_ns, msg.ts1), addr)

    def on_request_event(self, msg, link, addr) -> None:
        """REQUEST_EVENT: the held EVENTs again, or RESPONSE_EVENT_ERROR (sim/events.py)."""
        if msg.target_component not in (0, COMPID):
            return
        for m in self.p.notices.events.request(msg.first_sequence, msg.last_sequence,
                                               (msg.get_srcSystem(), msg.get_srcComponent())):
            self.p.links[link].send(m, addr)

    # --- missions (sim/mission.py) ------------------------------------------------------------
    def _mission(self, fn, msg, link, addr) -> None:
        if getattr(msg, "target_component", 0) not in (0, COMPID):
            return
        fn(msg, lambda m: self.p.links[link].send(m, addr))

    def on_mission_count(self, msg, link, addr) -> None:
        self._mission(self.p.mission.on_count, msg, link, addr)

    def on_mission_item_int(self, msg, link, addr) -> None:
        self._mission(self.p.mission.on_item, msg, link, addr)

    def on_mission_request_list(self, msg, link, addr) -> None:
        self._mission(self.p.mission.on_request_list, msg, link, addr)

    def on_mission_request_int(self, msg, link, addr) -> None:
        self._mission(self.p.mission.on_request, msg, link, addr)

    def on_mission_request(self, msg, link, addr) -> None:
        self._mission(self.p.mission.on_request, msg, link, addr)

    def on_mission_clear_all(self, msg, link, addr) -> None:
        self._mission(self.p.mission.on_clear_all, msg, link, addr)
