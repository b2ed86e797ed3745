"""What a planar range sensor cannot see: everything above and below the height it scans. Below is
covered (its objects are columns from the ground, docs/SENSING.md); above is not. With the planar
sensor alone the law gets a ceiling over the flight's heights, so it does not climb into space
nothing has looked at: without it, the U-trap's lid and the courtyard's top were met in the
bundled simulator (the law went up along a wall the sensor saw, into what it did not)."""
from __future__ import annotations

import dataclasses

import numpy as np

from .. import geometry as geo
from ..config.maps import ObstacleMap, plane_prim

CEILING_ABOVE_M = 2.0    # over the highest of the flight's given points (start, via, goal)
NAME = "unseen above (planar sensor)"


def with_unseen_ceiling(m: ObstacleMap, points_ned, above_m: float = CEILING_ABOVE_M) -> ObstacleMap:
    """`m` with a horizontal plane `above_m` over the highest of points_ned (NED: the least z),
    free space below it. Nothing to add without points."""
    pts = [np.asarray(p, float) for p in points_ned if p is not None]
    if not pts:
        return m
    z_top = min(float(p[2]) for p in pts) - float(above_m)
    lid = plane_prim(np.array([0.0, 0.0, z_top]), np.array([0.0, 0.0, 1.0]), NAME)
    return dataclasses.replace(m, prims=geo.PrimArrays.concat([m.prims, lid]))
