"""What one obstacle primitive declares (`Primitive`), each part used by one consumer:

  part              consumer                                          form
  distance          map clearances, route grid, certificate, raycast  njit (p, o, A, h, r) -> exact signed m
  collision         the simulator's collision check (sim/world.py)    njit, same signature (default: distance)
  law_surface       the law's compiled kernel (control/kernels.py)    njit (P, c, A, h, r, off, kappa) -> (s, d)
  law_distance      the law's spatial index (control/spatial.py)      njit (p, c, A, h, r, off, kappa) -> s
  law_surface_ref   the law's numpy reference (control/primitives.py) numpy, vectorized over N rows
  law_offset        the law's arrays (control/obstacles.py)           numpy (half, kappa) -> (N,), or None: 0
  inflate           the law's grown copy (ObstacleSet.from_map)       numpy (center, axes, half, radius, k)
  bounding_radius   route grid, raycast, viewer                       numpy (half, radius) -> (N,), inf: unbounded
  schemas           the map loader (config/maps.py)                   ((Table, parse), ...) one per map `type`
  mesh              the viewer (viewer/meshes.py)                     (m, idx, lo, hi) -> MeshGroup(s) | None
  plot              the matplotlib figures (offboard/plots.py)        (m, ax3d, ax_top, c, A, h, r) -> bool drawn

`s` is the jet (value, first, second time derivative) of the law's smooth surface distance (a
lower bound of the true distance, never above it) and `d` the vector jet of the unit direction
toward the surface (minus the gradient of s); offboard/control/primitives.py has the steering
term built on them. P is the position jet ((p), (p'), (p'')) as 3-tuples; c, h 3-tuples; A the
3x3 axes array (columns: local axes, NED).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable


@dataclass(frozen=True)
class Primitive:
    name: str
    kind: int                         # the code in PrimArrays.kind: declared here, once
    doc: str
    distance: Callable
    law_surface: Callable
    law_distance: Callable
    law_surface_ref: Callable
    inflate: Callable
    bounding_radius: Callable
    schemas: tuple = ()
    mesh: Callable | None = None
    plot: Callable | None = None
    collision: Callable | None = None
    law_offset: Callable | None = None
    grid_indexed: bool = False        # the law's index may grid it by |h| + r + offset (s >= |p - c| - that)
    unbounded: bool = False           # bounding_radius is inf (a half-space)

    @property
    def collision_distance(self) -> Callable:
        return self.distance if self.collision is None else self.collision

    @property
    def types(self) -> tuple[str, ...]:
        """The map file's `type:` names that load into this primitive."""
        return tuple(t.name.split()[-1] for t, _ in self.schemas)
