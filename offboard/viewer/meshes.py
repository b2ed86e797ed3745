"""Obstacle meshes in the map's frame, one registry entry per primitive (docs/VIEWER.md).

A primitive is drawn when the ObstacleMap has all the arrays its entry names and they are not
empty; a map without them (an older release) simply draws what it has. The cylinders, spheres and
ground have their `@primitive(...)` builders here; each kinded primitive (offboard/primitives) is
drawn by its own module's `mesh`, registered below from offboard/primitives/registry.py. Every
instance of a kind shares one triangle template (`faces`, `stride` vertices per instance), which
keeps the page small; the shapes (offboard/primitives/mesh.py) are shared.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..geometry import BOX, ELLIPSOID, PLANE  # noqa: F401  (the kind codes, re-exported: declared in their modules)
from ..primitives.mesh import (  # noqa: F401  (the shapes, re-exported for the builders and the tests)
    CUBE,
    CUBE_FACES,
    FAN6,
    MeshGroup,
    basis as _basis,
    box_ned as _box_ned,
    clip_line,
    cylinder_segment,
    plane_patch,
    rounded_box,
    tube,
    uv_sphere,
)
from ..primitives.registry import PRIMITIVES as _KINDED


@dataclass(frozen=True)
class Primitive:
    name: str
    arrays: tuple[str, ...]              # ObstacleMap attributes this primitive needs
    build: Callable                      # (obstacle_map, box_lo, box_hi, forest_like) -> MeshGroup(s) | None


PRIMITIVES: list[Primitive] = []


def primitive(name: str, *arrays: str):
    """Register a mesh builder for a primitive whose data are the ObstacleMap attributes `arrays`."""
    def deco(fn):
        PRIMITIVES.append(Primitive(name, arrays, fn))
        return fn
    return deco


def available(m, arrays) -> bool:
    """The map has every attribute, none is None, and none is an empty array."""
    for a in arrays:
        v = getattr(m, a, None)
        if v is None or (hasattr(v, "__len__") and len(v) == 0):
            return False
    return True


def obstacle_meshes(m, box_lo, box_hi) -> list[MeshGroup]:
    """Every registered primitive the map holds, clipped to the view box where unbounded."""
    if m is None:
        return []
    lo, hi = np.asarray(box_lo, float), np.asarray(box_hi, float)
    forest_like = available(m, ("cyl_radius",)) and available(m, ("sph_radius",))
    out = []
    for p in PRIMITIVES:
        if available(m, p.arrays):
            got = p.build(m, lo, hi, forest_like)
            for g in (got if isinstance(got, list) else [got]):
                if g is not None and len(g.vertices):
                    out.append(g)
    return out


def finite_bounds(m) -> tuple[np.ndarray, np.ndarray] | None:
    """Bounding box (map frame) of the bounded primitives (spheres; boxes, ellipsoids), or None."""
    if m is None:
        return None
    c, r = [], []
    if available(m, ("sph_radius",)):
        c.append(m.to_map_frame(m.sph_center_ned))
        r.append(np.asarray(m.sph_radius, float))
    if available(m, ("prims",)):
        pr = m.prims
        keep = ~np.isin(pr.kind, [p.kind for p in _KINDED.values() if p.unbounded])
        if keep.any():
            c.append(m.to_map_frame(pr.center[keep]))
            r.append(np.linalg.norm(pr.half[keep], axis=1) + pr.radius[keep])
    if not c:
        return None
    c, r = np.vstack(c), np.concatenate(r)[:, None]
    return (c - r).min(0), (c + r).max(0)


# -- the registry -----------------------------------------------------------------------------------
@primitive("cylinder", "cyl_point_ned", "cyl_axis_ned", "cyl_radius")
def _cylinders(m, lo, hi, forest_like):
    """Infinite cylinders, cut to the view box (grown by the radius so a grazing one still shows)."""
    n = 12
    pts, axes = m.to_map_frame(m.cyl_point_ned), m.to_map_frame(m.cyl_axis_ned)
    verts = []
    for o, a, r in zip(pts, axes, m.cyl_radius):
        s = clip_line(o, a, lo - r, hi + r)
        if s is not None:
            verts.append(cylinder_segment(o, a, float(r), s[0], s[1], n))
    if not verts:
        return None
    return MeshGroup("cylinders (trunks)" if forest_like else "cylinders", np.vstack(verts), tube(n),
                     2 * n, "#8b5a2b", 1.0)


@primitive("sphere", "sph_center_ned", "sph_radius")
def _spheres(m, lo, hi, forest_like):
    v, f = uv_sphere()
    c = m.to_map_frame(m.sph_center_ned)
    verts = np.vstack([ci + r * v for ci, r in zip(c, m.sph_radius)])
    if forest_like:
        return MeshGroup("spheres (canopies)", verts, f, len(v), "#2e8b57", 0.55)
    return MeshGroup("spheres", verts, f, len(v), "#8c8c8c", 0.75)


# -- the kinded primitives (ObstacleMap.prims): each module's `mesh`, in the registry's order -----------
def _kinded(p):
    def build(m, lo, hi, forest_like):
        idx = np.flatnonzero(m.prims.kind == p.kind)
        return p.mesh(m, idx, lo, hi) if len(idx) else None
    return build


for _p in _KINDED.values():
    if _p.mesh is not None:
        primitive(_p.name, "prims")(_kinded(_p))


@primitive("ground", "ground_z_ned")
def _ground(m, lo, hi, forest_like):
    lo_n, hi_n = _box_ned(m, lo, hi)
    p = plane_patch(np.array([0.0, 0.0, float(m.ground_z_ned)]), np.array([0.0, 0.0, -1.0]), lo_n, hi_n)
    if p is None:
        return None
    return MeshGroup("ground", m.to_map_frame(p), FAN6, 6, "#c2b280", 0.35)
