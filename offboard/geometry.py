"""Exact surface distances of every obstacle: the one place the companion and the simulator take
them from. The classic cylinders and spheres are here; the kinded primitives (plane, box, ellipsoid,
packed as `PrimArrays`) are one module each in offboard/primitives, and this module re-exports
their kind codes and the compiled dispatch by kind (offboard/primitives/dispatch.py).

Shared by the map loader (`offboard.config.maps`: clearances, start/goal checks), the control
law's spatial index (`offboard.control.spatial`: cylinders and spheres, and the exact clearance
of the new primitives) and the simulator's collision check (`sim.world`). numpy + numba only.

Signed distance from a point to the surface, metres, negative inside. Frames are the caller's
(NED everywhere in this project). Primitives (docs/OBSTACLES.md):
  cylinder   infinite: point o on the axis, unit axis a, radius r
  sphere     centre o, radius r
  plane      half-space: point o on the plane, unit normal n pointing into FREE space
  box        rounded box {x : dist(x, B) <= r} of the box B of half-extents h about centre o with
             axes the columns of A (orthonormal); r = 0 is a sharp box. A capsule (segment of
             half-length L/2 along A[:, 2], radius r) is the box with h = (0, 0, L/2).
  ellipsoid  centre o, axes the columns of A, semi-axes h (> 0); exact distance by bisection on
             the Lagrange multiplier of the closest-point problem (Eberly), ~60 iterations.

The kinded primitives are packed as arrays (`PrimArrays`): kind (N,) int64, center (N,3),
axes (N,3,3) (columns = the local axes in the caller's frame), half (N,3), radius (N,).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .primitives.arrays import PrimArrays
from .primitives.box import box_distance
from .primitives.dispatch import prim_collision_distance, prim_distance
from .primitives.ellipsoid import ellipsoid_distance
from .primitives.plane import plane_distance
from .primitives.registry import PRIMITIVES, kinds

_OPT = dict(cache=True, fastmath=False, nogil=True)

_KINDS = kinds()
PLANE, BOX, ELLIPSOID = _KINDS["plane"], _KINDS["box"], _KINDS["ellipsoid"]   # declared in their modules
KIND_NAMES = {k: name for name, k in _KINDS.items()}

__all__ = ["PrimArrays", "PLANE", "BOX", "ELLIPSOID", "KIND_NAMES", "cylinder_distance", "sphere_distance",
           "plane_distance", "box_distance", "ellipsoid_distance", "prim_distance", "prim_collision_distance",
           "prim_distances", "cylinder_distances", "sphere_distances", "prim_bounding_radius"]


# --- scalar kernels (compiled) ----------------------------------------------------------------
@njit(**_OPT)
def cylinder_distance(p, o, a, r):
    d0, d1, d2 = o[0] - p[0], o[1] - p[1], o[2] - p[2]
    s = d0 * a[0] + d1 * a[1] + d2 * a[2]
    d0 -= s * a[0]
    d1 -= s * a[1]
    d2 -= s * a[2]
    return math.sqrt(d0 * d0 + d1 * d1 + d2 * d2) - r


@njit(**_OPT)
def sphere_distance(p, o, r):
    d0, d1, d2 = o[0] - p[0], o[1] - p[1], o[2] - p[2]
    return math.sqrt(d0 * d0 + d1 * d1 + d2 * d2) - r


@njit(**_OPT)
def prim_distances(p, kind, center, axes, half, radius):
    out = np.empty(kind.shape[0])
    for i in range(kind.shape[0]):
        out[i] = prim_distance(p, kind[i], center[i], axes[i], half[i], radius[i])
    return out


@njit(**_OPT)
def cylinder_distances(p, point, axis, radius):
    out = np.empty(radius.shape[0])
    for i in range(radius.shape[0]):
        out[i] = cylinder_distance(p, point[i], axis[i], radius[i])
    return out


@njit(**_OPT)
def sphere_distances(p, center, radius):
    out = np.empty(radius.shape[0])
    for i in range(radius.shape[0]):
        out[i] = sphere_distance(p, center[i], radius[i])
    return out


def prim_bounding_radius(kind: np.ndarray, half: np.ndarray, radius: np.ndarray) -> np.ndarray:
    """Radius about the centre of a ball holding each bounded primitive (inf for unbounded ones:
    planes), from each primitive's `bounding_radius`; NaN for an unknown kind."""
    kind = np.asarray(kind)
    out = np.full(len(kind), np.nan)
    for p in PRIMITIVES.values():
        sel = kind == p.kind
        if sel.any():
            out[sel] = p.bounding_radius(np.asarray(half)[sel], np.asarray(radius)[sel])
    return out
