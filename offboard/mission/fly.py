"""`offboard fly`: resolve the inputs, connect (or start the bundled simulator), fly, report."""
from __future__ import annotations

import json
import signal
import sys
import time
from pathlib import Path

import numpy as np

from mavlink_px4.signing import SigningError

from .. import summary as flight_summary
from ..config import ConfigError
from ..link import LinkError, open_link, preflight
from ..outcome import Outcome, exit_code
from ..summary import FlightSummary
from .inputs import (
    baseline_overrides,
    bundled_estimator,
    criteria,
    follower_for,
    goal_tolerance,
    margin_parts,
    resolve_inputs,
    safety_margin,
    signing_options,
)
from .methods import controller_stats, make_controller
from .onconnect import PreflightRefused, check_uplink, preflight_on_connect, serial_streams, settle_serial_streams
from .options import FlyOptions
from .progress import ProgressMonitor
from .recorder import Recorder
from .runner import Mission, MissionConfig
from .simproc import SimError, SimProcess


def sensed_record_path(log_path) -> str:
    """Where a flight's sensed-map record goes: beside its log (`LOG.sensed.npz`)."""
    return str(Path(log_path).with_suffix("")) + ".sensed.npz"


def _note_reduced_margins(inp, margin_m: float, points_ned) -> None:
    from .controller import fitted_margins
    _, reduced = fitted_margins(inp.obstacle_map, margin_m, [p for p in points_ned if p is not None])
    for label, growth in reduced[:10]:
        print(f"offboard fly: note: {label} is nearer the start or goal than the {margin_m:.2f} m safety "
              f"margin; it is grown by {growth:.2f} m only", file=sys.stderr)
    if len(reduced) > 10:
        print(f"offboard fly: note: ... and {len(reduced) - 10} more obstacles", file=sys.stderr)


def _status_line(mission, t0_wall: float, n0: list) -> None:
    now = time.monotonic()
    if now - n0[1] < 0.25:
        return
    s, r = mission.state(), mission.report
    rate = (r.setpoints_sent - n0[0]) / max(1e-6, now - n0[1])
    n0[0], n0[1] = r.setpoints_sent, now
    dist = float(np.linalg.norm(s.p_ned - mission.goal_ned)) if s.has_position else float("nan")
    clr = float(mission.map.clearance_ned(s.p_ned)) if s.has_position else float("nan")
    rec = mission.recorder
    V = rec.last("V1") if rec and rec.rows else float("nan")
    sys.stderr.write(f"\r{s.mode:<12} {mission.phase:<16} dist {dist:6.2f} m  clearance {clr:5.2f} m  "
                     f"V1 {V:8.2f}  {rate:5.0f} Hz  t {now - t0_wall:5.1f} s ")
    sys.stderr.flush()


def run_fly(a: FlyOptions, log, labels: list | None = None) -> int:
    """Fly `a` (offboard/mission/options.py); `labels`: what the --via points are called (PX4's
    mission items for `offboard mission`). Returns the exit code (offboard/outcome.py)."""
    try:
        inp = resolve_inputs(a, labels=labels)
    except ConfigError as exc:
        print(f"offboard fly: error: {exc}", file=sys.stderr)
        return exit_code(Outcome.CONFIG_ERROR)
    try:
        signing = signing_options(a)
    except SigningError as exc:
        print(f"offboard fly: error: {exc}", file=sys.stderr)
        return exit_code(Outcome.CONFIG_ERROR)
    link_kw = signing.link_kwargs()
    frame = inp.obstacle_map.frame
    goal_ned = inp.obstacle_map.from_map_frame(inp.goal_map)
    start_ned = inp.obstacle_map.from_map_frame(inp.start_map) if inp.start_map is not None else None
    if a.sense == "range":          # a planar sensor sees one height: nothing above it is known
        from ..sense.unseen import with_unseen_ceiling
        inp.obstacle_map = with_unseen_ceiling(
            inp.obstacle_map, [start_ned, goal_ned, *(inp.obstacle_map.from_map_frame(np.array(w, float))
                                                      for w in inp.via)])
    margin, how = margin_parts(a, inp.vehicle)
    if not a.quiet:
        print(f"offboard fly: safety margin {margin:.2f} m ({how})", file=sys.stderr)
    _note_reduced_margins(inp, margin, (start_ned, goal_ned))
    via_ned = [inp.obstacle_map.from_map_frame(np.array(w, float)) for w in inp.via]
    labels = list(labels or [f"--via {k}" for k in range(len(via_ned))]) + ["the goal"]
    points = [*via_ned, goal_ned]            # flown in turn; each leg routed
    legs_routes, plan_s = [], 0.0
    if not a.no_route and start_ned is not None:
        from .routing import NoRouteError, plan_for
        hint = ("--clearance-margin M changes it" + (
            f", or --estimator off (the margin is then the radius, {inp.vehicle.radius_m:g} m)"
            if a.connect is None and bundled_estimator(a, inp.vehicle) != "off" else ""))
        frm = start_ned
        for k, p in enumerate(points):
            try:
                r, dt = plan_for(inp.obstacle_map, safety_margin(a, inp.vehicle), frm, p, hint=hint)
            except NoRouteError as exc:
                leg = f" to {labels[k]}" if len(points) > 1 else ""
                print(f"offboard fly: error: no route{leg}: {exc}", file=sys.stderr)
                if a.summary:
                    flight_summary.no_route(f"no route{leg}: {exc}").write(a.summary)
                return exit_code(Outcome.NO_ROUTE)
            legs_routes.append(r)
            plan_s += dt
            frm = p
        if not a.quiet:
            n_wp = sum(len(r.waypoints_ned) for r in legs_routes)
            print(f"offboard fly: route: {len(legs_routes)} leg(s), {n_wp} waypoints, "
                  f"{sum(r.length_m for r in legs_routes):.1f} m, clear of the grown surfaces by "
                  f"{min(r.min_clear_m for r in legs_routes):.2f} m, planned in {plan_s:.2f} s on a "
                  f"{legs_routes[0].resolution_m:g} m grid", file=sys.stderr)
    route = legs_routes[-1] if legs_routes else None
    bundled = a.connect is None
    lockstep = (not a.realtime) if bundled else a.lockstep
    if a.backend == "mavsdk" and lockstep:
        print("offboard fly: error: --backend mavsdk cannot run in lockstep (MAVSDK stamps "
              "setpoints with its own clock and re-sends at 20 Hz); add --realtime", file=sys.stderr)
        return exit_code(Outcome.CONFIG_ERROR)
    if bundled and inp.start_map is None:
        print("offboard fly: error: --start X Y Z is required with the bundled simulator", file=sys.stderr)
        return exit_code(Outcome.CONFIG_ERROR)
    try:                                  # --method and --baseline-gain, before anything starts
        from ..baselines import BaselineGains
        from .methods import CONTROLLERS
        BaselineGains().with_overrides(baseline_overrides(a))
        if a.method not in CONTROLLERS:
            raise ValueError(f"--method {a.method}: not implemented yet (docs/BASELINES.md)")
    except ValueError as exc:
        print(f"offboard fly: error: {exc}", file=sys.stderr)
        return exit_code(Outcome.CONFIG_ERROR)
    od_hz = a.obstacle_distance           # its range: checked where it is parsed (options.py)
    if od_hz is not None and a.backend == "mavsdk":
        why = "needs --backend pymavlink (MAVSDK has no OBSTACLE_DISTANCE sender)"
        print(f"offboard fly: error: --obstacle-distance: {why}", file=sys.stderr)
        return exit_code(Outcome.CONFIG_ERROR)
    shown = None
    if od_hz is not None:                 # compiled before anything starts (seconds, once)
        from ..sense.px4out import ObstacleDistanceOut
        shown = ObstacleDistanceOut(rate_hz=od_hz)
        shown.warm_up(inp.obstacle_map)
    try:
        check_uplink(a.connect, a.rate, "offboard fly")        # serial: the line's room for setpoints
    except (ConfigError, LinkError) as exc:
        print(f"offboard fly: error: {exc}", file=sys.stderr)
        return exit_code(Outcome.CONFIG_ERROR)
    sim = link = rec = stream = None
    summary: FlightSummary | None = None
    report = None
    t0 = time.monotonic()
    try:
        sense_args: list = []
        if a.sense:
            from ..sense.onboard import OnboardMap
            from ..sense.stream import SensorStream
            stream = SensorStream(port=a.sensor_listen)
            sense_args = ["--sense", a.sense, "--sensor-port", str(stream.port)]
            # built (and its kernels compiled) before the link opens: nothing slow between the
            # first telemetry and the first tick
            from ..sense.heading import HeadingCorrection, heading_estimated
            onboard = OnboardMap(stream, inp.obstacle_map, extrude=a.sense == "range",
                                 host_clock=a.sensor_clock == "host",
                                 heading=HeadingCorrection() if heading_estimated(a.sensed_heading, a.sense) else None)
            if route is not None:
                from .routing import warm_up_sensed
                warm_up_sensed()
        if bundled:
            from .simproc import free_udp_port
            port = free_udp_port()
            url = f"udpin://127.0.0.1:{port}"
            sim = SimProcess(api_port=port, map_path=inp.world_path or inp.map_path, vehicle=inp.vehicle_path,
                             start_map=inp.start_map, lockstep=lockstep, airborne=a.airborne,
                             truth_log=a.sim_truth_log, params=list(a.sim_param),
                             extra_args=signing.sim_args() + (["--voxel", str(a.voxel)] if a.voxel else [])
                             + (["--estimator", a.estimator] if a.estimator else [])
                             + ["--lockstep-spin-us", f"{a.lockstep_spin_us:g}"] + sense_args
                             + list(a.sim_arg))
            link = open_link(url, a.backend, **link_kw)
            sim.start()
        else:
            link = open_link(a.connect, a.backend, **link_kw)
        link.wait_heartbeat(a.connect_timeout)
        # preflight from PX4's parameters; the envelope it found replaces the file's (onconnect.py)
        pre = preflight_on_connect(link, inp.vehicle, a.rate, "offboard fly", log, quiet=a.quiet)
        inp.vehicle = preflight.apply(inp.vehicle, pre)
        serial_streams(link, lockstep)
        link.request_streams()
        settled = settle_serial_streams(link, "offboard fly", log, quiet=a.quiet)
        ctl = make_controller(a.method, inp.vehicle, inp.gains, inp.obstacle_map,
                              baseline_gains=baseline_overrides(a), hover_thrust=a.hover_thrust,
                              margin_m=safety_margin(a, inp.vehicle))
        cfg = MissionConfig(goal_ned=goal_ned, start_ned=start_ned, rate_hz=a.rate, lockstep=lockstep,
                            t_max_s=inp.t_max_s, land=a.land, loiter_s=a.loiter_s,
                            lockstep_tolerance_ms=_lockstep_tolerance_ms(a, sim),
                            lockstep_resend_s=a.lockstep_resend_ms / 1000.0,
                            lockstep_spin_s=a.lockstep_spin_us * 1e-6,
                            **criteria(a, goal_tolerance(a, inp, estimated=not bundled or
                                                     bundled_estimator(a, inp.vehicle) != "off")))
        rec = Recorder(frame) if (a.log or a.plot) else None
        mission = Mission(link, ctl, cfg, inp.obstacle_map, recorder=rec, log=log)
        mission.progress = ProgressMonitor(inp.gains.stall_window_s, inp.gains.stall_progress_m)
        if stream is not None:
            mission.onboard = onboard
            onboard.keep_history = bool(a.log or a.plot)
            mission.face_travel = a.sense in ("depth", "both")
        mission.shown = shown
        mission.certificate = _certificate(inp, safety_margin(a, inp.vehicle),
                                           estimated=not bundled or bundled_estimator(a, inp.vehicle) != "off")
        followers = [follower_for(r, ctl, inp.gains) for r in legs_routes] or [None] * len(points)
        if len(points) > 1 or followers[0] is not None:
            mission.set_path(list(zip(points, followers)))
        if route is not None:

            def replan(p_ned, avoid, obstacle_map=None, _margin=safety_margin(a, inp.vehicle)):
                from .routing import plan_for  # on what is known now: the prior map and what was sensed
                m = mission.map if obstacle_map is None else obstacle_map
                r, _ = plan_for(m, _margin, p_ned, goal_ned, avoid=avoid)
                return follower_for(r, ctl, inp.gains)
            mission.replan = replan
        _install_signals(mission)
        n0 = [0, time.monotonic()]
        on_tick = (lambda ms: _status_line(ms, t0, n0)) if sys.stderr.isatty() and not a.quiet else None
        t_stream = time.monotonic()
        report = mission.run(on_tick=on_tick)
        wall = time.monotonic() - t_stream
        if on_tick:
            sys.stderr.write("\n")
        fields = _summary(report, inp, a, lockstep, wall, link)
        fields["preflight"] = pre.as_dict()
        fields["streams_settled"] = settled
        # the log's t is mission seconds from here (the clock's: CLOCK_MONOTONIC in real time), the
        # TIMESYNC offset's clock too (docs/COMPANION.md "Time")
        fields["log_t0_s"] = None if lockstep else getattr(mission, "_t0", None)
        fields["certificate"] = mission.certificate.summary()
        fields["method"] = ctl.method
        fields["method_stats"] = controller_stats(ctl)
        fields["range_height"] = mission.height.summary()
        if mission.onboard is not None:
            fields["sensing"] = dict(mission.onboard.summary(), sense=a.sense, view_ticks=dict(mission.view_ticks),
                                    map_transfers=int(mission.ctl.transfers))
        if mission.shown is not None:
            fields["obstacle_distance"] = mission.shown.summary()
        if route is not None:
            to_map = inp.obstacle_map.to_map_frame
            whole = legs_routes[0].as_dict(to_map)
            for r in legs_routes[1:]:                  # the legs' routes joined into one polyline
                d = r.as_dict(to_map)
                whole["waypoints"] += d["waypoints"][1:]
                whole["length_m"] = round(whole["length_m"] + d["length_m"], 3)
                whole["min_clear_m"] = min(whole["min_clear_m"], d["min_clear_m"])
            fields["route"] = dict(whole, plan_s=round(plan_s, 3), legs=len(legs_routes),
                                    switches=mission.follower.switches if mission.follower else None)
            if mission.follower is not None and not any(mission.follower.route is r for r in legs_routes):
                fields["route_flown"] = mission.follower.route.as_dict(to_map)   # replanned after a stall
        fields["stalls"], fields["replans"] = report.stalls, report.replans
        sp = getattr(mission.clock, "spinner", None)
        if sp is not None:      # lockstep's waits: spun (a core was free) or blocked at once
            fields["lockstep_spin"] = {"spin_us": round(sp.spin_s * 1e6, 1), "waits_spun": sp.spun,
                                        "waits_blocked": sp.blocked, "waits_contended": sp.contended}
        if not mission.clock.lockstep:  # real time: ticks on telemetry's arrival, as measured
            fields["realtime_clock"] = mission.clock.stats()
        summary = FlightSummary.of(**fields)
        if rec is not None and a.log:
            rec.write(a.log)
        if stream is not None and a.log:
            onboard.write_history(sensed_record_path(a.log))
    except PreflightRefused as exc:
        summary = flight_summary.preflight_refused(f"preflight: {exc}", exc.report.as_dict())
    except (LinkError, SimError) as exc:
        print(f"offboard fly: error: {exc}", file=sys.stderr)
        summary = flight_summary.start_failed(Outcome.SIM_FAILED if isinstance(exc, SimError)
                                              else Outcome.CONNECT_FAILED, str(exc))
    finally:
        if link is not None:
            link.close()
        if stream is not None:
            stream.close()
        if sim is not None:
            simsum = sim.stop()
            if summary is not None:
                summary = _with_simulator(summary, simsum, goal_ned)
    if rec is not None and a.plot and report is not None:
        from .plot import write_plots  # PNGs and replay.html (after the simulator's collision count)
        write_plots(rec, inp.obstacle_map, a.plot, summary)
    if a.summary:
        summary.write(a.summary)
    if not a.quiet:
        print(json.dumps({k: summary.to_json_dict().get(k) for k in (
            "outcome", "reason", "reached", "time_to_goal", "min_clearance", "final_error_m",
            "collisions", "setpoints_sent", "setpoint_rate_hz")}))
    return exit_code(summary.outcome)


def _with_simulator(summary: FlightSummary, simsum, goal_ned) -> FlightSummary:
    """The bundled simulator's exit summary, collision count and truth beside the companion's view."""
    more = {"sim": simsum, "collisions": _collisions(simsum)}
    if isinstance(simsum, dict) and simsum.get("final_p_ned") is not None and summary.goal_map:
        more["final_error_truth_m"] = round(float(np.linalg.norm(
            np.asarray(simsum["final_p_ned"], float) - goal_ned)), 4)
    if summary.crash is not None and isinstance(simsum, dict):
        more["crash"] = dict(summary.crash, simulator={k: simsum.get(k) for k in ("collisions", "ground_strikes")})
    return summary.with_(**more)


# The certificate's V-rise tolerance for a flight through a rate loop: V1's derivative assumes an
# ideal rate actuator, and PX4's lag moves V1 up by at most 0.03 (0.15 % of V) between goal updates
# on ideal telemetry, EKF2-like estimate errors by up to 0.07 (0.6 %), on the good flights of the
# bundled simulator (7 scenes); a flight that loses the envelope sees V grow tenfold
# (docs/ENVELOPE.md, "The certificate").
RATE_LOOP_V_TOL = {"tol_abs": 0.1, "tol_rel": 0.02}
ESTIMATE_V_SMOOTH_S = 0.25     # s: V on an estimated state is low-passed this much before the check
ESTIMATE_V_TOL_ABS = 0.25      # on an estimated state: its error moved V1 by up to 0.20 in the 2 m gap (a
                               # 0.5 m free corridor), where a flight losing the envelope rose from 1.5 to 39


def _certificate(inp, margin_m: float, estimated: bool):
    """The runtime certificate (mission/certificate.py, docs/BATCH.md) on the true obstacles."""
    from ..control import ObstacleSet
    from .certificate import Certificate
    tol = dict(RATE_LOOP_V_TOL, v_smooth_s=ESTIMATE_V_SMOOTH_S if estimated else 0.0)
    if estimated:
        tol["tol_abs"] = ESTIMATE_V_TOL_ABS
    return Certificate(mass=inp.vehicle.mass_kg, kobs=inp.gains.kobs, katt=inp.gains.katt, rd=inp.gains.rd,
                       rate_max_radps=inp.vehicle.rate_max_radps, margin_m=margin_m,
                       obstacles=ObstacleSet.from_map(inp.obstacle_map), **tol)


def _lockstep_tolerance_ms(a: FlyOptions, sim) -> float:
    return a.lockstep_tolerance_ms


def _collisions(simsum):
    if not isinstance(simsum, dict):
        return None
    c = simsum.get("collisions")
    if isinstance(c, list):
        return len(c)
    return c


def _summary(r, inp, a: FlyOptions, lockstep: bool, wall_s: float, link) -> dict:
    """A flown mission's fields (FlightSummary's); run_fly adds the sections it owns."""
    fin = lambda x: None if x is None or not np.isfinite(x) else round(float(x), 4)  # noqa: E731
    return {
        "outcome": r.outcome.value, "reason": r.reason, "exit_code": exit_code(r.outcome),
        "reached": r.reached, "time_to_goal": r.time_to_goal, "min_clearance": fin(r.min_clearance),
        "final_error_m": fin(r.final_error_m), "collisions": None, "setpoints_sent": r.setpoints_sent,
        "setpoint_rate_hz": round(r.setpoints_sent / wall_s, 1) if wall_s > 0 else None,
        "wall_s": round(wall_s, 2), "rate_hz": a.rate, "lockstep": lockstep, "backend": a.backend,
        "goal_map": [float(x) for x in inp.goal_map], "map": inp.map_path, "vehicle": inp.vehicle_path,
        "frame": inp.obstacle_map.frame, "scene": inp.scene,
        "gains": inp.gains_path, "hover_thrust_believed": a.hover_thrust or float(inp.vehicle.hover_thrust),
        "V1_start": fin(r.V1_start), "hold_confirmed": r.hold_confirmed, "hold_point": r.hold_point,
        "thrust_sent": [fin(r.thrust_min_sent), fin(r.thrust_max_sent)],
        "max_rate_sent_radps": fin(r.max_rate_sent), "rate_saturated_ticks": r.rate_saturated_ticks,
        "envelope_ticks": r.envelope_ticks, "max_tilt_deg": fin(r.max_tilt_deg),
        "lowest_height_m": fin(r.lowest_height_m), "crash": r.crash, "nearest_obstacle": r.nearest_obstacle,
        "safety_margin_m": round(margin_parts(a, inp.vehicle)[0], 4), "safety_margin_from": margin_parts(a, inp.vehicle)[1],
        "events": [e.as_dict() if hasattr(e, "as_dict") else {"text": str(e[1])}   # offboard/link/events.py
                   for e in getattr(link, "events", [])][-50:],
        "link": link.robustness_stats() if hasattr(link, "robustness_stats") else None,
    }


def _install_signals(mission) -> None:
    def handler(signum, _frame):
        mission.interrupt(signal.Signals(signum).name)
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, handler)
