"""The on-board map's occupied voxels as a few obstacles the law can fly round (docs/SENSING.md).

One obstacle per object, not one per voxel or column: the law sums a steering term per obstacle,
so a trunk seen as twelve voxels must be one box, or it would steer twelve times as hard (the
first versions flew one box per column: 146-288 rate-saturated ticks in the Quickstart forest).

    occupied voxels near the vehicle
      -> horizontal slabs SLAB_VOX voxels thick (vertical band about the vehicle)
      -> 8-connected components of each slab's (north, east) cells
      -> one oriented rectangle per component (principal axes of its cells; split in two along
         its long axis while it fills less than MIN_FILL of its rectangle: an L-shaped wall
         becomes two boxes, not one that fills the corner)
      -> stacked: a rectangle is merged with the one in the slab above when their footprints
         agree within a voxel (a trunk is one tall box; the canopy on it is its own)
      -> a box (PrimArrays BOX, NED, axes: the rectangle's two and down) through its outer voxels'
         centres horizontally and covering them vertically, taken down to the ground when its
         lowest voxel is within GROUND_JOIN_M of it.
A planar sensor sees one height: `extrude=True` makes every component a column from the ground
to the band's top (the usual 2.5-D reading of a horizontal scan). numpy; the slabs'
components, the rectangles' principal axes and splits and the outlines' circles are compiled
(fitkern.py).
"""
from __future__ import annotations

import math

import numpy as np

from .. import geometry as geo
from . import fitkern

SLAB_VOX = 3            # voxels per slab (0.6 m at 0.2 m)
MIN_FILL = 0.45         # a component filling less of its rectangle is split along its long axis
MAX_SPLIT_DEPTH = 3
GROUND_JOIN_M = 1.0     # a box whose lowest voxel is this close to the ground reaches it
ROUND_MIN_CELLS = 5     # a footprint of fewer cells stays a box (too few to tell a circle)
ROUND_R_MAX = 1.0       # m: round objects wider than this stay boxes
ROUND_RMS = 0.5         # voxels: the outline centres' rms distance from the fitted circle, at most
ROUND_BOX_RATIO = 0.5   # ... and their rms distance from the box's faces at least this times that
ROUND_PAD = 0.25        # voxels: the capsule's radius beyond the fitted circle's
SHRINK_FLOOR = 0.25     # horizontally the box runs through its outer voxels' centres (within h/2 of
#                         the surface seen, either way, where covering them overstated it by up to h);
#                         a one-voxel object keeps half extents of h/4


def _same_footprint(a, b, h: float) -> bool:
    (an, ae), (bn, be) = a[0], b[0]
    if (an - bn) ** 2 + (ae - be) ** 2 > h * h or abs(a[2][0] - b[2][0]) > h or abs(a[2][1] - b[2][1]) > h:
        return False
    return abs(a[1][0] * b[1][0] + a[1][1] * b[1][1]) >= 0.9


def _slab_rectangles(sub: np.ndarray, ij0: np.ndarray, h: float) -> list:
    """Rectangles of one slab's footprint (sub (ni, nj, nz) bool, its (north, east) cells offset
    by ij0), each (centre, axis u, half, cells or None, (highest layer, lowest layer) of its
    component): a component's axis-aligned box when it fills at least MIN_FILL of it (trunks,
    walls along an axis), else the principal-axes fit with splits (a diagonal or L-shaped wall)."""
    comp, cells, off = fitkern.slab_components(np.ascontiguousarray(sub))
    out = []
    for c in range(len(comp)):
        i0, i1, j0, j1, count, top, bot = (int(v) for v in comp[c])
        cc = cells[off[c]:off[c + 1]] + ij0
        if count >= MIN_FILL * (i1 - i0) * (j1 - j0) or count <= 6:
            n0, e0 = (i0 + int(ij0[0])) * h, (j0 + int(ij0[1])) * h
            n1, e1 = (i1 + int(ij0[0])) * h, (j1 + int(ij0[1])) * h
            out.append(((0.5 * (n0 + n1), 0.5 * (e0 + e1)), (1.0, 0.0), (0.5 * (n1 - n0), 0.5 * (e1 - e0)), cc, (top, bot)))
        else:
            rows = fitkern.rectangles(cc, h, MIN_FILL, MAX_SPLIT_DEPTH)
            out += [(r[0:2], r[2:4], r[4:6], None, (top, bot)) for r in rows]
    return out


def fit(keys: np.ndarray, h: float, ground_z_ned: float | None = None, extrude: bool = False,
        top_z_ned: float | None = None, bottom_z_ned: float | None = None) -> geo.PrimArrays:
    """Boxes for the occupied voxel keys (N, 3) int (voxel (i, j, k) spans [i h, (i + 1) h) in
    NED). Extruded columns run from the ground (or, with none known, `bottom_z_ned`: the band's
    bottom) to at least `top_z_ned`, the band's top."""
    keys = np.asarray(keys, np.int64).reshape(-1, 3)
    if not len(keys):
        return geo.PrimArrays.empty()
    k0 = keys.min(axis=0)
    rel = keys - k0
    occ3 = np.zeros(tuple(rel.max(axis=0) + 1), bool)
    occ3[rel[:, 0], rel[:, 1], rel[:, 2]] = True
    nk = occ3.shape[2]
    step = nk if extrude else SLAB_VOX
    stacks: list = []            # [rect, k_top, k_bot, extra cells or None, open]
    open_prev: list = []
    for s0 in range(0, nk, step):     # NED: the first slab is the highest
        cur = []
        for rect in _slab_rectangles(occ3[:, :, s0:s0 + step], k0[:2], h):
            kt, kb = int(k0[2] + s0 + rect[4][0]), int(k0[2] + s0 + rect[4][1])
            st = next((x for x in open_prev if x[4] and _same_footprint(x[0], rect, h)), None)
            if st is not None:
                st[4] = False                      # one rectangle per stack per slab
                st[1], st[2] = min(st[1], kt), max(st[2], kb)
                st[0] = _union(st[0], rect)
                st[3] = None if st[3] is None or rect[3] is None else st[3] + [rect[3]]
                cur.append(st)
            else:
                st = [rect, kt, kb, None if rect[3] is None else [rect[3]], False]
                stacks.append(st)
                cur.append(st)
        for st in cur:
            st[4] = True
        open_prev = cur
    n = len(stacks)
    center, axes, half, rad = np.zeros((n, 3)), np.zeros((n, 3, 3)), np.zeros((n, 3)), np.zeros(n)
    for i, (rect, k_top, k_bot, cells, _) in enumerate(stacks):
        z_top, z_bot = k_top * h, (k_bot + 1) * h
        if extrude and top_z_ned is not None:
            z_top = min(z_top, float(top_z_ned))
        if ground_z_ned is not None and (extrude or ground_z_ned - z_bot <= GROUND_JOIN_M):
            z_bot = max(z_bot, float(ground_z_ned))
        elif extrude and bottom_z_ned is not None:
            z_bot = max(z_bot, float(bottom_z_ned))
        u = rect[1]
        axes[i] = np.array([[u[0], -u[1], 0.0], [u[1], u[0], 0.0], [0.0, 0.0, 1.0]])
        center[i] = [rect[0][0], rect[0][1], 0.5 * (z_top + z_bot)]
        half[i] = [max(SHRINK_FLOOR * h, rect[2][0] - 0.5 * h), max(SHRINK_FLOOR * h, rect[2][1] - 0.5 * h),
                   0.5 * (z_bot - z_top)]
        if cells is not None:             # axis-aligned: round off what its cells leave empty
            center[i, :2], half[i, :2], rad[i] = _rounded(cells, h, center[i, :2], half[i, :2])
    return geo.PrimArrays(np.full(n, geo.BOX, np.int64), center, axes, half, rad,
                          ("a sensed object",) * n)


def _rounded(cells: list, h: float, box_centre: np.ndarray, box_half: np.ndarray):
    """(centre (2,), half (2,), radius) of a stack's footprint: its box (radius 0), or the upright
    capsule (half 0 across) when the footprint is round (a trunk, a pole, seen whole or as an arc).

    A box round a trunk stands out at its corners by up to (sqrt 2 - 1) of its half-width: in a
    forest's gaps that is the difference between a way through and a stall. Round: a circle fits
    the centres of the footprint's outline cells (algebraic least squares) within ROUND_RMS of a
    voxel, and they lie not much nearer the box's faces than that (ROUND_BOX_RATIO: a block stays
    a box); its radius is at most ROUND_R_MAX; and the disc covering every outline centre is no
    wider than the box's circumscribed circle. The capsule's radius is the fit's plus ROUND_PAD of
    a voxel (a surface's voxel centres lie either side of it), at most that covering radius.
    Measured against true outlines: docs/SENSING.md, scripts/sensed_shape_study.py."""
    box = (box_centre, box_half, 0.0)
    xy = np.concatenate(cells) if len(cells) > 1 else cells[0]
    if len(xy) < ROUND_MIN_CELLS or min(box_half[0], box_half[1]) > ROUND_R_MAX + 0.5 * h:
        return box
    m, cn, ce, r_fit, rms_disc, rms_box, r_cover = fitkern.outline_circle(
        np.ascontiguousarray(xy, np.int64), h, float(box_centre[0]), float(box_centre[1]),
        float(box_half[0]), float(box_half[1]))
    if m < ROUND_MIN_CELLS:                                    # too few, collinear or no real circle
        return box
    if (r_fit > ROUND_R_MAX or rms_disc > ROUND_RMS * h or rms_box < ROUND_BOX_RATIO * rms_disc
            or r_cover > math.hypot(box_half[0], box_half[1])):
        return box
    radius = max(min(r_cover, r_fit + ROUND_PAD * h), SHRINK_FLOOR * h)
    return np.array([cn, ce]), np.zeros(2), radius


def _union(a, b):
    """The rectangle with a's axes covering a and b (footprints that agree within a voxel)."""
    if isinstance(a[1], tuple) and isinstance(b[1], tuple):   # both axis-aligned (most): min and max
        n0 = min(a[0][0] - a[2][0], b[0][0] - b[2][0])
        n1 = max(a[0][0] + a[2][0], b[0][0] + b[2][0])
        e0 = min(a[0][1] - a[2][1], b[0][1] - b[2][1])
        e1 = max(a[0][1] + a[2][1], b[0][1] + b[2][1])
        return ((0.5 * (n0 + n1), 0.5 * (e0 + e1)), (1.0, 0.0), (0.5 * (n1 - n0), 0.5 * (e1 - e0)), None, a[4])
    ux, uy = float(a[1][0]), float(a[1][1])
    lo_u = lo_w = math.inf
    hi_u = hi_w = -math.inf
    for r in (a, b):
        rx, ry = float(r[1][0]), float(r[1][1])
        cn, ce, hu, hw = float(r[0][0]), float(r[0][1]), float(r[2][0]), float(r[2][1])
        for su in (-1.0, 1.0):
            for sw in (-1.0, 1.0):
                x = cn + su * hu * rx - sw * hw * ry
                y = ce + su * hu * ry + sw * hw * rx
                pu, pw = x * ux + y * uy, -x * uy + y * ux
                lo_u, hi_u, lo_w, hi_w = min(lo_u, pu), max(hi_u, pu), min(lo_w, pw), max(hi_w, pw)
    cu, cw = 0.5 * (lo_u + hi_u), 0.5 * (lo_w + hi_w)
    return ((cu * ux - cw * uy, cu * uy + cw * ux), (ux, uy), (0.5 * (hi_u - lo_u), 0.5 * (hi_w - lo_w)), None, a[4])
