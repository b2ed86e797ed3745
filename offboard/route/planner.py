"""The global route: a collision-free way from the start to the goal over the map's exact
geometry grown by the safety margin, or the reason none exists (docs/ROUTE.md).

Method: A* on a voxel grid of the grown free space (`grid.py`, `search.py`: compiled), a
clearance preference (voxels within `comfort_m` of a grown surface cost `near_cost` more per
metre), then string pulling: each waypoint is joined to the farthest later one in line of sight,
and every final segment is checked on the law's own surfaces (`ObstacleSet`, sampled every 5 cm)
to keep `min_clear_m` from them. Pure computation: no I/O, no clock (the caller times it).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..control import clearance
from .grid import BLOCKED, NEAR, VoxelGrid, build_grid, grid_extent, mark_ball
from .search import TIE, astar, segment_clear


class NoRouteError(ValueError):
    """No collision-free route at the margin; `narrowest` describes the bottleneck when known."""

    def __init__(self, message: str, narrowest: dict | None = None):
        super().__init__(message)
        self.narrowest = narrowest


@dataclass(frozen=True)
class RouteParams:
    resolution_m: float = 0.25     # voxel edge; coarsened (and said) when the grid would pass max_voxels
    max_voxels: int = 24_000_000
    comfort_m: float = 0.5         # extra clearance the route prefers beyond the margin
    near_cost: float = 0.25        # extra cost per metre inside that band: a route is at most 1.25x the shortest
    floor_m: float = 0.5           # the route stays this high above the ground
    pad_m: float = 3.0             # the planning region around the start, goal and nearby obstacles
    check_step_m: float = 0.05     # exact segment check: sample spacing
    min_clear_m: float = 0.05      # ... clearance kept from the law's grown surfaces
    max_expansions: int = 60_000_000
    # above this many voxels (a city, not a scene) A*'s heuristic is weighted: the path then costs
    # at most large_grid_weight x the cheapest on the grid, and the search expands far fewer voxels
    # (the 200 m city: 277 k instead of 1.37 M; its route 1.125x the straight line, a lower bound)
    large_grid_voxels: int = 8_000_000
    large_grid_weight: float = 1.25


@dataclass
class Route:
    waypoints_ned: np.ndarray          # (n, 3): start ... goal
    length_m: float
    min_clear_m: float                 # smallest clearance of the segments to the grown surfaces (law's)
    resolution_m: float
    grid_shape: tuple
    grid_bytes: int
    expanded: int
    grid: VoxelGrid = field(repr=False, default=None)

    def as_dict(self, to_map=None) -> dict:
        conv = (lambda p: p) if to_map is None else to_map
        return {"waypoints": [[round(float(x), 3) for x in conv(p)] for p in self.waypoints_ned],
                "length_m": round(self.length_m, 3), "min_clear_m": round(self.min_clear_m, 3),
                "resolution_m": self.resolution_m, "grid_shape": list(self.grid_shape),
                "grid_mb": round(self.grid_bytes / 1e6, 2), "expanded": int(self.expanded)}


def law_clearance(obs, p_ned, reach: float) -> float:
    """The law's surface distance from p to the nearest grown surface (the ground included),
    inf beyond `reach` (compiled: control/clearance.py)."""
    return clearance.at(obs, p_ned, reach)


def segment_law_clearance(obs, a, b, step: float, reach: float = 2.0) -> float:
    """Smallest law surface distance along a -> b, as sampling every `step` finds it (exact
    below reach / 2). From a sample with clearance c the next is (c - best) / 2 further on when
    that is more than `step` (best: the smallest so far; a distance changes by at most its length
    along the segment, the half is a factor 2 of room for the law's smoothed surfaces): nothing
    skipped can be below best. Far fewer samples along an open segment."""
    return clearance.segment_clearance(obs, a, b, step, reach)


def segment_law_clear(obs, a, b, step: float, need: float, reach: float = 2.0) -> bool:
    """segment_law_clearance(a, b) >= need, by sphere tracing: from a sample with clearance c the
    next is max(step, (c - need) / 2) further on (a distance changes by at most its length along
    the segment; the half is a factor 2 of room for the law's smoothed surfaces). The same answer
    as sampling every `step`, with far fewer samples along a long open segment."""
    return clearance.segment_clear(obs, a, b, step, need, reach)


def _free_voxel_near(grid: VoxelGrid, p, max_r: int = 3):
    """The voxel of p, or the nearest non-blocked voxel within max_r voxels (start and goal may
    sit in a voxel whose centre is blocked when they are close to a surface)."""
    i, j, k = grid.index(p)
    best, best_d = None, math.inf
    for di in range(-max_r, max_r + 1):
        for dj in range(-max_r, max_r + 1):
            for dk in range(-max_r, max_r + 1):
                q = (i + di, j + dj, k + dk)
                if grid.inside(q) and grid.occ[q] != BLOCKED:
                    d = float(np.linalg.norm(grid.center(q) - p))
                    if d < best_d:
                        best, best_d = q, d
    return best


def _shortcut(grid: VoxelGrid, obs, pts: np.ndarray, P: RouteParams) -> np.ndarray:
    """String pulling: from each kept point, the farthest later point in line of sight (the grid,
    no NEAR voxels crossed unless an end is in one; then the law's exact surfaces), never closer to
    a grown surface than the grid path it replaces came, up to comfort_m: the clearance the
    search preferred is kept."""
    reach = P.comfort_m + 1.0
    c_pts = clearance.at_points(obs, pts, reach)
    idx = np.clip(np.rint((pts - grid.origin_ned) / grid.h).astype(np.int64), 0, np.array(grid.shape) - 1)
    near = grid.occ[idx[:, 0], idx[:, 1], idx[:, 2]] == NEAR
    out = [pts[0]]
    i, n = 0, len(pts)
    while i < n - 1:
        j_best = i + 1
        # farthest visible: scan down from the end (cheap grid test first)
        for j in range(n - 1, i + 1, -1):
            allow_near = bool(near[j] or near[i])
            if not segment_clear(grid.occ, grid.origin_ned, grid.h, pts[i], pts[j], allow_near):
                continue
            need = max(P.min_clear_m, 0.8 * min(P.comfort_m, float(c_pts[i:j + 1].min())))
            if segment_law_clear(obs, pts[i], pts[j], P.check_step_m, need, reach):
                j_best = j
                break
        out.append(pts[j_best])
        i = j_best
    return np.array(out)


def plan_route(obstacle_map, obs, growth, start_ned, goal_ned, params: RouteParams = RouteParams(),
               extra_points=(), avoid=()) -> Route:
    """Route from start to goal (NED). `obs`: the law's grown ObstacleSet (for the exact checks);
    `growth`: each obstacle's margin (clearances_ned order); `avoid`: (centre NED, radius m) regions
    the route may not enter (where a flight stalled). Raises NoRouteError."""
    P = params
    start, goal = np.asarray(start_ned, float), np.asarray(goal_ned, float)
    lo, hi = grid_extent(obstacle_map, [start, goal, *extra_points], P.pad_m, max(2.0, P.pad_m / 1.5))
    h = P.resolution_m
    while np.prod(np.floor((hi - lo) / h) + 1) > P.max_voxels:
        h *= 1.25
    h = round(h, 4)
    # a voxel centre must clear a grown surface by min_clear_m (the law's boxes are up to 0.05 m larger)
    grid = build_grid(obstacle_map, np.asarray(growth, float) + P.min_clear_m, lo, hi, h, P.comfort_m, P.floor_m)
    for c, r in avoid:
        mark_ball(grid, c, r)
    vs, vg = _free_voxel_near(grid, start), _free_voxel_near(grid, goal)
    if vs is None or vg is None:
        which = "start" if vs is None else "goal"
        raise NoRouteError(f"the {which} is inside the grown obstacles or the route's floor "
                           f"({P.floor_m:g} m above the ground) on the {h:g} m grid")
    weight = P.large_grid_weight if grid.occ.size > P.large_grid_voxels else TIE
    path, expanded = astar(grid.occ, np.array(vs, np.int64), np.array(vg, np.int64), P.near_cost,
                           P.max_expansions, weight)
    if len(path) == 0:
        raise NoRouteError(f"no collision-free route on the {h:g} m grid ({expanded} voxels searched)")
    pts = np.vstack([start, grid.origin_ned + h * path.astype(float), goal])
    wps = _shortcut(grid, obs, pts, P)
    clear = min(segment_law_clearance(obs, a, b, P.check_step_m) for a, b in zip(wps[:-1], wps[1:]))
    if not clear > 0.0:
        raise NoRouteError(f"the grid's route touches the law's grown surfaces (clearance {clear:.3f} m) on the "
                           f"{h:g} m grid: no route with room to fly")
    length = float(np.sum(np.linalg.norm(np.diff(wps, axis=0), axis=1)))
    return Route(wps, length, clear, h, grid.shape, grid.nbytes, int(expanded), grid)
