"""The inprocess runner for a spec with `methods` (docs/BASELINES.md): the companion's controller
for the method, in the rate-level in-process loop, with the route and margins `offboard fly`
uses; every figure of offboard/metrics as columns."""
from __future__ import annotations

import math

import numpy as np

from ..config import load_vehicle
from ..config.gains import parse_gains
from ..metrics import (
    average_goal_velocity,
    collision_count,
    compute_percentiles,
    flightbench_figures,
    mission_progress,
    optimality_factor,
    processing_time,
)
from ..outcome import Outcome


def run_inprocess_method(f: dict, scene_map, keep_trace: bool = False):
    from ..inprocess_rate import fly_rate
    from ..mission.inputs import follower_for
    from ..mission.methods import make_controller
    from ..mission.routing import plan_for
    from ..route import NoRouteError
    from .spec import runner_options
    meth, o = f["method"], runner_options(f)
    m = scene_map(f["scene"])
    veh = load_vehicle(f["vehicle_file"])
    gains = parse_gains(dict(f["gains"]), f["gains_file"])
    start, goal = m.from_map_frame(np.array(f["scene"]["start"])), m.from_map_frame(np.array(f["scene"]["goal"]))
    margin = float(veh.safety_margin_m)
    ctl = make_controller(meth["name"], veh, gains, m, baseline_gains=meth["baseline_gains"], margin_m=margin)
    ctl.fit_margin([start, goal])
    src, d_opt, plan_s = None, float(np.linalg.norm(goal - start)), None
    try:
        route, plan_s = plan_for(m, margin, start, goal)
        d_opt = float(route.length_m)
        if meth["route"]:
            src = follower_for(route, ctl, gains).update
    except NoRouteError as exc:
        return {"outcome": Outcome.NO_ROUTE.value, "reason": str(exc), "reached": False, "collisions": None}
    tr = fly_rate(ctl, m, start, goal, o.t_max_s, meth["rate_hz"], o.pos_tol_m, o.vel_tol_mps, goal_source=src)
    radius = float(veh.radius_m)
    contact = tr.clearance_m < radius
    n_coll = collision_count(tr.clearance_m, radius)
    if n_coll:
        outcome = Outcome.COLLISION
    elif tr.reached:
        outcome = Outcome.REACHED
    elif tr.failure:
        outcome = Outcome.CLEARANCE if tr.failure.startswith("clearance") else Outcome.LAW_FAULT
    else:
        outcome = Outcome.TIMEOUT
    finished = bool(tr.reached and not n_coll)
    fb = flightbench_figures(tr.t, tr.p_ned, tr.v_ned, goal, contact, a=tr.a_ned, compute_s=tr.compute_s)
    L = float(np.sum(np.linalg.norm(np.diff(tr.p_ned, axis=0), axis=1))) if len(tr.t) > 1 else 0.0
    p50, p99 = compute_percentiles(tr.compute_s)
    stats = getattr(ctl, "stats", {}) or {}
    res = {"outcome": outcome.value, "reason": tr.failure or "", "reached": finished, "time_to_goal_s": tr.time_to_goal,
           "min_clearance_m": _fin(float(np.min(tr.clearance_m))) if len(tr.t) else None, "collisions": n_coll,
           "final_error_m": float(np.linalg.norm(tr.p_ned[-1] - goal)) if len(tr.t) else None,
           "sim_time_s": float(tr.t[-1]) if len(tr.t) else 0.0, "method": meth["name"],
           "rate_saturated_ticks": int(np.sum(tr.rate_saturated)), "ticks": int(len(tr.t)),
           "compute_p50_us": p50, "compute_p99_us": p99, "route_plan_s": plan_s, "d_opt_m": d_opt,
           "ab_mission_progress": mission_progress(start, goal, tr.p_ned[-1] if len(tr.t) else start, finished),
           "ab_optimality_factor": optimality_factor(L, d_opt, float(np.linalg.norm(goal - start)), finished),
           "ab_average_goal_velocity_mps": average_goal_velocity(d_opt, tr.time_to_goal) if finished else 0.0,
           "ab_processing_time_ms": processing_time(tr.compute_s) * 1e3, "ab_collisions": n_coll,
           **_solver_counts(meth["name"], stats), **fb}
    if keep_trace:
        return res, tr, m
    return res


def _solver_counts(name: str, stats: dict) -> dict:
    """The QP baselines' counts (docs/BASELINES.md): cbf_* for cbf, mpc_* for mpc, None otherwise."""
    cbf, mpc = (stats if name == k else {} for k in ("cbf", "mpc"))
    return {"cbf_slack_ticks": cbf.get("slack_ticks"), "cbf_fallback_ticks": cbf.get("fallback_ticks"),
            "mpc_slack_ticks": mpc.get("slack_ticks"), "mpc_fallback_ticks": mpc.get("fallback_ticks"),
            "mpc_failed_solves": mpc.get("failed_solves")}


def _fin(x):
    return None if x is None or not math.isfinite(x) else float(x)
