"""Scans and frames to points in NED, with the vehicle's pose at the capture time, in one place.

Sensor frame (the simulator's and a mount's convention, sim/sensors.py): +x forward along the
optical axis, +y right, +z down. A depth pixel (u, v) of depth z is the point
z (1, (u + 0.5 - cx) / fx, (v + 0.5 - cy) / fy); a planar bin at bearing b (clockwise) and range r
is r (cos b, sin b, 0). Sensor -> body FRD by the mount (R_frd_sensor, p_frd_m), body -> NED by
the pose (R_ned_frd, p_ned).
"""
from __future__ import annotations

import math
from collections import deque

import numpy as np

from offboard import frames


class PoseHistory:
    """The estimate's recent poses by vehicle time: the pose a capture time falls on."""

    def __init__(self, keep_s: float = 1.0, tolerance_s: float = 0.03):
        self.buf: deque = deque()
        self.keep_s, self.tolerance_s = keep_s, tolerance_s

    def add(self, t_s: float, p_ned: np.ndarray, q_wxyz: np.ndarray, t_vehicle_s: float | None = None) -> None:
        """A pose at t_s on the captures' clock; t_vehicle_s: the same instant on the vehicle's."""
        if self.buf and t_s <= self.buf[-1][0]:
            return
        self.buf.append((t_s, np.array(p_ned, float), np.array(q_wxyz, float),
                         t_s if t_vehicle_s is None else float(t_vehicle_s)))
        while self.buf and self.buf[0][0] < t_s - self.keep_s:
            self.buf.popleft()

    def at(self, t_s: float):
        """(p_ned, R_ned_frd) of the sample nearest t_s within the tolerance, else None."""
        if not self.buf:
            return None
        best = min(self.buf, key=lambda s: abs(s[0] - t_s))
        if abs(best[0] - t_s) > self.tolerance_s:
            return None
        return best[1], frames.quat_to_rot(best[2])

    def vehicle_time(self, t_s: float) -> float:
        """The vehicle's time of the capture at t_s (on the captures' clock)."""
        best = min(self.buf, key=lambda s: abs(s[0] - t_s))
        return best[3] + (t_s - best[0])


def _to_ned(pts_sensor, p_ned, R_ned_frd, R_frd_sensor, p_frd_m):
    pts_frd = pts_sensor @ np.asarray(R_frd_sensor, float).T + np.asarray(p_frd_m, float)
    return pts_frd @ R_ned_frd.T + p_ned


def depth_points(frame, p_ned, R_ned_frd, R_frd_sensor=np.eye(3), p_frd_m=(0.0, 0.0, 0.0), stride: int = 2):
    """NED points of the valid pixels (every `stride`-th row and column)."""
    d = frame.depth_mm[::stride, ::stride].astype(float) / 1000.0
    h, w = frame.depth_mm.shape
    v, u = np.mgrid[0:h:stride, 0:w:stride]
    ok = (d > 0) & (d >= frame.min_m) & (d <= frame.max_m)
    z = d[ok]
    pts = np.stack([z, z * (u[ok] + 0.5 - frame.cx) / frame.fx, z * (v[ok] + 0.5 - frame.cy) / frame.fy], axis=-1)
    return _to_ned(pts, p_ned, R_ned_frd, R_frd_sensor, p_frd_m)


def planar_rays(scan, p_ned, R_ned_frd, R_frd_sensor=np.eye(3), p_frd_m=(0.0, 0.0, 0.0)):
    """(origin NED, hit points NED (K, 3), free-ray ends NED (F, 3)): each return's point, and for
    the bins that saw nothing within range, the ray's end at max range (free space to carve)."""
    r = scan.ranges_m
    b = scan.bearings_rad
    dirs = np.stack([np.cos(b), np.sin(b), np.zeros_like(b)], axis=-1)
    if scan.frame == "local_ned":             # already north-aligned: only the mount's position
        origin = p_ned + R_ned_frd @ np.asarray(p_frd_m, float)
        dirs_ned = dirs
    else:
        origin = p_ned + R_ned_frd @ np.asarray(p_frd_m, float)
        dirs_ned = dirs @ np.asarray(R_frd_sensor, float).T @ R_ned_frd.T
    hit = np.isfinite(r)
    free = np.isposinf(r)
    return origin, origin + r[hit, None] * dirs_ned[hit], origin + scan.max_m * dirs_ned[free]


def valid_pose(p_ned, R_ned_frd) -> bool:
    return bool(np.all(np.isfinite(p_ned)) and np.all(np.isfinite(R_ned_frd)) and
                math.isclose(abs(np.linalg.det(R_ned_frd)), 1.0, abs_tol=1e-3))
