"""Global routes over the map's exact geometry (docs/ROUTE.md): plan, then fly by subgoals."""
from .follow import RouteFollower
from .grid import VoxelGrid, build_grid, grid_extent
from .planner import NoRouteError, Route, RouteParams, law_clearance, plan_route, segment_law_clearance
from .registry import DEFAULT_PLANNER, PLANNERS

__all__ = ["RouteFollower", "VoxelGrid", "build_grid", "grid_extent", "NoRouteError", "Route", "RouteParams",
           "law_clearance", "plan_route", "segment_law_clearance", "PLANNERS", "DEFAULT_PLANNER"]
