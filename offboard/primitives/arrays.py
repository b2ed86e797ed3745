"""The kinded obstacle primitives of a map, packed (`PrimArrays`; docs/OBSTACLES.md): kind (N,)
int64 (a primitive's code, offboard/primitives/registry.py), center (N,3), axes (N,3,3) (columns =
the local axes in the caller's frame), half (N,3), radius (N,), label (N,) for messages."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PrimArrays:
    """The primitives, packed (see the module docstring). `label[i]` names item i for
    messages (e.g. 'box obstacles[3]', 'ground', 'bounds xmin')."""
    kind: np.ndarray
    center: np.ndarray
    axes: np.ndarray
    half: np.ndarray
    radius: np.ndarray
    label: tuple = ()

    def __len__(self) -> int:
        return int(self.kind.shape[0])

    @classmethod
    def empty(cls) -> "PrimArrays":
        return cls(np.zeros(0, np.int64), np.zeros((0, 3)), np.zeros((0, 3, 3)), np.zeros((0, 3)),
                   np.zeros(0), ())

    @classmethod
    def concat(cls, parts: list) -> "PrimArrays":
        parts = [p for p in parts if len(p)]
        if not parts:
            return cls.empty()
        return cls(np.concatenate([p.kind for p in parts]).astype(np.int64),
                   np.concatenate([p.center for p in parts]), np.concatenate([p.axes for p in parts]),
                   np.concatenate([p.half for p in parts]), np.concatenate([p.radius for p in parts]),
                   tuple(x for p in parts for x in p.label))

    def select(self, keep: np.ndarray) -> "PrimArrays":
        keep = np.asarray(keep, bool)
        return PrimArrays(self.kind[keep], self.center[keep], self.axes[keep], self.half[keep],
                          self.radius[keep], tuple(l for l, k in zip(self.label, keep) if k))


def prim(kind: int, center_ned, axes_ned, half, radius, label: str) -> PrimArrays:
    """One primitive as a PrimArrays of length 1."""
    return PrimArrays(np.array([kind], np.int64), np.asarray(center_ned, float).reshape(1, 3),
                      np.asarray(axes_ned, float).reshape(1, 3, 3),
                      np.asarray(half, float).reshape(1, 3), np.array([float(radius)]), (label,))
