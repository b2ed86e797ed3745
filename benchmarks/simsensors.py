"""Sensor costs (issue 21): ray casting a 160 x 120 depth frame and a 72-bin planar scan in a
1,000-obstacle world (trunks, rocks and yawed boxes over 100 x 100 m, the ground), from 40 seeded
poses; each figure is the whole `Sensor.measure` (cull, cast, noise, quantisation).

The simulator's half, run as a process of its own (benchmarks/sensors.py starts it):

  python -m benchmarks.simsensors
"""
from __future__ import annotations

import json
import time

import numpy as np


def world(n: int = 1000, seed: int = 0):
    from offboard.config.maps import parse_map
    rng = np.random.default_rng(seed)
    obs = []
    for i in range(n):
        x, y = (float(v) for v in rng.uniform(-50, 50, 2))
        if i % 3 == 0:
            obs.append({"type": "cylinder", "point": [x, y, 0.0], "axis": [0, 0, 1.0], "radius": float(rng.uniform(0.1, 0.4))})
        elif i % 3 == 1:
            obs.append({"type": "sphere", "center": [x, y, -1.0], "radius": float(rng.uniform(0.3, 1.0))})
        else:
            obs.append({"type": "box", "center": [x, y, -1.5], "size": [1.0, 2.0, 3.0], "yaw_deg": float(rng.uniform(0, 90))})
    return parse_map({"version": 2, "frame": "NED", "ground": {"z": 0.0}, "obstacles": obs}, "<bench sensors>")


def bench_sensors(n_poses: int = 40) -> dict:
    from offboard import frames, raycast
    from sim.sensors import DepthCamera, PlanarRange, Sensor
    scene = raycast.Scene(world())
    rng = np.random.default_rng(1)
    out = {}
    for key, model in (("depth", DepthCamera()), ("planar", PlanarRange())):
        s = Sensor(model, scene)
        s.measure(np.array([0.0, 0.0, -1.5]), np.eye(3))          # compile / load the cache
        ts = []
        for _ in range(n_poses):
            p = np.array([rng.uniform(-40, 40), rng.uniform(-40, 40), -1.5])
            yaw = rng.uniform(-np.pi, np.pi)
            R = frames.quat_to_rot(np.array([np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)]))
            t0 = time.perf_counter()
            s.measure(p, R)
            ts.append(time.perf_counter() - t0)
        ms = 1e3 * np.array(ts)
        out[f"sensor_{key}_frame_ms"] = round(float(np.median(ms)), 3)
        out[f"sensor_{key}_frame_ms_p99"] = round(float(np.percentile(ms, 99)), 3)
    return out


def write_frames(path: str, n: int = 30) -> None:
    """A depth camera's frames along a straight flight through the 1,000-obstacle world (the
    companion's map update is timed on them: benchmarks/sensors.py)."""
    import math

    from offboard import raycast
    from sim.sensors import DepthCamera, Sensor
    cam = DepthCamera()
    s = Sensor(cam, raycast.Scene(world()))
    fx = (cam.width / 2.0) / math.tan(math.radians(cam.hfov_deg) / 2.0)
    fy = (cam.height / 2.0) / math.tan(math.radians(cam.vfov_deg) / 2.0)
    P = np.array([[-30.0 + 2.0 * 0.0667 * k * 15, -5.0, -1.5] for k in range(n)])   # 2 m/s at 15 Hz
    imgs = np.stack([s.measure(p, np.eye(3)) for p in P])
    np.savez(path, depth_mm=imgs, p_ned=P, fx=fx, fy=fy, cx=cam.width / 2.0, cy=cam.height / 2.0,
             min_m=cam.min_m, max_m=cam.max_m)


if __name__ == "__main__":
    import sys
    if len(sys.argv) > 2 and sys.argv[1] == "--frames":
        write_frames(sys.argv[2])
    else:
        print(json.dumps(bench_sensors()))
