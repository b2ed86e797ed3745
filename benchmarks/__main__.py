"""`offboard bench [--json FILE] [--quick] [--long]` / `python -m benchmarks`.

One run prints every figure of issue 6 as a table (and, with --json, one flat JSON object):
law step time vs obstacles in range and vs map size, the in-process closed loop, the lockstep
MAVLink loop (real companion CLI + real simulator, two processes, UDP loopback), real-time
jitter/latency at 250 Hz, and the companion's memory over a flight. Speed is measured here only,
never asserted in tests. See docs/BENCHMARKS.md for the method and the figures.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time

GOALS = {  # key: (limit, "<=" | ">="), the goals on a 2-core machine
    "step_us_in_range_10": (50.0, "<="), "step_us_in_range_100": (200.0, "<="),
    "closed_loop_steps_per_s": (20000.0, ">="), "lockstep_cycles_per_s": (2500.0, ">="),
    "lockstep_vs_pingpong": (0.5, ">="),
    "jitter_p99_ms": (1.0, "<="), "latency_p99_ms": (2.0, "<="), "memory_growth_pct": (5.0, "<="),
    "boxes_ratio_100k_vs_100": (1.2, "<="), "map_ratio_100k_vs_100": (1.2, "<="),
    "route_city_plan_s": (2.0, "<="),
    "sensor_depth_frame_ms": (10.0, "<="), "sensor_depth_frame_ms_p99": (10.0, "<="),
    **{k: (10.0, "<=") for k in ("sense_map_update_ms", "sense_map_update_ms_p99", "sense_to_setpoint_ms",
                                 "sense_to_setpoint_ms_p99")},   # within the 100 Hz control period
    **{f"env_{n}_rate_saturated_ticks": (0, "<=") for n in ("double_pillar", "wall_gap", "wall_square",
                                                            "ceiling_room", "headon_trunk")},
}


def machine() -> str:
    cpu = platform.processor() or ""
    try:
        with open("/proc/cpuinfo") as fh:
            cpu = next((ln.split(":", 1)[1].strip() for ln in fh if ln.startswith("model name")), cpu)
    except OSError:
        pass
    import numba
    import numpy
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    return (f"{cpu}, {os.cpu_count()} cores, {platform.system()} {platform.release()}, "
            f"Python {platform.python_version()}, numpy {numpy.__version__}, numba {numba.__version__}, "
            f"load avg {load:.2f} at start")


def run(quick: bool, long: bool, log=print) -> dict:
    from offboard.config import load_gains, load_vehicle
    from offboard.control import LawParams
    from offboard.paths import resolve_config

    from . import law, loops
    out: dict = {"machine": machine()}
    t_start = time.monotonic()
    P = LawParams.from_config(load_vehicle(resolve_config("vehicles", "paper_quadrotor")),
                              load_gains(resolve_config("gains", "forest_torque")))
    n = 1000 if quick else 3000
    log("law step vs obstacles in range ...")
    out.update(law.bench_in_range(P, n=n))
    log("law step vs map size ...")
    out.update(law.bench_map_size(P, n=n))
    out.update(law.bench_parts(P))
    out["map_ratio_100k_vs_100"] = round(out["step_us_map_100000"] / out["step_us_map_100"], 3)
    log("law step vs box-map size ...")
    out.update(law.bench_box_map(P, n=n))
    out["boxes_ratio_100k_vs_100"] = round(out["step_us_boxes_100000"] / out["step_us_boxes_100"], 3)
    log("in-process closed loop (forest) ...")
    out.update(loops.closed_loop(5.0 if quick else None))
    t_fly = 600.0 if long else (20.0 if quick else 60.0)
    log(f"lockstep flight, real companion CLI, {t_fly:g} s simulated ...")
    ls = loops.lockstep_flight(t_fly, log=long, timeout_s=max(240.0, t_fly * 2))
    out.update({"lockstep_cycles_per_s": round(ls["cycles_per_s"], 1), "lockstep_rtf": round(ls["rtf"], 2),
                "lockstep_sim_time_s": ls["sim_time_s"], "lockstep_wall_s": ls["wall_s"],
                "lockstep_outcome": ls["outcome"], "memory_peak_mb": round(ls["peak_rss_mb"], 1),
                "memory_growth_pct": _r(ls["growth_pct"], 2),
                "memory_growth_pct_10min_extrapolated": _r(ls["growth_pct_10min"], 2),
                "memory_flight_sim_s": ls["sim_time_s"], "memory_flight_logged": bool(long)})
    from .pingpong import pingpong
    log("bare pymavlink ping-pong (the lockstep's floor) ...")
    out.update(pingpong(5000 if quick else 20000))
    # the floor: the pair (one SET_ATTITUDE_TARGET out, LPN + AQ back); the lockstep runs on
    # ODOMETRY (one datagram each way), so its own ping-pong is printed too (a higher floor)
    out["lockstep_vs_pingpong"] = round(out["lockstep_cycles_per_s"] / out["pingpong_cycles_per_s"], 3)
    out["lockstep_vs_pingpong_odometry"] = round(out["lockstep_cycles_per_s"] /
                                                 out["pingpong_odometry_cycles_per_s"], 3)
    out["lockstep_state_source"] = ls.get("state_source")
    sp = ls.get("spin", {})
    out["lockstep_waits_spun_pct"] = _r(100.0 * sp.get("waits_spun", 0) / max(1, sp.get("waits_spun", 0)
                                                                         + sp.get("waits_blocked", 0)), 1)
    log("lockstep flight, never spinning (--lockstep-spin-us 0: every wait blocks, as the ping-pong) ...")
    ns = loops.lockstep_flight(t_fly / 2, log=False, timeout_s=240.0, extra=["--lockstep-spin-us", "0"])
    out["lockstep_blocking_cycles_per_s"] = round(ns["cycles_per_s"], 1)
    out["lockstep_blocking_vs_pingpong"] = round(ns["cycles_per_s"] / out["pingpong_cycles_per_s"], 3)
    log("lockstep flight on the fallback pair (simulator --no-odometry) ...")
    fb = loops.lockstep_flight(t_fly / 2, log=False, timeout_s=240.0, extra=["--sim-arg=--no-odometry"])
    out["lockstep_fallback_cycles_per_s"] = round(fb["cycles_per_s"], 1)
    out["lockstep_fallback_state_source"] = fb.get("state_source")
    from .cycle import cycle_parts
    log("one lockstep cycle's parts, in-process ...")
    out.update(cycle_parts())
    from . import robustness
    log("simulator telemetry rates in real time, quiet and under a datagram flood ...")
    out.update(robustness.sim_rates(4.0 if quick else 8.0))
    log("100k fuzz frames into the simulator ...")
    out.update(robustness.sim_fuzz())
    from . import sensors
    log("sensors: a 160 x 120 depth frame and a 72-bin scan in a 1,000-obstacle world ...")
    out.update(sensors.bench_sensors())
    from . import route
    log("route planning: the 200 x 200 x 30 m city, 100,000 boxes ...")
    out.update(route.bench_route(quick))
    log("the envelope scenes through the bundled simulator ...")
    out.update(route.bench_envelope())
    t_rt = 6.0 if quick else 15.0
    log(f"real time 250 Hz, {t_rt:g} s ...")
    rt = loops.realtime_latency(t_rt)
    out.update({k: _r(v, 3) for k, v in rt.items()})
    out["bench_wall_s"] = round(time.monotonic() - t_start, 1)
    out["machine"] += f", load avg {os.getloadavg()[0]:.2f} at end"
    return out


def _r(x, nd):
    return None if x is None else round(float(x), nd)


def _verdict(key: str, out: dict) -> str:
    """The row's goal: its median's and, when the p99 has a goal too, both (MISSED if either is)."""
    keys = [k for k in (key, key + "_p99") if k in GOALS and out.get(k) is not None]
    if not keys:
        return ""
    ok = all(out[k] <= GOALS[k][0] if GOALS[k][1] == "<=" else out[k] >= GOALS[k][0] for k in keys)
    lim, op = GOALS[keys[0]]
    return f"{'met' if ok else 'MISSED'} ({op} {lim:g}{', p99 too' if len(keys) > 1 else ''})"


ROWS = [
    ("Law step, torque_command (headline), 1 in range", "step_us_in_range_1", "us"),
    ("Law step, torque_command, 10 in range", "step_us_in_range_10", "us"),
    ("Law step, torque_command, 50 in range", "step_us_in_range_50", "us"),
    ("Law step, torque_command, 100 in range", "step_us_in_range_100", "us"),
    ("Law step, rate_command, 10 in range", "rate_step_us_in_range_10", "us"),
    ("Law step, rate_command, 100 in range", "rate_step_us_in_range_100", "us"),
    ("Map 100 obstacles (~10 in range)", "step_us_map_100", "us"),
    ("Map 1,000 obstacles", "step_us_map_1000", "us"),
    ("Map 10,000 obstacles", "step_us_map_10000", "us"),
    ("Map 100,000 obstacles", "step_us_map_100000", "us"),
    ("Map 100k / map 100 (goal <= 1.20)", "map_ratio_100k_vs_100", "x"),
    ("Box city 100 boxes + ground (~10 in range)", "step_us_boxes_100", "us"),
    ("Box city 100,000 boxes + ground", "step_us_boxes_100000", "us"),
    ("Boxes 100k / boxes 100 (goal <= 1.20)", "boxes_ratio_100k_vs_100", "x"),
    ("In-process closed loop, forest", "closed_loop_steps_per_s", "steps/s"),
    ("In-process closed loop, real-time factor", "closed_loop_rtf", "x"),
    ("Lockstep loop (real `offboard fly` + `python -m sim`), 250 Hz", "lockstep_cycles_per_s", "cycles/s"),
    ("Lockstep loop, real-time factor", "lockstep_rtf", "x"),
    ("Bare pymavlink ping-pong, SET_ATTITUDE_TARGET -> LPN + AQ (two processes)", "pingpong_cycles_per_s", "cycles/s"),
    ("Bare pymavlink ping-pong, SET_ATTITUDE_TARGET -> ODOMETRY", "pingpong_odometry_cycles_per_s", "cycles/s"),
    ("Lockstep / ping-pong (LPN + AQ, the issue's floor)", "lockstep_vs_pingpong", "x"),
    ("Lockstep / ping-pong (ODOMETRY, the lockstep's own messages)", "lockstep_vs_pingpong_odometry", "x"),
    ("Lockstep loop on the fallback pair (--no-odometry)", "lockstep_fallback_cycles_per_s", "cycles/s"),
    ("Cycle part (in-process): companion parses ODOMETRY", "c_parse_odometry_us", "us"),
    ("... companion plausibility + ODOMETRY frames", "c_plausible_and_frames_us", "us"),
    ("... companion Controller.step (law, observer, mapping)", "c_controller_step_us", "us"),
    ("... of which rate_command", "c_rate_command_us", "us"),
    ("... companion packs SET_ATTITUDE_TARGET", "c_pack_set_attitude_target_us", "us"),
    ("... simulator parses SET_ATTITUDE_TARGET", "s_parse_set_attitude_target_us", "us"),
    ("... simulator decodes the setpoint", "s_decode_us", "us"),
    ("... simulator physics step (all of Simulator.step)", "s_step_us", "us"),
    ("... of which vehicle.step (compiled physics + rate loop + mixer)", "s_vehicle_step_us", "us"),
    ("... of which the collision check", "s_clearance_us", "us"),
    ("... simulator builds ODOMETRY", "s_build_odometry_us", "us"),
    ("... simulator packs ODOMETRY", "s_pack_odometry_us", "us"),
    ("Simulator real time: ATTITUDE 100 Hz asked, wall-clock rate", "rt_ATTITUDE_hz", "Hz"),
    ("... LOCAL_POSITION_NED 50 Hz asked", "rt_LOCAL_POSITION_NED_hz", "Hz"),
    ("... ODOMETRY 25 Hz asked", "rt_ODOMETRY_hz", "Hz"),
    ("... during a 10,000-datagram flood: ATTITUDE", "flood_ATTITUDE_hz", "Hz"),
    ("... during the flood: LOCAL_POSITION_NED", "flood_LOCAL_POSITION_NED_hz", "Hz"),
    ("Fuzz: datagrams the simulator read of 103,000 sent", "fuzz_datagrams_read", "datagrams"),
    ("Fuzz: ATTITUDE (50 Hz default) during the fuzz", "fuzz_ATTITUDE_hz", "Hz"),
    ("Fuzz: setpoints accepted of the 50 Hz stream", "fuzz_setpoint_hz", "Hz"),
    ("Real time 250 Hz: setpoint period jitter p50", "jitter_p50_ms", "ms"),
    ("Real time 250 Hz: setpoint period jitter p99", "jitter_p99_ms", "ms"),
    ("Real time: telemetry-to-setpoint latency p50", "latency_p50_ms", "ms"),
    ("Real time: telemetry-to-setpoint latency p99", "latency_p99_ms", "ms"),
    ("Real time: tick wake-up to setpoint (compute) p99", "compute_p99_ms", "ms"),
    ("Route: 200 x 200 x 30 m city (2.5 m doors, margin 0.75 m), corner to corner: plan", "route_city_plan_s", "s"),
    ("... its grid's resolution", "route_city_resolution_m", "m"),
    ("... its grid (1 byte a voxel)", "route_city_grid_mb", "MB"),
    ("... the search's arrays", "route_city_search_mb", "MB"),
    ("... route length / straight line", "route_city_length_m", "m"),
    ("... loading the map", "route_city_load_s", "s"),
    ("Route: 100,000 boxes over 200 x 200 m: load", "route_boxes_load_s", "s"),
    ("... plan", "route_boxes_plan_s", "s"),
    *[(f"Envelope scene {n} (bundled simulator, estimator on): {what}", f"env_{n}_{key}", unit)
      for n in ("double_pillar", "wall_gap", "wall_square", "ceiling_room", "headon_trunk")
      for what, key, unit in (("rate-saturated ticks", "rate_saturated_ticks", "ticks"),
                              ("largest rate sent", "max_rate_radps", "rad/s"),
                              ("largest tilt (estimate)", "max_tilt_deg", "deg"),
                              ("time to goal", "time_to_goal_s", "s"))],
    ("Sensor: 160 x 120 depth frame ray-cast, 1,000-obstacle world", "sensor_depth_frame_ms", "ms"),
    ("Sensor: 72-bin planar scan, same world", "sensor_planar_frame_ms", "ms"),
    ("Companion: map update per depth frame, same world (carve, insert, objects' fit)", "sense_map_update_ms", "ms"),
    ("... of which the objects' fit", "sense_fit_ms", "ms"),
    ("... objects the law sees (median)", "sense_boxes_median", "objects"),
    ("Companion, real time, depth camera, no map: frame read to setpoint sent", "sense_to_setpoint_ms", "ms"),
    ("... the map update in that flight", "sense_update_in_flight_ms", "ms"),
    ("Companion peak RSS", "memory_peak_mb", "MB"),
    ("Companion RSS growth over the flight", "memory_growth_pct", "%"),
    ("... extrapolated to a 10-minute flight", "memory_growth_pct_10min_extrapolated", "%"),
]


def table(out: dict) -> str:
    lines = ["| figure | median | p99 | unit | goal |", "|---|---:|---:|---|---|"]
    for label, key, unit in ROWS:
        v = out.get(key)
        p99 = out.get(key + "_p99")
        lines.append(f"| {label} | {'' if v is None else v} | {'' if p99 is None else p99} | {unit} | "
                     f"{_verdict(key, out)} |")
    lines.append("")
    lines.append(f"Machine: {out.get('machine')}. Bench wall time {out.get('bench_wall_s')} s.")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="offboard bench", description=__doc__.splitlines()[0])
    ap.add_argument("--json", metavar="FILE", help="write the figures as one flat JSON object")
    ap.add_argument("--quick", action="store_true", help="fewer samples, shorter flights (~1 min)")
    ap.add_argument("--long", action="store_true", help="memory over a 10-minute (simulated) logged flight")
    a = ap.parse_args(argv)
    out = run(a.quick, a.long, log=lambda s: print(s, file=sys.stderr, flush=True))
    print(table(out))
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(out, fh, indent=2, sort_keys=True)
            fh.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
