"""`offboard daemon`: supervise the link, fly goals sent over the control socket.

Re-entry policy (docs/COMPANION.md): after a failsafe, a pilot override or a lost link the daemon
never re-enters OFFBOARD by itself; only a new `goto` does. SIGHUP reloads the map; SIGTERM asks
PX4 for Hold (if the vehicle is armed) and exits.
"""
from __future__ import annotations

import signal
import sys
import time

import numpy as np

from ..config import ConfigError, check_point_free, load_map
from ..link import LinkError, open_link
from ..mission.controller import Controller
from ..mission.fly import criteria, margin_for_points, resolve_inputs, safety_margin
from ..mission.runner import LANDED_ON_GROUND, Mission, MissionConfig
from .control import ControlError, ControlServer, default_address

RECONNECT_S = 1.0
LINK_TIMEOUT_S = 3.0


class Daemon:
    def __init__(self, a, log):
        self.a, self.log = a, log
        if a.map is None:
            raise ConfigError("command line", "--map", "the daemon needs --map FILE")
        self.inp = resolve_inputs(a, need_goal=False)
        from mavlink_px4.signing import SigningError

        from ..mission.fly import signing_options
        try:
            self.link_kw = signing_options(a).link_kwargs()
        except SigningError as exc:
            raise ConfigError("command line", "--signing-key", str(exc)) from None
        self.link = None
        self.mission: Mission | None = None
        self.ctl: Controller | None = None
        self.stop_reason: str | None = None
        self.reload_requested = False
        self.feed = None            # the live view's sink (--view), given every tick like a Recorder

    # -- link supervision --------------------------------------------------------------------
    def ensure_link(self) -> bool:
        if self.link is not None:
            return True
        try:
            link = open_link(self.a.connect, self.a.backend, **self.link_kw)
            link.wait_heartbeat(RECONNECT_S)
        except LinkError as exc:
            if "link" in locals():
                link.close()
            self.log("link_waiting", error=str(exc))
            return False
        link.request_streams()
        self.link = link
        self.log("link_up", sysid=link.target_sysid, compid=link.target_compid, mode=link.state.mode)
        return True

    def drop_link(self, why: str) -> None:
        self.log("link_down", reason=why)
        if self.link is not None:
            self.link.close()
        self.link, self.mission = None, None

    # -- commands ----------------------------------------------------------------------------
    def handle(self, req: dict) -> dict:
        cmd = req["cmd"]
        if cmd == "status":
            return {"ok": True, "status": self.status()}
        if cmd == "reload_map":
            return self.reload_map()
        if cmd == "hold":
            if self.mission is not None and not self.mission.done:
                self.mission.hold("hold requested over the control socket")
            elif self.link is not None and self.link.state.armed:
                self.link.set_mode("AUTO.LOITER")
            self.log("hold")
            return {"ok": True}
        if cmd == "goto":
            return self.path([req.get("goal")], "goal")
        if cmd == "path":
            wps = req.get("waypoints")
            if not isinstance(wps, list) or not wps:
                return {"ok": False, "error": "path needs waypoints: a non-empty list of [x, y, z] (map frame)"}
            return self.path(wps, "waypoints")
        return {"ok": False, "error": f"unknown cmd {cmd!r} (goto, path, hold, status, reload_map)"}

    def path(self, points, field: str) -> dict:
        """Fly to the points in turn (map frame), each leg routed (docs/ROUTE.md) unless --no-route;
        refused, naming the point or the leg, when one is inside an obstacle or has no route."""
        m = self.inp.obstacle_map
        goals = []
        for k, goal in enumerate(points):
            name = field if field == "goal" else f"{field}[{k}]"
            try:
                g = np.array(goal, float).reshape(3)
            except (TypeError, ValueError):
                return {"ok": False, "error": f"{name} must be [x, y, z] numbers (map frame)"}
            if not np.all(np.isfinite(g)):
                return {"ok": False, "error": f"{name} must be finite"}
            try:
                check_point_free(m, g, m.path, name, margin=margin_for_points(self.a, self.inp.vehicle))
            except ConfigError as exc:
                return {"ok": False, "error": str(exc)}
            goals.append(m.from_map_frame(g))
        if self.link is None:
            return {"ok": False, "error": "no link to the autopilot (reconnecting)"}
        legs, routes = [], []
        if getattr(self.a, "no_route", False):
            legs = [(g, None) for g in goals]
        else:
            frm = self._route_origin()
            for k, g in enumerate(goals):
                try:
                    f = self._plan(frm, g)
                except ValueError as exc:         # NoRouteError
                    leg = "to the goal" if field == "goal" else f"to {field}[{k}]"
                    return {"ok": False, "error": f"no route {leg}: {exc}"}
                legs.append((g, f))
                routes.append(f.route.as_dict(m.to_map_frame))
                frm = g
        if self.mission is not None and not self.mission.done:
            self.mission.set_path(legs)
        else:
            self.start_mission(legs)
        reply = {"ok": True, field: [[float(x) for x in m.to_map_frame(g)] for g in goals]}
        if field == "goal":
            reply["goal"] = reply["goal"][0]
        if routes:
            reply["routes"] = routes
        return reply

    def _route_origin(self) -> np.ndarray:
        """Where the next route starts: the vehicle, or above it (the take-off point) on the ground."""
        s, m = self.link.state, self.inp.obstacle_map
        on_ground = not s.armed or s.landed_state == LANDED_ON_GROUND
        if self.mission is not None and not self.mission.done and not on_ground:
            return np.array(s.p_ned, float)
        if self.a.start:
            return m.from_map_frame(np.array(self.a.start, float))
        return np.array(s.p_ned, float) + (np.array([0.0, 0.0, -2.0]) if on_ground else 0.0)

    def _plan(self, frm, goal):
        from ..mission.fly import follower_for
        from ..mission.routing import plan_for
        if self.ctl is None:
            self._make_controller()
        route, _ = plan_for(self.inp.obstacle_map, safety_margin(self.a, self.inp.vehicle), frm, goal)
        return follower_for(route, self.ctl, self.inp.gains)

    def _make_controller(self) -> None:
        a, inp = self.a, self.inp
        self.ctl = Controller(inp.vehicle, inp.gains, inp.obstacle_map, hover_thrust=a.hover_thrust,
                              margin_m=safety_margin(a, inp.vehicle))

    def start_mission(self, legs) -> None:
        a, inp = self.a, self.inp
        if self.ctl is None:
            self._make_controller()
        goal_ned = legs[0][0]
        start_ned = inp.obstacle_map.from_map_frame(np.array(a.start, float)) if a.start else None
        cfg = MissionConfig(goal_ned=goal_ned, start_ned=start_ned, rate_hz=a.rate, lockstep=a.lockstep,
                            hold_at_goal=True, lockstep_tolerance_ms=a.lockstep_tolerance_ms,
                            lockstep_resend_s=a.lockstep_resend_ms / 1000.0,
                            lockstep_spin_s=a.lockstep_spin_us * 1e-6, **criteria(a))
        self.mission = Mission(self.link, self.ctl, cfg, inp.obstacle_map, recorder=self.feed, log=self.log)
        self.mission.follower = legs[0][1]
        self.mission._legs = list(legs[1:])
        if legs[0][1] is not None:
            def replan(p_ned, avoid, _goal=goal_ned):
                from ..mission.fly import follower_for
                from ..mission.routing import plan_for
                r, _ = plan_for(inp.obstacle_map, safety_margin(a, inp.vehicle), p_ned, self.mission.goal_ned,
                                avoid=avoid)
                return follower_for(r, self.ctl, inp.gains)
            self.mission.replan = replan
        self.log("mission_start", goal=[round(float(x), 3) for x in inp.obstacle_map.to_map_frame(goal_ned)])

    def reload_map(self) -> dict:
        self.reload_requested = False
        try:
            m = load_map(self.inp.map_path, getattr(self.a, "voxel", None)).with_ground_default(
                self.inp.vehicle.gravity_mps2)
        except ConfigError as exc:
            self.log("map_reload_failed", error=str(exc))
            return {"ok": False, "error": str(exc)}
        self.inp.obstacle_map = m
        if self.ctl is not None:
            self.ctl.set_map(m)
        if self.mission is not None:
            self.mission.map = m
        self.log("map_reloaded", path=m.path, obstacles=m.n_obstacles)
        return {"ok": True, "obstacles": m.n_obstacles}

    def status(self) -> dict:
        base = {"link": self.link is not None, "map": self.inp.map_path}
        if self.mission is not None:
            base.update(self.mission.status())
        elif self.link is not None:
            s = self.link.state
            base.update({"phase": "idle", "mode": s.mode, "armed": s.armed})
        else:
            base.update({"phase": "no_link"})
        return base

    # -- loop --------------------------------------------------------------------------------
    def step(self, server: ControlServer) -> None:
        while not server.requests.empty():
            req, reply_q = server.requests.get_nowait()
            reply_q.put(self.handle(req))
        if self.reload_requested:
            self.reload_map()
        if not self.ensure_link():
            time.sleep(0.2)
            return
        m = self.mission
        if m is not None and not m.done:
            m.tick()
            if m.done:
                self.log("mission_end", outcome=m.report.outcome.value, reason=m.report.reason)
                if m.report.outcome.value in ("link_lost",):
                    self.drop_link(m.report.reason)
            return
        self.link.send_heartbeat_if_due()
        self.link.poll(0.02)
        if time.monotonic() - self.link.state.t_heartbeat_wall > LINK_TIMEOUT_S:
            self.drop_link(f"no heartbeat for {LINK_TIMEOUT_S:g} s")

    def shutdown(self) -> None:
        """SIGTERM: Hold over MAVLink (if we command or the vehicle is armed), then exit."""
        m = self.mission
        if m is not None and not m.done:
            m.interrupt(self.stop_reason or "SIGTERM")
            t_end = time.monotonic() + 10.0
            while not m.done and time.monotonic() < t_end:
                m.tick()
        elif self.link is not None and self.link.state.armed:
            self.link.set_mode("AUTO.LOITER")
        self.log("exit", reason=self.stop_reason)
        if self.link is not None:
            self.link.close()


def _start_view(d: Daemon, port: int | None):
    """The live 3D view (`--view PORT`, docs/VIEWER.md), or None; OSError names the port."""
    if port is None:
        return None
    from ..viewer.live import LiveView
    try:
        view = LiveView(d, port).start()
    except OSError as exc:
        raise OSError(f"--view {port}: cannot listen on 127.0.0.1:{port}: {exc.strerror or exc}") from None
    d.feed = view.feed
    return view


def run_daemon(a, log) -> int:
    server = view = None
    try:
        d = Daemon(a, log)
        server = ControlServer(a.control or default_address()).start()
        view = _start_view(d, getattr(a, "view", None))
    except (ConfigError, ControlError, OSError) as exc:
        if server is not None:
            server.close()
        print(f"offboard daemon: error: {exc}", file=sys.stderr)
        return 2
    extra = {"view": view.server.url, "view_port": view.server.port} if view else {}
    log("ready", control=server.address, connect=a.connect, map=d.inp.map_path, **extra)
    signal.signal(signal.SIGTERM, lambda *_: setattr(d, "stop_reason", "SIGTERM"))
    signal.signal(signal.SIGINT, lambda *_: setattr(d, "stop_reason", "SIGINT"))
    signal.signal(signal.SIGHUP, lambda *_: setattr(d, "reload_requested", True))
    try:
        while d.stop_reason is None:
            d.step(server)
        d.shutdown()
    finally:
        server.close()
        if view is not None:
            view.close()
    return 0
