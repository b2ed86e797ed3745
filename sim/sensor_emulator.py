"""`python -m sim.sensor_emulator`: the bundled simulator's sensors on a vehicle someone else
simulates (issue 21 item 2, docs/SENSING.md). PX4's SIH simulates no horizontal sensor; this
process reads SIH's ground truth (HIL_STATE_QUATERNION, PX4 sends it to 19410 at ~25 Hz inside
../shared/px4_sitl/run's namespace), ray-casts the same sensors (sim/sensors.py) against a world
file the companion never sees, and sends the same streams as `python -m sim --sense` to the
companion's sensor port: OBSTACLE_DISTANCE for the planar sensor, one datagram per depth frame.

Frames. The truth's lat/lon/alt are projected about `--origin` (EKF2's GPS_GLOBAL_ORIGIN: the
world is laid in PX4's local NED frame) with PX4's map projection; heights are measured from the
first sample (the vehicle on its pad: the world's ground), as the real-PX4 judge measures them.
A frame's capture time is when its truth sample arrived, on this computer's monotonic clock (SIH
sends time_usec 0): the companion reads it with `--sensor-clock host`, as it would a camera driver's. `--forward PORT` re-sends every datagram received (a judge keeps its own record).
"""
from __future__ import annotations

import argparse
import json
import os
import signal
import socket
import sys
import time

import numpy as np

from mavlink_px4 import adapter
from offboard import frames
from offboard.config import ConfigError, load_map
from sim import sensing


class TruthPose:
    """HIL_STATE_QUATERNION -> (t_s on PX4's clock, p_ned, R_ned_frd), heights from the first sample."""

    def __init__(self, origin):
        self.origin = tuple(float(x) for x in origin)
        self.z_pad = None

    def __call__(self, msg):
        p = frames.geodetic_to_ned(msg.lat * 1e-7, msg.lon * 1e-7, msg.alt * 1e-3, *self.origin)
        if self.z_pad is None:
            self.z_pad = float(p[2])
        p = np.array([p[0], p[1], p[2] - self.z_pad])
        q = np.asarray(msg.attitude_quaternion, float)
        if not (np.all(np.isfinite(p)) and np.all(np.isfinite(q)) and abs(np.linalg.norm(q) - 1.0) < 1e-3):
            return None
        # SIH (v1.16) sends time_usec 0: a capture is stamped on this computer's monotonic clock
        # when its truth sample arrives (the companion: --sensor-clock host, as for a camera driver)
        return time.monotonic(), p, frames.quat_to_rot(q / np.linalg.norm(q))


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="python -m sim.sensor_emulator", description=__doc__.split("\n\n")[0])
    ap.add_argument("--world", required=True, help="the world the sensors see (a map file, PX4's local NED)")
    ap.add_argument("--origin", type=float, nargs=3, required=True, metavar=("LAT", "LON", "ALT"),
                    help="EKF2's origin (GPS_GLOBAL_ORIGIN): deg, deg, m AMSL")
    ap.add_argument("--truth-port", type=int, default=19410, help="where SIH's HIL_STATE_QUATERNION arrives")
    ap.add_argument("--forward", type=int, default=0, metavar="PORT", help="re-send every truth datagram here")
    ap.add_argument("--host", default="127.0.0.1")
    ap.add_argument("--sense", choices=sensing.SENSE, required=True)
    ap.add_argument("--sensor-port", type=int, required=True, help="the companion's sensor port")
    ap.add_argument("--sensor-noise", type=float, default=None, metavar="FRAC")
    ap.add_argument("--sensor-dropout", type=float, default=None, metavar="P")
    ap.add_argument("--sensor-latency-ms", type=float, default=None, metavar="MS")
    ap.add_argument("--sensor-fov", type=float, default=None, metavar="DEG")
    ap.add_argument("--sensor-rate", type=float, default=None, metavar="HZ")
    ap.add_argument("--sensor-seed", type=int, default=0)
    ap.add_argument("--summary", default=None, metavar="FILE.json", help="counts at exit")
    ap.add_argument("--t-max", type=float, default=3600.0, help="stop after this many seconds of wall time")
    return ap


def main(argv=None) -> int:
    a = build_parser().parse_args(argv)
    try:
        world = load_map(a.world)
        models = sensing.models(a.sense, a.sensor_noise, a.sensor_dropout,
                                None if a.sensor_latency_ms is None else a.sensor_latency_ms / 1000.0,
                                a.sensor_fov, a.sensor_rate)
    except (ConfigError, ValueError) as exc:
        print(f"sensor_emulator: error: {exc}", file=sys.stderr)
        return 2
    rig = sensing.SensorRig(models, world.with_ground_default(9.81), a.host, a.sensor_port, a.sensor_seed)
    pose = TruthPose(a.origin)
    parser = adapter.Parser()
    rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    rx.bind((a.host, a.truth_port))
    rx.settimeout(0.2)
    fwd = (a.host, a.forward) if a.forward else None
    counts = {"datagrams": 0, "truth": 0, "bad_truth": 0}
    stop = []
    signal.signal(signal.SIGTERM, lambda *_: stop.append(1))
    signal.signal(signal.SIGINT, lambda *_: stop.append(1))
    print(json.dumps({"event": "ready", "truth_port": a.truth_port, "sensor_port": a.sensor_port}), flush=True)
    t_end = time.monotonic() + a.t_max
    try:
        while not stop and time.monotonic() < t_end:
            try:
                data, _ = rx.recvfrom(65536)
            except socket.timeout:
                continue
            except OSError:
                break
            counts["datagrams"] += 1
            if fwd:
                rx.sendto(data, fwd)
            for msg in parser.parse(data):
                if msg.get_type() != "HIL_STATE_QUATERNION":
                    continue
                got = pose(msg)
                if got is None:
                    counts["bad_truth"] += 1
                    continue
                counts["truth"] += 1
                rig.step(*got)
    finally:
        rx.close()
        rig.close()
        out = {"event": "exit", **counts, **rig.summary()}
        print(json.dumps(out), flush=True)
        if a.summary:                    # whole or not at all
            tmp = f"{a.summary}.tmp{os.getpid()}"
            with open(tmp, "w") as fh:
                json.dump(out, fh, indent=1)
            os.replace(tmp, a.summary)
    return 0


if __name__ == "__main__":
    sys.exit(main())
