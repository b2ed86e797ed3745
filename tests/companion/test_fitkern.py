"""The compiled parts of the sensed objects' fit (offboard/sense/fitkern.py) against references
written the plain way (scipy.ndimage for components, numpy's eigh and lstsq for axes and circles)."""
import math

import numpy as np
import pytest
from scipy import ndimage

from offboard.sense import fitkern

H = 0.2


def _random_slab(rng):
    ni, nj, nz = (int(v) for v in rng.integers(1, 25, 3))
    return rng.random((ni, nj, min(nz, 3))) < rng.uniform(0.02, 0.5)


def test_slab_components_match_scipy_labels_boxes_cells_and_heights():
    rng = np.random.default_rng(7)
    for _ in range(300):
        sub = _random_slab(rng)
        occ2 = sub.any(axis=2)
        lab, n = ndimage.label(occ2, structure=np.ones((3, 3), bool))
        comp, cells, off = fitkern.slab_components(np.ascontiguousarray(sub))
        assert len(comp) == n
        first = np.argmax(sub, axis=2)
        last = sub.shape[2] - 1 - np.argmax(sub[:, :, ::-1], axis=2)
        for c, sl in enumerate(ndimage.find_objects(lab)):
            mine = lab == c + 1
            assert tuple(comp[c, :4]) == (sl[0].start, sl[0].stop, sl[1].start, sl[1].stop)
            assert comp[c, 4] == mine.sum() == off[c + 1] - off[c]
            np.testing.assert_array_equal(cells[off[c]:off[c + 1]], np.argwhere(mine))   # raster order
            assert comp[c, 5] == first[mine].min() and comp[c, 6] == last[mine].max()


def _axis_reference(cells):
    xy = (cells + 0.5) * H
    w, v = np.linalg.eigh(np.cov((xy - xy.mean(axis=0)).T))
    return v[:, 1], w


def test_rectangles_lie_on_the_principal_axis_and_cover_every_cell():
    rng = np.random.default_rng(11)
    checked = 0
    for _ in range(400):
        cells = np.unique(rng.integers(0, 14, (int(rng.integers(3, 40)), 2)), axis=0).astype(np.int64)
        rows = fitkern.rectangles(cells, H, 0.0, 0)           # min_fill 0: one rectangle, no split
        assert rows.shape == (1, 6)
        u_ref, w = _axis_reference(cells)
        u = rows[0, 2:4]
        assert u[0] > 0 or (u[0] == 0 and u[1] > 0)               # the sign convention
        assert abs(math.hypot(*u) - 1.0) < 1e-12
        if w[1] - w[0] > 1e-6 * max(w[1], 1e-12):                 # a well-defined axis
            assert abs(abs(u @ u_ref) - 1.0) < 1e-9
            checked += 1
        centre, half = rows[0, 0:2], rows[0, 4:6]
        wv = np.array([-u[1], u[0]])
        d = (cells + 0.5) * H - centre                             # every cell's square inside
        assert np.all(np.abs(d @ u) + 0.5 * H * (abs(u[0]) + abs(u[1])) <= half[0] + 1e-9)
        assert np.all(np.abs(d @ wv) + 0.5 * H * (abs(wv[0]) + abs(wv[1])) <= half[1] + 1e-9)
    assert checked > 300


def test_an_l_shaped_wall_splits_into_two_rectangles_and_a_diagonal_stays_one():
    ell = np.array([[i, 0] for i in range(12)] + [[0, j] for j in range(1, 12)], np.int64)
    rows = fitkern.rectangles(ell, H, 0.45, 3)
    assert len(rows) >= 2
    assert sum(r[4] * r[5] * 4 for r in rows) < 0.6 * (12 * H) ** 2      # far less than the L's box
    diag = np.array([[i, i] for i in range(12)], np.int64)
    rows = fitkern.rectangles(diag, H, 0.45, 3)
    assert len(rows) == 1 and abs(abs(rows[0, 2]) - math.sqrt(0.5)) < 1e-12


def _inside(rows, pt):
    """Rows of `rectangles` whose rectangle holds the point (north, east), m."""
    hits = []
    for r in rows:
        d, u = np.asarray(pt) - r[0:2], r[2:4]
        w = np.array([-u[1], u[0]])
        if abs(d @ u) <= r[4] and abs(d @ w) <= r[5]:
            hits.append(r)
    return hits


def test_a_corridors_walls_are_cut_apart_and_no_rectangle_fills_the_corridor():
    # corridor_turn's first scan: a back wall and the two side walls 3 m apart, one component
    # (they meet at the corners). The median along the walls never parted the two sides: a
    # rectangle at the split depth spanned the corridor, with the vehicle inside it.
    u_shape = np.array([[0, j] for j in range(16)] + [[i, 0] for i in range(1, 30)]
                       + [[i, 15] for i in range(1, 30)], np.int64)
    rows = fitkern.rectangles(u_shape, H, 0.45, 3)
    for i in range(3, 30):                                       # along the corridor's middle
        assert not _inside(rows, ((i + 0.5) * H, 7.5 * H)), (i, rows)
    assert all(r[5] < 2 * H or r[4] < 2 * H for r in rows)       # each rectangle is one wall's
    two = np.array([[i, 0] for i in range(20)] + [[i, 12] for i in range(20)], np.int64)
    rows = fitkern.rectangles(two, H, 0.45, 0)                   # at any depth, even none
    assert len(rows) == 2 and not _inside(rows, (10 * H, 6 * H))
    thick = np.array([[i, j] for i in range(20) for j in (0, 1, 3)], np.int64)   # one empty row:
    rows = fitkern.rectangles(thick, H, 0.45, 0)                 # fills enough, left whole
    assert len(rows) == 1


def test_an_outline_circle_finds_a_voxelized_trunk_and_refuses_a_line():
    for r_m in (0.3, 0.5, 0.9):
        rv = r_m / H
        cells = np.array([(i, j) for i in range(-8, 9) for j in range(-8, 9)
                          if math.hypot(i + 0.5 - 0.37, j + 0.5 + 0.21) <= rv], np.int64) + 40
        m, cn, ce, r_fit, rms_disc, rms_box, r_cover = fitkern.outline_circle(cells, H, 8.0, 8.0, 1.0, 1.0)
        assert m >= 5
        assert abs(cn - (40 * H + 0.37 * H)) < 0.5 * H and abs(ce - (40 * H - 0.21 * H)) < 0.5 * H
        assert abs(r_fit - (r_m - 0.5 * H)) < 0.5 * H            # through the outline cells' centres
        assert rms_disc < 0.5 * H and r_cover >= r_fit
    line = np.array([[i, 3] for i in range(10)], np.int64)
    assert fitkern.outline_circle(line, H, 1.0, 0.7, 1.0, 0.1)[0] == 0    # collinear: no circle


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_outline_circle_is_the_least_squares_circle(seed):
    rng = np.random.default_rng(seed)
    cells = np.unique(rng.integers(0, 9, (30, 2)), axis=0).astype(np.int64)
    m, cn, ce, r_fit, *_ = fitkern.outline_circle(cells, H, 0.9, 0.9, 0.9, 0.9)
    g = np.zeros((11, 11), bool)
    g[cells[:, 0] + 1, cells[:, 1] + 1] = True
    rim = g.copy()
    rim[1:-1, 1:-1] &= ~(g[:-2, 1:-1] & g[2:, 1:-1] & g[1:-1, :-2] & g[1:-1, 2:])
    pts = (np.argwhere(rim) - 1 + 0.5) * H
    assert m == len(pts)
    sol = np.linalg.lstsq(np.column_stack([2 * pts, np.ones(len(pts))]), (pts * pts).sum(axis=1), rcond=None)[0]
    assert abs(cn - sol[0]) < 1e-9 and abs(ce - sol[1]) < 1e-9
    assert abs(r_fit - math.sqrt(sol[2] + sol[0] ** 2 + sol[1] ** 2)) < 1e-9
