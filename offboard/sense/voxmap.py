"""The on-board map: a rolling dense voxel grid of occupancy scores that decay, in NED, compiled.

A voxel's score rises by HIT per scan or frame that puts a return in it (once per call, however
many returns), falls by MISS when a ray passes through it to a farther return or to its free
range (once per call), and decays toward 0 with DECAY_TAU_S while unseen (a moved obstacle is
forgotten; a passed one is kept long enough to fly past it). Occupied: score >= THRESHOLD.
Voxels a ray passed through are remembered as seen free (t_free).

Voxel (i, j, k) spans [i h, (i + 1) h) x ... in NED: keys are global, the grid is a window of
`size_m` about the vehicle that rolls when it moves (`recentre`): what leaves the window is
forgotten, what falls outside it is dropped and counted (`outside`). A dense grid, not a hash:
a depth frame's 4,800 carving rays and 19,200 returns cost ~1-3 ms in the compiled loops, where
the dict this replaced took ~45 ms a frame (over the 10 ms control period). The grid is a ring in
each axis (`_slot`): rolling clears only the slabs that enter (a copy of the 33 MB cost 10-25 ms).
Unseen space is not free: see docs/SENSING.md for how the flight treats it.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

HIT, MISS, THRESHOLD, MAX_SCORE = 1.0, 0.5, 1.0, 4.0
DECAY_TAU_S = 30.0
_OPT = dict(cache=True, nogil=True)


@njit(**_OPT)
def _value(score, t_seen, idx, t):
    s = score[idx]
    return s * math.exp(-(t - t_seen[idx]) / DECAY_TAU_S) if s > 0.0 else 0.0


@njit(**_OPT)
def _miss(score, t_seen, idx, t):
    """One miss on voxel idx: its decayed score less MISS (at 0 it is empty)."""
    v = _value(score, t_seen, idx, t) - MISS
    if v <= 0.0:
        score[idx] = 0.0
    else:
        score[idx] = v
        t_seen[idx] = t


@njit(**_OPT)
def _wrap(i, r, n):
    a = i + r
    return a - n if a >= n else a


@njit(**_OPT)
def _column(i, j, r, shape):
    """Where the window's column (i, j) starts in storage: the grid is a ring in each axis (r: the
    window's first key modulo the shape, `VoxelMap.r`), so rolling the window moves no voxel
    (`_clear_entering`). 0 <= i, j < shape; its voxel k is at + _wrap(k, r[2], shape[2])."""
    return (_wrap(i, r[0], shape[0]) * shape[1] + _wrap(j, r[1], shape[1])) * shape[2]


@njit(**_OPT)
def _slot(i, j, k, r, shape):
    """Where the window's voxel (i, j, k) is stored (`_column`)."""
    return _column(i, j, r, shape) + _wrap(k, r[2], shape[2])


@njit(**_OPT)
def _insert(score, t_seen, stamp, call, o, r, shape, h, pts, t):
    outside = 0
    for n in range(pts.shape[0]):
        i = int(math.floor(pts[n, 0] / h)) - o[0]
        j = int(math.floor(pts[n, 1] / h)) - o[1]
        k = int(math.floor(pts[n, 2] / h)) - o[2]
        if i < 0 or j < 0 or k < 0 or i >= shape[0] or j >= shape[1] or k >= shape[2]:
            outside += 1
            continue
        idx = _slot(i, j, k, r, shape)
        if stamp[idx] == call:
            continue
        stamp[idx] = call
        score[idx] = min(MAX_SCORE, _value(score, t_seen, idx, t) + HIT)
        t_seen[idx] = t
    return outside


@njit(**_OPT)
def _carve(score, t_seen, t_free, stamp, call, o, r, shape, h, origin, ends, t, stop_short):
    step = 0.5 * h
    for n in range(ends.shape[0]):
        d0, d1, d2 = ends[n, 0] - origin[0], ends[n, 1] - origin[1], ends[n, 2] - origin[2]
        L = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
        if not (L > 0.0) or not math.isfinite(L):
            continue
        reach = L - stop_short
        m = int(reach / step) + 1
        for q in range(m):
            s = q * step
            if s >= reach:
                break
            f = s / L
            i = int(math.floor((origin[0] + f * d0) / h)) - o[0]
            j = int(math.floor((origin[1] + f * d1) / h)) - o[1]
            k = int(math.floor((origin[2] + f * d2) / h)) - o[2]
            if i < 0 or j < 0 or k < 0 or i >= shape[0] or j >= shape[1] or k >= shape[2]:
                continue
            idx = _slot(i, j, k, r, shape)
            if stamp[idx] == call:
                continue
            stamp[idx] = call
            t_free[idx] = t
            if score[idx] > 0.0:
                _miss(score, t_seen, idx, t)


@njit(**_OPT)
def _see_through(score, t_seen, stamp, call, o, r, shape, h, keys, origin, R_sensor_ned, depth_m, fx, fy, cx, cy,
                 near_m, far_m, t):
    """A depth frame's free-space test of occupied voxels: a voxel in the view, between near_m
    and far_m, whose whole footprint on the image (the pixels its half-diagonal covers, one more
    each side) has returns farther than it by more than a voxel, or none within range, was looked
    through: it loses MISS. Returns how many lost it."""
    H, W = depth_m.shape
    n_miss = 0
    half = 0.8660254 * h
    for n in range(keys.shape[0]):
        c0 = (keys[n, 0] + 0.5) * h - origin[0]
        c1 = (keys[n, 1] + 0.5) * h - origin[1]
        c2 = (keys[n, 2] + 0.5) * h - origin[2]
        x = R_sensor_ned[0, 0] * c0 + R_sensor_ned[0, 1] * c1 + R_sensor_ned[0, 2] * c2
        if not (x - half > near_m and x + half < far_m):
            continue
        y = R_sensor_ned[1, 0] * c0 + R_sensor_ned[1, 1] * c1 + R_sensor_ned[1, 2] * c2
        z = R_sensor_ned[2, 0] * c0 + R_sensor_ned[2, 1] * c1 + R_sensor_ned[2, 2] * c2
        u = cx + fx * y / x - 0.5
        v = cy + fy * z / x - 0.5
        ru = int(math.ceil(fx * half / x)) + 1
        rv = int(math.ceil(fy * half / x)) + 1
        u0, u1 = int(math.floor(u)) - ru, int(math.ceil(u)) + ru
        v0, v1 = int(math.floor(v)) - rv, int(math.ceil(v)) + rv
        if u0 < 0 or v0 < 0 or u1 >= W or v1 >= H:
            continue                       # not wholly in the view
        through = True
        for a in range(v0, v1 + 1):
            for b in range(u0, u1 + 1):
                d = depth_m[a, b]
                if d <= x + half + h:      # a return at or before the voxel (0 = no return is inf here)
                    through = False
                    break
            if not through:
                break
        if not through:
            continue
        i, j, k = keys[n, 0] - o[0], keys[n, 1] - o[1], keys[n, 2] - o[2]
        if i < 0 or j < 0 or k < 0 or i >= shape[0] or j >= shape[1] or k >= shape[2]:
            continue
        idx = _slot(i, j, k, r, shape)
        if stamp[idx] == call or score[idx] <= 0.0:
            continue
        stamp[idx] = call
        _miss(score, t_seen, idx, t)
        n_miss += 1
    return n_miss


@njit(**_OPT)
def _occupied(score, t_seen, o, r, shape, lo, hi, t, out):
    n = 0
    for i in range(max(0, lo[0]), min(shape[0], hi[0])):
        for j in range(max(0, lo[1]), min(shape[1], hi[1])):
            base = _column(i, j, r, shape)
            for k in range(max(0, lo[2]), min(shape[2], hi[2])):
                idx = base + _wrap(k, r[2], shape[2])
                if score[idx] > 0.0 and _value(score, t_seen, idx, t) >= THRESHOLD:
                    if n < out.shape[0]:
                        out[n, 0], out[n, 1], out[n, 2] = i + o[0], j + o[1], k + o[2]
                    n += 1
    return n


@njit(**_OPT)
def _unknown(score, t_seen, t_free, o, r, shape, h, pts, t):
    """How many of the points lie in voxels neither occupied nor seen free within DECAY_TAU_S
    (outside the window: unknown)."""
    n = 0
    for m in range(pts.shape[0]):
        i = int(math.floor(pts[m, 0] / h)) - o[0]
        j = int(math.floor(pts[m, 1] / h)) - o[1]
        k = int(math.floor(pts[m, 2] / h)) - o[2]
        if not (0 <= i < shape[0] and 0 <= j < shape[1] and 0 <= k < shape[2]):
            n += 1
            continue
        idx = _slot(i, j, k, r, shape)
        if _value(score, t_seen, idx, t) >= THRESHOLD:
            continue
        if not (t - t_free[idx] < DECAY_TAU_S):
            n += 1
    return n


@njit(**_OPT)
def _clear_entering(score, t_seen, t_free, o_old, o_new, r_new, shape):
    """Empty the voxels that enter the window when it rolls from key o_old to o_new: per axis, the
    slab of the new window outside the old (all of it after a jump past the window)."""
    for ax in range(3):
        s = o_new[ax] - o_old[ax]
        lo, hi = (max(0, shape[ax] - s), shape[ax]) if s > 0 else (0, min(shape[ax], -s))
        if lo >= hi:
            continue
        r0 = (lo, hi) if ax == 0 else (0, shape[0])
        r1 = (lo, hi) if ax == 1 else (0, shape[1])
        r2 = (lo, hi) if ax == 2 else (0, shape[2])
        for i in range(r0[0], r0[1]):
            for j in range(r1[0], r1[1]):
                base = _column(i, j, r_new, shape)
                for k in range(r2[0], r2[1]):
                    idx = base + _wrap(k, r_new[2], shape[2])
                    score[idx], t_seen[idx], t_free[idx] = 0.0, 0.0, -np.inf


@njit(**_OPT)
def _forget(score, t_seen, t, floor):
    gone = 0
    for idx in range(score.shape[0]):
        if score[idx] > 0.0 and score[idx] * math.exp(-(t - t_seen[idx]) / DECAY_TAU_S) < floor:
            score[idx] = 0.0
            gone += 1
    return gone


class VoxelMap:
    def __init__(self, voxel_m: float = 0.2, size_m: tuple = (32.0, 32.0, 16.0)):
        self.h = float(voxel_m)
        self.shape = np.array([max(4, int(round(s / self.h))) for s in size_m], np.int64)
        n = int(np.prod(self.shape))          # 2 M voxels at 0.2 m: 33 MB
        self.score = np.full(n, 0.0, np.float32)     # written now (np.zeros would fault each page in flight)
        self.t_seen = np.full(n, 0.0, np.float32)  # vehicle seconds: 0.25 ms resolution after an hour
        self.t_free = np.full(n, -np.inf, np.float32)
        self.stamp = np.full(n, 0, np.int32)       # the last insert/carve call that met the voxel
        self.o = None                  # key of the window's first voxel (set by the first recentre)
        self.r = None                  # o modulo the shape: where that voxel is stored (`_slot`)
        self.call = 0
        self.inserted = 0
        self.outside = 0               # returns that fell outside the window (dropped)

    def recentre(self, p_ned) -> bool:
        """Roll the window so that p is within a quarter of its size of the centre; True if moved."""
        p = np.floor(np.asarray(p_ned, float) / self.h).astype(np.int64)
        want = p - self.shape // 2
        if self.o is not None and np.all(np.abs(want - self.o) <= self.shape // 4):
            return False
        if self.o is not None:
            _clear_entering(self.score, self.t_seen, self.t_free, self.o, want.astype(np.int64), want % self.shape,
                            self.shape)
        self.o = want
        self.r = want % self.shape
        return True

    def _next_call(self) -> int:
        self.call += 1
        return self.call

    @staticmethod
    def warm_up() -> None:
        """Compile (or load) the kernels now, not in flight."""
        v = VoxelMap(1.0, (4.0, 4.0, 4.0))
        v.carve(np.zeros(3), np.array([[1.5, 0.0, 0.0]]), 0.0, 0.5)
        v.insert(np.array([[1.5, 0.0, 0.0]]), 0.0)
        v.occupied_keys(0.0, np.zeros(3), 2.0, 2.0)
        v.recentre(np.full(3, 3.0))
        v.forget(1.0)
        v.unknown_count(np.zeros((1, 3)), 1.0)
        v.see_through(np.array([[1, 0, 0]]), np.zeros(3), np.eye(3), np.full((8, 8), np.inf), 4.0, 4.0, 4.0, 4.0,
                      0.2, 10.0, 0.0)

    def insert(self, pts_ned: np.ndarray, t: float) -> None:
        pts = np.asarray(pts_ned, float).reshape(-1, 3)
        pts = np.ascontiguousarray(pts[np.all(np.isfinite(pts), axis=1)])
        if self.o is None:
            if not len(pts):
                return
            self.recentre(pts.mean(axis=0))
        self.outside += _insert(self.score, self.t_seen, self.stamp, self._next_call(), self.o, self.r, self.shape,
                                self.h, pts, float(t))
        self.inserted += len(pts)

    def carve(self, origin_ned: np.ndarray, ends_ned: np.ndarray, t: float, stop_short_m: float) -> None:
        """Lower the voxels along origin -> each end, stopping stop_short_m before the end."""
        o = np.asarray(origin_ned, float)
        ends = np.ascontiguousarray(np.asarray(ends_ned, float).reshape(-1, 3))
        if not len(ends) or not np.all(np.isfinite(o)):
            return
        if self.o is None:
            self.recentre(o)
        _carve(self.score, self.t_seen, self.t_free, self.stamp, self._next_call(), self.o, self.r, self.shape, self.h,
               o, ends, float(t), float(stop_short_m))

    def see_through(self, keys, origin_ned, R_ned_sensor, depth_m, fx: float, fy: float, cx: float, cy: float,
                    near_m: float, far_m: float, t: float) -> int:
        """Lower the occupied voxels `keys` that a depth image (H, W metres along the optical axis,
        inf = no return within far_m) looked through (`_see_through`); the sensor frame is x along
        the optical axis, y right, z down. Returns how many."""
        K = np.ascontiguousarray(np.asarray(keys, np.int64).reshape(-1, 3))
        if self.o is None or not len(K):
            return 0
        return int(_see_through(self.score, self.t_seen, self.stamp, self._next_call(), self.o, self.r, self.shape, self.h,
                                K, np.asarray(origin_ned, float), np.ascontiguousarray(np.asarray(R_ned_sensor, float).T),
                                np.ascontiguousarray(depth_m, dtype=np.float64), float(fx), float(fy), float(cx),
                                float(cy), float(near_m), float(far_m), float(t)))

    def occupied_keys(self, t: float, center_ned=None, radius_m: float = math.inf,
                      band_m: float = math.inf) -> np.ndarray:
        """(M, 3) int keys of the occupied voxels within radius_m horizontally of the centre and
        band_m of its height (the whole window without a centre)."""
        if self.o is None:
            return np.zeros((0, 3), np.int64)
        lo, hi = np.zeros(3, np.int64), self.shape.copy()
        if center_ned is not None:
            c = np.asarray(center_ned, float) / self.h
            r = np.array([radius_m, radius_m, band_m]) / self.h
            r = np.where(np.isfinite(r), r, 1e9)
            lo = np.maximum(0, np.floor(c - r).astype(np.int64) - self.o)
            hi = np.minimum(self.shape, np.floor(c + r).astype(np.int64) + 1 - self.o)
        out = np.zeros((4096, 3), np.int64)
        n = _occupied(self.score, self.t_seen, self.o, self.r, self.shape, lo, hi, float(t), out)
        if n > len(out):
            out = np.zeros((n, 3), np.int64)
            n = _occupied(self.score, self.t_seen, self.o, self.r, self.shape, lo, hi, float(t), out)
        K = out[:n]
        if center_ned is not None and math.isfinite(radius_m):
            cc = (K[:, :2] + 0.5) * self.h
            K = K[np.linalg.norm(cc - np.asarray(center_ned, float)[:2], axis=1) <= radius_m]
        return K

    def occupied(self, t: float, center_ned=None, radius_m: float = math.inf) -> np.ndarray:
        """(M, 3) centres of the occupied voxels (within radius of the centre, horizontally)."""
        return (self.occupied_keys(t, center_ned, radius_m) + 0.5) * self.h

    def _index(self, key) -> int | None:
        """The storage index of the voxel with this key, or None outside the window."""
        if self.o is None:
            return None
        i, j, k = (int(x) - int(y) for x, y in zip(key, self.o))
        if not (0 <= i < self.shape[0] and 0 <= j < self.shape[1] and 0 <= k < self.shape[2]):
            return None
        return int(_slot(i, j, k, self.r, self.shape))

    def cell(self, key) -> tuple | None:
        """(score as stored, t_seen, t_free) of the voxel with this key; None outside the window."""
        idx = self._index(key)
        return None if idx is None else (float(self.score[idx]), float(self.t_seen[idx]), float(self.t_free[idx]))

    def seen_free(self, key, t: float) -> bool:
        """A ray passed through the voxel within DECAY_TAU_S and nothing is in it now."""
        idx = self._index(key)
        if idx is None:
            return False
        return t - self.t_free[idx] < DECAY_TAU_S and _value(self.score, self.t_seen, idx, t) < THRESHOLD

    def unknown_count(self, pts_ned: np.ndarray, t: float) -> int:
        """How many of the points (N, 3) NED are in unknown space: no ray passed their voxel within
        DECAY_TAU_S and it is not occupied (`seen_free`'s complement, less what is known full);
        outside the window, or before any data, all of them."""
        pts = np.ascontiguousarray(np.asarray(pts_ned, float).reshape(-1, 3))
        if self.o is None:
            return len(pts)
        return int(_unknown(self.score, self.t_seen, self.t_free, self.o, self.r, self.shape, self.h, pts, float(t)))

    def forget(self, t: float) -> int:
        """Zero the voxels whose score decayed below 5 % of the threshold; returns how many."""
        return int(_forget(self.score, self.t_seen, float(t), 0.05 * THRESHOLD))

    @property
    def count(self) -> int:
        """Voxels holding a score."""
        return int(np.count_nonzero(self.score))
