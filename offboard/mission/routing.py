"""The mission's route: planned over the map with the law's fitted margins (route/ package), and,
when there is none, where the way is too narrow and what margin would fit it."""
from __future__ import annotations

import math
import time

import numpy as np

from ..control import ObstacleSet
from ..route import DEFAULT_PLANNER, PLANNERS, NoRouteError, Route, RouteParams
from .controller import fitted_margins

BISECTIONS = 7          # margin scale found to 1/128 of the margin


def _plan(obstacle_map, growth, pts, params, extra_points, avoid=(), planner: str = DEFAULT_PLANNER) -> Route:
    obs = ObstacleSet.from_map(obstacle_map, inflate_m=growth)
    return PLANNERS[planner](obstacle_map, obs, growth, pts[0], pts[1], params, extra_points, avoid)


def plan_for(obstacle_map, margin_m: float, start_ned, goal_ned, params: RouteParams | None = None,
             extra_points=(), hint: str = "", avoid=()) -> tuple[Route, float]:
    """(route, planning seconds) from start to goal, NED, on the map grown as the law grows it
    (`fitted_margins` about the start, the goal and `extra_points`). Raises NoRouteError whose
    message names the narrowest passage, where it is and the margin that would fit it (`hint`
    says which flag changes the margin)."""
    params = params or RouteParams()
    pts = [np.asarray(start_ned, float), np.asarray(goal_ned, float), *extra_points]
    growth, _ = fitted_margins(obstacle_map, margin_m, pts)
    t0 = time.perf_counter()
    try:
        route = _plan(obstacle_map, growth, pts, params, extra_points, avoid)
    except NoRouteError as exc:
        if avoid:            # a replan round a stall: no diagnosis (the marked regions are not the map's)
            raise
        raise _diagnosed(obstacle_map, growth, margin_m, pts, params, extra_points, exc, hint) from None
    return route, time.perf_counter() - t0


def warm_up_sensed() -> None:
    """Plan once round a box, so that a replan on sensed boxes in flight finds the route's box
    kernels compiled (a cold numba cache took ~8 s there on real PX4: stale telemetry)."""
    from .. import geometry as geo
    from ..config.maps import empty_map
    m = empty_map("NED").with_ground_default(9.81)
    box = geo.PrimArrays(np.array([geo.BOX], np.int64), np.array([[2.0, 0.0, -1.5]]), np.eye(3)[None],
                         np.array([[0.3, 0.3, 1.5]]), np.zeros(1), ("warm-up",))
    import dataclasses
    m = dataclasses.replace(m, prims=box)
    warm_up_map(m, 0.3, np.array([0.0, 0.0, -1.5]), np.array([4.0, 0.0, -1.5]))


def warm_up_map(obstacle_map, margin_m: float, point_ned, to_ned=None) -> None:
    """Plan one short leg from `point_ned` (to `to_ned`, else 0.5 m north) on this map, so that the
    first route a flight asks for finds the grid's and the search's kernels compiled: on a cold
    numba cache they took ~5 s inside a daemon's first goto. A point inside an obstacle warms
    less; nothing is raised."""
    p = np.asarray(point_ned, float)
    try:
        plan_for(obstacle_map, margin_m, p, p + np.array([0.5, 0.0, 0.0]) if to_ned is None else to_ned)
    except NoRouteError:
        pass


def _direction(m, p, i: int) -> np.ndarray:
    """Unit direction from p toward obstacle i's nearest surface point (minus the gradient of its
    exact distance, central differences)."""
    g = np.zeros(3)
    for k in range(3):
        e = np.zeros(3)
        e[k] = 1e-4
        g[k] = -(m.clearances_ned(p + e)[i] - m.clearances_ned(p - e)[i]) / 2e-4
    n = float(np.linalg.norm(g))
    return g / n if n > 0 else g


def _two_sides(m, p, c) -> tuple[int, int | None]:
    """The nearest obstacle at p, and the nearest one on the other side of the passage (its
    surface in a direction at least 90 degrees from the first's)."""
    order = np.argsort(c)
    first = int(order[0])
    d1 = _direction(m, p, first)
    for i in order[1:]:
        if float(_direction(m, p, int(i)) @ d1) < 0.0:
            return first, int(i)
    return first, (int(order[1]) if len(order) > 1 else None)


def _diagnosed(obstacle_map, growth, margin_m, pts, params, extra_points, exc, hint) -> NoRouteError:
    """The largest fraction of the margin that still has a route (bisection), and on that route the
    narrowest place: the two nearest obstacles there, the gap between them, where it is."""
    m = obstacle_map
    lead = f"no route from the start to the goal with a {margin_m:.2f} m safety margin"
    try:
        _plan(m, growth * 0.0, pts, params, extra_points)
    except NoRouteError:
        return NoRouteError(f"{lead}: none exists even with no margin (the goal is enclosed, or the "
                            f"start is): {exc}")
    lo, hi, best = 0.0, 1.0, None
    for _ in range(BISECTIONS):
        mid = 0.5 * (lo + hi)
        try:
            best = _plan(m, growth * mid, pts, params, extra_points)
            lo = mid
        except NoRouteError:
            hi = mid
    if best is None:
        best = _plan(m, growth * 0.0, pts, params, extra_points)
    # the narrowest place of that route: the smallest true clearance along it
    wps = best.waypoints_ned
    pts_on = np.concatenate([np.linspace(a, b, max(2, int(np.ceil(np.linalg.norm(b - a) / 0.05))))
                             for a, b in zip(wps[:-1], wps[1:])])
    ends = [p for p in pts[:2]]
    far = np.array([min(np.linalg.norm(q - e) for e in ends) > margin_m + 0.5 for q in pts_on])
    cand = pts_on[far] if far.any() else pts_on
    clear = np.array([m.clearances_ned(q) for q in cand])
    k = int(np.argmin(clear.min(axis=1)))
    c = clear[k]
    first, second = _two_sides(m, cand[k], c)
    width = float(c[first] + (c[second] if second is not None else c[first]))
    fits = max(0.0, math.floor((float(c[first]) - params.min_clear_m) * 100.0) / 100.0)
    where = ", ".join(f"{x:.2f}" for x in m.to_map_frame(cand[k]))
    between = m.label(first) + (f" and {m.label(second)}" if second is not None else "")
    narrowest = {"width_m": round(width, 3), "at_map": [round(float(x), 3) for x in m.to_map_frame(cand[k])],
                 "between": [m.label(first)] + ([m.label(second)] if second is not None else []),
                 "margin_that_fits_m": round(fits, 3), "margin_m": margin_m}
    tail = f"; {hint}" if hint else ""
    return NoRouteError(f"{lead}: the narrowest passage is {width:.2f} m wide, between {between}, at ({where}) "
                        f"({m.frame}); a margin of at most {fits:.2f} m fits it{tail}", narrowest)


__all__ = ["plan_for", "NoRouteError", "RouteParams"]
