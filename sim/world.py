"""Collision checks against the obstacle map, with the simulator's own geometry.

A body of radius r at p collides with an infinite cylinder (point c, unit axis a, radius R) when
the distance from p to the axis is < R + r, and with a sphere (centre c, radius R) when |p - c| < R + r.
"""
from __future__ import annotations

import numpy as np


class World:
    def __init__(self, obstacle_map, radius_m: float):
        self.radius = float(radius_m)
        self.map = obstacle_map
        if obstacle_map is None:
            self.cyl_p = self.cyl_a = self.sph_c = np.zeros((0, 3))
            self.cyl_r = self.sph_r = np.zeros(0)
            self.cyl_i = self.sph_i = np.zeros(0, int)
        else:
            self.cyl_p, self.cyl_a = obstacle_map.cyl_point_ned, obstacle_map.cyl_axis_ned
            self.cyl_r, self.sph_c = obstacle_map.cyl_radius, obstacle_map.sph_center_ned
            self.sph_r = obstacle_map.sph_radius
            self.cyl_i = np.asarray(obstacle_map.cyl_index if obstacle_map.cyl_index is not None
                                    else np.arange(len(self.cyl_r)), int)
            self.sph_i = np.asarray(obstacle_map.sph_index if obstacle_map.sph_index is not None
                                    else np.arange(len(self.sph_r)), int)

    def clearance(self, p_ned: np.ndarray) -> tuple[float, int, str]:
        """(surface-to-body clearance m, obstacle index in the file, kind); inf, -1 if none."""
        best, idx, kind = np.inf, -1, ""
        if len(self.cyl_r):
            d = p_ned - self.cyl_p
            along = np.einsum("ij,ij->i", d, self.cyl_a)
            perp = np.linalg.norm(d - along[:, None] * self.cyl_a, axis=1)
            c = perp - self.cyl_r - self.radius
            k = int(np.argmin(c))
            best, idx, kind = float(c[k]), int(self.cyl_i[k]), "cylinder"
        if len(self.sph_r):
            c = np.linalg.norm(p_ned - self.sph_c, axis=1) - self.sph_r - self.radius
            k = int(np.argmin(c))
            if c[k] < best:
                best, idx, kind = float(c[k]), int(self.sph_i[k]), "sphere"
        return best, idx, kind
