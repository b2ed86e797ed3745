"""The mission's route: planned over the map with the law's fitted margins (route/ package)."""
from __future__ import annotations

import time

import numpy as np

from ..control import ObstacleSet
from ..route import NoRouteError, Route, RouteParams, plan_route
from .controller import fitted_margins


def plan_for(obstacle_map, margin_m: float, start_ned, goal_ned, params: RouteParams | None = None,
             extra_points=()) -> tuple[Route, float]:
    """(route, planning seconds) from start to goal, NED, on the map grown as the law grows it
    (`fitted_margins` about the start, the goal and `extra_points`). Raises NoRouteError."""
    pts = [np.asarray(start_ned, float), np.asarray(goal_ned, float), *extra_points]
    growth, _ = fitted_margins(obstacle_map, margin_m, pts)
    obs = ObstacleSet.from_map(obstacle_map, inflate_m=growth)
    t0 = time.perf_counter()
    route = plan_route(obstacle_map, obs, growth, pts[0], pts[1], params or RouteParams(), extra_points)
    return route, time.perf_counter() - t0


__all__ = ["plan_for", "NoRouteError", "RouteParams"]
