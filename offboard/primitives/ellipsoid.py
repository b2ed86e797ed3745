"""The ellipsoid: centre o, axes the columns of A, semi-axes h (> 0), grown by r (the map's files
give r = 0). Exact distance by bisection on the Lagrange multiplier of the closest-point problem
(Eberly), ~60 iterations. The law's distance is (|y| - 1) / |grad|y|| with y = x / h, a lower
bound of the true distance (docs/OBSTACLES.md).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .. import frames
from ..tables import Param, Table
from .arrays import PrimArrays, prim
from .common import QUAT, YAW, axes_to_ned, local, rotation, type_param, vec_param, world_dir
from .jets import jdot, jmul, jrecip, jscale, jsqrt
from .kjets import local_jet, local_point, mtv, sadd, scl, smul, srecip, ssqrt, sub, world_dir as kworld_dir
from .mesh import MeshGroup, uv_sphere
from .spec import Primitive

_OPT = dict(cache=True, fastmath=False, nogil=True)
KIND = 2


# --- distance (exact) and collision ---------------------------------------------------------------
@njit(**_OPT)
def _ellipsoid_root(e0, e1, e2, y0, y1, y2):
    """Root t > -min(e)^2 of sum (e_i y_i / (t + e_i^2))^2 = 1 (y_i >= 0), by bisection."""
    emin = min(e0, min(e1, e2))
    lo = -emin * emin
    r0, r1, r2 = e0 * y0, e1 * y1, e2 * y2
    hi = math.sqrt(r0 * r0 + r1 * r1 + r2 * r2) + 1e-300      # F(hi) <= 0
    for _ in range(200):
        t = 0.5 * (lo + hi)
        if t <= lo or t >= hi:
            break
        a0, a1, a2 = r0 / (t + e0 * e0), r1 / (t + e1 * e1), r2 / (t + e2 * e2)
        f = a0 * a0 + a1 * a1 + a2 * a2 - 1.0
        if f > 0.0:
            lo = t
        else:
            hi = t
    return 0.5 * (lo + hi)


@njit(**_OPT)
def ellipsoid_distance(p, o, A, h):
    """Exact outside (to rounding); inside, the depth through the same stationary point (exact
    except on the plane of the minor axis, where it is an upper bound of the depth)."""
    x = local_point(p, o, A)
    y0, y1, y2 = abs(x[0]), abs(x[1]), abs(x[2])
    e0, e1, e2 = h[0], h[1], h[2]
    g = (y0 / e0) ** 2 + (y1 / e1) ** 2 + (y2 / e2) ** 2
    if g == 1.0:
        return 0.0
    tiny = 1e-12 * max(e0, max(e1, e2))
    if g < 1.0:                                  # inside: keep the root bracket non-degenerate
        y0, y1, y2 = max(y0, tiny), max(y1, tiny), max(y2, tiny)
    t = _ellipsoid_root(e0, e1, e2, y0, y1, y2)
    c0 = e0 * e0 * y0 / (t + e0 * e0)
    c1 = e1 * e1 * y1 / (t + e1 * e1)
    c2 = e2 * e2 * y2 / (t + e2 * e2)
    d = math.sqrt((y0 - c0) ** 2 + (y1 - c1) ** 2 + (y2 - c2) ** 2)
    return d if g > 1.0 else -d


@njit(**_OPT)
def distance(p, o, A, h, r):
    return ellipsoid_distance(p, o, A, h) - r


# --- the law: jets of the surface distance and direction --------------------------------------------
@njit(**_OPT)
def law_surface(P, c, A, h, r, off, kappa):
    x = local_jet(P, c, A)
    y0, y1, y2 = scl(1.0 / h[0], x[0]), scl(1.0 / h[1], x[1]), scl(1.0 / h[2], x[2])
    ny = ssqrt(sadd(sadd(smul(y0, y0), smul(y1, y1)), smul(y2, y2)))
    inv_ny = srecip(ny)
    g0, g1, g2 = (smul(scl(1.0 / h[0], y0), inv_ny), smul(scl(1.0 / h[1], y1), inv_ny),
                  smul(scl(1.0 / h[2], y2), inv_ny))
    ng = ssqrt(sadd(sadd(smul(g0, g0), smul(g1, g1)), smul(g2, g2)))
    s = smul((ny[0] - 1.0, ny[1], ny[2]), srecip(ng))
    return s, kworld_dir(g0, g1, g2, A)


@njit(**_OPT)
def law_distance(p, c, A, h, r, off, kappa):
    x = mtv(A, sub((p[0], p[1], p[2]), (c[0], c[1], c[2])))
    y0, y1, y2 = x[0] / h[0], x[1] / h[1], x[2] / h[2]
    ny = math.sqrt(y0 * y0 + y1 * y1 + y2 * y2)
    g0, g1, g2 = y0 / h[0] / ny, y1 / h[1] / ny, y2 / h[2] / ny
    return (ny - 1.0) / math.sqrt(g0 * g0 + g1 * g1 + g2 * g2)


def law_surface_ref(p_jet, center, axes, half, radius, offset, kappa):
    x = local(p_jet, center, axes)
    y = x / half[None]
    ny = jsqrt(jdot(y, y))
    g = jscale(jrecip(ny), y / half[None])
    ng = jsqrt(jdot(g, g))
    F = ny.copy()
    F[0] -= 1.0
    return jmul(F, jrecip(ng)), world_dir(g, axes)


def inflate(center, axes, half, radius, k):
    """h_i + c k, c = (h_max + h_min) / (2 sqrt(h_max h_min)) >= 1 (Kantorovich): contains the
    Minkowski sum with a ball of radius k."""
    hm, hn = half.max(axis=1), half.min(axis=1)
    return center, half + (k * (hm + hn) / (2.0 * np.sqrt(hm * hn)))[:, None], radius


def bounding_radius(half, radius):
    return half.max(axis=1, initial=0.0) + radius


# --- the map schema -------------------------------------------------------------------------------
TABLE = Table("obstacle ellipsoid", "Ellipsoid (format 2).", (
    type_param("ellipsoid"), vec_param("center", "centre"),
    Param("radii", "float[3]", "m", "semi-axes along the local axes", min=0.0, gt=True), YAW, QUAT))


def parse(f, frame: str, label: str) -> PrimArrays:
    T = TABLE
    center = T.get(f, "center")
    radii = T.get(f, "radii")
    A = axes_to_ned(rotation(f, T), frame)
    return prim(KIND, frames.map_to_ned(center, frame), A, radii, 0.0, label)


# --- the viewer and the figures -----------------------------------------------------------------------
def mesh(m, idx, lo, hi):
    """Surface at distance r (the radius field) outside the ellipsoid, along its normal: exact."""
    pr = m.prims
    u, f = uv_sphere(14, 8)
    out = []
    for i in idx:
        o, A, h, r = pr.center[i], pr.axes[i], pr.half[i], float(pr.radius[i])
        nrm = u / h
        nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
        out.append(o + (u * h + r * nrm) @ A.T)
    if not out:
        return None
    return MeshGroup("ellipsoids", m.to_map_frame(np.vstack(out)), f, len(u), "#7b68ee", 0.7)


def plot(m, ax, ax2, c, A, h, r) -> bool:
    uu, vv = np.mgrid[0:2 * np.pi:16j, 0:np.pi:9j]
    loc = np.stack([h[0] * np.cos(uu) * np.sin(vv), h[1] * np.sin(uu) * np.sin(vv), h[2] * np.cos(vv)], -1)
    pts = m.to_map_frame(c + loc @ A.T)
    ax.plot_surface(pts[..., 0], pts[..., 1], pts[..., 2], color="peru", alpha=0.4, linewidth=0)
    ax2.fill(pts[:, 4, 0], pts[:, 4, 1], color="peru", alpha=0.4)
    return True


PRIMITIVE = Primitive(
    name="ellipsoid", kind=KIND, doc=__doc__, distance=distance, law_surface=law_surface, law_distance=law_distance,
    law_surface_ref=law_surface_ref, inflate=inflate, bounding_radius=bounding_radius, schemas=((TABLE, parse),),
    mesh=mesh, plot=plot)
