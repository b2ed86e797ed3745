"""Runtime certificate: checks the stability/avoidance proof's assumptions tick by tick.

The proof (Garimella et al. 2016, eq. 13-14 and the appendix) guarantees V non-increasing and no
collision under assumptions that a real flight can break. Each check counts the ticks where its
assumption failed and the time spent so (docs/BATCH.md, "The runtime certificate", says what
each means for the guarantee):

  v_rise    V on the estimate rose above its smallest value since the goal last changed by more
            than tol_abs + tol_rel V_ref (V_ref: V when the goal last changed; `goal_changed`
            starts a new window: the route follower moves the goal, and V is about a fixed goal);
            V low-passed over `v_smooth_s` first when the state is an estimate (its noise is not
            the law's);
            The proof has dV/dt <= 0 along the exact flow; a rise means the model, the step,
            the actuators or a disturbance broke it;
  rate_sat  a body-rate command beyond rate_max (the law assumes unbounded inputs);
  thrust_sat  thrust outside [thrust_min, thrust_max] (same);
  head_on   the steering's degenerate case, inside the detection range rd and above
            `headon_min_speed`: for a cylinder or a sphere the velocity (projected across a
            cylinder's axis) points at its centre within `headon_deg` (v x d vanishes:
            IMPLEMENTER_NOTES); for a plane, box, capsule or ellipsoid the velocity points at its
            nearest surface point within `headon_deg` AND that direction is within `headon_deg`
            of the escape bias (the only case the bias does not resolve: docs/OBSTACLES.md §3);
  kobs      information, never in `clean`: kobs < pi e^katt sqrt(2 m V), the appendix's
            sufficient condition for avoidance, does not hold on the sublevel set the flight is
            in. It is very conservative (hundreds of N m for a forest, where kobs 1.5-2 avoids
            every tree), so it fires on most flights and says little;
  margin    clearance (centre to the nearest true surface of any primitive, on the estimate;
            the ground excluded) below the margin.

Use: `c = Certificate(...); c.update(t, V, p_ned, v_ned, ...)` every tick (t in mission seconds),
`c.goal_changed()` when the law's goal moves; `c.summary()`.
Pure computation: no I/O, no clock.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .. import geometry as geo
from ..control.primitives import ESCAPE_BIAS_NED

CHECKS = ("v_rise", "rate_sat", "thrust_sat", "head_on", "kobs", "margin")
# assumptions whose failure voids the guarantee for that flight (kobs is a conservative
# sufficient condition, reported but not part of `clean`)
HARD_CHECKS = ("v_rise", "rate_sat", "thrust_sat", "head_on", "margin")


def kobs_bound(mass: float, katt: float, V: float) -> float:
    """The appendix bound pi e^katt sqrt(2 m V) (IMPLEMENTER_NOTES, general m)."""
    return math.pi * math.exp(katt) * math.sqrt(2.0 * mass * max(V, 0.0))


class Certificate:
    def __init__(self, *, mass: float, kobs: float, katt: float, rd: float,
                 rate_max_radps=None, thrust_range_n=None, margin_m: float = 0.0,
                 obstacles=None, tol_rel: float = 1e-6, tol_abs: float = 1e-9, v_smooth_s: float = 0.0,
                 headon_deg: float = 2.0, headon_min_speed: float = 0.1):
        """`obstacles`: an ObstacleSet-like object (cyl_point, cyl_axis, cyl_radius, sph_center,
        sph_radius; NED) for the head-on and clearance checks, or None to skip head-on."""
        self.mass, self.kobs, self.katt, self.rd = float(mass), float(kobs), float(katt), float(rd)
        self.rate_max = None if rate_max_radps is None else np.asarray(rate_max_radps, float)
        self.thrust_range = None if thrust_range_n is None else tuple(float(x) for x in thrust_range_n)
        self.margin = float(margin_m)
        self.tol_rel, self.tol_abs = float(tol_rel), float(tol_abs)
        self.v_smooth_s = float(v_smooth_s)     # v_rise looks at V low-passed this much (0: raw)
        self._V_s = None
        self.cos_headon = math.cos(math.radians(headon_deg))
        self.headon_min_speed = float(headon_min_speed)
        self._geo = None
        if obstacles is not None:
            self._geo = tuple(np.ascontiguousarray(getattr(obstacles, k), dtype=float) for k in
                              ("cyl_point", "cyl_axis", "cyl_radius", "sph_center", "sph_radius"))
            n_pr = len(getattr(obstacles, "pr_kind", ()))
            counts = np.asarray(getattr(obstacles, "pr_counts", np.ones(n_pr, bool)), bool)
            self._prims = (np.ascontiguousarray(getattr(obstacles, "pr_kind", np.zeros(0, np.int64)), np.int64),
                           *(np.ascontiguousarray(getattr(obstacles, k, np.zeros((0,) + sh)), dtype=float)
                             for k, sh in (("pr_center", (3,)), ("pr_axes", (3, 3)), ("pr_half", (3,)),
                                           ("pr_radius", ()))),
                           np.ascontiguousarray(counts, np.bool_), np.ascontiguousarray(ESCAPE_BIAS_NED, float))
            # compiled (or loaded from numba's cache) now, not at the first tick of the climb: a
            # first compile takes seconds, which a lockstep simulator would see as a stall
            self._evaluate(np.zeros(3), np.zeros(3))
        # the V at which the appendix bound holds: kobs >= pi e^katt sqrt(2 m V)
        self._V_kobs = (self.kobs / (math.pi * math.exp(self.katt))) ** 2 / (2.0 * self.mass)
        self.ticks = {k: 0 for k in CHECKS}
        self.time_s = {k: 0.0 for k in CHECKS}
        self.first_s = {k: None for k in CHECKS}
        self.last_s = {k: None for k in CHECKS}
        self.n = 0
        self.t0 = self.t_prev = None
        self.V0 = self.V_prev = self.V_min = None
        self.V_ref = self.V_win_min = None       # this goal's window: V at its start, its smallest V
        self.goal_changes = 0
        self.V_max = -math.inf
        self.max_rise = 0.0
        self.max_rise_rel = 0.0
        self.min_clearance = math.inf
        self.clearance = math.inf      # the last tick's clearance

    def _flag(self, name: str, t: float, dt: float) -> None:
        self.ticks[name] += 1
        self.time_s[name] += dt
        if self.first_s[name] is None:
            self.first_s[name] = t
        self.last_s[name] = t

    def goal_changed(self) -> None:
        """The law's goal moved: V is about a new point, so its next value starts a new window."""
        self.V_ref = self.V_win_min = self._V_s = None
        self.goal_changes += 1

    def _evaluate(self, p, v):
        return _geometry(p, v, *self._geo, self.rd, self.headon_min_speed, *self._prims, self.cos_headon)

    def update(self, t: float, V: float, p_ned, v_ned, omega_frd=None, thrust_n: float | None = None,
               clearance: float | None = None, rate_saturated: bool | None = None,
               thrust_saturated: bool | None = None) -> None:
        """One tick: time t (s), Lyapunov value V on the estimate, estimated position and velocity
        (NED), the rate command (FRD rad/s) and thrust (N) as commanded, the clearance if known
        (centre to nearest surface, m; computed from `obstacles` otherwise). `rate_saturated` /
        `thrust_saturated` override the comparisons with the limits when the caller knows."""
        dt = 0.0 if self.t_prev is None else max(0.0, t - self.t_prev)
        if self.t0 is None:
            self.t0 = t
        self.t_prev = t
        self.n += 1
        V = float(V)
        if math.isfinite(V):
            if self.V0 is None:
                self.V0 = self.V_prev = self.V_min = V
            if self._V_s is None or self.v_smooth_s <= 0.0:
                self._V_s = V
            else:
                self._V_s += (V - self._V_s) * dt / (self.v_smooth_s + dt)
            Vs = self._V_s
            if self.V_ref is None:
                self.V_ref = self.V_win_min = Vs
            rise = Vs - self.V_win_min
            if rise > self.tol_abs + self.tol_rel * abs(self.V_ref):
                self._flag("v_rise", t, dt)
            self.max_rise = max(self.max_rise, rise)
            self.max_rise_rel = max(self.max_rise_rel, rise / abs(self.V_ref) if self.V_ref else 0.0)
            self.V_win_min = min(self.V_win_min, Vs)
            self.V_min, self.V_prev = min(self.V_min, V), V
            self.V_max = max(self.V_max, V)
            if V > self._V_kobs:
                self._flag("kobs", t, dt)
        if rate_saturated is None and omega_frd is not None and self.rate_max is not None:
            w = omega_frd
            rm = self.rate_max
            rate_saturated = abs(w[0]) > rm[0] + 1e-9 or abs(w[1]) > rm[1] + 1e-9 or abs(w[2]) > rm[2] + 1e-9
        if rate_saturated:
            self._flag("rate_sat", t, dt)
        if thrust_saturated is None and thrust_n is not None and self.thrust_range is not None:
            thrust_saturated = not (self.thrust_range[0] - 1e-9 <= thrust_n <= self.thrust_range[1] + 1e-9)
        if thrust_saturated:
            self._flag("thrust_sat", t, dt)
        if self._geo is not None:
            c, cos_max = self._evaluate(np.asarray(p_ned, float), np.asarray(v_ned, float))
            if clearance is None:
                clearance = c
            if cos_max > self.cos_headon:
                self._flag("head_on", t, dt)
        if clearance is not None:
            self.clearance = float(clearance)
        if clearance is not None and math.isfinite(clearance):
            self.min_clearance = min(self.min_clearance, float(clearance))
            if clearance < self.margin:
                self._flag("margin", t, dt)

    def summary(self) -> dict:
        """Flat dict (batch rows, fly's summary): per check ticks, seconds, first and last time;
        `clean` when no hard assumption failed; the appendix bound at the largest V seen."""
        out = {"cert_ticks": self.n, "cert_duration_s": (self.t_prev - self.t0) if self.n else 0.0}
        for k in CHECKS:
            out[f"cert_{k}_ticks"] = self.ticks[k]
            out[f"cert_{k}_s"] = round(self.time_s[k], 6)
            out[f"cert_{k}_first_s"] = self.first_s[k]
            out[f"cert_{k}_last_s"] = self.last_s[k]
        out["cert_clean"] = all(self.ticks[k] == 0 for k in HARD_CHECKS)
        out["cert_V0"] = self.V0
        out["cert_max_V_rise"] = self.max_rise
        out["cert_max_V_rise_rel"] = self.max_rise_rel
        out["cert_goal_changes"] = self.goal_changes
        out["cert_v_rise_tol"] = {"abs": self.tol_abs, "rel": self.tol_rel, "smooth_s": self.v_smooth_s}
        Vmax = self.V_max if self.V_max > -math.inf else 0.0
        out["cert_kobs"] = self.kobs
        out["cert_kobs_bound"] = kobs_bound(self.mass, self.katt, Vmax)
        out["cert_kobs_V_threshold"] = self._V_kobs
        out["cert_min_clearance_m"] = None if self.min_clearance == math.inf else self.min_clearance
        return out


@njit(cache=True, fastmath=False, nogil=True)
def _prim_dir(p, kind, c, A, h, r):
    """Unit direction from p toward the primitive's nearest surface point: minus the gradient of
    its exact distance (central differences, 1e-5 m), so every kind is handled alike."""
    g = np.empty(3)
    q = p.copy()
    for k in range(3):
        q[k] = p[k] + 1e-5
        f1 = geo.prim_distance(q, kind, c, A, h, r)
        q[k] = p[k] - 1e-5
        f0 = geo.prim_distance(q, kind, c, A, h, r)
        q[k] = p[k]
        g[k] = -(f1 - f0) / 2e-5
    n = math.sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2])
    return g / n if n > 0.0 else g


@njit(cache=True, fastmath=False, nogil=True)
def _geometry(p, v, cyl_p, cyl_a, cyl_r, sph_c, sph_r, rd, v_min, pr_kind, pr_c, pr_A, pr_h, pr_r, pr_counts,
              bias, cos_headon):
    """(min centre-to-surface clearance over every obstacle but the ground, max cos(velocity,
    direction to centre) over the degenerate-steering cases within rd of their surface with the
    relevant speed above v_min; -1 if none). Clearances are offboard.geometry's."""
    best, cos_max = math.inf, -1.0
    for k in range(cyl_r.shape[0]):
        c = geo.cylinder_distance(p, cyl_p[k], cyl_a[k], cyl_r[k])
        best = min(best, c)
        if c < rd:
            a0, a1, a2 = cyl_a[k, 0], cyl_a[k, 1], cyl_a[k, 2]
            d0, d1, d2 = cyl_p[k, 0] - p[0], cyl_p[k, 1] - p[1], cyl_p[k, 2] - p[2]
            al = d0 * a0 + d1 * a1 + d2 * a2
            d0, d1, d2 = d0 - al * a0, d1 - al * a1, d2 - al * a2
            rho = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
            va = v[0] * a0 + v[1] * a1 + v[2] * a2
            w0, w1, w2 = v[0] - va * a0, v[1] - va * a1, v[2] - va * a2
            sp = math.sqrt(w0 * w0 + w1 * w1 + w2 * w2)
            if rho > 0.0 and sp > v_min:
                cos_max = max(cos_max, (w0 * d0 + w1 * d1 + w2 * d2) / (sp * rho))
    sp = math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    for k in range(sph_r.shape[0]):
        c = geo.sphere_distance(p, sph_c[k], sph_r[k])
        best = min(best, c)
        if c < rd and sp > v_min:
            d0, d1, d2 = sph_c[k, 0] - p[0], sph_c[k, 1] - p[1], sph_c[k, 2] - p[2]
            rho = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
            if rho > 0.0:
                cos_max = max(cos_max, (v[0] * d0 + v[1] * d1 + v[2] * d2) / (sp * rho))
    for k in range(pr_kind.shape[0]):
        c = geo.prim_distance(p, pr_kind[k], pr_c[k], pr_A[k], pr_h[k], pr_r[k])
        if pr_counts[k]:
            best = min(best, c)
        if c < rd and sp > v_min:
            d = _prim_dir(p, pr_kind[k], pr_c[k], pr_A[k], pr_h[k], pr_r[k])
            cos_v = (v[0] * d[0] + v[1] * d[1] + v[2] * d[2]) / sp
            cos_b = abs(bias[0] * d[0] + bias[1] * d[1] + bias[2] * d[2])
            if cos_b > cos_headon:               # the bias has no tangential part here
                cos_max = max(cos_max, cos_v)
    return best, cos_max
