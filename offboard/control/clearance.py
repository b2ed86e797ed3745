"""The law's clearance (surface distance to the nearest grown surface, the ground included) at a
point, along a segment and at many points, compiled over an ObstacleSet's two indexes: one call
per question, not one per sample (the route follower asks ~100 of them in an update; through
the indexes' Python wrappers that cost 3-13 ms a tenth of a second, beside a sensed map's refit).

The same arithmetic as sampling with `ObstacleSet.nearby` and `nearby_prims`, bit for bit
(tests/control/test_clearance.py): the queries are the indexes' own kernels."""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .spatial import query_index, query_prims

_OPT = dict(cache=True, nogil=True)


@njit(**_OPT)
def _at(p, reach, I, P):
    best = math.inf
    _, _, c_cyl, c_sph = query_index(p, reach, *I)
    for c in c_cyl:
        best = min(best, c)
    for c in c_sph:
        best = min(best, c)
    if P[0].shape[0] > 0:
        _, c_pr = query_prims(p, reach, *P)
        for c in c_pr:
            best = min(best, c)
    return best


@njit(**_OPT)
def _point(a, u, s, L):
    t = min(s, L)
    q = np.empty(3)
    for i in range(3):
        q[i] = a[i] + t * u[i]
    return q


@njit(**_OPT)
def _segment_clear(a, u, L, step, need, reach, I, P):
    s = 0.0
    while True:
        reach = max(reach, need + 2 * step)
        c = _at(_point(a, u, s, L), reach, I, P)
        if c < need:
            return False
        if s >= L:
            return True
        s += max(step, 0.5 * ((c if math.isfinite(c) else reach) - need))


@njit(**_OPT)
def _segment_clearance(a, u, L, step, reach, I, P):
    s, best = 0.0, math.inf
    while True:
        c = _at(_point(a, u, s, L), reach, I, P)
        best = min(best, c)
        if s >= L:
            return best
        lo = min(c, reach)
        ref = best if math.isfinite(best) else 0.5 * reach
        s += max(step, 0.5 * (lo - ref))


@njit(**_OPT)
def _points(pts, reach, I, P):
    out = np.empty(pts.shape[0])
    for n in range(pts.shape[0]):
        out[n] = _at(pts[n].copy(), reach, I, P)
    return out


def _args(obs) -> tuple:
    return obs.index.args, obs.prim_index.args


def at(obs, p_ned, reach: float) -> float:
    """The law's surface distance from p to the nearest grown surface, inf beyond `reach`."""
    return float(_at(np.asarray(p_ned, float).reshape(3).copy(), float(reach), *_args(obs)))


def at_points(obs, pts_ned, reach: float) -> np.ndarray:
    """`at` for each of the points (N, 3)."""
    pts = np.ascontiguousarray(np.asarray(pts_ned, float).reshape(-1, 3))
    return _points(pts, float(reach), *_args(obs))


def _line(a, b):
    a, b = np.asarray(a, float).reshape(3).copy(), np.asarray(b, float).reshape(3)
    L = float(np.linalg.norm(b - a))
    return a, ((b - a) / L if L > 0.0 else np.zeros(3)), L


def segment_clear(obs, a, b, step: float, need: float, reach: float) -> bool:
    """Whether every sample of a -> b (sphere-traced: planner.segment_law_clear) is `need` clear."""
    a, u, L = _line(a, b)
    if L <= 0.0:
        return at(obs, a, reach) >= need
    return bool(_segment_clear(a, u, L, float(step), float(need), float(reach), *_args(obs)))


def segment_clearance(obs, a, b, step: float, reach: float) -> float:
    """The smallest clearance along a -> b as planner.segment_law_clearance samples it."""
    a, u, L = _line(a, b)
    if L <= 0.0:
        return at(obs, a, reach)
    return float(_segment_clearance(a, u, L, float(step), float(reach), *_args(obs)))


def warm_up(obs) -> None:
    """Compile (or load) every entry point before any loop is timed: a first call in flight
    loaded its cache in ~40 ms."""
    at(obs, np.zeros(3), 1.0)
    at_points(obs, np.zeros((1, 3)), 1.0)
    segment_clear(obs, np.zeros(3), np.ones(3), 0.1, 0.05, 2.0)
    segment_clearance(obs, np.zeros(3), np.ones(3), 0.1, 2.0)
