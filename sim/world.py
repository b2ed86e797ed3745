"""Collision checks against the obstacle map, with the simulator's own geometry.

A body of radius r at p collides with an infinite cylinder (point c, unit axis a, radius R) when
the distance from p to the axis is < R + r, and with a sphere (centre c, radius R) when |p - c| < R + r.
"""
from __future__ import annotations

import math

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
        if _clearance_nb is not None:       # compiled loop, same expression and tie-breaking
            c, k, sph = _clearance_nb(np.asarray(p_ned, float), self.cyl_p, self.cyl_a, self.cyl_r,
                                      self.sph_c, self.sph_r, self.radius)
            if k < 0:
                return np.inf, -1, ""
            return (c, int(self.sph_i[k]), "sphere") if sph else (c, int(self.cyl_i[k]), "cylinder")
        return self.clearance_numpy(p_ned)

    def clearance_numpy(self, p_ned: np.ndarray) -> tuple[float, int, str]:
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


try:
    from numba import njit as _njit
except ImportError:
    _njit = None

if _njit is not None:
    @_njit(cache=True, fastmath=False, nogil=True)
    def _clearance_nb(p, cyl_p, cyl_a, cyl_r, sph_c, sph_r, radius):
        """Brute force over the map (tens of thousands of obstacles in ~0.1 ms), first minimum
        of each kind, a sphere only if strictly nearer. -> (clearance, row, is_sphere)."""
        best, k_best, sph = np.inf, -1, False
        for k in range(cyl_r.shape[0]):
            d0, d1, d2 = p[0] - cyl_p[k, 0], p[1] - cyl_p[k, 1], p[2] - cyl_p[k, 2]
            al = d0 * cyl_a[k, 0] + d1 * cyl_a[k, 1] + d2 * cyl_a[k, 2]
            e0, e1, e2 = d0 - al * cyl_a[k, 0], d1 - al * cyl_a[k, 1], d2 - al * cyl_a[k, 2]
            c = math.sqrt(e0 * e0 + e1 * e1 + e2 * e2) - cyl_r[k] - radius
            if c < best or k_best < 0:
                best, k_best = c, k
        kc = -1
        bs = np.inf
        for k in range(sph_r.shape[0]):
            d0, d1, d2 = p[0] - sph_c[k, 0], p[1] - sph_c[k, 1], p[2] - sph_c[k, 2]
            c = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2) - sph_r[k] - radius
            if c < bs or kc < 0:
                bs, kc = c, k
        if kc >= 0 and (k_best < 0 or bs < best):
            best, k_best, sph = bs, kc, True
        return best, k_best, sph
else:
    _clearance_nb = None
