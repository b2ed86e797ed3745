"""In-process closed loop: the torque-level law on the paper's plant, no MAVLink, no clock.

Used by `offboard reproduce`, `offboard batch` (runner inprocess), the tests and the benchmarks.
The plant is `offboard.dynamics` (the paper's semi-implicit integrator) with `offboard.wind`; the
simulator is not involved. Pure computation; the caller writes files. The vehicle starts at rest
at the start point, level, with u = m g (hover) or 0 (no gravity).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from .control import ControlLawError, InsideObstacleError, LawParams, ObstacleSet, torque_command
from .dynamics import reorthonormalize, step_arrays, step_arrays_numpy


@dataclass
class Trace:
    """Every step of a run (NED). Arrays have one row per step, the initial state included."""

    t: np.ndarray
    p_ned: np.ndarray
    v_ned: np.ndarray
    u: np.ndarray
    tau_frd: np.ndarray
    V2: np.ndarray
    Vdot2: np.ndarray
    reached: bool
    time_to_goal: float | None
    failure: str | None       # None, or why the run stopped early (e.g. inside an obstacle)
    goal_changes: tuple = ()  # step indices at which the law's goal moved (a route follower's)


def run(p_start_ned, p_goal_ned, params: LawParams, obstacles: ObstacleSet, dt: float,
        t_max: float, pos_tol: float = 0.1, vel_tol: float = 0.05, stepper=step_arrays,
        wind: dict | None = None, plant_drag: float | None = None, law_knows_mean_wind: bool = False,
        observer=None, goal_source=None, goal_every_s: float = 0.1) -> Trace:
    """Fly from rest at the start to the goal; stop when within tolerances or at t_max.

    Steps with the compiled `offboard.dynamics.step_arrays` (the numpy `step_semi_implicit`'s
    arithmetic; tests/bench/test_fast_stepper.py holds a full forest run equal to 1e-12).
    `wind`: keyword arguments of `offboard.wind.Wind` (mean_ned, turbulence, seed, ...): the plant's
    linear drag `plant_drag` (default: the law's c_drag) acts on v - w(t). With
    `law_knows_mean_wind` the law's known force includes the mean wind's drag c_drag w_mean (an
    ideal estimate of the steady part; gusts stay unmodelled). `observer(k, t, p, v, R, w, u, cmd)`
    is called after every law evaluation (the runtime certificate). `goal_source(p)` (a route
    follower's `update`), when given, chooses the law's goal every `goal_every_s`; the run ends at
    the final goal p_goal_ned as before, and `Trace.goal_changes` lists where the goal moved."""
    m = params.mass
    u0 = float(np.linalg.norm(params.f0_ned))
    p, v, R, w = np.asarray(p_start_ned, float).copy(), np.zeros(3), np.eye(3), np.zeros(3)
    u, ud = u0, 0.0
    goal = np.asarray(p_goal_ned, float)
    J, e, f0, c_d = (np.asarray(params.J, float), np.asarray(params.e, float),
                     np.asarray(params.f0_ned, float), float(params.c_drag))
    n_max = int(np.ceil(t_max / dt)) + 1
    W = None
    if plant_drag is not None:
        c_d = float(plant_drag)
    if wind:
        from .wind import Wind
        wm = Wind(**wind)
        W = wm.sample(np.arange(n_max) * dt) * c_d        # drag force of the air's motion, N
        if law_knows_mean_wind:
            params = replace(params, f0_ned=np.asarray(params.f0_ned, float) + params.c_drag * wm.mean_ned)
    T, P, V, U = np.empty(n_max), np.empty((n_max, 3)), np.empty((n_max, 3)), np.empty(n_max)
    TAU, V2, VD = np.empty((n_max, 3)), np.empty(n_max), np.empty(n_max)
    reached, t_goal, failure, k = False, None, None, 0
    final = goal.copy()
    every = max(1, int(round(goal_every_s / dt)))
    changes = []
    for k in range(n_max):
        if goal_source is not None and k % every == 0:
            g = np.asarray(goal_source(p), float)
            if not np.array_equal(g, goal):
                goal = g.copy()
                changes.append(k)
        try:
            cmd = torque_command(p, v, R, w, u, ud, goal, params, obstacles)
        except InsideObstacleError as exc:
            failure = f"collision: {exc}"
            break
        except ControlLawError as exc:
            failure = f"control law: {exc}"
            break
        T[k], P[k], V[k], U[k] = k * dt, p, v, u
        TAU[k], V2[k], VD[k] = cmd.tau_frd, cmd.V2, cmd.Vdot2
        if observer is not None:
            observer(k, k * dt, p, v, R, w, u, cmd)
        dp = p - final
        if math.sqrt(dp @ dp) < pos_tol and math.sqrt(v @ v) < vel_tol:
            reached, t_goal = True, k * dt
            k += 1
            break
        f_k = f0 if W is None else f0 + W[k]
        p, v, R, w, u, ud = stepper(p, v, R, w, u, ud, cmd.tau_frd, cmd.u_ddot, dt, m, J, e, f_k, c_d)
        if k % 1000 == 999:
            R = reorthonormalize(R)
    else:
        k = n_max
    return Trace(T[:k], P[:k], V[:k], U[:k], TAU[:k], V2[:k], VD[:k], reached, t_goal, failure, tuple(changes))


def run_reference(p_start_ned, p_goal_ned, params: LawParams, obstacles: ObstacleSet, dt: float,
                  t_max: float, pos_tol: float = 0.1, vel_tol: float = 0.05) -> Trace:
    """`run` with the numpy stepper `step_semi_implicit` (the loop as first written)."""
    return run(p_start_ned, p_goal_ned, params, obstacles, dt, t_max, pos_tol, vel_tol,
               stepper=step_arrays_numpy)


def run_scenario(scenario, pos_tol=None, vel_tol=None, runner=None) -> Trace:
    """Run a loaded `offboard.config.Scenario`'s `reproduce` section (`runner`: default `run`)."""
    spec = scenario.reproduce
    params = LawParams.from_config(spec.vehicle, spec.gains)
    m = scenario.map
    return (runner or run)(m.from_map_frame(scenario.start_map), m.from_map_frame(scenario.goal_map),
                           params, ObstacleSet.from_map(m), spec.dt_s, spec.t_max_s,
                           pos_tol or scenario.position_tol_m, vel_tol or scenario.velocity_tol_mps)
