"""Spatial index of the obstacle primitives: which surfaces are within a range of a point.

Used by `ObstacleSet.nearby` so that a control step costs in proportion to the obstacles near the
vehicle, not to the size of the map. The answer is the brute-force one exactly: the grid only
proposes candidates (conservatively), and every candidate is then tested with the same
surface distance as the brute force (`brute_force_nearby`; both are offboard.geometry's), so the
in-range sets and the surface distances are bit-for-bit those of the brute force, in the same
(ascending) order.

Layout (uniform grids, compressed-sparse-row cells):
  spheres    one 3-D grid; each sphere is entered in every cell its bounding box (centre +- r)
             overlaps.
  cylinders  infinite, so they have no 3-D bounding box. Cylinders are grouped by axis (exactly
             equal unit axes, sign ignored: a forest's trees share one axis). A group of at least
             MIN_GROUP cylinders gets a 2-D grid in the plane perpendicular to its axis, where
             each cylinder is a disc (its projected point +- r) and the query is the projected
             point +- range. Cylinders with arbitrary, unshared axes (and groups beyond
             MAX_GROUPS) fall back to a compiled brute force over those cylinders only.
  outsized   an item whose box would cover more than MAX_CELLS_PER_ITEM cells (a huge sphere or
             cylinder next to small ones) is also kept in the brute-force list.
Small maps (fewer than GRID_MIN items of a kind) use the compiled brute force only.
The index is built from the arrays once (`build`); an `ObstacleSet` is immutable in use and is
rebuilt, with its index, whenever the map changes (`ObstacleSet.from_map` on reload).

Cell size: about one item per cell (map area or volume / item count), enlarged until the grid
has at most ~2 cells per item, so memory is O(N) whatever the map's extent.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .. import geometry as geo

_OPT = dict(cache=True, fastmath=False, nogil=True)

GRID_MIN = 48            # below this many items of a kind, brute force (compiled) is as fast
MIN_GROUP = 8            # cylinders sharing an axis: fewer than this go to the brute-force list
MAX_GROUPS = 8           # at most this many 2-D cylinder grids
MAX_CELLS_PER_ITEM = 64
_PAD_REL = 1e-9          # candidate boxes are widened by this (relative) + _PAD_ABS: conservative
_PAD_ABS = 1e-9


# --- grid build -----------------------------------------------------------------------------
@njit(**_OPT)
def _cell_range(lo_item, hi_item, lo, inv_h, n):
    i0 = int(math.floor((lo_item - lo) * inv_h))
    i1 = int(math.floor((hi_item - lo) * inv_h))
    if i0 < 0:
        i0 = 0
    if i1 > n - 1:
        i1 = n - 1
    if i1 < i0:
        i1 = i0
    return i0, i1


@njit(**_OPT)
def _item_cells(box_lo, box_hi, it, lo, inv_h, n, lo_i, hi_i):
    k = box_lo.shape[1]
    for j in range(3):
        lo_i[j] = 0
        hi_i[j] = 0
    for j in range(k):
        lo_i[j], hi_i[j] = _cell_range(box_lo[it, j], box_hi[it, j], lo[j], inv_h, n[j])


@njit(**_OPT)
def _cell_id(a, b, c3, n, k):
    return (a * n[1] + b) * n[2] + c3 if k == 3 else a * n[1] + b


@njit(**_OPT)
def _build_csr(box_lo, box_hi, items, lo, inv_h, n):
    """CSR cells of a k-D grid (k = 2 or 3) holding each item in every cell its box overlaps.
    `items`: which rows of box_lo/box_hi to enter (their original indices are stored)."""
    k = box_lo.shape[1]
    n_cells = 1
    for j in range(k):
        n_cells *= n[j]
    starts = np.zeros(n_cells + 1, np.int64)
    lo_i = np.zeros(3, np.int64)
    hi_i = np.zeros(3, np.int64)
    for t in range(items.shape[0]):
        _item_cells(box_lo, box_hi, items[t], lo, inv_h, n, lo_i, hi_i)
        for a in range(lo_i[0], hi_i[0] + 1):
            for b in range(lo_i[1], hi_i[1] + 1):
                for c3 in range(lo_i[2], hi_i[2] + 1):
                    starts[_cell_id(a, b, c3, n, k) + 1] += 1
    for c in range(n_cells):
        starts[c + 1] += starts[c]
    fill = starts[:-1].copy()
    out = np.empty(starts[n_cells], np.int64)
    for t in range(items.shape[0]):
        it = items[t]
        _item_cells(box_lo, box_hi, it, lo, inv_h, n, lo_i, hi_i)
        for a in range(lo_i[0], hi_i[0] + 1):
            for b in range(lo_i[1], hi_i[1] + 1):
                for c3 in range(lo_i[2], hi_i[2] + 1):
                    cell = _cell_id(a, b, c3, n, k)
                    out[fill[cell]] = it
                    fill[cell] += 1
    return starts, out


# --- grid query -----------------------------------------------------------------------------
@njit(**_OPT)
def _grid_candidates(q, rng, lo, inv_h, n, starts, items, buf, m):
    """Append to buf[m:] the items of every cell overlapping the box q +- rng (k = len(q));
    returns the new count (buf grows by doubling)."""
    k = q.shape[0]
    lo_i = np.zeros(3, np.int64)
    hi_i = np.zeros(3, np.int64)
    for j in range(k):
        a = q[j] - rng
        b = q[j] + rng
        if b < lo[j] or a > lo[j] + n[j] / inv_h:
            return m, buf
        lo_i[j], hi_i[j] = _cell_range(a, b, lo[j], inv_h, n[j])
    for a in range(lo_i[0], hi_i[0] + 1):
        for b in range(lo_i[1], hi_i[1] + 1):
            for c3 in range(lo_i[2], hi_i[2] + 1):
                cell = _cell_id(a, b, c3, n, k)
                s0, s1 = starts[cell], starts[cell + 1]
                if m + (s1 - s0) > buf.shape[0]:
                    nb = np.empty(2 * (m + (s1 - s0)) + 16, np.int64)
                    nb[:m] = buf[:m]
                    buf = nb
                for s in range(s0, s1):
                    buf[m] = items[s]
                    m += 1
    return m, buf


@njit(**_OPT)
def _finish(cand, m, rest, is_cyl, P3, A3, r, p, surface_range):
    """Exact test of the candidates (deduplicated) and of the brute-force list; sorted output."""
    both = np.empty(m + rest.shape[0], np.int64)
    both[:m] = cand[:m]
    both[m:] = rest
    both.sort()
    idx = np.empty(both.shape[0], np.int64)
    dist = np.empty(both.shape[0])
    n_out = 0
    prev = -1
    for t in range(both.shape[0]):
        i = both[t]
        if i == prev:
            continue
        prev = i
        c = geo.cylinder_distance(p, P3[i], A3[i], r[i]) if is_cyl else geo.sphere_distance(p, P3[i], r[i])
        if c <= surface_range:
            idx[n_out] = i
            dist[n_out] = c
            n_out += 1
    return idx[:n_out], dist[:n_out]


@njit(**_OPT)
def query_index(p, surface_range,
                cyl_point, cyl_axis, cyl_radius, g_u, g_lo, g_inv_h, g_n, g_pad, g_cell_off,
                g_item_off, g_starts, g_items, cyl_rest,
                sph_center, sph_radius, s_lo, s_inv_h, s_n, s_pad, s_starts, s_items, sph_rest):
    """(ic, isp, c_cyl, c_sph) exactly as the brute force, from the grids + brute-force lists."""
    buf = np.empty(64, np.int64)
    m = 0
    q = np.empty(2)
    for g in range(g_u.shape[0]):
        q[0] = g_u[g, 0, 0] * p[0] + g_u[g, 0, 1] * p[1] + g_u[g, 0, 2] * p[2]
        q[1] = g_u[g, 1, 0] * p[0] + g_u[g, 1, 1] * p[1] + g_u[g, 1, 2] * p[2]
        c0, c1 = g_cell_off[g], g_cell_off[g + 1]
        i0, i1 = g_item_off[g], g_item_off[g + 1]
        rng = surface_range + g_pad[g] * (1.0 + abs(surface_range))
        m, buf = _grid_candidates(q, rng, g_lo[g], g_inv_h[g], g_n[g], g_starts[c0:c1],
                                  g_items[i0:i1], buf, m)
    ic, c_cyl = _finish(buf, m, cyl_rest, True, cyl_point, cyl_axis, cyl_radius, p, surface_range)
    m = 0
    if s_starts.shape[0] > 1:
        rng = surface_range + s_pad * (1.0 + abs(surface_range))
        m, buf = _grid_candidates(p, rng, s_lo, s_inv_h, s_n, s_starts, s_items, buf, m)
    isp, c_sph = _finish(buf, m, sph_rest, False, sph_center, cyl_axis, sph_radius, p,
                         surface_range)
    return ic, isp, c_cyl, c_sph


# --- Python side ----------------------------------------------------------------------------
def _cell_size(box_lo: np.ndarray, box_hi: np.ndarray) -> tuple[np.ndarray, float, np.ndarray]:
    """Grid origin, cell size and cell counts: ~1 item per cell, at most ~2 cells per item."""
    lo, hi = box_lo.min(axis=0), box_hi.max(axis=0)
    k, n_items = box_lo.shape[1], box_lo.shape[0]
    ext = np.maximum(hi - lo, 1e-9)
    h = max(float(np.prod(ext) / n_items) ** (1.0 / k), float(np.median(box_hi - box_lo)), 1e-6)
    while True:
        n = np.maximum(1, np.ceil(ext / h)).astype(np.int64)
        if int(np.prod(n)) <= 2 * n_items + 8 and int(n.max()) <= 1 << 16:
            break
        h *= 1.25
    return lo, h, n


class _Grid:
    def __init__(self, box_lo, box_hi, items):
        """A grid over the boxes of `items` (rows of box_lo/box_hi); items whose box spans more
        than MAX_CELLS_PER_ITEM cells are returned in `self.outsized` instead."""
        self.lo, h, self.n = _cell_size(box_lo[items], box_hi[items])
        self.inv_h = 1.0 / h
        span = np.floor((box_hi[items] - self.lo) * self.inv_h) - np.floor((box_lo[items] - self.lo) * self.inv_h) + 1
        big = np.prod(np.minimum(span, self.n), axis=1) > MAX_CELLS_PER_ITEM
        self.outsized = items[big]
        self.starts, self.items = _build_csr(box_lo, box_hi, items[~big].astype(np.int64),
                                             self.lo.astype(float), self.inv_h, self.n)
        scale = float(np.max(np.abs(np.concatenate([box_lo[items].ravel(), box_hi[items].ravel()]))))
        self.pad = _PAD_REL * (1.0 + scale) + _PAD_ABS


def _perp_basis(a: np.ndarray) -> np.ndarray:
    """Two unit vectors perpendicular to the unit vector a (rows of a (2, 3) array)."""
    t = np.array([1.0, 0.0, 0.0]) if abs(a[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    u1 = np.cross(a, t)
    u1 /= np.linalg.norm(u1)
    return np.stack([u1, np.cross(a, u1)])


def _axis_key(a: np.ndarray) -> tuple:
    """Axes equal up to sign share a key (exact values)."""
    for x in a:
        if x != 0.0:
            return tuple(float(v) for v in (a if x > 0 else -a))
    return (0.0, 0.0, 0.0)


class SpatialIndex:
    """Index of an obstacle set's arrays (NED). `query(p, range)` == brute force, exactly."""

    def __init__(self, cyl_point, cyl_axis, cyl_radius, sph_center, sph_radius):
        self.cyl_point, self.cyl_axis, self.cyl_radius = cyl_point, cyl_axis, cyl_radius
        self.sph_center, self.sph_radius = sph_center, sph_radius
        self._build_cylinders()
        self._build_spheres()

    def _build_cylinders(self) -> None:
        n = len(self.cyl_radius)
        groups: dict[tuple, list[int]] = {}
        if n >= GRID_MIN:
            for i in range(n):
                groups.setdefault(_axis_key(self.cyl_axis[i]), []).append(i)
        big = sorted((g for g in groups.values() if len(g) >= MIN_GROUP), key=len, reverse=True)
        big = big[:MAX_GROUPS]
        in_grid = np.zeros(n, bool)
        us, los, invs, ns, pads, cell_off, item_off, starts, items = [], [], [], [], [], [0], [0], [], []
        for g in big:
            idx = np.asarray(g, np.int64)
            U = _perp_basis(np.asarray(_axis_key(self.cyl_axis[idx[0]])))
            q = np.zeros((n, 2))
            q[idx] = self.cyl_point[idx] @ U.T
            r = np.zeros((n, 1))
            r[idx, 0] = self.cyl_radius[idx]
            grid = _Grid(q - r, q + r, idx)
            in_grid[idx] = True
            in_grid[grid.outsized] = False
            us.append(U)
            los.append(grid.lo)
            invs.append(grid.inv_h)
            ns.append(grid.n)
            pads.append(grid.pad)
            starts.append(grid.starts)
            items.append(grid.items)
            cell_off.append(cell_off[-1] + len(grid.starts))
            item_off.append(item_off[-1] + len(grid.items))
        G = len(us)
        self.g_u = np.array(us, float).reshape(G, 2, 3)
        self.g_lo = np.array(los, float).reshape(G, 2)
        self.g_inv_h = np.array(invs, float).reshape(G)
        self.g_n = np.array(ns, np.int64).reshape(G, 2)
        self.g_pad = np.array(pads, float).reshape(G)
        # cell_off[g]..cell_off[g+1]-1 are group g's `starts` (n_cells + 1 entries each)
        self.g_cell_off = np.array(cell_off, np.int64)
        self.g_item_off = np.array(item_off, np.int64)
        self.g_starts = np.concatenate(starts) if starts else np.zeros(0, np.int64)
        self.g_items = np.concatenate(items) if items else np.zeros(0, np.int64)
        self.cyl_rest = np.nonzero(~in_grid)[0].astype(np.int64)
        self.n_cyl_groups = G

    def _build_spheres(self) -> None:
        n = len(self.sph_radius)
        if n >= GRID_MIN:
            r = self.sph_radius[:, None]
            grid = _Grid(self.sph_center - r, self.sph_center + r, np.arange(n, dtype=np.int64))
            self.s_lo, self.s_inv_h, self.s_n, self.s_pad = grid.lo.astype(float), grid.inv_h, grid.n, grid.pad
            self.s_starts, self.s_items = grid.starts, grid.items
            self.sph_rest = np.sort(grid.outsized).astype(np.int64)
        else:
            self.s_lo, self.s_inv_h, self.s_n, self.s_pad = np.zeros(3), 1.0, np.ones(3, np.int64), 0.0
            self.s_starts, self.s_items = np.zeros(1, np.int64), np.zeros(0, np.int64)
            self.sph_rest = np.arange(n, dtype=np.int64)

    @property
    def args(self) -> tuple:
        """The arrays `query_index` takes after (p, surface_range)."""
        return (self.cyl_point, self.cyl_axis, self.cyl_radius,
                self.g_u, self.g_lo, self.g_inv_h, self.g_n, self.g_pad, self.g_cell_off,
                self.g_item_off, self.g_starts, self.g_items, self.cyl_rest,
                self.sph_center, self.sph_radius, self.s_lo, self.s_inv_h, self.s_n,
                self.s_pad, self.s_starts, self.s_items, self.sph_rest)

    def query(self, p_ned, surface_range: float):
        p = np.asarray(p_ned, float).reshape(3)
        return query_index(p, float(surface_range), *self.args)

    def stats(self) -> dict:
        return {"cylinder_grids": self.n_cyl_groups, "cylinders_brute_force": int(len(self.cyl_rest)),
                "sphere_grid_cells": int(len(self.s_starts) - 1),
                "spheres_brute_force": int(len(self.sph_rest))}


def brute_force_nearby(cyl_point, cyl_axis, cyl_radius, sph_center, sph_radius, p_ned, surface_range):
    """The reference: every obstacle tested (offboard.geometry's distances)."""
    p = np.ascontiguousarray(p_ned, dtype=float).reshape(3)
    c_cyl = geo.cylinder_distances(p, cyl_point, cyl_axis, cyl_radius)
    c_sph = geo.sphere_distances(p, sph_center, sph_radius)
    ic = np.nonzero(c_cyl <= surface_range)[0]
    isp = np.nonzero(c_sph <= surface_range)[0]
    return ic, isp, c_cyl[ic], c_sph[isp]


# --- format-2 primitives ------------------------------------------------------------------------
# Boxes and capsules go into a 3-D grid by their bounding ball (centre, |h| + r + smoothing
# offset: the law's distance s >= |p - c| - that radius). Planes (few: the ground, bounds faces,
# walls) and ellipsoids (whose law distance is a lower bound that can be well below the true
# distance off their axes) are tested directly. The range test is on the law's own distance s
# (offboard/primitives/dispatch.py prim_law_distance), so a skipped primitive contributes below exp(-20) of kobs.
from ..primitives.dispatch import prim_law_distance  # noqa: E402
from ..primitives.registry import PRIMITIVES  # noqa: E402


@njit(**_OPT)
def _prim_dists(p, idx, kind, center, axes, half, radius, offset, kappa, surface_range):
    idx = np.unique(idx)
    out_i = np.empty(idx.shape[0], np.int64)
    out_c = np.empty(idx.shape[0])
    n = 0
    for t in range(idx.shape[0]):
        i = idx[t]
        c = prim_law_distance(p, kind[i], center[i], axes[i], half[i], radius[i], offset[i], kappa)
        if c <= surface_range:
            out_i[n] = i
            out_c[n] = c
            n += 1
    return out_i[:n], out_c[:n]


@njit(**_OPT)
def query_prims(p, surface_range, kind, center, axes, half, radius, offset, kappa,
                lo, inv_h, n, pad, starts, items, rest):
    buf = np.empty(64, np.int64)
    m = 0
    if starts.shape[0] > 1:
        rng = surface_range + pad * (1.0 + abs(surface_range))
        m, buf = _grid_candidates(p, rng, lo, inv_h, n, starts, items, buf, m)
    both = np.empty(m + rest.shape[0], np.int64)
    both[:m] = buf[:m]
    both[m:] = rest
    return _prim_dists(p, both, kind, center, axes, half, radius, offset, kappa, surface_range)


class PrimIndex:
    """Index of the format-2 primitives of an ObstacleSet. `query(p, range)` -> (ip, s) exactly
    as `brute_force`, ascending."""

    def __init__(self, kind, center, axes, half, radius, offset, kappa):
        self.arrays = (kind, center, axes, half, radius, offset, float(kappa))
        n = len(kind)
        gridded = [p.kind for p in PRIMITIVES.values() if p.grid_indexed]   # boxes and capsules
        boxes = np.nonzero(np.isin(kind, gridded))[0].astype(np.int64)
        if len(boxes) >= GRID_MIN:
            rb = (np.linalg.norm(half, axis=1) + radius + offset)[:, None] * (1.0 + 1e-9) + 1e-9
            grid = _Grid(center - rb, center + rb, boxes)
            self.grid = (grid.lo.astype(float), grid.inv_h, grid.n, grid.pad, grid.starts, grid.items)
            in_grid = np.zeros(n, bool)
            in_grid[boxes] = True
            in_grid[grid.outsized] = False
            self.rest = np.nonzero(~in_grid)[0].astype(np.int64)
        else:
            self.grid = (np.zeros(3), 1.0, np.ones(3, np.int64), 0.0, np.zeros(1, np.int64),
                         np.zeros(0, np.int64))
            self.rest = np.arange(n, dtype=np.int64)

    @property
    def args(self) -> tuple:
        """The arrays `query_prims` takes after (p, surface_range)."""
        return (*self.arrays, *self.grid, self.rest)

    def query(self, p_ned, surface_range: float):
        p = np.asarray(p_ned, float).reshape(3)
        return query_prims(p, float(surface_range), *self.args)

    def brute_force(self, p_ned, surface_range: float):
        p = np.asarray(p_ned, float).reshape(3)
        return _prim_dists(p, np.arange(len(self.arrays[0]), dtype=np.int64), *self.arrays,
                           float(surface_range))

    def stats(self) -> dict:
        return {"box_grid_cells": int(len(self.grid[4]) - 1), "primitives_tested_directly": int(len(self.rest))}
