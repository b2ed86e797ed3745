"""How well the on-board map's objects fit what they stand for (docs/SENSING.md, "Objects").

Voxelizes random trunks (0.15-0.5 m in radius, seen whole, as half or as a third of their outline)
and square blocks (0.6-2 m, one, two or four faces seen, some rotated) at the map's 0.2 m, fits
them with offboard/sense/objects.fit, and prints against the true outline:
  understate: how far a true surface point lies outside the fit (what the law would not see);
  overstate:  how far the fit reaches beyond the true surface (room taken from a gap).
once with every footprint a box (the fit before rounding) and once as flown (round footprints
as upright capsules).  Run: .venv/bin/python scripts/sensed_shape_study.py [--trials N]
"""
from __future__ import annotations

import argparse
import math

import numpy as np

from offboard.sense import objects

H = 0.2


def _voxels(outline: np.ndarray) -> np.ndarray:
    keys = {(int(np.floor(x / H)), int(np.floor(y / H)), k) for x, y in outline for k in range(-20, 0)}
    return np.array(sorted(keys))


def _signed_distance(prims, p: np.ndarray) -> np.ndarray:
    """2-D signed distance of points (N, 2) to the union of the fitted shapes' footprints."""
    best = np.full(len(p), np.inf)
    for c, half, r, A in zip(prims.center, prims.half, prims.radius, prims.axes):
        q = np.abs((p - c[:2]) @ A[:2, :2]) - half[:2]
        d = np.linalg.norm(np.maximum(q, 0.0), axis=-1) + np.minimum(q.max(axis=-1), 0.0) - r
        best = np.minimum(best, d)
    return best


def trunks(trials: int, rng) -> tuple[list, list]:
    under, over = [], []
    for _ in range(trials):
        r, c = rng.uniform(0.15, 0.5), rng.uniform(0.0, 1.0, 2)
        a0, span = rng.uniform(0, 2 * math.pi), rng.choice([math.pi, 2 * math.pi, 2.0, 4.0])
        ang = np.linspace(a0, a0 + span, 100)
        outline = c + r * np.column_stack([np.cos(ang), np.sin(ang)])
        prims = objects.fit(_voxels(outline), H, ground_z_ned=0.0)
        under.append(float(_signed_distance(prims, outline).max()))
        reach = []
        for t in np.linspace(0, 2 * math.pi, 24, endpoint=False):
            ts = np.linspace(r, r + 0.7, 141)
            inside = _signed_distance(prims, c + ts[:, None] * np.array([math.cos(t), math.sin(t)])) <= 0
            reach.append(ts[inside].max() - r if inside.any() else 0.0)
        over.append(max(reach))
    return under, over


def blocks(trials: int, rng) -> tuple[list, int]:
    under, rounded = [], 0
    for _ in range(trials):
        s, c = rng.uniform(0.3, 1.0), rng.uniform(0.0, 1.0, 2)
        th = rng.choice([0.0, rng.uniform(0, math.pi / 2)])
        R = np.array([[math.cos(th), -math.sin(th)], [math.sin(th), math.cos(th)]])
        t = np.linspace(-s, s, 60)
        faces = [np.column_stack([t, np.full(60, -s)]), np.column_stack([np.full(60, s), t]),
                 np.column_stack([t, np.full(60, s)]), np.column_stack([np.full(60, -s), t])]
        outline = c + np.concatenate(faces[:rng.choice([1, 2, 4])]) @ R.T
        prims = objects.fit(_voxels(outline), H, ground_z_ned=0.0)
        rounded += int((prims.radius > objects.SHRINK_FLOOR * H + 1e-9).any())
        under.append(float(_signed_distance(prims, outline).max()))
    return under, rounded


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=150)
    n = ap.parse_args().trials
    flown = objects._rounded
    for name, rounding in (("boxes only", lambda cells, h, c, half: (c, half, 0.0)), ("as flown", flown)):
        objects._rounded = rounding
        u, o = trunks(n, np.random.default_rng(1))
        bu, nr = blocks(n, np.random.default_rng(2))
        print(f"{name:10s} trunks: understate max {max(u):.3f} p90 {np.percentile(u, 90):.3f} m;"
              f" overstate median {np.median(o):.3f} p90 {np.percentile(o, 90):.3f} max {max(o):.3f} m |"
              f" blocks: understate max {max(bu):.3f} p90 {np.percentile(bu, 90):.3f} m, rounded {nr}/{n}")
    objects._rounded = flown


if __name__ == "__main__":
    main()
