"""Collision checks against the obstacle map, with the shared exact geometry (`offboard.geometry`;
each kinded primitive's `collision`, offboard/primitives, through the compiled dispatch).

A body of radius r at p collides with an obstacle when its centre is closer than r to the
obstacle's surface (or inside it): cylinders, spheres, planes (walls, ceilings, the map's bounds),
boxes, capsules, ellipsoids. The ground is not an obstacle here: it is the vehicle's floor
(sim.vehicle), and touching it faster than a landing is a crash (sim.app, `ground_strike`).
"""
from __future__ import annotations

import numpy as np

from offboard import geometry as geo


class World:
    def __init__(self, obstacle_map, radius_m: float):
        self.radius = float(radius_m)
        self.map = obstacle_map
        z3, z = np.zeros((0, 3)), np.zeros(0)
        if obstacle_map is None:
            self.cyl_p = self.cyl_a = self.sph_c = z3
            self.cyl_r = self.sph_r = z
            self.prims = geo.PrimArrays.empty()
            self.labels = []
        else:
            m = obstacle_map
            self.cyl_p, self.cyl_a, self.cyl_r = m.cyl_point_ned, m.cyl_axis_ned, m.cyl_radius
            self.sph_c, self.sph_r = m.sph_center_ned, m.sph_radius
            self.prims = m.prims
            self.labels = None          # from the map, on demand
        self._labels: dict[int, tuple[int, str]] = {}
        self._args = (np.ascontiguousarray(self.cyl_p, float), np.ascontiguousarray(self.cyl_a, float),
                      np.ascontiguousarray(self.cyl_r, float), np.ascontiguousarray(self.sph_c, float),
                      np.ascontiguousarray(self.sph_r, float),
                      np.ascontiguousarray(self.prims.kind, np.int64), np.ascontiguousarray(self.prims.center, float),
                      np.ascontiguousarray(self.prims.axes, float), np.ascontiguousarray(self.prims.half, float),
                      np.ascontiguousarray(self.prims.radius, float))

    def clearance(self, p_ned: np.ndarray) -> tuple[float, int, str]:
        """(surface-to-body clearance m, obstacle index in the file (-1 for bounds faces), what
        it is, e.g. 'box obstacles[3]'); inf, -1, '' if there is nothing."""
        c, k = _nearest(np.asarray(p_ned, float), *self._args)
        if k < 0:
            return np.inf, -1, ""
        hit = self._labels.get(k)
        if hit is None:                 # the label of a row never changes: built once per row
            label = self.map.label(k)
            hit = self._labels[k] = (int(label.split("[")[1].rstrip("]")) if "obstacles[" in label else -1, label)
        return c - self.radius, hit[0], hit[1]


from numba import njit  # noqa: E402


@njit(cache=True, fastmath=False, nogil=True)
def _nearest(p, cyl_p, cyl_a, cyl_r, sph_c, sph_r, kind, center, axes, half, radius):
    """Brute force over the map (tens of thousands of obstacles in ~0.1 ms): (distance, row in
    ObstacleMap.clearances_ned order), first minimum."""
    best, k_best = np.inf, -1
    n0 = cyl_r.shape[0]
    for k in range(n0):
        c = geo.cylinder_distance(p, cyl_p[k], cyl_a[k], cyl_r[k])
        if c < best or k_best < 0:
            best, k_best = c, k
    n1 = sph_r.shape[0]
    for k in range(n1):
        c = geo.sphere_distance(p, sph_c[k], sph_r[k])
        if c < best or k_best < 0:
            best, k_best = c, n0 + k
    for k in range(kind.shape[0]):
        c = geo.prim_collision_distance(p, kind[k], center[k], axes[k], half[k], radius[k])
        if c < best or k_best < 0:
            best, k_best = c, n0 + n1 + k
    return best, k_best
