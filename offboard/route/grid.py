"""The voxel grid the route is planned on: the map's exact obstacles grown by the safety margin.

A voxel is *blocked* when its centre is inside some grown obstacle (exact distance from the
centre to the true surface below that obstacle's growth, `offboard.geometry`), below the route's
floor height above the ground, or outside the map's bounds less the margin; *near* when it is
free but within `comfort_m` more of a grown surface (the search pays extra there, so a route
keeps its distance where the map leaves room). Frames: NED throughout, metres.

Every voxel centre is tested against every obstacle whose grown bounding box reaches it
(infinite cylinders and planes are clipped to the grid), compiled: the cost grows with the
voxels the obstacles cover, not with voxels x obstacles.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from .. import geometry as geo

_OPT = dict(cache=True, fastmath=False, nogil=True)

FREE, NEAR, BLOCKED = np.uint8(0), np.uint8(1), np.uint8(2)


@dataclass(frozen=True)
class VoxelGrid:
    origin_ned: np.ndarray   # (3,) centre of voxel (0, 0, 0)
    h: float                 # voxel edge, m
    occ: np.ndarray          # (nx, ny, nz) uint8: FREE, NEAR or BLOCKED

    @property
    def shape(self) -> tuple:
        return self.occ.shape

    @property
    def nbytes(self) -> int:
        return int(self.occ.nbytes)

    def index(self, p_ned) -> tuple:
        """Voxel index (rounded) of a point; may lie outside the grid."""
        q = np.rint((np.asarray(p_ned, float) - self.origin_ned) / self.h).astype(np.int64)
        return int(q[0]), int(q[1]), int(q[2])

    def center(self, ijk) -> np.ndarray:
        return self.origin_ned + self.h * np.asarray(ijk, float)

    def inside(self, ijk) -> bool:
        return all(0 <= int(ijk[k]) < self.occ.shape[k] for k in range(3))


def grid_extent(obstacle_map, points_ned, pad_m: float, z_pad_m: float) -> tuple[np.ndarray, np.ndarray]:
    """(lo, hi) NED of the region to plan in: the map's bounds when it has them, else the box of
    the points (start, goal, take-off) and of the bounded obstacles near them, padded; vertically
    from the ground (or the lowest point less the pad) to the highest point or obstacle top plus
    `z_pad_m`."""
    pts = np.array([p for p in points_ned if p is not None], float).reshape(-1, 3)
    lo, hi = pts.min(axis=0) - pad_m, pts.max(axis=0) + pad_m
    m = obstacle_map
    boxes = []
    pr = m.prims
    rb = geo.prim_bounding_radius(pr.kind, pr.half, pr.radius)
    finite = np.isfinite(rb)                 # the bounded primitives (not the planes)
    if finite.any():
        r = rb[finite]
        boxes.append(np.stack([pr.center[finite] - r[:, None], pr.center[finite] + r[:, None]], axis=1))
    if len(m.sph_radius):
        boxes.append(np.stack([m.sph_center_ned - m.sph_radius[:, None], m.sph_center_ned + m.sph_radius[:, None]],
                              axis=1))
    if boxes:
        b = np.concatenate(boxes)
        # obstacles that overlap the points' horizontal box widen it (a building the way goes round)
        near = np.all((b[:, 0, :2] <= hi[:2]) & (b[:, 1, :2] >= lo[:2]), axis=1)
        if near.any():
            lo[:2] = np.minimum(lo[:2], b[near, 0, :2].min(axis=0) - pad_m)
            hi[:2] = np.maximum(hi[:2], b[near, 1, :2].max(axis=0) + pad_m)
            lo[2] = min(lo[2], float(b[near, 0, 2].min()) - z_pad_m)    # NED: up is -z
    lo[2] = min(lo[2], float(pts[:, 2].min()) - z_pad_m)
    if m.ground_z_ned is not None:
        hi[2] = float(m.ground_z_ned)
    if m.bounds_ned is not None:
        lo, hi = np.maximum(lo, m.bounds_ned[0]), np.minimum(hi, m.bounds_ned[1])
        if m.ground_z_ned is not None:
            hi[2] = min(hi[2], float(m.ground_z_ned))
    return lo, hi


def build_grid(obstacle_map, growth: np.ndarray, lo_ned, hi_ned, h: float, comfort_m: float,
               floor_m: float) -> VoxelGrid:
    """Occupancy of the region [lo, hi] at voxel edge h. `growth`: each obstacle's margin in
    `ObstacleMap.clearances_ned`'s order (the law's fitted margins); `floor_m`: the height above
    the ground below which the route may not go."""
    lo, hi = np.asarray(lo_ned, float), np.asarray(hi_ned, float)
    n = np.maximum(1, np.floor((hi - lo) / h).astype(np.int64) + 1)
    occ = np.zeros((int(n[0]), int(n[1]), int(n[2])), np.uint8)
    m = obstacle_map
    ncyl, nsph = len(m.cyl_radius), len(m.sph_radius)
    g = np.asarray(growth, float)
    pr = m.prims
    _mark_cylinders(occ, lo, h, m.cyl_point_ned, m.cyl_axis_ned, m.cyl_radius, g[:ncyl], comfort_m)
    _mark_spheres(occ, lo, h, m.sph_center_ned, m.sph_radius, g[ncyl:ncyl + nsph], comfort_m)
    if len(pr):
        rb = geo.prim_bounding_radius(pr.kind, pr.half, pr.radius)
        _mark_prims(occ, lo, h, pr.kind, pr.center, pr.axes, pr.half, pr.radius, rb, g[ncyl + nsph:], comfort_m)
    if m.ground_z_ned is not None:
        _mark_below(occ, lo, h, float(m.ground_z_ned) - floor_m, float(m.ground_z_ned) - floor_m - comfort_m)
    return VoxelGrid(lo.copy(), float(h), occ)


@njit(**_OPT)
def _set(occ, i, j, k, c, margin, comfort):
    if c < margin:
        occ[i, j, k] = 2
    elif c < margin + comfort and occ[i, j, k] == 0:
        occ[i, j, k] = 1


@njit(**_OPT)
def _range(lo_item, hi_item, lo, h, n):
    """Index range of the voxel centres in [lo_item, hi_item] along one axis (clamped to the grid
    in floating point first: an unbounded item must not overflow the integer conversion)."""
    a = min(max((lo_item - lo) / h, -1.0), float(n))      # numba's math.ceil/floor return int64
    b = min(max((hi_item - lo) / h, -1.0), float(n))
    return max(int(math.ceil(a)), 0), min(int(math.floor(b)), n - 1)


@njit(**_OPT)
def _mark_box_region(occ, lo, h, blo, bhi):
    """Index ranges of the voxel centres inside [blo, bhi]."""
    i0, i1 = _range(blo[0], bhi[0], lo[0], h, occ.shape[0])
    j0, j1 = _range(blo[1], bhi[1], lo[1], h, occ.shape[1])
    k0, k1 = _range(blo[2], bhi[2], lo[2], h, occ.shape[2])
    return i0, i1, j0, j1, k0, k1


@njit(**_OPT)
def _mark_cylinders(occ, lo, h, point, axis, radius, growth, comfort):
    hi = lo + h * np.array([occ.shape[0] - 1.0, occ.shape[1] - 1.0, occ.shape[2] - 1.0])
    for n in range(radius.shape[0]):
        reach = radius[n] + growth[n] + comfort + h
        # the axis's segment inside the grid box (slab clipping), widened by the reach
        t0, t1 = -1e30, 1e30
        for k in range(3):
            a = axis[n, k]
            if abs(a) < 1e-12:
                if point[n, k] < lo[k] - reach or point[n, k] > hi[k] + reach:
                    t0, t1 = 1.0, 0.0
            else:
                ta, tb = (lo[k] - reach - point[n, k]) / a, (hi[k] + reach - point[n, k]) / a
                t0, t1 = max(t0, min(ta, tb)), min(t1, max(ta, tb))
        if t0 > t1:
            continue
        blo = np.empty(3)
        bhi = np.empty(3)
        for k in range(3):
            e0, e1 = point[n, k] + t0 * axis[n, k], point[n, k] + t1 * axis[n, k]
            blo[k], bhi[k] = min(e0, e1) - reach, max(e0, e1) + reach
        i0, i1, j0, j1, k0, k1 = _mark_box_region(occ, lo, h, blo, bhi)
        p = np.empty(3)
        for i in range(i0, i1 + 1):
            for j in range(j0, j1 + 1):
                for k in range(k0, k1 + 1):
                    p[0], p[1], p[2] = lo[0] + h * i, lo[1] + h * j, lo[2] + h * k
                    _set(occ, i, j, k, geo.cylinder_distance(p, point[n], axis[n], radius[n]), growth[n], comfort)


@njit(**_OPT)
def _mark_spheres(occ, lo, h, center, radius, growth, comfort):
    for n in range(radius.shape[0]):
        reach = radius[n] + growth[n] + comfort + h
        i0, i1, j0, j1, k0, k1 = _mark_box_region(occ, lo, h, center[n] - reach, center[n] + reach)
        p = np.empty(3)
        for i in range(i0, i1 + 1):
            for j in range(j0, j1 + 1):
                for k in range(k0, k1 + 1):
                    p[0], p[1], p[2] = lo[0] + h * i, lo[1] + h * j, lo[2] + h * k
                    _set(occ, i, j, k, geo.sphere_distance(p, center[n], radius[n]), growth[n], comfort)


@njit(**_OPT)
def _mark_plane(occ, lo, h, o, nrm, growth, comfort):
    """A half-space (distance (p - o) . n): along each column of voxels the distance is linear
    in k, so only the voxels within growth + comfort of it are visited (the grid is clipped to
    the bounds: that is a few layers per face, not the whole grid)."""
    nx, ny, nz = occ.shape
    thr = growth + comfort
    dk = h * nrm[2]
    p = np.empty(3)
    for i in range(nx):
        for j in range(ny):
            base = ((lo[0] + h * i - o[0]) * nrm[0] + (lo[1] + h * j - o[1]) * nrm[1]
                    + (lo[2] - o[2]) * nrm[2])
            if abs(dk) < 1e-12:
                if base >= thr:
                    continue
                k0, k1 = 0, nz - 1
            elif dk > 0.0:                  # distance grows with k: k < (thr - base) / dk
                k0, k1 = 0, min(nz - 1, int(math.floor(min(max((thr - base) / dk, -1.0), float(nz)))))
            else:                           # distance falls with k: k > (thr - base) / dk
                k0, k1 = max(0, int(math.ceil(min(max((thr - base) / dk, -1.0), float(nz))))), nz - 1
            for k in range(k0, k1 + 1):
                p[0], p[1], p[2] = lo[0] + h * i, lo[1] + h * j, lo[2] + h * k
                _set(occ, i, j, k, geo.plane_distance(p, o, nrm), growth, comfort)


@njit(**_OPT)
def _mark_prims(occ, lo, h, kind, center, axes, half, radius, rbound, growth, comfort):
    for n in range(kind.shape[0]):
        if kind[n] == geo.PLANE:
            _mark_plane(occ, lo, h, center[n], axes[n][:, 2], growth[n], comfort)
            continue
        else:                  # the primitive's axis-aligned box (|A| half + r) widened by the reach
            ext = np.empty(3)
            for r in range(3):
                ext[r] = min(rbound[n], abs(axes[n][r, 0]) * half[n][0] + abs(axes[n][r, 1]) * half[n][1]
                             + abs(axes[n][r, 2]) * half[n][2] + radius[n]) + growth[n] + comfort + h
            i0, i1, j0, j1, k0, k1 = _mark_box_region(occ, lo, h, center[n] - ext, center[n] + ext)
        # an axis-aligned box: its own voxels are blocked whatever the growth (no distance needed
        # there), and the distance elsewhere is the closed form of the box's (same value)
        ci0, ci1, cj0, cj1, ck0, ck1 = 1, 0, 1, 0, 1, 0
        aligned = (kind[n] == geo.BOX and abs(axes[n][0, 0]) == 1.0 and abs(axes[n][1, 1]) == 1.0
                   and abs(axes[n][2, 2]) == 1.0)
        if aligned:
            ci0, ci1, cj0, cj1, ck0, ck1 = _mark_box_region(occ, lo, h, center[n] - half[n], center[n] + half[n])
        c0, c1, c2 = center[n][0], center[n][1], center[n][2]
        h0, h1, h2 = half[n][0], half[n][1], half[n][2]
        p = np.empty(3)
        for i in range(i0, i1 + 1):
            for j in range(j0, j1 + 1):
                core = ci0 <= i <= ci1 and cj0 <= j <= cj1
                k = k0
                while k <= k1:
                    if core and ck0 <= k <= ck1:
                        for kk in range(k, ck1 + 1):
                            occ[i, j, kk] = 2
                        k = ck1 + 1
                        continue
                    p[0], p[1], p[2] = lo[0] + h * i, lo[1] + h * j, lo[2] + h * k
                    if aligned:                  # geometry.box_distance with A = diag(+-1)
                        q0, q1, q2 = abs(p[0] - c0) - h0, abs(p[1] - c1) - h1, abs(p[2] - c2) - h2
                        m0, m1, m2 = max(q0, 0.0), max(q1, 0.0), max(q2, 0.0)
                        d = (math.sqrt(m0 * m0 + m1 * m1 + m2 * m2) + min(max(q0, max(q1, q2)), 0.0)
                             - radius[n])
                    else:
                        d = geo.prim_distance(p, kind[n], center[n], axes[n], half[n], radius[n])
                    _set(occ, i, j, k, d, growth[n], comfort)
                    k += 1


@njit(**_OPT)
def _mark_below(occ, lo, h, z_floor, z_comfort):
    """NED: blocked where z > z_floor (too low), near where z > z_comfort."""
    for k in range(occ.shape[2]):
        z = lo[2] + h * k
        if z > z_floor:
            v = 2
        elif z > z_comfort:
            v = 1
        else:
            continue
        for i in range(occ.shape[0]):
            for j in range(occ.shape[1]):
                if occ[i, j, k] < v:
                    occ[i, j, k] = v


def mark_ball(grid: VoxelGrid, center_ned, radius_m: float) -> None:
    """Block every voxel whose centre is within radius_m of a point (a region to stay out of)."""
    c = np.asarray(center_ned, float)
    lo = np.maximum(0, np.floor((c - radius_m - grid.origin_ned) / grid.h).astype(int))
    hi = np.minimum(np.array(grid.occ.shape) - 1, np.ceil((c + radius_m - grid.origin_ned) / grid.h).astype(int))
    if np.any(hi < lo):
        return
    ii, jj, kk = np.meshgrid(*(np.arange(lo[k], hi[k] + 1) for k in range(3)), indexing="ij")
    q = grid.origin_ned + grid.h * np.stack([ii, jj, kk], axis=-1)
    inside = np.linalg.norm(q - c, axis=-1) <= radius_m
    grid.occ[ii[inside], jj[inside], kk[inside]] = BLOCKED
