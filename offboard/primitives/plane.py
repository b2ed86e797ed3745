"""The plane: a half-space, point o on the plane, unit normal n pointing into FREE space (stored as
the axes' column 2, a tangent in column 0 for the steering's escape direction). Walls, ceilings,
the map's bounds and the law's ground are planes (docs/OBSTACLES.md). The law's distance is exact.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from .. import frames
from ..tables import Param, Table
from .arrays import PrimArrays, prim
from .common import type_param, vec_param
from .kjets import dot, scl, sub
from .mesh import FAN6, MeshGroup, box_ned, plane_patch
from .spec import Primitive

_OPT = dict(cache=True, fastmath=False, nogil=True)
KIND = 0


# --- distance (exact) and collision ---------------------------------------------------------------
@njit(**_OPT)
def plane_distance(p, o, n):
    return (p[0] - o[0]) * n[0] + (p[1] - o[1]) * n[1] + (p[2] - o[2]) * n[2]


@njit(**_OPT)
def distance(p, o, A, h, r):
    return plane_distance(p, o, A[:, 2])


# --- the law: jets of the surface distance and direction --------------------------------------------
@njit(**_OPT)
def law_surface(P, c, A, h, r, off, kappa):
    n = (A[0, 2], A[1, 2], A[2, 2])
    s = (dot(n, sub(P[0], c)), dot(n, P[1]), dot(n, P[2]))
    nd = scl(-1.0, n)
    return s, (nd, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))


@njit(**_OPT)
def law_distance(p, c, A, h, r, off, kappa):
    return dot((A[0, 2], A[1, 2], A[2, 2]), sub((p[0], p[1], p[2]), (c[0], c[1], c[2])))


def law_surface_ref(p_jet, center, axes, half, radius, offset, kappa):
    n = len(radius)
    nrm = axes[:, :, 2]
    s = np.einsum("nj,kj->kn", nrm, p_jet)
    s[0] -= np.sum(nrm * center, axis=1)
    d = np.zeros((3, n, 3))
    d[0] = -nrm
    return s, d


def inflate(center, axes, half, radius, k):
    """Moved k into free space (exact)."""
    return center + k[:, None] * axes[:, :, 2], half, radius


def bounding_radius(half, radius):
    return np.full(len(radius), np.inf)


# --- the map schema -------------------------------------------------------------------------------
TABLE = Table("obstacle plane", "Half-space (format 2).", (
    type_param("plane"), vec_param("point", "a point on the plane"),
    Param("normal", "float[3]", "-", "normal pointing into free space (normalized at load)", nonzero=True)))


def make(point_ned, normal_ned, label: str) -> PrimArrays:
    """A half-space; `normal_ned` (unit) points into free space. Stored as axes with the normal
    in column 2 and a tangent in column 0 (for the steering's escape direction)."""
    n = np.asarray(normal_ned, float)
    n = n / np.linalg.norm(n)
    t = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    t1 = np.cross(n, t)
    t1 /= np.linalg.norm(t1)
    return prim(KIND, point_ned, np.column_stack([t1, np.cross(n, t1), n]), np.zeros(3), 0.0, label)


def parse(f, frame: str, label: str) -> PrimArrays:
    point = frames.map_to_ned(TABLE.get(f, "point"), frame)
    return make(point, frames.map_to_ned(TABLE.get(f, "normal"), frame), label)


# --- the viewer and the figures -----------------------------------------------------------------------
def mesh(m, idx, lo, hi):
    pr = m.prims
    lo_n, hi_n = box_ned(m, lo, hi)
    patches = [plane_patch(pr.center[i], pr.axes[i][:, 2], lo_n, hi_n) for i in idx]
    patches = [m.to_map_frame(p) for p in patches if p is not None]
    if not patches:
        return None
    return MeshGroup("planes (walls, bounds)", np.vstack(patches), FAN6, 6, "#6a7fa0", 0.18)


def plot(m, ax, ax2, c, A, h, r) -> bool:
    """Not drawn (the figure's title names how many)."""
    return False


PRIMITIVE = Primitive(
    name="plane", kind=KIND, doc=__doc__, distance=distance, law_surface=law_surface, law_distance=law_distance,
    law_surface_ref=law_surface_ref, inflate=inflate, bounding_radius=bounding_radius, schemas=((TABLE, parse),),
    mesh=mesh, plot=plot, unbounded=True)
