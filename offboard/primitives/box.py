"""The rounded box: {x : dist(x, B) <= r} of the box B of half-extents h about centre o with axes
the columns of A (orthonormal); r = 0 is a sharp box. A capsule (segment of half-length L/2 along
A[:, 2], radius r) is the box with h = (0, 0, L/2). Map types `box` and `capsule`.

The law's distance smooths each slab |x_i| <= h_i with a softplus of steepness BOX_KAPPA and
subtracts the most that smoothing adds (`box_offset`): a lower bound of the exact distance, within
BOX_SMOOTHING_M of it (docs/OBSTACLES.md).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .. import frames
from ..tables import Param, Table
from .arrays import PrimArrays, prim
from .common import QUAT, RADIUS, YAW, axes_to_ned, jfun_softplus, local, rotation, type_param, vec_param, world_dir
from .jets import jdot, jmul, jsigmoid, jsqrt
from .kjets import local_jet, local_point, mtv, sadd, slin, smul, ssig, ssoftplus, ssqrt, sub, world_dir as kworld_dir
from .mesh import CUBE, CUBE_FACES, MeshGroup, rounded_box
from .spec import Primitive

_OPT = dict(cache=True, fastmath=False, nogil=True)
KIND = 1
BOX_SMOOTHING_M = 0.05                                   # the law's surface is at most this far out
BOX_KAPPA = 2.0 * np.sqrt(3.0) * np.log(2.0) / BOX_SMOOTHING_M   # softplus steepness, 1/m (~48)


# --- distance (exact) and collision ---------------------------------------------------------------
@njit(**_OPT)
def box_distance(p, o, A, h, r):
    x = local_point(p, o, A)
    q0, q1, q2 = abs(x[0]) - h[0], abs(x[1]) - h[1], abs(x[2]) - h[2]
    m0, m1, m2 = max(q0, 0.0), max(q1, 0.0), max(q2, 0.0)
    outside = math.sqrt(m0 * m0 + m1 * m1 + m2 * m2)
    inside = min(max(q0, max(q1, q2)), 0.0)
    return outside + inside - r


distance = box_distance


# --- the law: jets of the surface distance and direction --------------------------------------------
@njit(**_OPT)
def _box_axis(x, h, kappa):
    """phi(x) = q(x - h) + q(-x - h) (smooth distance beyond the slab |x| <= h) and phi'(x)."""
    a_p = slin(x, -h, 1.0)
    a_m = slin(x, -h, -1.0)
    sp, sm = ssig(a_p, kappa), ssig(a_m, kappa)
    return sadd(ssoftplus(a_p, kappa), ssoftplus(a_m, kappa)), (sp[0] - sm[0], sp[1] - sm[1], sp[2] - sm[2])


@njit(**_OPT)
def law_surface(P, c, A, h, r, off, kappa):
    x = local_jet(P, c, A)
    f0, g0 = _box_axis(x[0], h[0], kappa)
    f1, g1 = _box_axis(x[1], h[1], kappa)
    f2, g2 = _box_axis(x[2], h[2], kappa)
    nrm = ssqrt(sadd(sadd(smul(f0, f0), smul(f1, f1)), smul(f2, f2)))
    s = (nrm[0] - r - off, nrm[1], nrm[2])
    return s, kworld_dir(smul(f0, g0), smul(f1, g1), smul(f2, g2), A)


@njit(**_OPT)
def _softplus_value(x, kappa):
    return max(x, 0.0) + math.log1p(math.exp(-kappa * abs(x))) / kappa


@njit(**_OPT)
def law_distance(p, c, A, h, r, off, kappa):
    x = mtv(A, sub((p[0], p[1], p[2]), (c[0], c[1], c[2])))
    n2 = 0.0
    for i in range(3):
        f = _softplus_value(x[i] - h[i], kappa) + _softplus_value(-x[i] - h[i], kappa)
        n2 += f * f
    return math.sqrt(n2) - r - off


def law_surface_ref(p_jet, center, axes, half, radius, offset, kappa):
    x = local(p_jet, center, axes)
    a_p, a_m = x.copy(), -x
    a_p[0] -= half
    a_m[0] -= half
    phi = jfun_softplus(a_p, kappa) + jfun_softplus(a_m, kappa)     # smooth distance beyond each slab
    dphi = jsigmoid(a_p, kappa) - jsigmoid(a_m, kappa)     # its derivative in x
    s = jsqrt(jdot(phi, phi))
    s[0] -= radius + offset
    return s, world_dir(jmul(phi, dphi), axes)


def box_offset(half: np.ndarray, kappa: float = BOX_KAPPA) -> np.ndarray:
    """|c| with c_i = (log 2 + log(1 + exp(-2 kappa h_i))) / kappa: the most the smoothed norm
    |phi| exceeds the exact distance to the box (docs/OBSTACLES.md); subtracted from s."""
    c = (np.log(2.0) + np.log1p(np.exp(-2.0 * kappa * np.asarray(half, float)))) / kappa
    return np.linalg.norm(c, axis=-1)


def inflate(center, axes, half, radius, k):
    """+k on the radius (exact: the Minkowski sum with a ball)."""
    return center, half, radius + k


def bounding_radius(half, radius):
    return np.linalg.norm(half, axis=1) + radius


# --- the map schema -------------------------------------------------------------------------------
TABLE = Table("obstacle box", "Box, rounded by `rounding` (format 2): either center + size (+ yaw_deg | q_wxyz) "
              "or min + max (axis-aligned).", (
    type_param("box"), vec_param("center", "centre (with size)", default=None),
    vec_param("size", "full extents along the box's axes, each > 0 (with center)", default=None),
    vec_param("min", "lower corner, axis-aligned (with max)", default=None),
    vec_param("max", "upper corner, each coordinate > min's (with min)", default=None),
    YAW, QUAT, Param("rounding", "float", "m", "corner radius: the set within this of the box", default=0.0,
                     min=0.0)))
CAPSULE = Table("obstacle capsule", "Segment a-b grown by a radius (format 2).", (
    type_param("capsule"), vec_param("a", "one end of the segment"), vec_param("b", "the other end (not equal to a)"),
    RADIUS))


def from_extents(lo_map, hi_map, frame: str, label: str, rounding: float = 0.0) -> PrimArrays:
    """The axis-aligned box [lo, hi] (map frame)."""
    lo_n, hi_n = frames.map_to_ned(lo_map, frame), frames.map_to_ned(hi_map, frame)
    lo, hi = np.minimum(lo_n, hi_n), np.maximum(lo_n, hi_n)
    return prim(KIND, 0.5 * (lo + hi), np.eye(3), 0.5 * (hi - lo), rounding, label)


def parse(f, frame: str, label: str) -> PrimArrays:
    T = TABLE
    rounding = T.get(f, "rounding")
    if f.has("min") or f.has("max"):
        for bad in ("center", "size", "yaw_deg", "q_wxyz"):
            if f.has(bad):
                f.fail(bad, "a box is either center + size (+ yaw_deg | q_wxyz) or min + max (axis-aligned)")
        lo, hi = T.get(f, "min", required=True), T.get(f, "max", required=True)
        for k in range(3):
            if not hi[k] > lo[k]:
                f.fail("max", f"degenerate box: max[{k}] = {hi[k]} must be > min[{k}] = {lo[k]}")
        return from_extents(lo, hi, frame, label, rounding)
    center, size = T.get(f, "center", required=True), T.get(f, "size", required=True)
    for k in range(3):
        if not size[k] > 0:
            f.fail("size", f"degenerate box: size[{k}] = {size[k]} must be > 0")
    A = axes_to_ned(rotation(f, T), frame)
    return prim(KIND, frames.map_to_ned(center, frame), A, 0.5 * size, rounding, label)


def parse_capsule(f, frame: str, label: str) -> PrimArrays:
    T = CAPSULE
    a = frames.map_to_ned(T.get(f, "a"), frame)
    b = frames.map_to_ned(T.get(f, "b"), frame)
    r = T.get(f, "radius")
    L = float(np.linalg.norm(b - a))
    if not L > 1e-9:
        f.fail("b", f"zero-length capsule: b equals a ({f.d['b']!r}); use a sphere")
    z = (b - a) / L
    t = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(t, z)
    x /= np.linalg.norm(x)
    return prim(KIND, 0.5 * (a + b), np.column_stack([x, np.cross(z, x), z]), [0.0, 0.0, 0.5 * L], r, label)


# --- the viewer and the figures -----------------------------------------------------------------------
def mesh(m, idx, lo, hi):
    """Boxes (sharp: 8 corners) and rounded boxes / capsules (rounded_box) in two groups."""
    pr = m.prims
    sharp, soft = [], []
    for i in idx:
        o, A, h, r = pr.center[i], pr.axes[i], pr.half[i], float(pr.radius[i])
        if r <= 0:
            sharp.append(o + (CUBE * h) @ A.T)
        else:
            v, f = rounded_box(h, r)
            soft.append((o + v @ A.T, f))
    groups = []
    if sharp:
        groups.append(MeshGroup("boxes", m.to_map_frame(np.vstack(sharp)), CUBE_FACES, 8, "#b07a4a", 0.9))
    # rounded shapes differ in topology only if their grids differ: same steps, same counts
    if soft:
        groups.append(MeshGroup("rounded boxes / capsules", m.to_map_frame(np.vstack([v for v, _ in soft])),
                                soft[0][1], len(soft[0][0]), "#a0522d", 0.9))
    return groups or None


_EDGES = [(0, 1), (0, 2), (0, 4), (1, 3), (1, 5), (2, 3), (2, 6), (3, 7), (4, 5), (4, 6), (5, 7), (6, 7)]


def plot(m, ax, ax2, c, A, h, r) -> bool:
    """Capsules as thick segments; boxes as a wireframe and a footprint."""
    if np.count_nonzero(h) == 1 and r > 0:        # capsule
        ends = m.to_map_frame(np.array([c - A @ h, c + A @ h]))
        ax.plot(*ends.T, color="dimgray", lw=3)
        ax2.plot(ends[:, 0], ends[:, 1], color="dimgray", lw=max(2.0, 20 * r), solid_capstyle="round")
        return True
    sgn = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
    corners = m.to_map_frame(c + (sgn * (h + r)) @ A.T)
    for i, j in _EDGES:
        ax.plot(*corners[[i, j]].T, color="slategray", lw=0.8)
    foot = corners[[0, 2, 6, 4, 0]]          # the bottom face (yaw-only boxes: the footprint)
    ax2.fill(foot[:, 0], foot[:, 1], color="slategray", alpha=0.5)
    return True


PRIMITIVE = Primitive(
    name="box", kind=KIND, doc=__doc__, distance=distance, law_surface=law_surface, law_distance=law_distance,
    law_surface_ref=law_surface_ref, inflate=inflate, bounding_radius=bounding_radius,
    schemas=((TABLE, parse), (CAPSULE, parse_capsule)), mesh=mesh, plot=plot,
    law_offset=lambda half, kappa: box_offset(half, kappa), grid_indexed=True)
