"""Obstacle map files, format version 1 (docs/CONTRACTS.md). Loaded into NED once, here."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .. import frames
from .errors import ConfigError
from .fields import Fields, read_yaml

MAP_VERSION = 1
OBSTACLE_TYPES = ("cylinder", "sphere")


@dataclass(frozen=True)
class ObstacleMap:
    """Obstacles in NED. Cylinders are infinite (point on axis, unit axis, radius)."""

    path: str
    frame: str
    cyl_point_ned: np.ndarray   # (N, 3)
    cyl_axis_ned: np.ndarray    # (N, 3), unit
    cyl_radius: np.ndarray      # (N,)
    sph_center_ned: np.ndarray  # (M, 3)
    sph_radius: np.ndarray      # (M,)
    cyl_index: np.ndarray = None  # (N,) index of each cylinder in the file's obstacle list
    sph_index: np.ndarray = None  # (M,) index of each sphere in the file's obstacle list

    @property
    def n_obstacles(self) -> int:
        return len(self.cyl_radius) + len(self.sph_radius)

    def clearance_ned(self, p_ned: np.ndarray) -> float:
        """Distance from a point to the nearest obstacle surface (negative inside); inf if empty."""
        return float(np.min(self.clearances_ned(p_ned))) if self.n_obstacles else float("inf")

    def clearances_ned(self, p_ned: np.ndarray) -> np.ndarray:
        """Distance to each obstacle surface, cylinders first then spheres."""
        p = np.asarray(p_ned, dtype=float)
        d = self.cyl_point_ned - p
        d_perp = d - np.sum(d * self.cyl_axis_ned, axis=1, keepdims=True) * self.cyl_axis_ned
        c_cyl = np.linalg.norm(d_perp, axis=1) - self.cyl_radius
        c_sph = np.linalg.norm(self.sph_center_ned - p, axis=1) - self.sph_radius
        return np.concatenate([c_cyl, c_sph])

    def to_map_frame(self, v_ned: np.ndarray) -> np.ndarray:
        return frames.ned_to_map(v_ned, self.frame)

    def from_map_frame(self, v_map: np.ndarray) -> np.ndarray:
        return frames.map_to_ned(v_map, self.frame)


def empty_map(frame: str = "ENU") -> ObstacleMap:
    z3, z = np.zeros((0, 3)), np.zeros(0)
    zi = np.zeros(0, dtype=int)
    return ObstacleMap("<empty>", frame, z3, z3.copy(), z, z3.copy(), z.copy(), zi, zi.copy())


def parse_map(doc: dict, path: str) -> ObstacleMap:
    top = Fields(doc, path)
    version = top.raw("version")
    if version != MAP_VERSION:
        top.fail("version", f"unsupported map format version {version!r}; this release reads {MAP_VERSION}")
    frame = top.string("frame", choices=frames.WORLD_FRAMES)
    items = top.raw("obstacles")
    if not isinstance(items, list):
        top.fail("obstacles", f"must be a list, got {type(items).__name__}")
    cp, ca, cr, sc, sr, ci, si = [], [], [], [], [], [], []
    for i, item in enumerate(items):
        f = Fields(item, path, f"obstacles[{i}]")
        kind = f.string("type")
        if kind == "cylinder":
            point = f.vector("point")
            axis = f.vector("axis", nonzero=True)
            radius = f.number("radius", positive=True)
            cp.append(frames.map_to_ned(point, frame))
            a = frames.map_to_ned(axis, frame)
            ca.append(a / np.linalg.norm(a))
            cr.append(radius)
            ci.append(i)
        elif kind == "sphere":
            center = f.vector("center")
            radius = f.number("radius", positive=True)
            sc.append(frames.map_to_ned(center, frame))
            sr.append(radius)
            si.append(i)
        else:
            f.fail("type", f"unknown obstacle type {kind!r}; known types: {', '.join(OBSTACLE_TYPES)}")
    return ObstacleMap(
        path=str(path), frame=frame,
        cyl_point_ned=np.array(cp).reshape(-1, 3), cyl_axis_ned=np.array(ca).reshape(-1, 3),
        cyl_radius=np.array(cr, dtype=float), sph_center_ned=np.array(sc).reshape(-1, 3),
        sph_radius=np.array(sr, dtype=float),
        cyl_index=np.array(ci, dtype=int), sph_index=np.array(si, dtype=int),
    )


def load_map(path: str | Path) -> ObstacleMap:
    """Read and validate a map file; raises ConfigError naming the file, obstacle index and field."""
    return parse_map(read_yaml(path), str(path))


def check_point_free(m: ObstacleMap, p_map: np.ndarray, file: str, field: str, margin: float = 0.0) -> None:
    """Refuse a point (in the map's frame) inside an obstacle (or within `margin` of it)."""
    c = m.clearances_ned(m.from_map_frame(p_map))
    if len(c) and float(np.min(c)) <= margin:
        i = int(np.argmin(c))
        ncyl = len(m.cyl_radius)
        which = (f"cylinder obstacles[{m.cyl_index[i]}]" if i < ncyl
                 else f"sphere obstacles[{m.sph_index[i - ncyl]}]")
        raise ConfigError(file, field, f"point {list(map(float, p_map))} is inside {which} of "
                          f"{m.path} (clearance {float(c[i]):.3f} m, margin {margin} m)")
