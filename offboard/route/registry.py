"""The route planners (docs/ARCHITECTURE.md, "How to add a planner"): name -> planner function
with `plan_route`'s signature

    plan(obstacle_map, obs, growth, start_ned, goal_ned, params, extra_points=(), avoid=()) -> Route

raising NoRouteError when there is none. The mission's routing (offboard/mission/routing.py) calls
the one it is given by name; "astar" (the voxel A* with shortcuts, planner.py) is the default.
"""
from __future__ import annotations

from ..registry import Registry
from .planner import plan_route

PLANNERS: Registry = Registry("route planner")
PLANNERS.register("astar", plan_route)
DEFAULT_PLANNER = "astar"
