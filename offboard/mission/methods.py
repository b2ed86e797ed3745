"""The companion's controller with another avoidance law (`--method`, docs/BASELINES.md).

Everything but the law is the gyroscopic controller's (controller.py): the grown obstacles, the
velocity blend, the force observer, the thrust state, the heading hold, the SetpointMapper (rate
and thrust limits, NaN guard). A baseline's desired thrust vector goes through the law's envelope
(envelope_reference) and the attitude mapping (baselines/mapping.py); the thrust it asks is
reached in one period (u_dot = (u - u_n) / dt), then clamped by the mapper as the law's is.
"""
from __future__ import annotations

import math
import time

import numpy as np

from ..baselines import METHODS, BaselineGains, force_to_rates_thrust
from ..baselines.apf import apf_thrust
from ..control import NonFiniteCommandError, RateCommand
from ..control.envelope import envelope_reference
from ..control.law import _env
from ..registry import Registry
from .controller import Controller

# `--method` (docs/ARCHITECTURE.md, "How to add a control method"): name -> Controller class. Its
# name must also be in baselines/gains.py METHODS (the CLI's choices and the batch spec's axis);
# a name there and not here is "not implemented yet".
CONTROLLERS: Registry = Registry("control method")
CONTROLLERS.register("gyro", Controller)


class BaselineController(Controller):
    """A Controller whose `command` is a baseline's thrust vector -> envelope -> mapping."""

    def __init__(self, *args, baseline_gains: BaselineGains | None = None, **kw):
        self.bgains = baseline_gains or BaselineGains()
        self.stats = {"ticks": 0, "compute_s": []}
        super().__init__(*args, **kw)

    def thrust_vector(self, p, v, R, goal):
        """(g_d_ned, V, clearance): the method's desired thrust vector, N."""
        raise NotImplementedError

    def command(self, p_ned, v_ned, R_ned_frd, goal_ned, dt_s: float) -> RateCommand:
        t0 = time.perf_counter()
        P = self.params
        p, v, R = (np.asarray(x, float) for x in (p_ned, v_ned, R_ned_frd))
        g_d, V, clearance = self.thrust_vector(p, v, R, np.asarray(goal_ned, float))
        g = R @ (P.e * self.u_n)
        activity = 0.0
        if P.tilt_max_rad > 0.0:
            acc = (g + P.f0_ned - P.c_drag * v + self.observer.d_hat_ned) / P.mass
            g_d, _, activity = envelope_reference(g_d, np.zeros(3), p, v, acc, P.mass, *_env(P, self.obstacles)[1:])
        omega, u, _ = force_to_rates_thrust(g_d, R, P.e, self.bgains.k_att_radps,
                                            float(np.min(self.mapper.rate_max[:2])))   # roll, pitch
        if not (np.all(np.isfinite(omega)) and math.isfinite(u) and np.all(np.isfinite(g_d))):
            raise NonFiniteCommandError(f"non-finite {self.method} command {omega.tolist()}, {u}")
        u_dot = (u - self.u_n) / dt_s if dt_s > 0 else 0.0
        self.stats["ticks"] += 1
        self.stats["compute_s"].append(time.perf_counter() - t0)
        return RateCommand(omega, float(u_dot), float(V), math.nan, g - g_d, g_d, float(clearance), float(activity))


@CONTROLLERS.register("apf")
class APFController(BaselineController):
    method = "apf"

    def thrust_vector(self, p, v, R, goal):
        return apf_thrust(p, v, goal, self.params, self.obstacles, self.bgains, self.observer.d_hat_ned)


@CONTROLLERS.register("cbf")
class CBFController(BaselineController):
    method = "cbf"
    filter_on = True

    def __init__(self, *args, **kw):
        from ..baselines import cbf  # qpsolvers + scipy: loaded when built, not in the loop
        self._cbf = cbf
        super().__init__(*args, **kw)
        self.stats.update(slack_ticks=0, fallback_ticks=0, max_slack=0.0)

    def thrust_vector(self, p, v, R, goal):
        g_d, info = self._cbf.cbf_thrust(p, v, goal, self.params, self.obstacles, self.bgains, self.observer.d_hat_ned,
                               filter_on=self.filter_on)
        s = self.stats
        s["slack_ticks"] += int(info["slack"] > self._cbf.SLACK_TOL)
        s["fallback_ticks"] += int(info["fallback"])
        s["max_slack"] = max(s["max_slack"], info["slack"])
        return g_d, info["V"], info["clearance"]


@CONTROLLERS.register("mpc")
class MPCController(BaselineController):
    method = "mpc"
    solver = "qpoases"

    def __init__(self, *args, **kw):
        from ..baselines import mpc  # casadi: loaded when built, not in the loop
        self._mpc = mpc
        super().__init__(*args, **kw)
        self.planner = mpc.MPCPlanner(self.params, self.bgains, self.solver)
        self.stats.update(solves=0, slack_ticks=0, fallback_ticks=0, failed_solves=0, brake_ticks=0, max_slack=0.0)

    def thrust_vector(self, p, v, R, goal):
        P = self.params
        f = P.f0_ned - P.c_drag * v + self.observer.d_hat_ned
        a = (R @ (P.e * self.u_n) + f) / P.mass             # the acceleration the thrust state gives now
        u, info = self.planner.plan(p, v, a, goal, self.obstacles, self._dt)
        s = self.stats
        s["solves"] += int(info["solved"])
        s["failed_solves"] += int(bool(info["status"]) and not info["solved"])
        s["slack_ticks"] += int(info["slack"] > self._mpc.SLACK_TOL)
        s["fallback_ticks"] += int(bool(info["fallback"]))
        s["brake_ticks"] += int(info["fallback"] == "brake")
        s["max_slack"] = max(s["max_slack"], info["slack"])
        return P.mass * u - f, self._mpc.goal_energy(p, v, goal, P), info["clearance"]

    def command(self, p_ned, v_ned, R_ned_frd, goal_ned, dt_s: float) -> RateCommand:
        self._dt = dt_s
        return super().command(p_ned, v_ned, R_ned_frd, goal_ned, dt_s)


def make_controller(method: str, vehicle, gains, obstacle_map, baseline_gains: dict | BaselineGains | None = None,
                    **kw) -> Controller:
    """The companion's controller for `method` (gyro: the law, unchanged)."""
    if method not in METHODS:
        raise ValueError(f"unknown method {method!r} (expected {', '.join(METHODS)})")
    if method not in CONTROLLERS:
        raise ValueError(f"method {method!r} is not implemented yet (docs/BASELINES.md)")
    if method == "gyro":
        return Controller(vehicle, gains, obstacle_map, **kw)
    bg = baseline_gains if isinstance(baseline_gains, BaselineGains) else BaselineGains().with_overrides(baseline_gains)
    return CONTROLLERS[method](vehicle, gains, obstacle_map, baseline_gains=bg, **kw)


def controller_stats(ctl) -> dict:
    """Per-flight figures of a baseline controller (empty for the law)."""
    s = getattr(ctl, "stats", None)
    if not s:
        return {}
    c = np.asarray(s["compute_s"], float)
    out = {"method": ctl.method, "ticks": s["ticks"],
           "compute_p50_us": float(np.percentile(c, 50) * 1e6) if len(c) else None,
           "compute_p99_us": float(np.percentile(c, 99) * 1e6) if len(c) else None}
    out.update({k: v for k, v in s.items() if k not in ("ticks", "compute_s")})
    return out
