"""Sensor costs (issue 21): the simulator's side (`benchmarks/simsensors.py`: ray casting) in a
process of its own (the companion's files never import `sim`); the companion's map update per
depth frame; the sensor-to-setpoint latency in a real-time flight. `python -m benchmarks.sensors`."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def bench_sensors(latency: bool = True) -> dict:
    r = subprocess.run([sys.executable, "-m", "benchmarks.simsensors"], capture_output=True, text=True, timeout=300,
                       cwd=str(ROOT))
    if r.returncode != 0:
        raise RuntimeError(f"benchmarks.simsensors failed: {r.stderr[-2000:]}")
    out = json.loads(r.stdout.strip().splitlines()[-1])
    out.update(bench_map_update())
    if latency:
        out.update(bench_sense_to_setpoint())
    return out


def bench_map_update() -> dict:
    """The companion's map update per depth frame (points, carving, insertion, the objects' fit)
    on 30 frames of a flight through the 1,000-obstacle world (cast by the simulator's side)."""
    import tempfile
    import time

    import numpy as np

    from offboard.sense import fitkern, objects, points
    from offboard.sense.voxmap import VoxelMap
    from offboard.sense.wire import DepthFrame
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "frames.npz"
        r = subprocess.run([sys.executable, "-m", "benchmarks.simsensors", "--frames", str(path)],
                           capture_output=True, text=True, timeout=300, cwd=str(ROOT))
        if r.returncode != 0:
            raise RuntimeError(f"benchmarks.simsensors --frames failed: {r.stderr[-2000:]}")
        z = np.load(path)
        frames = [DepthFrame(k, 0.0667 * k, float(z["fx"]), float(z["fy"]), float(z["cx"]), float(z["cy"]),
                             float(z["min_m"]), float(z["max_m"]), img) for k, img in enumerate(z["depth_mm"])]
        P = z["p_ned"]
    VoxelMap.warm_up()
    fitkern.warm_up()
    vm, R, ms, fit_ms, boxes = VoxelMap(0.2), np.eye(3), [], [], []
    for f, p in zip(frames, P):
        t0 = time.perf_counter()
        vm.recentre(p)
        pts = points.depth_points(f, p, R)
        vm.carve(p, pts, f.t_s, vm.h)
        vm.insert(pts[pts[:, 2] < -0.25], f.t_s)
        t1 = time.perf_counter()
        b = objects.fit(vm.occupied_keys(f.t_s, p, 6.0, 3.0), vm.h, 0.0)
        t2 = time.perf_counter()
        ms.append(1e3 * (t2 - t0))
        fit_ms.append(1e3 * (t2 - t1))
        boxes.append(len(b))
    a, b = np.array(ms[2:]), np.array(fit_ms[2:])
    return {"sense_map_update_ms": round(float(np.median(a)), 3), "sense_map_update_ms_p99": round(float(np.percentile(a, 99)), 3),
            "sense_fit_ms": round(float(np.median(b)), 3), "sense_fit_ms_p99": round(float(np.percentile(b, 99)), 3), "sense_boxes_median": int(np.median(boxes))}


def bench_sense_to_setpoint(t_max_s: float = 40.0) -> dict:
    """Real time, the bundled simulator, the Quickstart forest on the depth camera with no map:
    from the companion reading a frame off its sensor port to sending the setpoint computed on
    the map holding it (the tick that read it), p50/p99, and the map update's own cost."""
    import tempfile
    with tempfile.TemporaryDirectory() as d:
        summ = Path(d) / "s.json"
        subprocess.run([sys.executable, "-m", "offboard", "fly", "--scenario", "forest", "--sense", "depth",
                        "--realtime", "--quiet", "--t-max", f"{t_max_s:g}", "--summary", str(summ)],
                       capture_output=True, text=True, timeout=t_max_s + 120, cwd=str(ROOT))
        if not summ.exists():
            raise RuntimeError("the real-time sensing flight wrote no summary")
        sg = json.loads(summ.read_text()).get("sensing") or {}
    return {"sense_to_setpoint_ms": sg.get("to_setpoint_ms_p50"), "sense_to_setpoint_ms_p99": sg.get("to_setpoint_ms_p99"),
            "sense_update_in_flight_ms": sg.get("update_ms_p50"), "sense_update_in_flight_ms_p99": sg.get("update_ms_p99"),
            "sense_frames_in_flight": sg.get("frames")}


if __name__ == "__main__":
    print(json.dumps(bench_sensors()))
