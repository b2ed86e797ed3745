"""The estimate's heading error, observed through what the sensors see (docs/SENSING.md "Heading").

A return is placed with the estimate's attitude. With its heading off by e, all a capture sees is
rotated by e about the sensor, while the position (GNSS-aided) is not: a static trunk then moves
across the map by about sin(e) per metre flown (on real PX4 SIH, EKF2's heading is off SIH's truth
by 6.4 deg rms from boot to boot, 8-10 deg in many). The correction d that makes the last
`window_s` of captures agree best, each rotated by d about its own sensor origin, is -e: the
flown displacement observes it (one capture kept per `min_step_m` of it). No motion, or nothing
seen: no evidence, d kept. Each estimate moves d by `smoothing` of the way, scaled down while the
window's origins span less than `full_baseline_m` (and, with `full_gain` > 0, while its peak
stands less than `min_gain + full_gain` above the median: off by default, it slowed the depth
camera's convergence: 6 of 60 boots failed with it, 1 of 61 without).

Agreement: the number of pairs of horizontal returns within a cell of `cell_m` (the sum of the
squared counts over two grids offset by half a cell), over candidates d every `coarse_deg` within
`span_deg` of 0, then every `step_deg` within `coarse_deg` of the best, refined by a parabola
through the best three. Evidence only where the world constrains it: the best coarse candidate
must stand `min_gain` (25 %) above the candidates' median and not at the span's end. Trunks and
posts give 2.1-2.8 times the median in a forest; a wall approached head on gives nothing (a
rotation about the sensor slides it along itself), 1.08-1.14, and its noise had walked the
correction to the span's end while the vehicle stalled before it. Pure: no clock, no I/O.
"""
from __future__ import annotations

import math
from collections import deque

import numpy as np
from numba import njit

_TABLE = 1 << 13          # cells hashed into this many bins (a collision adds a pair)


@njit(cache=True, nogil=True)
def agreement(cands, ox, oy, rx, ry, cell_m):
    """For each candidate rotation d: the pairs of points (origin + rot(d) rel) sharing a cell of
    cell_m, summed over two grids offset by half a cell (fewer pairs lost to a cell's edge)."""
    out = np.zeros(len(cands))
    n = np.zeros(_TABLE, np.int64)
    for k in range(len(cands)):
        c, s = math.cos(cands[k]), math.sin(cands[k])
        acc = 0.0
        for g in range(2):
            fx = fy = 0.5 * g
            n[:] = 0
            for i in range(len(rx)):
                x = ox[i] + c * rx[i] - s * ry[i]
                y = oy[i] + s * rx[i] + c * ry[i]
                ix = np.int64(math.floor(x / cell_m + fx))
                iy = np.int64(math.floor(y / cell_m + fy))
                h = ((ix * 73856093) ^ (iy * 19349663)) & (_TABLE - 1)
                acc += 2 * n[h] + 1            # (m + 1)^2 - m^2: the squared counts as they grow
                n[h] += 1
        out[k] = acc
    return out


def warm_up() -> None:
    """Compile before any loop is timed."""
    z = np.zeros(3)
    agreement(np.zeros(2), z, z, z, z, 0.1)


def heading_estimated(mode: str, sense: str) -> bool:
    """fly --sensed-heading: `estimate`, `off`, or `auto`: estimated with the planar range sensor
    alone. The depth camera's estimate leaves 4-6 deg rms in flight whatever EKF2's error: on real
    PX4 it was worse than EKF2's own in 4 of 6 flights (1.9-4.3 deg rms there; equal in a fifth), and with the bundled
    PX4_SIH's ~5 deg (docs/SENSING.md "Heading"); the planar sensor's leaves 2-4."""
    return mode == "estimate" or (mode == "auto" and sense == "range")


def rot_z(d_rad: float) -> np.ndarray:
    """The rotation about NED down (clockwise seen from above) by d_rad: R_ned_corrected_ned."""
    c, s = math.cos(d_rad), math.sin(d_rad)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


class HeadingCorrection:
    """d_rad: the heading correction to apply to the estimate's attitude before placing returns
    (R_ned_frd_corrected = rot_z(d_rad) @ R_ned_frd)."""

    def __init__(self, window_s: float = 6.0, every_s: float = 0.5, span_deg: float = 25.0,
                 coarse_deg: float = 1.0, step_deg: float = 0.25, cell_m: float = 0.1, band_m: float = 0.6,
                 range_m: tuple = (0.3, 8.0), max_points: int = 96, max_total: int = 2400,
                 min_baseline_m: float = 2.0, full_baseline_m: float = 4.0, min_step_m: float = 0.2,
                 min_points: int = 150, min_gain: float = 0.25, full_gain: float = 0.0, smoothing: float = 0.5):
        self.window_s, self.every_s = float(window_s), float(every_s)
        self.coarse = np.radians(np.arange(-span_deg, span_deg + 0.5 * coarse_deg, coarse_deg))
        self.fine = np.radians(np.arange(-coarse_deg, coarse_deg + 0.5 * step_deg, step_deg))
        self.span_rad = math.radians(span_deg)
        self.cell_m, self.band_m, self.range_m = float(cell_m), float(band_m), range_m
        self.max_points, self.max_total = int(max_points), int(max_total)
        self.min_baseline_m, self.full_baseline_m = float(min_baseline_m), float(full_baseline_m)
        self.min_step_m, self.min_points = float(min_step_m), int(min_points)
        self.min_gain, self.full_gain, self.smoothing = float(min_gain), float(full_gain), float(smoothing)
        self.d_rad = 0.0
        self._buf: deque = deque()     # (t, origin NE (2,), returns relative to it, uncorrected (M, 2))
        self._t_next = -math.inf
        self.counts = {"estimates": 0, "no_baseline": 0, "too_few": 0, "flat": 0, "same_place": 0, "edge": 0}
        self._added = 0                # captures kept; an estimate needs one since the last
        self._added_at_estimate = -1
        self._baseline = 0.0
        self._ratio = 0.0
        self.history: list = []        # (t, best d this update (rad) or nan, d_rad after)

    def add(self, t_s: float, origin_ned: np.ndarray, hits_ned: np.ndarray, d_used_rad: float = 0.0,
            planar: bool = False) -> None:
        """A capture's returns (NED) from its sensor origin, placed with the estimate's heading
        corrected by d_used_rad: those within the range limits, and (a camera's) within the height
        band of the origin, are kept (at most max_points, evenly taken), as the estimate placed
        them. A planar sensor's are all kept: it sees columns, at heights its tilt chooses."""
        rel = (np.asarray(hits_ned, float).reshape(-1, 3) - np.asarray(origin_ned, float)) @ rot_z(d_used_rad)
        h = np.hypot(rel[:, 0], rel[:, 1])
        keep = (planar | (np.abs(rel[:, 2]) <= self.band_m)) & (h >= self.range_m[0]) & (h <= self.range_m[1])
        rel = rel[keep, :2]
        if len(rel) > self.max_points:
            rel = rel[np.linspace(0, len(rel) - 1, self.max_points).astype(int)]
        t = float(t_s)
        o = np.array(origin_ned[:2], float)
        # one capture per place: hovering adds nothing the last capture there did not see, and
        # would outweigh the captures that observe the rotation (those from apart)
        if self._buf and float(np.hypot(*(o - self._buf[-1][1]))) < self.min_step_m:
            self.counts["same_place"] += 1
        else:
            self._buf.append((t, o, rel))
            self._added += 1
        while self._buf and self._buf[0][0] < t - self.window_s:
            self._buf.popleft()

    def update(self, t_s: float) -> float:
        """d_rad after this time's estimate (at most every `every_s`)."""
        t = float(t_s)
        if t < self._t_next:
            return self.d_rad
        self._t_next = t + self.every_s
        if self._added == self._added_at_estimate:   # the same window again (hovering): nothing new
            return self.d_rad
        self._added_at_estimate = self._added
        best = self.estimate()
        if best is not None:          # a longer baseline and a clearer peak: a larger step
            w = self.smoothing * min(1.0, self._baseline / self.full_baseline_m)
            if self.full_gain > 0:
                w *= min(1.0, (self._ratio - 1.0 - self.min_gain) / self.full_gain)
            self.d_rad += w * (best - self.d_rad)
            self.counts["estimates"] += 1
        self.history.append((t, math.nan if best is None else best, self.d_rad))
        return self.d_rad

    def estimate(self) -> float | None:
        """The candidate with the most agreeing pairs over the window, or None (no evidence)."""
        caps = [c for c in self._buf if len(c[2])]
        if len(caps) < 3:
            self.counts["too_few"] += 1
            return None
        o = np.array([c[1] for c in caps])
        self._baseline = float(np.hypot(*(o.max(0) - o.min(0))))
        if self._baseline < self.min_baseline_m:
            self.counts["no_baseline"] += 1
            return None
        rel = np.concatenate([c[2] for c in caps])
        org = np.repeat(o, [len(c[2]) for c in caps], axis=0)
        if len(rel) < self.min_points:
            self.counts["too_few"] += 1
            return None
        if len(rel) > self.max_total:                     # evenly thinned: the cost is bounded
            i = np.linspace(0, len(rel) - 1, self.max_total).astype(int)
            rel, org = rel[i], org[i]
        score = self._scores(self.coarse, org, rel)
        k = int(np.argmax(score))
        self._ratio = float(score[k]) / max(float(np.median(score)), 1e-9)
        if self._ratio < 1.0 + self.min_gain:      # nothing stands out: no evidence
            self.counts["flat"] += 1
            return None
        if k in (0, len(score) - 1):        # still rising at the span's end: not a peak
            self.counts["edge"] += 1
            return None
        cands = self.coarse[k] + self.fine
        score = self._scores(cands, org, rel)
        k = int(np.argmax(score))
        d = float(cands[k])
        if 0 < k < len(score) - 1:                        # the parabola through the best three
            a, b, c = score[k - 1], score[k], score[k + 1]
            den = a - 2 * b + c
            if den < 0:
                d += 0.5 * (a - c) / den * float(cands[1] - cands[0])
        return float(np.clip(d, -self.span_rad, self.span_rad))

    def _scores(self, cands: np.ndarray, org: np.ndarray, rel: np.ndarray) -> np.ndarray:
        return agreement(cands, np.ascontiguousarray(org[:, 0]), np.ascontiguousarray(org[:, 1]),
                         np.ascontiguousarray(rel[:, 0]), np.ascontiguousarray(rel[:, 1]), self.cell_m)

    def summary(self) -> dict:
        return {"heading_correction_deg": round(math.degrees(self.d_rad), 3), **self.counts}
