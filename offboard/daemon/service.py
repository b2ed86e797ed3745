"""`offboard daemon`: supervise the link, fly goals sent over the control socket.

Re-entry policy (docs/COMPANION.md): after a failsafe, a pilot override or a lost link the daemon
never re-enters OFFBOARD by itself; only a new `goto` does. SIGHUP reloads the map; SIGTERM asks
PX4 for Hold (if the vehicle is armed) and exits. As a service (packaging/systemd/): its flags
from `--config FILE` (config.py), its events as journald reads them (journal.py), each mission's
log and summary in `--log-dir` within `--log-dir-max-mb` (logdir.py). At start, control requests
wait (at most STARTUP_S) until the link is up and the vehicle's state is in, so the first
`status` after a restart reports the vehicle as it is (often in PX4's failsafe) and nothing else
happens: the daemon never re-enters OFFBOARD on its own.
"""
from __future__ import annotations

import os
import signal
import sys
import time

import numpy as np

from ..config import ConfigError, check_point_free, load_map
from ..link import LinkError, open_link
from ..mission.controller import Controller
from ..mission.inputs import criteria, margin_for_points, resolve_inputs, safety_margin
from ..mission.options import DaemonOptions, flight_options
from ..mission.progress import ProgressMonitor
from ..mission.runner import LANDED_ON_GROUND, Mission, MissionConfig
from ..summary import FlightSummary
from .control import ControlError, ControlServer, default_address

RECONNECT_S = 1.0
LINK_TIMEOUT_S = 3.0
STARTUP_S = 4.0          # requests held at start until the vehicle's state is in (< the server's 5 s)


class Daemon:
    def __init__(self, a: DaemonOptions, log):
        self.a, self.log = a, log
        self.fly = flight_options(a)      # what each flight is given, as `fly`'s options (inputs.py reads them)
        if a.map is None:
            raise ConfigError("command line", "--map", "the daemon needs --map FILE")
        self.inp = resolve_inputs(self.fly, need_goal=False)
        from mavlink_px4.signing import SigningError

        from ..mission.inputs import signing_options
        try:
            self.link_kw = signing_options(self.fly).link_kwargs()
        except SigningError as exc:
            raise ConfigError("command line", "--signing-key", str(exc)) from None
        self.link = None
        self.mission: Mission | None = None
        self.ctl: Controller | None = None
        self.stop_reason: str | None = None
        self.reload_requested = False
        self.feed = None            # the live view's sink (--view), given every tick like a Recorder
        self.preflight = None       # the last link's preflight report (offboard/link/preflight.py)
        self.t_start = time.monotonic()
        self.started = False        # the link came up with a state, or STARTUP_S passed
        self.logdir = None
        if a.log_dir:
            from .logdir import LogDir
            self.logdir = LogDir(a.log_dir, a.log_dir_max_mb)
        self.recorder = None
        self.file_vehicle = self.inp.vehicle
        # the law's and the route's kernels compile (or load from numba's cache) here, before
        # `ready`: seconds on a cold cache, which inside the first goto held the control socket
        # and the loop as long
        self._make_controller()
        if not a.no_route:
            from ..mission.routing import warm_up_map
            m = self.inp.obstacle_map
            at = m.from_map_frame(np.array(a.start, float)) if a.start else np.array([0.0, 0.0, -2.0])
            warm_up_map(m, safety_margin(self.fly, self.inp.vehicle), at)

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
        self.run_preflight(link)
        link.request_streams()
        self.link = link
        self.log("link_up", sysid=link.target_sysid, compid=link.target_compid, mode=link.state.mode)
        return True

    def run_preflight(self, link) -> None:
        """PX4's parameters, at every link up: the envelope for the next missions, or a refusal
        that every goto is answered with."""
        from ..link import preflight
        from ..mission.onconnect import PreflightRefused, preflight_on_connect
        try:
            self.preflight = preflight_on_connect(link, self.file_vehicle, self.a.rate, "offboard daemon",
                                                  quiet=True)
        except PreflightRefused as exc:
            self.preflight = exc.report
            self.log("preflight_refused", refusals=[f.line() for f in exc.report.refusals])
            return
        self.inp.vehicle = preflight.apply(self.file_vehicle, self.preflight)
        self._make_controller()                  # with this envelope (the kernels are warm)
        self.log("preflight", warnings=[f.line() for f in self.preflight.warnings],
                 envelope=self.preflight.envelope_line())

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
                check_point_free(m, g, m.path, name, margin=margin_for_points(self.fly, self.inp.vehicle))
            except ConfigError as exc:
                return {"ok": False, "error": str(exc)}
            goals.append(m.from_map_frame(g))
        if self.link is None:
            return {"ok": False, "error": "no link to the autopilot (reconnecting)"}
        if self.preflight is not None and self.preflight.refused:
            return {"ok": False, "error": "preflight refused: " + "; ".join(
                f"{f.param} = {f.value}: {f.text}" for f in self.preflight.refusals)}
        legs, routes = [], []
        if self.a.no_route:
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
        s = self.mission.state() if self.mission is not None else self.link.state
        m = self.inp.obstacle_map
        on_ground = not s.armed or s.landed_state == LANDED_ON_GROUND
        if self.mission is not None and not self.mission.done and not on_ground:
            return np.array(s.p_ned, float)
        if self.a.start:
            return m.from_map_frame(np.array(self.a.start, float))
        return np.array(s.p_ned, float) + (np.array([0.0, 0.0, -2.0]) if on_ground else 0.0)

    def _plan(self, frm, goal):
        from ..mission.inputs import follower_for
        from ..mission.routing import plan_for
        if self.ctl is None:
            self._make_controller()
        route, _ = plan_for(self.inp.obstacle_map, safety_margin(self.fly, self.inp.vehicle), frm, goal)
        return follower_for(route, self.ctl, self.inp.gains)

    def _make_controller(self) -> None:
        a, inp = self.a, self.inp
        self.ctl = Controller(inp.vehicle, inp.gains, inp.obstacle_map, hover_thrust=a.hover_thrust,
                              margin_m=safety_margin(self.fly, inp.vehicle))

    def start_mission(self, legs) -> None:
        a, inp = self.a, self.inp
        if self.ctl is None:
            self._make_controller()
        goal_ned = legs[0][0]
        start_ned = inp.obstacle_map.from_map_frame(np.array(a.start, float)) if a.start else None
        cfg = MissionConfig(goal_ned=goal_ned, start_ned=start_ned, rate_hz=a.rate, lockstep=a.lockstep,
                            hold_at_goal=True, lockstep_tolerance_ms=a.lockstep_tolerance_ms,
                            lockstep_resend_s=a.lockstep_resend_ms / 1000.0,
                            lockstep_spin_s=a.lockstep_spin_us * 1e-6, **criteria(self.fly))
        self.recorder = None
        if self.logdir is not None:
            from ..mission.recorder import Recorder
            self.recorder = Recorder(inp.obstacle_map.frame)
        sinks = [r for r in (self.feed, self.recorder) if r is not None]
        rec = sinks[0] if len(sinks) == 1 else _Tee(sinks) if sinks else None
        self.mission = Mission(self.link, self.ctl, cfg, inp.obstacle_map, recorder=rec, log=self.log)
        self.mission.follower = legs[0][1]
        self.mission.queue_legs(legs[1:])
        self.mission.progress = ProgressMonitor(inp.gains.stall_window_s, inp.gains.stall_progress_m)
        if legs[0][1] is not None:
            def replan(p_ned, avoid, _sensed=None):      # the daemon flies no sensor: its own map
                from ..mission.inputs import follower_for
                from ..mission.routing import plan_for
                r, _ = plan_for(inp.obstacle_map, safety_margin(self.fly, inp.vehicle), p_ned, self.mission.goal_ned,
                                avoid=avoid)
                return follower_for(r, self.ctl, inp.gains)
            self.mission.replan = replan
        self.log("mission_start", goal=[round(float(x), 3) for x in inp.obstacle_map.to_map_frame(goal_ned)])

    def reload_map(self) -> dict:
        self.reload_requested = False
        try:
            m = load_map(self.inp.map_path, self.a.voxel).with_ground_default(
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
        base = {"link": self.link is not None, "map": self.inp.map_path,
                "uptime_s": round(time.monotonic() - self.t_start, 2)}
        if self.mission is not None:
            base.update(self.mission.status())
        elif self.link is not None:
            s = self.link.state
            pos = self.inp.obstacle_map.to_map_frame(s.p_ned) if s.has_position else None
            base.update({"phase": "idle", "mode": s.mode, "armed": s.armed,
                         "position": None if pos is None else [round(float(x), 3) for x in pos]})
        else:
            base.update({"phase": "no_link"})
        if self.link is not None:
            from ..link.state import LANDED_NAMES
            base["landed_state"] = LANDED_NAMES.get(self.link.state.landed_state, "undefined")
        if self.preflight is not None:
            base["preflight"] = {"refused": self.preflight.refused, "warnings": len(self.preflight.warnings),
                                 "envelope": self.preflight.envelope_line()}
        return base

    def _mission_done(self, m) -> None:
        """The mission's log and summary into --log-dir (bounded)."""
        if self.logdir is None:
            return
        r = m.report
        summary = FlightSummary.of(
            outcome=r.outcome, reason=r.reason, reached=r.reached, time_to_goal=r.time_to_goal,
            setpoints_sent=r.setpoints_sent, min_clearance=r.min_clearance if r.min_clearance < float("inf") else None,
            final_error_m=r.final_error_m, hold_confirmed=r.hold_confirmed, goal_map=m.status().get("goal"),
            map=self.inp.map_path, frame=self.inp.obstacle_map.frame,
            link=self.link.robustness_stats() if self.link is not None else None,
            preflight=self.preflight.as_dict() if self.preflight is not None else None)
        try:
            csv_path, json_path = self.logdir.write(self.recorder, summary)
        except OSError as exc:
            self.log("log_dir_error", error=str(exc))
            return
        self.log("flight_logged", log=str(csv_path), summary=str(json_path), log_dir_bytes=self.logdir.size(),
                 deleted_total=self.logdir.deleted)

    # -- loop --------------------------------------------------------------------------------
    def step(self, server: ControlServer) -> None:
        if not self.started:
            self.started = (time.monotonic() - self.t_start > STARTUP_S or
                            (self.link is not None and self.link.state.has_position))
            if not self.started:
                if self.ensure_link():
                    self.link.send_heartbeat_if_due()
                    self.link.poll(0.02)
                else:
                    time.sleep(0.2)
                return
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
                self._mission_done(m)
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


class _Tee:
    """Two per-tick sinks (the live view and the log directory's Recorder) as one."""

    def __init__(self, sinks):
        self.sinks = sinks

    def add(self, *args, **kw) -> None:
        for s in self.sinks:
            s.add(*args, **kw)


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


def run_daemon(a: DaemonOptions, log) -> int:
    server = view = None
    try:
        d = Daemon(a, log)
        server = ControlServer(a.control or default_address()).start()
        view = _start_view(d, a.view)
    except (ConfigError, ControlError, OSError) as exc:
        if server is not None:
            server.close()
        print(f"offboard daemon: error: {exc}", file=sys.stderr)
        return 2
    extra = {"view": view.server.url, "view_port": view.server.port} if view else {}
    if d.logdir is not None:
        extra.update(log_dir=str(d.logdir.path), log_dir_max_mb=a.log_dir_max_mb)
    log("ready", control=server.address, connect=a.connect, map=d.inp.map_path, pid=os.getpid(), **extra)
    from .journal import Notifier
    notifier = Notifier()
    notifier.notify("READY=1")
    signal.signal(signal.SIGTERM, lambda *_: setattr(d, "stop_reason", "SIGTERM"))
    signal.signal(signal.SIGINT, lambda *_: setattr(d, "stop_reason", "SIGINT"))
    signal.signal(signal.SIGHUP, lambda *_: setattr(d, "reload_requested", True))
    try:
        while d.stop_reason is None:
            d.step(server)
            notifier.alive()
        notifier.notify("STOPPING=1")
        d.shutdown()
    finally:
        server.close()
        if view is not None:
            view.close()
    return 0
