"""The compiled clearance queries (offboard/control/clearance.py) give exactly what sampling the
obstacle set's own queries gives: the reference below is the plain loop over `nearby` and
`nearby_prims` (the route planner's and follower's former code)."""
import math

import numpy as np
import pytest

from offboard import geometry as geo
from offboard.control import clearance
from offboard.control.obstacles import ObstacleSet


def _ref_at(obs, p, reach):
    _, _, c_cyl, c_sph = obs.nearby(p, reach)
    best = min([math.inf, *c_cyl.tolist(), *c_sph.tolist()])
    if len(obs.pr_kind):
        _, c_pr = obs.nearby_prims(p, reach)
        if len(c_pr):
            best = min(best, float(c_pr.min()))
    return best


def _ref_segment_clear(obs, a, b, step, need, reach):
    L = float(np.linalg.norm(b - a))
    if L <= 0.0:
        return _ref_at(obs, a, reach) >= need
    u, s = (b - a) / L, 0.0
    while True:
        reach = max(reach, need + 2 * step)
        c = _ref_at(obs, a + min(s, L) * u, reach)
        if c < need:
            return False
        if s >= L:
            return True
        s += max(step, 0.5 * ((c if math.isfinite(c) else reach) - need))


def _ref_segment_clearance(obs, a, b, step, reach):
    L = float(np.linalg.norm(b - a))
    if L <= 0.0:
        return _ref_at(obs, a, reach)
    u, s, best = (b - a) / L, 0.0, math.inf
    while True:
        c = _ref_at(obs, a + min(s, L) * u, reach)
        best = min(best, c)
        if s >= L:
            return best
        lo = min(c, reach)
        ref = best if math.isfinite(best) else 0.5 * reach
        s += max(step, 0.5 * (lo - ref))


def _world(rng, n_cyl, n_sph, n_box):
    cp = np.column_stack([rng.uniform(-10, 10, (n_cyl, 2)), np.zeros(n_cyl)])
    ca = np.tile([0.0, 0.0, 1.0], (n_cyl, 1))
    sc = rng.uniform(-10, 10, (n_sph, 3))
    kind = np.full(n_box, geo.BOX, np.int64)
    th = rng.uniform(0, math.pi, n_box)
    axes = np.zeros((n_box, 3, 3))
    axes[:, 0, 0], axes[:, 1, 0], axes[:, 0, 1], axes[:, 1, 1], axes[:, 2, 2] = (
        np.cos(th), np.sin(th), -np.sin(th), np.cos(th), 1.0)
    prims = geo.PrimArrays(kind, rng.uniform(-10, 10, (n_box, 3)) * [1, 1, 0.3], axes,
                           rng.uniform(0.1, 1.0, (n_box, 3)), rng.uniform(0, 0.3, n_box) * (rng.random(n_box) < 0.5),
                           ("box",) * n_box)
    return ObstacleSet(cp, ca, rng.uniform(0.2, 0.6, n_cyl), sc, rng.uniform(0.2, 1.0, n_sph), prims,
                       ground_z_ned=0.0)


@pytest.mark.parametrize("sizes", [(0, 0, 0), (3, 2, 4), (40, 30, 60)])   # brute force and gridded
def test_compiled_clearances_are_the_sampled_ones_bit_for_bit(sizes):
    rng = np.random.default_rng(sum(sizes))
    obs = _world(rng, *sizes)
    for _ in range(60):
        a = rng.uniform(-11, 11, 3) * [1, 1, 0.3] - [0, 0, 1.5]
        b = a + rng.uniform(-8, 8, 3) * [1, 1, 0.2]
        reach = float(rng.choice([1.0, 2.0, 5.0]))
        assert clearance.at(obs, a, reach) == _ref_at(obs, a, reach)
        for step, need in ((0.1, 0.05), (0.1, 0.3), (0.25, -0.1)):
            assert clearance.segment_clear(obs, a, b, step, need, 2.0) == _ref_segment_clear(obs, a, b, step, need, 2.0)
        assert clearance.segment_clearance(obs, a, b, 0.1, 2.0) == _ref_segment_clearance(obs, a, b, 0.1, 2.0)
    pts = rng.uniform(-11, 11, (50, 3)) * [1, 1, 0.2]
    np.testing.assert_array_equal(clearance.at_points(obs, pts, 5.0), [_ref_at(obs, q, 5.0) for q in pts])
    assert clearance.segment_clear(obs, pts[0], pts[0], 0.1, 0.0, 2.0) == (_ref_at(obs, pts[0], 2.0) >= 0.0)


def test_a_segment_through_a_trunk_is_not_clear_and_beside_it_is():
    obs = ObstacleSet(np.zeros((1, 3)), np.array([[0.0, 0.0, 1.0]]), np.array([0.5]), np.zeros((0, 3)), np.zeros(0))
    assert not clearance.segment_clear(obs, np.array([-3.0, 0.0, -1.0]), np.array([3.0, 0.0, -1.0]), 0.1, 0.05, 2.0)
    assert clearance.segment_clear(obs, np.array([-3.0, 1.0, -1.0]), np.array([3.0, 1.0, -1.0]), 0.1, 0.05, 2.0)
    c = clearance.segment_clearance(obs, np.array([-3.0, 1.0, -1.0]), np.array([3.0, 1.0, -1.0]), 0.01, 2.0)
    assert abs(c - 0.5) < 0.02            # the law's surface: 1 m from the axis, radius 0.5
