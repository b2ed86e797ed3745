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

CEILING_ABOVE_M = 1.5    # over the highest of the flight's given points (start, via, goal): the
#                          vehicle's centre stays a margin (0.75 m) under it, so within 0.75 m of the
#                          heights it scans. At 2.0 a U-trap flight that replanned its way out for
#                          106 s passed 0.27 m in truth under the lid 1.5 m over the scan height.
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
