"""Flying a route with the law: the law's goal is a subgoal on the route, moved forward only, at a
distance ahead that sets the speed (docs/ROUTE.md, "Following a route").

The route is sampled every `sample_m`, each sample with the law's clearance to the grown surfaces.
At each update, for the vehicle at p:
  sigma_p   the arclength of the nearest sample, searched forward from the last one (monotone);
  s_gov     the smallest clearance of the route over the next `look_m` and at p itself;
  v_lim     min(v_max, v_cap, v_min + c_v s_gov): the speed the law may reach there;
  D         the distance ahead at which the law's pull (pseudo-Huber, kp, L) balances its damping
            kv at v_lim: pull(D) = kv v_lim, capped at d_max;
  sigma_g   max(previous sigma_g, the farthest sample within sigma_p + max(D, look_m) in line of
            sight of p): the route point aimed at (p inside a region the route may not enter,
            where no line is clear: the route's first sample out of it);
  goal      D from p toward that point, or beyond it as far toward D as stays clear of the
            grown surfaces (the route's end itself once it is in sight within D); when the line
            to that point crosses a grown surface (the vehicle sagged below a roof's edge), the
            farthest route point before it that is clear, or the route point nearest the
            vehicle, until it is back in view ("clear": by 5 cm, or by what the vehicle already
            keeps, less 5 cm).
The goal is fixed between updates, so the law's V1 (or V2) about it is non-increasing between
them; sigma_g only grows and the route is finite, so from the last update on the goal is the
route's end and the law's own convergence applies. Pure: no clock, no I/O.
"""
from __future__ import annotations

import math

import numpy as np

from ..control import clearance
from .grid import BLOCKED
from .planner import Route, law_clearance, segment_law_clear
from .search import segment_clear


def pull_distance(v_lim: float, kp: float, L: float, kv: float, d_max: float) -> float:
    """Distance to the goal at which the goal pull kp e / sqrt(1 + e^2/L^2) (or kp e with L <= 0)
    equals kv v_lim: the law then settles at v_lim. d_max when the pull cannot reach it."""
    F = kv * v_lim
    if L <= 0.0:
        return min(d_max, F / kp)
    x = F / (kp * L)
    if x >= 1.0:
        return d_max
    return min(d_max, L * x / math.sqrt(1.0 - x * x))


class RouteFollower:
    def __init__(self, route: Route, obs, *, kp: float, L: float, kv: float, v_max: float = 2.0,
                 v_min: float = 0.3, c_v: float = 2.0, d_max: float = 12.0, look_m: float = 3.0,
                 sample_m: float = 0.25, los_clear_m: float | None = None, check_step_m: float = 0.1):
        self.route, self.obs = route, obs
        self.kp, self.L, self.kv = float(kp), float(L), float(kv)
        self.v_max, self.v_min, self.c_v, self.d_max = float(v_max), float(v_min), float(c_v), float(d_max)
        self.look_m, self.step = float(look_m), float(check_step_m)
        wps = np.asarray(route.waypoints_ned, float)
        pts, sig = [wps[0]], [0.0]
        for a, b in zip(wps[:-1], wps[1:]):
            L_seg = float(np.linalg.norm(b - a))
            n = max(1, int(math.ceil(L_seg / sample_m)))
            for t in np.arange(1, n + 1) / n:
                pts.append(a + t * (b - a))
                sig.append(sig[-1] + L_seg / n)
        self.pts, self.sigma = np.array(pts), np.array(sig)
        self.clear = clearance.at_points(obs, self.pts, 5.0)
        self.los_clear_m = min(0.3, 0.8 * route.min_clear_m) if los_clear_m is None else float(los_clear_m)
        self.i_p = 0                   # nearest sample (monotone)
        self.i_g = 0                   # subgoal sample (monotone)
        self.switches = 0              # updates that moved the subgoal
        self.v_lim = self.v_max
        self.v_cap = math.inf          # a cap the mission sets from outside (the camera's view: runner.py)
        self.goal = self.pts[0].copy()   # the law's goal (set by update)
        self.remaining_m = float(self.sigma[-1])   # the route still to fly from the vehicle (update)


    @property
    def subgoal_ned(self) -> np.ndarray:
        return self.goal

    def ahead_ned(self, dist_m: float) -> np.ndarray:
        """The route point dist_m ahead of the vehicle's place on it."""
        j = int(np.searchsorted(self.sigma, self.sigma[self.i_p] + dist_m, side="right")) - 1
        return self.pts[min(len(self.pts) - 1, max(self.i_p, j))]

    def blocked_ahead(self, ahead_m: float = 6.0) -> bool:
        """Whether the route within ahead_m of the vehicle's place on it enters the law's grown
        surfaces as they are now (obstacles sensed since the route was planned)."""
        j = int(np.searchsorted(self.sigma, self.sigma[self.i_p] + ahead_m, side="right"))
        return bool(np.any(clearance.at_points(self.obs, self.pts[self.i_p:j], 1.0) < 0.0))

    @property
    def done(self) -> bool:
        return self.i_g == len(self.pts) - 1

    def _blocked_at(self, p_ned) -> bool:
        """p is in a BLOCKED voxel of the route's grid (a stall's marked region, or nearer a grown
        surface than the route's clearance)."""
        g = self.route.grid
        if g is None:
            return False
        ijk = g.index(p_ned)
        return g.inside(ijk) and bool(g.occ[ijk] == BLOCKED)

    def visible(self, p_ned, q_ned) -> bool:
        g = self.route.grid
        if g is not None and not segment_clear(g.occ, g.origin_ned, g.h, p_ned, q_ned, True):
            return False
        return segment_law_clear(self.obs, p_ned, q_ned, self.step, self.los_clear_m)

    def not_into(self, p_ned, q_ned, c_p: float) -> bool:
        """The segment p -> q stays out of the law's grown surfaces (by 5 cm, or by what the
        vehicle already keeps, less 5 cm): whether the vehicle still sees the point it aims at,
        and how far beyond it the goal may go. Not the comfort band `visible` asks of new aim
        points: among trees the line from the vehicle passes inside it all the time (the
        Quickstart lost 6.5 s falling back), and off the centre of a tight gap every line from
        the vehicle starts inside it (on real PX4 the vehicle stopped in the gap and drifted to
        the margin). A roof's edge between them still blocks it."""
        return segment_law_clear(self.obs, p_ned, q_ned, self.step, min(0.05, c_p - 0.05))

    def update(self, p_ned) -> np.ndarray:
        """The subgoal for the vehicle at p (NED): toward the farthest route point in sight, at the
        distance D that makes the law settle at v_lim (beyond that point when it is nearer than D,
        so that a bend in the route does not slow the vehicle: the next update, 1/10 s later,
        aims past the bend); the route's end itself once it is in sight within D."""
        p = np.asarray(p_ned, float)
        n = len(self.pts)
        w = min(n, self.i_p + 1 + int(self.look_m / max(1e-9, self.sigma[-1] / max(1, n - 1))) + 40)
        d = np.linalg.norm(self.pts[self.i_p:w] - p, axis=1)
        self.i_p += int(np.argmin(d))
        self.remaining_m = float(self.sigma[-1] - self.sigma[self.i_p] + np.min(d))
        ahead = self.sigma <= self.sigma[self.i_p] + self.look_m
        c_p = law_clearance(self.obs, p, 5.0)
        s_gov = min(float(self.clear[self.i_p:][ahead[self.i_p:]].min()), c_p)
        self.v_lim = min(self.v_max, self.v_cap, self.v_min + self.c_v * max(0.0, s_gov))
        D = pull_distance(self.v_lim, self.kp, self.L, self.kv, self.d_max)
        j = int(np.searchsorted(self.sigma, self.sigma[self.i_p] + max(D, self.look_m), side="right")) - 1
        j = max(self.i_g, min(n - 1, j))
        if self._blocked_at(p):        # inside a region the route may not enter: every grid line from
            # here is blocked, so aim along the route to its first sample out of it (the planner's
            # path leaves the region there). A replan after a stall starts inside the marked
            # region (1 m from its centre, 1.5 m radius): the subgoal stayed at the route's start
            # and the vehicle hovered there until the next stall (sensing studies, forest 31)
            j = max(self.i_g, next((k for k in range(self.i_p, n) if not self._blocked_at(self.pts[k])), n - 1))
        else:
            while j > self.i_g and not self.visible(p, self.pts[j]):
                j -= max(1, (j - self.i_g) // 4)
        if j != self.i_g:
            self.i_g = j
            self.switches += 1
        a = self.i_g                   # the point aimed at: i_g, or, when the vehicle lost sight of it
        # (it sagged below a roof's edge), the farthest in sight
        if not self.not_into(p, self.pts[a], c_p):
            a = next((k for k in range(self.i_g - 1, self.i_p - 1, -1) if self.not_into(p, self.pts[k], c_p)),
                     self.i_p)
        q = self.pts[a]
        dist = float(np.linalg.norm(q - p))
        if (a == n - 1 and dist <= D) or dist <= 1e-6 or a != self.i_g:
            self.goal = q.copy()
        elif dist >= D:
            self.goal = p + (q - p) * (D / dist)
        else:                          # beyond q, as far toward D as stays in sight (else q itself)
            lo, hi = 1.0, D / dist
            if self.not_into(p, p + (q - p) * hi, c_p):
                lo = hi
            else:
                for _ in range(4):
                    mid = 0.5 * (lo + hi)
                    if self.not_into(p, p + (q - p) * mid, c_p):
                        lo = mid
                    else:
                        hi = mid
            self.goal = p + (q - p) * lo
        return self.goal
