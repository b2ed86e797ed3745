"""The companion's estimate of the unmodelled force: a disturbance observer on velocity.

Model (NED, SI): m v' = g + f0 - c_d v + d, with g = R e u the thrust the companion believes it
commands, f0 gravity, c_d the known linear drag and d the unknown force (a wrong hover thrust or
thrust scale, the tilt error of PX4's attitude estimate, a steady wind through the drag). The
observer

    v_hat' = (g + f0 - c_d v + d_hat) / m + 2 w (v - v_hat)
    d_hat' = m w^2 (v - v_hat)

has error dynamics s^2 + 2 w s + w^2 (critically damped at w rad/s) for a constant d, so d_hat -> d
with time constant ~1/w. It replaces an integral on the position error, which winds up during a
long approach (it integrated the whole distance to the goal) and overshot the goal by metres: the
observer's input is the force balance, which is zero in any transient the model explains. The
estimate is bounded by f_hat_max (|d_hat| clipped: no wind-up against the bound either). The law
treats d_hat as a known constant force (law.py); its proof is unchanged for a constant d.

>>> import numpy as np
>>> s = ObserverState.at_rest(np.zeros(3))
>>> for _ in range(2000):       # 20 s of hover at 10 ms: 0.5 N missing upward, v measured 0
...     s = observe(s, np.zeros(3), np.array([0, 0, -9.31]), np.array([0, 0, 9.81]), 1.0, 0.0,
...                 0.01, 1.0, 3.0)
>>> np.round(s.d_hat_ned, 3).tolist()
[0.0, 0.0, -0.5]
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ObserverState:
    v_hat_ned: np.ndarray      # m/s
    d_hat_ned: np.ndarray      # N

    @classmethod
    def at_rest(cls, v_ned, d_hat_ned=None) -> "ObserverState":
        return cls(np.asarray(v_ned, float).copy(),
                   np.zeros(3) if d_hat_ned is None else np.asarray(d_hat_ned, float).copy())


def observe(state: ObserverState, v_ned, g_ned, f0_ned, mass: float, c_drag: float, dt: float,
            bandwidth: float, d_max: float) -> ObserverState:
    """One explicit step of the observer over dt (s). Non-finite input keeps the state.
    On floats, component by component, in numpy's order of operations (the same bits as the
    3-vector expressions in its comments, ~4x faster on one tick)."""
    vs, gs = [float(x) for x in v_ned], [float(x) for x in g_ned]
    if bandwidth <= 0.0 or not (all(map(math.isfinite, vs)) and all(map(math.isfinite, gs))
                                and math.isfinite(dt) and dt > 0.0):
        return state
    dt = min(dt, 0.5 / bandwidth)                # explicit Euler stays well inside stability
    vh, dh, f0 = state.v_hat_ned.tolist(), state.d_hat_ned.tolist(), np.asarray(f0_ned, float).tolist()
    kv, kd = 2.0 * bandwidth, dt * mass * bandwidth ** 2
    v_hat, d_hat = [0.0] * 3, [0.0] * 3
    for i in range(3):
        err = vs[i] - vh[i]                                          # v - v_hat
        v_dot = (gs[i] + f0[i] - c_drag * vs[i] + dh[i]) / mass      # (g + f0 - c v + d_hat) / m
        v_hat[i] = vh[i] + dt * (v_dot + kv * err)                   # v_hat + dt (v_dot + 2 w err)
        d_hat[i] = dh[i] + kd * err                                  # d_hat + dt m w^2 err
    d_hat = np.array(d_hat)
    if d_hat[0] * d_hat[0] + d_hat[1] * d_hat[1] + d_hat[2] * d_hat[2] > 0.99 * d_max * d_max:
        n = float(np.linalg.norm(d_hat))         # near or past the bound: numpy's norm, as always
        if n > d_max:
            d_hat = d_hat * (d_max / n) if n > 0.0 else np.zeros(3)
    return ObserverState(np.array(v_hat), d_hat)
