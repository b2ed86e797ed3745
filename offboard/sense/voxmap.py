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
the dict this replaced took ~45 ms a frame (over the 10 ms control period).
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
def _insert(score, t_seen, stamp, call, o, shape, h, pts, t):
    outside = 0
    for n in range(pts.shape[0]):
        i = int(math.floor(pts[n, 0] / h)) - o[0]
        j = int(math.floor(pts[n, 1] / h)) - o[1]
        k = int(math.floor(pts[n, 2] / h)) - o[2]
        if i < 0 or j < 0 or k < 0 or i >= shape[0] or j >= shape[1] or k >= shape[2]:
            outside += 1
            continue
        idx = (i * shape[1] + j) * shape[2] + k
        if stamp[idx] == call:
            continue
        stamp[idx] = call
        score[idx] = min(MAX_SCORE, _value(score, t_seen, idx, t) + HIT)
        t_seen[idx] = t
    return outside


@njit(**_OPT)
def _carve(score, t_seen, t_free, stamp, call, o, shape, h, origin, ends, t, stop_short):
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
            idx = (i * shape[1] + j) * shape[2] + k
            if stamp[idx] == call:
                continue
            stamp[idx] = call
            t_free[idx] = t
            if score[idx] > 0.0:
                _miss(score, t_seen, idx, t)


@njit(**_OPT)
def _see_through(score, t_seen, stamp, call, o, shape, h, keys, origin, R_sensor_ned, depth_m, fx, fy, cx, cy,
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
        idx = (i * shape[1] + j) * shape[2] + k
        if stamp[idx] == call or score[idx] <= 0.0:
            continue
        stamp[idx] = call
        _miss(score, t_seen, idx, t)
        n_miss += 1
    return n_miss


@njit(**_OPT)
def _occupied(score, t_seen, o, shape, lo, hi, t, out):
    n = 0
    for i in range(max(0, lo[0]), min(shape[0], hi[0])):
        for j in range(max(0, lo[1]), min(shape[1], hi[1])):
            base = (i * shape[1] + j) * shape[2]
            for k in range(max(0, lo[2]), min(shape[2], hi[2])):
                if score[base + k] > 0.0 and _value(score, t_seen, base + k, t) >= THRESHOLD:
                    if n < out.shape[0]:
                        out[n, 0], out[n, 1], out[n, 2] = i + o[0], j + o[1], k + o[2]
                    n += 1
    return n


class VoxelMap:
    def __init__(self, voxel_m: float = 0.2, size_m: tuple = (32.0, 32.0, 16.0)):
        self.h = float(voxel_m)
        self.shape = np.array([max(4, int(round(s / self.h))) for s in size_m], np.int64)
        n = int(np.prod(self.shape))          # 2 M voxels at 0.2 m: 33 MB
        self.score = np.zeros(n, np.float32)
        self.t_seen = np.zeros(n, np.float32)  # vehicle seconds: 0.25 ms resolution after an hour
        self.t_free = np.full(n, -np.inf, np.float32)
        self.stamp = np.zeros(n, np.int32)     # the last insert/carve call that met the voxel
        self.o = None                  # key of the window's first voxel (set by the first recentre)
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
            shift = want - self.o
            new = [np.zeros_like(self.score), np.zeros_like(self.t_seen), np.full_like(self.t_free, -np.inf)]
            src = tuple(slice(max(0, int(s)), int(n) + min(0, int(s))) for s, n in zip(shift, self.shape))
            dst = tuple(slice(max(0, -int(s)), int(n) - max(0, int(s))) for s, n in zip(shift, self.shape))
            for old, nw in zip((self.score, self.t_seen, self.t_free), new):
                nw.reshape(tuple(self.shape))[dst] = old.reshape(tuple(self.shape))[src]
            self.score, self.t_seen, self.t_free = new
        self.o = want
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
        v.see_through(np.array([[1, 0, 0]]), np.zeros(3), np.eye(3), np.full((8, 8), np.inf), 4.0, 4.0, 4.0, 4.0,
                      0.2, 10.0, 0.0)

    def insert(self, pts_ned: np.ndarray, t: float) -> None:
        pts = np.asarray(pts_ned, float).reshape(-1, 3)
        pts = np.ascontiguousarray(pts[np.all(np.isfinite(pts), axis=1)])
        if self.o is None:
            if not len(pts):
                return
            self.recentre(pts.mean(axis=0))
        self.outside += _insert(self.score, self.t_seen, self.stamp, self._next_call(), self.o, self.shape,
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
        _carve(self.score, self.t_seen, self.t_free, self.stamp, self._next_call(), self.o, self.shape, self.h,
               o, ends, float(t), float(stop_short_m))

    def see_through(self, keys, origin_ned, R_ned_sensor, depth_m, fx: float, fy: float, cx: float, cy: float,
                    near_m: float, far_m: float, t: float) -> int:
        """Lower the occupied voxels `keys` that a depth image (H, W metres along the optical axis,
        inf = no return within far_m) looked through (`_see_through`); the sensor frame is x along
        the optical axis, y right, z down. Returns how many."""
        K = np.ascontiguousarray(np.asarray(keys, np.int64).reshape(-1, 3))
        if self.o is None or not len(K):
            return 0
        return int(_see_through(self.score, self.t_seen, self.stamp, self._next_call(), self.o, self.shape, self.h,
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
        n = _occupied(self.score, self.t_seen, self.o, self.shape, lo, hi, float(t), out)
        if n > len(out):
            out = np.zeros((n, 3), np.int64)
            n = _occupied(self.score, self.t_seen, self.o, self.shape, lo, hi, float(t), out)
        K = out[:n]
        if center_ned is not None and math.isfinite(radius_m):
            cc = (K[:, :2] + 0.5) * self.h
            K = K[np.linalg.norm(cc - np.asarray(center_ned, float)[:2], axis=1) <= radius_m]
        return K

    def occupied(self, t: float, center_ned=None, radius_m: float = math.inf) -> np.ndarray:
        """(M, 3) centres of the occupied voxels (within radius of the centre, horizontally)."""
        return (self.occupied_keys(t, center_ned, radius_m) + 0.5) * self.h

    def seen_free(self, key, t: float) -> bool:
        """A ray passed through the voxel within DECAY_TAU_S and nothing is in it now."""
        if self.o is None:
            return False
        i, j, k = (int(x) - int(y) for x, y in zip(key, self.o))
        if not (0 <= i < self.shape[0] and 0 <= j < self.shape[1] and 0 <= k < self.shape[2]):
            return False
        idx = (i * self.shape[1] + j) * self.shape[2] + k
        return t - self.t_free[idx] < DECAY_TAU_S and _value(self.score, self.t_seen, idx, t) < THRESHOLD

    def forget(self, t: float) -> int:
        """Zero the voxels whose score decayed below 5 % of the threshold; returns how many."""
        live = self.score > 0.0
        v = self.score[live] * np.exp(-(t - self.t_seen[live]) / DECAY_TAU_S)
        gone = np.flatnonzero(live)[v < 0.05 * THRESHOLD]
        self.score[gone] = 0.0
        return int(len(gone))

    @property
    def count(self) -> int:
        """Voxels holding a score."""
        return int(np.count_nonzero(self.score))
