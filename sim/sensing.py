"""The simulator's sensor rig (`--sense range|depth|both`): the sensors of sim/sensors.py measured
on the true pose at their rates (simulated time), held back by their latency, and sent to the
companion's sensor port as a sensor driver would (offboard/sense/wire.py): OBSTACLE_DISTANCE from
component 158 for the planar sensor, one datagram per depth frame. Dropped datagrams are the
link's business (UDP); the rig never blocks."""
from __future__ import annotations

import heapq
import math
import socket
from dataclasses import replace

import numpy as np

from mavlink_px4 import adapter, mavlink, obstacle_distance as od
from offboard import raycast
from offboard.sense import wire
from sim.sensors import DepthCamera, PlanarRange, Sensor

SENSE = ("range", "depth", "both")
SENSOR_COMPID = mavlink.MAV_COMP_ID_PERIPHERAL


def models(sense: str, noise: float | None = None, dropout: float | None = None, latency_s: float | None = None,
           fov_deg: float | None = None, rate_hz: float | None = None) -> list:
    if sense not in SENSE:
        raise ValueError(f"--sense {sense!r}: expected one of {', '.join(SENSE)}")
    for name, v, lo, hi in (("--sensor-noise", noise, 0.0, 0.5), ("--sensor-dropout", dropout, 0.0, 1.0),
                            ("--sensor-latency-ms", None if latency_s is None else 1e3 * latency_s, 0.0, 2000.0),
                            ("--sensor-fov", fov_deg, 5.0, 360.0), ("--sensor-rate", rate_hz, 0.5, 200.0)):
        if v is not None and not (math.isfinite(v) and lo <= v <= hi):
            raise ValueError(f"{name} {v:g}: expected a number within {lo:g}..{hi:g}")
    out = []
    if sense in ("range", "both"):
        m = PlanarRange()
        if fov_deg is not None:     # the bins that fit in the field of view, centred forward
            n = max(1, int(fov_deg // m.increment_deg))
            m = replace(m, bins=n, angle_offset_deg=-(n - 1) * m.increment_deg / 2.0)
        out.append(m)
    if sense in ("depth", "both"):
        m = DepthCamera()
        if fov_deg is not None:
            v = math.degrees(2 * math.atan(math.tan(math.radians(fov_deg) / 2) * m.height / m.width))
            m = replace(m, hfov_deg=float(fov_deg), vfov_deg=v)
        out.append(m)
    kw = {k: v for k, v in (("noise_frac", noise), ("dropout", dropout), ("latency_s", latency_s),
                            ("rate_hz", rate_hz)) if v is not None}
    return [replace(m, **kw) for m in out]


class SensorRig:
    def __init__(self, sensor_models: list, obstacle_map, host: str, port: int, seed: int = 0):
        scene = raycast.Scene(obstacle_map)
        self.sensors = [Sensor(m, scene, seed + i) for i, m in enumerate(sensor_models)]
        for s in self.sensors:            # compile the casts now, not at the first frame (lockstep waits)
            s.ranges(np.zeros(3), np.eye(3))
        self.next_t = [0.0] * len(self.sensors)
        self.dest = (host, int(port))
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.setblocking(False)
        self.mav = adapter.encoder(1, SENSOR_COMPID)
        self.pending: list = []          # (t_release, n, payload)
        self.n = 0
        self.sent_depth_seq = 0          # the depth stream's own sequence (the companion counts gaps)
        self.sent = {"planar": 0, "depth": 0}
        self.send_errors = 0

    def step(self, t_sim: float, p_ned: np.ndarray, R_ned_frd: np.ndarray) -> None:
        for i, s in enumerate(self.sensors):
            if t_sim + 1e-9 < self.next_t[i]:
                continue
            period = 1.0 / s.model.rate_hz
            # on the rate's grid; a clock that starts late or jumps (a truth stream) restarts it
            self.next_t[i] = self.next_t[i] + period if t_sim < self.next_t[i] + period else t_sim + period
            frame = s.measure(p_ned, R_ned_frd)
            t_usec = int(round(t_sim * 1e6))
            if isinstance(s.model, DepthCamera):
                m = s.model
                fx = (m.width / 2.0) / math.tan(math.radians(m.hfov_deg) / 2.0)
                fy = (m.height / 2.0) / math.tan(math.radians(m.vfov_deg) / 2.0)
                data, kind = wire.encode_depth(self.sent_depth_seq, t_usec, fx, fy, m.width / 2.0, m.height / 2.0,
                                               m.min_m, m.max_m, frame), "depth"
            else:
                m = s.model
                msg = od.encode(frame, m.increment_deg, m.angle_offset_deg, m.min_m, m.max_m, t_usec)
                data, kind = bytes(msg.pack(self.mav)), "planar"
            if kind == "depth":
                self.sent_depth_seq += 1
            heapq.heappush(self.pending, (t_sim + s.model.latency_s, self.n, kind, data))
            self.n += 1
        while self.pending and self.pending[0][0] <= t_sim + 1e-9:
            _, _, kind, data = heapq.heappop(self.pending)
            try:
                self.sock.sendto(data, self.dest)
                self.sent[kind] += 1
            except OSError:
                self.send_errors += 1

    def summary(self) -> dict:
        return {"sent": dict(self.sent), "send_errors": self.send_errors,
                "sensors": [type(s.model).__name__ for s in self.sensors]}

    def close(self) -> None:
        self.sock.close()
