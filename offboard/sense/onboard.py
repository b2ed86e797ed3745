"""The sensed map in flight: scans and frames in (SensorStream), the on-board voxel map updated
with the estimate's pose at each capture, and every `every_s` the obstacle map the law flies on:
the prior map (if any) plus the occupied voxels within `radius_m` (and `band_m` of the vehicle's
height), fitted as one box per object (objects.py)."""
from __future__ import annotations

import dataclasses
import math
import time

import numpy as np

from .. import geometry as geo
from . import fitkern, heading as hdg, objects, points as pts
from .voxmap import VoxelMap

GROUND_BAND_M = 0.25     # returns this close to the known ground are the ground (the map has it already)
MIN_RETURN_M = 0.2       # a return nearer the sensor than this (or its own minimum) is no obstacle
ROUTE_RADIUS_M = 14.0    # a replan plans on the objects this far out (the law steers on radius_m's)


class OnboardMap:
    def __init__(self, stream, base_map, voxel_m: float = 0.2, radius_m: float = 6.0, every_s: float = 0.5,
                 extrude: bool = False, band_m: float = 3.0, host_clock: bool = False, see_through: bool = True,
                 heading: hdg.HeadingCorrection | None = None):
        self.stream, self.base = stream, base_map
        self.vox = VoxelMap(voxel_m)
        VoxelMap.warm_up()
        fitkern.warm_up()
        self.poses = pts.PoseHistory()
        self.host_clock = bool(host_clock)     # captures stamped on this computer's monotonic clock
        self.radius_m, self.every_s = radius_m, every_s
        self.extrude, self.band_m = bool(extrude), float(band_m)   # extrude: a planar sensor only
        self.camera_hfov_rad: float | None = None    # the depth camera's, from its frames
        self.camera_vfov_rad: float | None = None
        self.keep_history = False      # keep every update's voxels and boxes (the viewer's record)
        self.t_mission = math.nan      # the mission's clock at this tick (the runner sets it; the log's t)
        self.history: list = []        # (t vehicle s, p_ned, occupied voxel centres NED, boxes)
        self._t_next = -1e9
        self._forget_due = False
        self.see_through = bool(see_through)     # depth frames clear what they look through (_see_through)
        self.counts = {"no_pose": 0, "frames": 0, "scans": 0, "updates": 0, "rejected_points": 0,
                       "seen_through": 0}
        self.update_ms: list = []
        self.t_read = None             # perf_counter when this tick read new returns (None: none)
        self.to_setpoint_ms: list = []  # from reading returns to sending the setpoint computed on them
        self.max_boxes = 0
        gz = getattr(base_map, "ground_z_ned", None)
        self.ground_z = None if gz is None else float(gz)
        self.counts["ground_returns"] = 0
        self._k_flat: int | None = None    # the grid layer the planar evidence is kept in (_z_flat)
        self.n_sensed = 0              # objects of the last refit: the map's last n_sensed obstacles
        self.heading = heading         # the estimate's heading error from the returns (heading.py), or None
        if heading is not None:
            hdg.warm_up()

    def _valid(self, origin: np.ndarray, p: np.ndarray, min_m: float) -> np.ndarray:
        """The returns that can be obstacles: finite, and at least max(MIN_RETURN_M, the sensor's
        own minimum) from the sensor (a bad driver's 0 m is never an obstacle at the vehicle)."""
        p = np.asarray(p, float).reshape(-1, 3)
        if not len(p):
            return p
        r = np.linalg.norm(p - origin, axis=1)
        keep = np.all(np.isfinite(p), axis=1) & (r >= max(MIN_RETURN_M, float(min_m) if math.isfinite(min_m) else 0.0))
        self.counts["rejected_points"] += int((~keep).sum())
        return p[keep]

    def _see_through(self, x, pose, tv: float) -> None:
        """The frame's free space, projected: an occupied voxel within the map's reach whose whole
        footprint on the image saw farther (or nothing within range) loses a miss. Rays carve only
        up to returns; this clears what the estimate's wander put beside an object (GNSS-aided
        EKF2 moves 0.2-0.4 m in 3-10 s: a trunk seen over seconds became a smear that closed a
        gap, docs/SENSING.md)."""
        if not self.see_through:
            return
        keys = self.vox.occupied_keys(tv, pose[0], min(self.radius_m, x.max_m),
                                      math.inf if self.extrude else self.band_m)
        if not len(keys):
            return
        d = x.depth_mm.astype(float) / 1000.0
        d[x.depth_mm == 0] = np.inf               # no return: nothing within max range
        near = max(MIN_RETURN_M, float(x.min_m))
        self.counts["seen_through"] += self.vox.see_through(keys, pose[0], pose[1], d, x.fx, x.fy, x.cx, x.cy,
                                                            near, float(x.max_m), tv)

    def _flat(self, *arrays):
        """The planar sensor's points moved to one layer of the grid (`_z_flat`): the 2.5-D
        reading made in the map, not only in the fit. A horizontal scan sees a column at one
        height, and the vehicle's tilt puts that height anywhere in a band of metres; in 3-D,
        a return kept the voxel at the height it hit, and only a later ray at that same height
        could clear it. On real PX4 EKF2's heading is 8-10 deg off SIH's truth in most boots:
        what a sensor sees is rotated about the vehicle, so a trunk's returns move across the
        map as the vehicle approaches it (0.17 m per metre flown) and stayed, a box reaching
        1 m into the gap beside it (docs/SENSING.md). In one layer every bin's ray clears the
        columns it passes, whatever the tilt. Ground returns are told apart before this, at
        their true height."""
        z = self._z_flat()
        out = []
        for a in arrays:
            a = np.array(a, float, copy=True).reshape(-1, 3)
            a[:, 2] = z
            out.append(a)
        out[0] = out[0].reshape(3)
        return out

    def _z_flat(self) -> float:
        """The layer the planar evidence is kept in: the window's middle layer when first needed,
        kept while the window holds it (a roll that drops it clears it: then the new middle)."""
        v = self.vox
        if self._k_flat is None or not (v.o[2] <= self._k_flat < v.o[2] + v.shape[2]):
            self._k_flat = int(v.o[2] + v.shape[2] // 2)
        return (self._k_flat + 0.5) * v.h

    def _off_ground(self, p: np.ndarray, count: bool = True) -> np.ndarray:
        if self.ground_z is None or not len(p):
            return p
        keep = p[:, 2] < self.ground_z - GROUND_BAND_M
        if count:
            self.counts["ground_returns"] += int((~keep).sum())
        return p[keep]

    def tick(self, s):
        """One mission tick with the (corrected) state `s`: the new obstacle map, or None."""
        if not (s.has_position and s.has_attitude):
            return None
        t = float(s.t_pos_vehicle)
        # the pose by the clock the captures are stamped with: the vehicle's, or (host) when this
        # estimate arrived here (loopback or a serial line: milliseconds late)
        self.poses.add(time.monotonic() if self.host_clock else t, s.p_ned, s.q_wxyz, t)
        w0 = time.perf_counter()
        self.vox.recentre(s.p_ned)
        fresh = 0
        for kind, x in self.stream.poll():
            pose = self.poses.at(x.t_s)
            if pose is None or not pts.valid_pose(*pose):
                self.counts["no_pose"] += 1
                continue
            tv = self.poses.vehicle_time(x.t_s)     # the map keeps vehicle time
            d_rad = 0.0 if self.heading is None else self.heading.d_rad
            if d_rad:                   # the heading the returns say (heading.py): rotated about the sensor
                pose = (pose[0], hdg.rot_z(d_rad) @ pose[1])
            if kind == "depth":
                self.camera_hfov_rad = 2.0 * math.atan(0.5 * x.depth_mm.shape[1] / x.fx)
                self.camera_vfov_rad = 2.0 * math.atan(0.5 * x.depth_mm.shape[0] / x.fy)
                p_hit = self._valid(pose[0], pts.depth_points(x, *pose), x.min_m)
                if self.heading is not None:
                    self.heading.add(tv, pose[0], self._off_ground(p_hit, count=False), d_rad)
                self.vox.carve(pose[0], p_hit, tv, stop_short_m=self.vox.h)
                self.vox.insert(self._off_ground(p_hit), tv)
                self._see_through(x, pose, tv)
                self.counts["frames"] += 1
                fresh += 1
            else:
                origin, hits, free = pts.planar_rays(x, *pose)
                hits = self._valid(origin, hits, x.min_m)
                free = self._valid(origin, free, x.min_m)
                found = self._off_ground(hits)
                if self.heading is not None:
                    self.heading.add(tv, origin, found, d_rad, planar=True)
                if self.extrude:        # one height seen: its evidence is 2-D (_flat)
                    origin, hits, free, found = self._flat(origin, hits, free, found)
                self.vox.carve(origin, np.vstack([hits, free]), tv, stop_short_m=self.vox.h)
                self.vox.insert(found, tv)
                self.counts["scans"] += 1
                fresh += 1
        if self.heading is not None and fresh:
            self.heading.update(t)
        # the law's map is refit in the tick new returns arrive (so a frame reaches the setpoint
        # of the tick that read it), and at least every `every_s` (decay, the vehicle's moves)
        if not fresh and t < self._t_next:
            self.t_read = None
            if self._forget_due:       # housekeeping in a tick with no returns to refit on
                self._forget_due = False
                self.vox.forget(t)
            return None
        self.t_read = w0 if fresh else None
        if self.counts["updates"] % 50 == 0:
            self._forget_due = True    # drops only voxels far below the threshold: not the law's map
        self._t_next = t + self.every_s
        keys, boxes = self._objects(s.p_ned, t, self.radius_m)
        if self.keep_history:
            self.history.append((t, np.array(s.p_ned, float), (keys + 0.5) * self.vox.h, boxes, self.t_mission,
                                 0.0 if self.heading is None else self.heading.d_rad))
        self.max_boxes = max(self.max_boxes, len(boxes))
        self.counts["updates"] += 1
        m = self.base
        self.n_sensed = len(boxes)     # the last n_sensed of the map's obstacles (clearances_ned's order)
        if len(boxes):
            m = dataclasses.replace(m, prims=geo.PrimArrays.concat([m.prims, boxes]))
        self.update_ms.append(1e3 * (time.perf_counter() - w0))
        return m

    def _objects(self, p_ned, t: float, radius_m: float):
        """(occupied voxel keys, one box per object) within radius_m horizontally and the band."""
        keys = self.vox.occupied_keys(t, p_ned, radius_m, math.inf if self.extrude else self.band_m)
        z = float(p_ned[2])
        boxes = objects.fit(keys, self.vox.h, self.ground_z, extrude=self.extrude,
                            top_z_ned=z - self.band_m, bottom_z_ned=z + self.band_m)
        if len(boxes) and not self.extrude:
            boxes = self._up_into_unknown(boxes, t, z - self.band_m)
        return keys, boxes

    def route_map(self, p_ned, t: float):
        """The map a replan plans on: the prior plus the objects the grid holds within
        ROUTE_RADIUS_M (the law steers on those within radius_m). The route remembers what the
        law no longer sees: with 6 m, a courtyard's back wall seen from 8 m away was free space
        to the next replan, and the route led back to it."""
        _, boxes = self._objects(np.asarray(p_ned, float), float(t), ROUTE_RADIUS_M)
        if not len(boxes):
            return self.base
        return dataclasses.replace(self.base, prims=geo.PrimArrays.concat([self.base.prims, boxes]))

    def _up_into_unknown(self, boxes, t: float, z_top_ned: float):
        """Each upright box whose top has unknown space above it (no ray passed there lately and
        nothing is known in it: most of five points over its top face, a voxel up) goes up
        through that space, voxel by voxel, to the band's top: what is not seen is not free. A
        trunk seen from 1.7 to 3.5 m (the 60 deg camera, its vertical view +-20 deg) was a box
        with a top, and the law climbed at 40 deg over it into the trunk's unseen part (degraded
        camera, forest 59: a contact in truth). A top seen from above, or seen past, stays."""
        h = self.vox.h
        centre, half = boxes.center.copy(), boxes.half.copy()
        grown = 0
        for i in range(len(boxes)):
            ax = boxes.axes[i]
            if abs(ax[2, 2]) < 0.999:                 # not upright
                continue
            top = centre[i, 2] - half[i, 2]
            ru, rw = 0.5 * (half[i, 0] + boxes.radius[i]), 0.5 * (half[i, 1] + boxes.radius[i])
            foot = np.array([[0.0, 0.0], [ru, 0.0], [-ru, 0.0], [0.0, rw], [0.0, -rw]])
            xy = centre[i, :2] + foot[:, :1] * ax[:2, 0] + foot[:, 1:] * ax[:2, 1]
            z, new_top = top - 0.5 * h, top
            while z > z_top_ned and self.vox.unknown_count(np.column_stack([xy, np.full(5, z)]), t) >= 3:
                new_top, z = z - 0.5 * h, z - h
            if new_top < top:
                bottom = centre[i, 2] + half[i, 2]
                centre[i, 2], half[i, 2] = 0.5 * (new_top + bottom), 0.5 * (bottom - new_top)
                grown += 1
        if not grown:
            return boxes
        self.counts["up_into_unknown"] = self.counts.get("up_into_unknown", 0) + grown
        return dataclasses.replace(boxes, center=centre, half=half)

    def write_history(self, path) -> None:
        """The record of every update (docs/SENSING.md "The record"): an .npz with t (U,) vehicle
        time, t_mission (U,) the log's t, p_ned (U, 3), voxels (V, 3) NED with voxel_update (V,),
        boxes' centre (B, 3), axes (B, 3, 3), half (B, 3), rounding radius (B,) (an upright
        capsule: half 0 across, docs/SENSING.md) with box_update (B,): what the law flew on,
        update by update; heading_correction_rad (U,): the heading correction the returns were
        placed with (heading.py; 0 without it)."""
        from ..atomic import write_binary_atomic
        H = self.history
        t = np.array([h[0] for h in H], float)
        p = np.array([h[1] for h in H], float).reshape(-1, 3)
        vox = np.concatenate([h[2] for h in H]) if H else np.zeros((0, 3))
        vu = np.concatenate([np.full(len(h[2]), i) for i, h in enumerate(H)]) if H else np.zeros(0, int)
        B = [h[3] for h in H]
        bc = np.concatenate([b.center for b in B]) if B else np.zeros((0, 3))
        ba = np.concatenate([b.axes for b in B]) if B else np.zeros((0, 3, 3))
        bh = np.concatenate([b.half for b in B]) if B else np.zeros((0, 3))
        br = np.concatenate([b.radius for b in B]) if B else np.zeros(0)
        bu = np.concatenate([np.full(len(b), i) for i, b in enumerate(B)]) if B else np.zeros(0, int)
        write_binary_atomic(path, lambda fh: np.savez_compressed(
            fh, t=t, t_mission=np.array([h[4] for h in H], float), p_ned=p, voxels=vox.astype(np.float32),
            voxel_update=vu.astype(np.int32), box_center=bc, box_axes=ba, box_half=bh, box_radius=br,
            box_update=bu.astype(np.int32), voxel_m=np.float64(self.vox.h),
            heading_correction_rad=np.array([h[5] for h in H], float)))

    def summary(self) -> dict:
        u = np.array(self.update_ms) if self.update_ms else np.zeros(1)
        return {**self.counts, "stream": dict(self.stream.counts), "voxels": self.vox.count,
                **({} if self.heading is None else {"heading": self.heading.summary()}),
                "outside_window": self.vox.outside,
                "max_boxes": self.max_boxes, "update_ms_p50": round(float(np.median(u)), 3),
                "update_ms_p99": round(float(np.percentile(u, 99)), 3),
                **_pcts("to_setpoint_ms", self.to_setpoint_ms)}

    def sent(self) -> None:
        """The setpoint computed on this tick's map has gone (the runner calls it after sending)."""
        if self.t_read is not None:
            self.to_setpoint_ms.append(1e3 * (time.perf_counter() - self.t_read))
            self.t_read = None


def _pcts(name: str, xs: list) -> dict:
    if not xs:
        return {f"{name}_p50": None, f"{name}_p99": None}
    a = np.asarray(xs, float)
    return {f"{name}_p50": round(float(np.median(a)), 3), f"{name}_p99": round(float(np.percentile(a, 99)), 3)}
