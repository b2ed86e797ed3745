"""Obstacle map files, format versions 1 and 2 (docs/CONTRACTS.md). Loaded into NED once, here.

Format 1: cylinders and spheres, read exactly as before. Format 2 adds `ground`, `bounds` and the
types of the registered primitives (offboard/primitives/registry.py: plane, box, capsule,
ellipsoid; each module declares its tables and parser; docs/OBSTACLES.md has their geometry), and
refuses unknown keys. Importers (RotorPy world JSON, point clouds) live in `importers.py`, built on this module's
`ObstacleMap` and builders; `mapfile.load_map` reads any of them by the file's suffix.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from .. import frames, geometry as geo
from ..primitives.arrays import prim
from ..primitives.box import from_extents as box_from_extents
from ..primitives.common import RADIUS as _RADIUS, axes_to_ned, type_param as _type, vec_param as _vec
from ..primitives.plane import make as plane_prim
from ..primitives.registry import PRIMITIVES, by_type
from .errors import ConfigError
from .fields import Fields
from .schema import Param, Table

__all__ = ["ObstacleMap", "empty_map", "parse_map", "check_point_free", "prim", "plane_prim", "box_from_extents",
           "axes_to_ned", "bounds_prims", "resolve_floor", "OBSTACLES", "OBSTACLE_TYPES", "OBSTACLE_TYPES_2"]

MAP_VERSION = 2
MAP_VERSIONS = (1, 2)
OBSTACLE_TYPES = ("cylinder", "sphere")
OBSTACLE_TYPES_2 = OBSTACLE_TYPES + tuple(t for p in PRIMITIVES.values() for t in p.types)
BOUND_FACES = ("xmin", "xmax", "ymin", "ymax", "zmin", "zmax")

# --- the tables: one declaration per key (docs/PARAMETERS.md is generated from them) ------------
MAP = Table("map", "A map file's top level. Format 2 refuses unknown keys; format 1 (cylinders and "
            "spheres) tolerates them.", (
    Param("version", "int", "", "file format version", choices=MAP_VERSIONS),
    Param("frame", "str", "", "the frame of every coordinate in the file", choices=frames.WORLD_FRAMES),
    Param("ground", "any", "", "format 2: `{z: H}` (the table below), `true` (z = 0), `null`/`false` (no ground); "
          "absent: the vehicle decides (the ground at NED z = 0 under gravity, none without)", default=None),
    Param("bounds", "any", "", "format 2: the free box, `{extents: [...]}` (the table below) or the list itself; "
          "inside is free", default=None),
    Param("obstacles", "list", "", "the obstacles, each a mapping with a `type` (tables below); required in format 1",
          default=[]),
    Param("name", "str", "", "free text for people (not read)", default=None, note=True),
    Param("description", "str", "", "free text for people (not read)", default=None, note=True),
))
GROUND = Table("map ground", "`ground:` as a mapping.", (
    Param("z", "float", "m", "the ground's height along the map frame's z axis", default=0.0),
))
BOUNDS = Table("map bounds", "`bounds:` as a mapping.", (
    Param("extents", "float[6]", "m", "[xmin, xmax, ymin, ymax, zmin, zmax] of the free box, map frame (max > min)"),
))


OBSTACLES = {t.name.split()[-1]: t for t in (
    Table("obstacle cylinder", "Infinite cylinder (formats 1 and 2).", (
        _type("cylinder"), _vec("point", "a point on the axis"),
        Param("axis", "float[3]", "-", "axis direction (normalized at load)", nonzero=True), _RADIUS)),
    Table("obstacle sphere", "Sphere (formats 1 and 2).", (_type("sphere"), _vec("center", "centre"), _RADIUS)),
)} | {t.name.split()[-1]: t for p in PRIMITIVES.values() for t, _ in p.schemas}   # the primitives' own
GROUND_MODES = ("file", "default", "off")   # ground given in the file; not said (vehicle decides); turned off


@dataclass(frozen=True)
class ObstacleMap:
    """Obstacles in NED. Cylinders are infinite (point on axis, unit axis, radius).

    `prims` holds the format-2 primitives (planes, boxes, capsules as boxes, ellipsoids) and the
    six inward faces of `bounds`, exactly as written (true geometry; the control law may inflate
    its own copy). The ground is kept apart: `ground_z_ned` (None: no ground) and `ground_mode`
    (see `with_ground_default`)."""

    path: str
    frame: str
    cyl_point_ned: np.ndarray   # (N, 3)
    cyl_axis_ned: np.ndarray    # (N, 3), unit
    cyl_radius: np.ndarray      # (N,)
    sph_center_ned: np.ndarray  # (M, 3)
    sph_radius: np.ndarray      # (M,)
    cyl_index: np.ndarray = None  # (N,) index of each cylinder in the file's obstacle list
    sph_index: np.ndarray = None  # (M,) index of each sphere in the file's obstacle list
    prims: geo.PrimArrays = field(default_factory=geo.PrimArrays.empty)
    ground_z_ned: float | None = None
    ground_mode: str = "default"
    bounds_ned: np.ndarray | None = None   # (2, 3): lower and upper corner of the free box, NED
    version: int = 1
    floor: geo.PrimArrays = field(default_factory=geo.PrimArrays.empty)   # see with_ground_default
    start_map: np.ndarray | None = None   # defaults for --start / --goal carried by an imported world
    goal_map: np.ndarray | None = None

    @property
    def n_obstacles(self) -> int:
        return len(self.cyl_radius) + len(self.sph_radius) + len(self.prims)

    def with_ground_default(self, gravity_mps2: float) -> "ObstacleMap":
        """Resolve `ground_mode == 'default'`: a vehicle with gravity gets the ground at NED z = 0
        (the take-off pad's height, PX4's local origin); one without gets none. A ground given in
        the file, or turned off there, is kept. Called once by `fly`, the daemon and the simulator."""
        if self.ground_mode != "default":
            return self
        if gravity_mps2 <= 0:   # no ground; the bounds' floor (if any) is an ordinary face
            return dataclasses.replace(self, ground_mode="off", floor=geo.PrimArrays.empty(),
                                       prims=geo.PrimArrays.concat([self.prims, self.floor]))
        z = float(self.floor.center[0, 2]) if len(self.floor) else 0.0   # bounds: their floor
        return dataclasses.replace(self, ground_z_ned=z, ground_mode="file", floor=geo.PrimArrays.empty())

    def ground_clearance_ned(self, p_ned: np.ndarray) -> float:
        """Height of p above the ground (m, negative below); inf without a ground."""
        if self.ground_z_ned is None:
            return float("inf")
        return float(self.ground_z_ned - np.asarray(p_ned, float)[2])

    def clearance_ned(self, p_ned: np.ndarray) -> float:
        """Distance from a point to the nearest obstacle surface (negative inside); inf if empty.
        The ground is not an obstacle here (the vehicle stands on it): see ground_clearance_ned."""
        c = self.clearances_ned(p_ned)
        return float(np.min(c)) if len(c) else float("inf")

    def clearances_ned(self, p_ned: np.ndarray) -> np.ndarray:
        """Exact distance to each obstacle surface: cylinders, spheres, then `prims` in order."""
        p = np.ascontiguousarray(p_ned, dtype=float).reshape(3)
        pr = self.prims
        return np.concatenate([
            geo.cylinder_distances(p, self.cyl_point_ned, self.cyl_axis_ned, self.cyl_radius),
            geo.sphere_distances(p, self.sph_center_ned, self.sph_radius),
            geo.prim_distances(p, pr.kind, pr.center, pr.axes, pr.half, pr.radius)])

    def label(self, i: int) -> str:
        """What item i of `clearances_ned` is, for messages (e.g. 'box obstacles[4]')."""
        ncyl, nsph = len(self.cyl_radius), len(self.sph_radius)
        if i < ncyl:
            return f"cylinder obstacles[{self.cyl_index[i]}]"
        if i < ncyl + nsph:
            k = int(self.sph_index[i - ncyl])
            return f"sphere obstacles[{k}]" if k >= 0 else "a sensed voxel"
        return self.prims.label[i - ncyl - nsph]

    def nearest(self, p_ned: np.ndarray) -> dict | None:
        """The obstacle whose surface is nearest p (the ground not among them): its index in
        clearances_ned's order, label, where it is (map frame: the point of a cylinder's axis
        nearest p, a sphere's or a primitive's centre, a plane's point) and the clearance."""
        c = self.clearances_ned(p_ned)
        if not len(c):
            return None
        i = int(np.argmin(c))
        ncyl, nsph = len(self.cyl_radius), len(self.sph_radius)
        p = np.asarray(p_ned, float)
        if i < ncyl:
            a = self.cyl_axis_ned[i]
            where = self.cyl_point_ned[i] + float((p - self.cyl_point_ned[i]) @ a) * a
        elif i < ncyl + nsph:
            where = self.sph_center_ned[i - ncyl]
        else:
            where = self.prims.center[i - ncyl - nsph]
        return {"index": i, "label": self.label(i), "at_map": [round(float(x), 3) for x in self.to_map_frame(where)],
                "clearance_m": round(float(c[i]), 3)}

    def to_map_frame(self, v_ned: np.ndarray) -> np.ndarray:
        return frames.ned_to_map(v_ned, self.frame)

    def from_map_frame(self, v_map: np.ndarray) -> np.ndarray:
        return frames.map_to_ned(v_map, self.frame)


def empty_map(frame: str = "ENU") -> ObstacleMap:
    z3, z = np.zeros((0, 3)), np.zeros(0)
    zi = np.zeros(0, dtype=int)
    return ObstacleMap("<empty>", frame, z3, z3.copy(), z, z3.copy(), z.copy(), zi, zi.copy())


# --- builders (NED) shared with the importers --------------------------------------------------
def bounds_prims(lo_ned: np.ndarray, hi_ned: np.ndarray) -> geo.PrimArrays:
    """The faces of the free box [lo, hi] (NED) as inward-facing half-spaces, labelled by the
    NED face (`bounds north_min`...): (the five walls and ceiling, the floor)."""
    parts = []
    names = ("north", "east", "down")
    for k in range(3):
        e = np.zeros(3)
        e[k] = 1.0
        parts.append(plane_prim(lo_ned, e, f"bounds {names[k]}_min"))
        parts.append(plane_prim(hi_ned, -e, f"bounds {names[k]}_max"))
    return geo.PrimArrays.concat(parts[:5]), parts[5]


def _parse_ground(top: Fields, frame: str):
    """-> (ground_z_ned | None, mode)."""
    if not top.has("ground"):
        return None, "default"
    g = top.raw("ground")
    if g is None or g is False:
        return None, "off"
    if g is True:
        return 0.0, "file"
    z_map = GROUND.read(top.mapping("ground"))["z"]
    # the ground's height along the map's vertical axis, to NED z (ENU up -> NED down, in frames)
    return float(frames.map_to_ned(np.array([0.0, 0.0, z_map]), frame)[2]), "file"


def _parse_bounds(top: Fields, frame: str):
    if not top.has("bounds") or top.raw("bounds") is None:
        return None
    b = top.raw("bounds")
    if isinstance(b, dict):
        ext = BOUNDS.read(top.mapping("bounds"))["extents"]
        key = "bounds.extents"
    else:
        ext = dataclasses.replace(BOUNDS["extents"], name="bounds").read(top)   # the list form
        key = "bounds"
    lo_m, hi_m = ext[0::2], ext[1::2]
    for k in range(3):
        if not hi_m[k] > lo_m[k]:
            raise ConfigError(top.file, key, f"empty bounds: {BOUND_FACES[2 * k + 1]} = {hi_m[k]} must be "
                              f"> {BOUND_FACES[2 * k]} = {lo_m[k]}")
    a, c = frames.map_to_ned(lo_m, frame), frames.map_to_ned(hi_m, frame)
    return np.stack([np.minimum(a, c), np.maximum(a, c)])


def parse_map(doc: dict, path: str) -> ObstacleMap:
    top = Fields(doc, path)
    version = top.raw("version")
    if version not in MAP_VERSIONS or isinstance(version, bool):
        top.fail("version", f"unsupported map format version {version!r}; this release reads "
                 f"{', '.join(map(str, MAP_VERSIONS))}")
    if version >= 2:
        MAP.check_keys(top)
    frame = MAP.get(top, "frame")
    items = MAP.get(top, "obstacles", required=version < 2)
    types = OBSTACLE_TYPES_2 if version >= 2 else OBSTACLE_TYPES
    cp, ca, cr, sc, sr, ci, si, prims = [], [], [], [], [], [], [], []
    for i, item in enumerate(items):
        f = Fields(item, path, f"obstacles[{i}]")
        kind = f.string("type")
        if kind not in types:
            f.fail("type", f"unknown obstacle type {kind!r}; known types (format {version}): {', '.join(types)}")
        T = OBSTACLES[kind]
        if version >= 2:
            T.check_keys(f)
        label = f"{kind} obstacles[{i}]"
        if kind == "cylinder":
            point, axis, radius = T.get(f, "point"), T.get(f, "axis"), T.get(f, "radius")
            cp.append(frames.map_to_ned(point, frame))
            a = frames.map_to_ned(axis, frame)
            ca.append(a / np.linalg.norm(a))
            cr.append(radius)
            ci.append(i)
        elif kind == "sphere":
            center, radius = T.get(f, "center"), T.get(f, "radius")
            sc.append(frames.map_to_ned(center, frame))
            sr.append(radius)
            si.append(i)
        else:                                   # a registered primitive's own parser
            prims.append(by_type(kind)[1](f, frame, label))
    ground_z, ground_mode = _parse_ground(top, frame) if version >= 2 else (None, "default")
    bounds = _parse_bounds(top, frame) if version >= 2 else None
    floor = geo.PrimArrays.empty()
    if bounds is not None:
        walls, floor = bounds_prims(bounds[0], bounds[1])
        prims.append(walls)
        floor, extra = resolve_floor(floor, ground_mode, ground_z)
        prims.append(extra)
    return ObstacleMap(
        path=str(path), frame=frame,
        cyl_point_ned=np.array(cp).reshape(-1, 3), cyl_axis_ned=np.array(ca).reshape(-1, 3),
        cyl_radius=np.array(cr, dtype=float), sph_center_ned=np.array(sc).reshape(-1, 3),
        sph_radius=np.array(sr, dtype=float),
        cyl_index=np.array(ci, dtype=int), sph_index=np.array(si, dtype=int),
        prims=geo.PrimArrays.concat(prims), ground_z_ned=ground_z, ground_mode=ground_mode,
        bounds_ned=bounds, version=int(version), floor=floor,
    )


def resolve_floor(floor: geo.PrimArrays, ground_mode: str, ground_z: float | None):
    """The bounds' floor face -> (kept aside for `with_ground_default`, added to the obstacles).
    A ground at or above the floor supersedes it; turned off or below it, the floor is a wall."""
    if ground_mode == "default":
        return floor, geo.PrimArrays.empty()
    if ground_mode == "file" and ground_z <= float(floor.center[0, 2]) + 1e-9:
        return geo.PrimArrays.empty(), geo.PrimArrays.empty()
    return geo.PrimArrays.empty(), floor


def check_point_free(m: ObstacleMap, p_map: np.ndarray, file: str, field: str, margin: float = 0.0) -> None:
    """Refuse a point (in the map's frame) inside an obstacle (or within `margin` of it), below
    the ground, or outside the bounds."""
    p_ned = m.from_map_frame(p_map)
    pts = list(map(float, p_map))
    if m.bounds_ned is not None:
        lo, hi = m.bounds_ned
        if np.any(p_ned < lo) or np.any(p_ned > hi):
            raise ConfigError(file, field, f"point {pts} is outside the bounds of {m.path} "
                              f"(NED {lo.tolist()} to {hi.tolist()})")
    h = m.ground_clearance_ned(p_ned)
    if h < 0.0:
        raise ConfigError(file, field, f"point {pts} is {-h:.3f} m below the ground of {m.path}")
    c = m.clearances_ned(p_ned)
    if len(c) and float(np.min(c)) <= margin:
        i = int(np.argmin(c))
        raise ConfigError(file, field, f"point {pts} is inside {m.label(i)} of "
                          f"{m.path} (clearance {float(c[i]):.3f} m, margin {margin} m)")
