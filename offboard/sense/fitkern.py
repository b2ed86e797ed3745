"""Compiled parts of the objects' fit (offboard/sense/objects.py): the per-component arithmetic
that cost most of a depth frame's map update in numpy (small arrays, ~30 calls a frame).

`rectangles`: a component's oriented rectangles (principal axes, split along the long axis while
it fills too little of its box). `slab_components`: a slab's connected footprints and their
heights. `outline_circle`: the circle fitted to a footprint's outline. The same
arithmetic as the numpy code they replaced, to rounding (docs/SENSING.md, `objects.py`; figures
in docs/BENCHMARKS.md, "Sensing costs")."""
from __future__ import annotations

import math

import numpy as np
from numba import njit

_OPT = dict(cache=True, nogil=True)


@njit(**_OPT)
def _major_axis(sxx, sxy, syy):
    """The unit eigenvector of the larger eigenvalue of [[sxx, sxy], [sxy, syy]], sign fixed
    (first component > 0, or = 0 and second > 0). Ties (isotropic) give (0, 1), as LAPACK's
    eigh does for a diagonal matrix with equal entries."""
    if sxy == 0.0:
        if sxx > syy:
            ux, uy = 1.0, 0.0
        else:
            ux, uy = 0.0, 1.0
    else:
        lam = 0.5 * (sxx + syy) + math.sqrt(0.25 * (sxx - syy) ** 2 + sxy * sxy)
        ax, ay = lam - syy, sxy            # two forms of the same vector: take the better scaled
        bx, by = sxy, lam - sxx
        if ax * ax + ay * ay >= bx * bx + by * by:
            n = math.sqrt(ax * ax + ay * ay)
            ux, uy = ax / n, ay / n
        else:
            n = math.sqrt(bx * bx + by * by)
            ux, uy = bx / n, by / n
    if abs(ux) < 1e-12:                  # along an axis but for rounding: exactly on it
        ux, uy = 0.0, 1.0
    elif abs(uy) < 1e-12:
        ux, uy = 1.0, 0.0
    if ux < 0.0 or (ux == 0.0 and uy < 0.0):
        ux, uy = -ux, -uy
    return ux, uy


@njit(**_OPT)
def rectangles(cells, h, min_fill, max_depth):
    """(R, 6) rows (centre_n, centre_e, u_n, u_e, half_u, half_w) covering the cells (M, 2) int:
    the principal axes of the cells' centres, split at the median along u while a segment of
    more than 6 cells fills less than `min_fill` of its rectangle (at most `max_depth` times).
    A segment whose cells leave an empty band across it (wider than 1.5 voxels, either axis:
    after a split, two walls of a corridor side by side) is cut there instead, at any depth: the
    median along u never separates them, and their one rectangle filled the corridor between.
    A component is 8-connected, so only its splits' segments can have such a band.
    Rows in depth-first order, the lower half first."""
    m = cells.shape[0]
    xs = np.empty(m)
    ys = np.empty(m)
    for i in range(m):
        xs[i] = (cells[i, 0] + 0.5) * h
        ys[i] = (cells[i, 1] + 0.5) * h
    out = np.empty((m, 6))
    n_out = 0
    cap = m + 4 * max_depth + 4                      # a stack of segments [lo, hi) of xs/ys: one
    st_lo = np.empty(cap, np.int64)                  # pending sibling per level, and a level per
    st_hi = np.empty(cap, np.int64)                  # split (each takes a cell or more)
    st_d = np.empty(cap, np.int64)
    pw = np.empty(m)
    st_lo[0], st_hi[0], st_d[0] = 0, m, 0
    top = 1
    pu = np.empty(m)
    tx = np.empty(m)
    ty = np.empty(m)
    while top > 0:
        top -= 1
        lo, hi, depth = st_lo[top], st_hi[top], st_d[top]
        n = hi - lo
        cx = 0.0
        cy = 0.0
        for i in range(lo, hi):
            cx += xs[i]
            cy += ys[i]
        cx /= n
        cy /= n
        if n >= 3:
            sxx = 0.0
            sxy = 0.0
            syy = 0.0
            for i in range(lo, hi):
                dx, dy = xs[i] - cx, ys[i] - cy
                sxx += dx * dx
                sxy += dx * dy
                syy += dy * dy
            ux, uy = _major_axis(sxx / (n - 1), sxy / (n - 1), syy / (n - 1))
        else:
            ux, uy = 1.0, 0.0
        wx, wy = -uy, ux
        pad_u = 0.5 * h * (abs(ux) + abs(uy))
        pad_w = 0.5 * h * (abs(wx) + abs(wy))
        lo_u = lo_w = math.inf
        hi_u = hi_w = -math.inf
        for i in range(lo, hi):
            dx, dy = xs[i] - cx, ys[i] - cy
            a, b = dx * ux + dy * uy, dx * wx + dy * wy
            pu[i], pw[i] = a, b
            lo_u, hi_u, lo_w, hi_w = min(lo_u, a), max(hi_u, a), min(lo_w, b), max(hi_w, b)
        lo_u, hi_u, lo_w, hi_w = lo_u - pad_u, hi_u + pad_u, lo_w - pad_w, hi_w + pad_w
        area = (hi_u - lo_u) * (hi_w - lo_w)
        if n > 6 and n * h * h < min_fill * area:
            proj, cut, grow = pu, math.nan, 1
            best = 1.5                                   # voxels: an empty band this wide, or more
            for k in range(2):
                pk = pw if k == 0 else pu
                sk = np.sort(pk[lo:hi])
                step = h * ((abs(wx) + abs(wy)) if k == 0 else (abs(ux) + abs(uy)))
                for i in range(1, n):
                    if (sk[i] - sk[i - 1]) / step > best:
                        best, proj, cut, grow = (sk[i] - sk[i - 1]) / step, pk, 0.5 * (sk[i - 1] + sk[i]), 0
            if cut != cut and depth < max_depth:
                cut = np.median(pu[lo:hi])
            na = 0
            if cut == cut:
                for i in range(lo, hi):
                    if proj[i] <= cut:
                        na += 1
            if 0 < na < n:                       # a stable partition: the lower half first
                ia, ib = lo, lo + na
                for i in range(lo, hi):
                    if proj[i] <= cut:
                        tx[ia], ty[ia] = xs[i], ys[i]
                        ia += 1
                    else:
                        tx[ib], ty[ib] = xs[i], ys[i]
                        ib += 1
                for i in range(lo, hi):
                    xs[i], ys[i] = tx[i], ty[i]
                st_lo[top], st_hi[top], st_d[top] = lo + na, hi, depth + grow
                st_lo[top + 1], st_hi[top + 1], st_d[top + 1] = lo, lo + na, depth + grow
                top += 2
                continue
        mu, mw = 0.5 * (lo_u + hi_u), 0.5 * (lo_w + hi_w)
        out[n_out, 0] = cx + ux * mu + wx * mw
        out[n_out, 1] = cy + uy * mu + wy * mw
        out[n_out, 2], out[n_out, 3] = ux, uy
        out[n_out, 4], out[n_out, 5] = 0.5 * (hi_u - lo_u), 0.5 * (hi_w - lo_w)
        n_out += 1
    return out[:n_out]


@njit(**_OPT)
def slab_components(sub):
    """The 8-connected components of a slab's footprint, sub (ni, nj, nz) bool: a cell of the
    footprint is occupied in any layer. Components are numbered 0.. in raster order of their first
    cell (scipy.ndimage.label's order). Returns (comp (n, 7) int64 rows: i0, i1, j0, j1 (bounding
    box, stop exclusive), cells, highest layer, lowest layer; cells (M, 2) int64, component by
    component, each in raster order; off (n + 1,): component c's cells are cells[off[c]:off[c+1]])."""
    ni, nj, nz = sub.shape
    lab = np.full((ni, nj), -1, np.int64)
    occ = np.zeros((ni, nj), np.bool_)
    first = np.full((ni, nj), nz, np.int64)
    last = np.full((ni, nj), -1, np.int64)
    for i in range(ni):
        for j in range(nj):
            for k in range(nz):
                if sub[i, j, k]:
                    if not occ[i, j]:
                        occ[i, j] = True
                        first[i, j] = k
                    last[i, j] = k
    queue = np.empty(ni * nj, np.int64)
    comp = np.zeros((ni * nj, 7), np.int64)
    n = 0
    for i in range(ni):
        for j in range(nj):
            if not occ[i, j] or lab[i, j] >= 0:
                continue
            lab[i, j] = n
            queue[0] = i * nj + j
            q_head, q_tail = 0, 1
            while q_head < q_tail:
                ci, cj = queue[q_head] // nj, queue[q_head] % nj
                q_head += 1
                for di in range(-1, 2):
                    for dj in range(-1, 2):
                        a, b = ci + di, cj + dj
                        if 0 <= a < ni and 0 <= b < nj and occ[a, b] and lab[a, b] < 0:
                            lab[a, b] = n
                            queue[q_tail] = a * nj + b
                            q_tail += 1
            comp[n, 0], comp[n, 1], comp[n, 2], comp[n, 3] = ni, -1, nj, -1
            comp[n, 5], comp[n, 6] = nz, -1
            n += 1
    off = np.zeros(n + 1, np.int64)
    for i in range(ni):
        for j in range(nj):
            c = lab[i, j]
            if c < 0:
                continue
            off[c + 1] += 1
            comp[c, 0], comp[c, 1] = min(comp[c, 0], i), max(comp[c, 1], i + 1)
            comp[c, 2], comp[c, 3] = min(comp[c, 2], j), max(comp[c, 3], j + 1)
            comp[c, 5], comp[c, 6] = min(comp[c, 5], first[i, j]), max(comp[c, 6], last[i, j])
    for c in range(n):
        comp[c, 4] = off[c + 1]
        off[c + 1] += off[c]
    cells = np.empty((off[n], 2), np.int64)
    fill = off[:n].copy()
    for i in range(ni):
        for j in range(nj):
            c = lab[i, j]
            if c >= 0:
                cells[fill[c], 0], cells[fill[c], 1] = i, j
                fill[c] += 1
    return comp[:n], cells, off


@njit(**_OPT)
def _solve3(A, b):
    """x with A x = b (3 x 3), Gaussian elimination with partial pivoting (LAPACK gesv's order);
    ok False on a zero pivot (gesv's singular case)."""
    M = A.copy()
    x = b.copy()
    for c in range(3):
        p = c
        for r in range(c + 1, 3):
            if abs(M[r, c]) > abs(M[p, c]):
                p = r
        if M[p, c] == 0.0:
            return False, x
        if p != c:
            for k in range(3):
                M[c, k], M[p, k] = M[p, k], M[c, k]
            x[c], x[p] = x[p], x[c]
        for r in range(c + 1, 3):
            f = M[r, c] / M[c, c]
            for k in range(c, 3):
                M[r, k] -= f * M[c, k]
            x[r] -= f * x[c]
    for c in range(2, -1, -1):
        for k in range(c + 1, 3):
            x[c] -= M[c, k] * x[k]
        x[c] /= M[c, c]
    return True, x


@njit(**_OPT)
def outline_circle(xy, h, bcx, bcy, bhx, bhy):
    """The circle through a footprint's outline: xy (M, 2) int cells (repeats allowed); outline
    cells are those with an empty 4-neighbour, taken at their centres (in raster order). Returns
    (n outline cells, centre n, centre e, fitted radius, rms distance from the circle, rms
    distance from the box's faces (box centre bc, half extents bh), the covering radius); the
    circle is the algebraic least-squares fit (its 3 x 3 normal equations). n = 0: no fit
    (a singular system, a collinear outline, or no real circle)."""
    i0, j0 = xy[0, 0], xy[0, 1]
    i1, j1 = i0, j0
    for n in range(xy.shape[0]):
        i0, i1 = min(i0, xy[n, 0]), max(i1, xy[n, 0])
        j0, j1 = min(j0, xy[n, 1]), max(j1, xy[n, 1])
    lo_i, lo_j = i0 - 1, j0 - 1
    g = np.zeros((i1 - lo_i + 2, j1 - lo_j + 2), np.bool_)
    for n in range(xy.shape[0]):
        g[xy[n, 0] - lo_i, xy[n, 1] - lo_j] = True
    ni, nj = g.shape
    px = np.empty(ni * nj)
    py = np.empty(ni * nj)
    m = 0
    for i in range(ni):
        for j in range(nj):
            if not g[i, j]:
                continue
            inner = (0 < i < ni - 1 and 0 < j < nj - 1 and g[i - 1, j] and g[i + 1, j]
                     and g[i, j - 1] and g[i, j + 1])
            if not inner:
                px[m] = (i + lo_i + 0.5) * h
                py[m] = (j + lo_j + 0.5) * h
                m += 1
    if m == 0:
        return 0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    cx = 0.0
    cy = 0.0
    for n in range(m):
        cx += px[n]
        cy += py[n]
    cx /= m
    cy /= m
    A = np.zeros((3, 3))
    b = np.zeros(3)
    for n in range(m):
        v0, v1 = 2.0 * (px[n] - cx), 2.0 * (py[n] - cy)
        rr = (px[n] - cx) ** 2 + (py[n] - cy) ** 2
        A[0, 0] += v0 * v0
        A[0, 1] += v0 * v1
        A[0, 2] += v0
        A[1, 1] += v1 * v1
        A[1, 2] += v1
        b[0] += v0 * rr
        b[1] += v1 * rr
        b[2] += rr
    A[1, 0], A[2, 0], A[2, 1], A[2, 2] = A[0, 1], A[0, 2], A[1, 2], float(m)
    ok, sol = _solve3(A, b)
    if not ok:
        return 0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    r2 = sol[2] + sol[0] ** 2 + sol[1] ** 2
    if not r2 > 0.0:                       # no real circle
        return 0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    r_fit = math.sqrt(r2)
    s_disc = 0.0
    s_box = 0.0
    r_cover = 0.0
    for n in range(m):
        d = math.hypot(px[n] - cx - sol[0], py[n] - cy - sol[1])
        s_disc += (d - r_fit) ** 2
        r_cover = max(r_cover, d)
        s_box += min(abs(bhx - abs(px[n] - bcx)), abs(bhy - abs(py[n] - bcy))) ** 2
    return m, cx + sol[0], cy + sol[1], r_fit, math.sqrt(s_disc / m), math.sqrt(s_box / m), r_cover


def warm_up() -> None:
    """Compile before any loop is timed."""
    rectangles(np.array([[0, 0], [1, 0], [2, 1], [0, 3], [5, 5], [6, 5], [7, 6], [9, 9]], np.int64),
               0.2, 0.45, 3)
    slab_components(np.ones((2, 2, 2), np.bool_))
    outline_circle(np.array([[0, 1], [1, 0], [1, 2], [2, 1], [3, 3]], np.int64), 0.2, 0.3, 0.3, 0.3, 0.3)
