"""The simulator's half of one lockstep cycle, part by part, in-process (no sockets): microseconds
per call, median. Run by `benchmarks/cycle.py` (`offboard bench`) as a process of its own: the
one benchmark that imports the simulator, which never shares a process with the companion's half.

  python -m benchmarks.simcycle
"""
from __future__ import annotations

import json
import os

import numpy as np

os.environ.setdefault("MAVLINK20", "1")
from mavlink_px4 import adapter, dialect as mv  # noqa: E402

from .timing import timed  # noqa: E402


def _timed(f, n: int) -> float:
    """Median of n calls, microseconds."""
    return timed(f, n)[0]


def parts(sc) -> dict:
    from sim import telemetry
    from sim.app import SimConfig, Simulator
    from sim.setpoints import Setpoint, decode
    sim = Simulator(SimConfig(map=sc.map_path, start=tuple(sc.start_map), airborne=True, lockstep=True,
                              api_port=0, api_listen=0, gcs_port=0, gcs_listen=0))
    try:
        sim.warm_up()
        c = sim.commander
        c.armed, c.user_mode = True, "OFFBOARD"
        sim.lockstep.setpoint = Setpoint("rates", np.array([0.0, 0.0, 0.0]), None, 0.5)
        enc, parser = adapter.encoder(245, 190), adapter.Parser()
        sat = mv.MAVLink_set_attitude_target_message(1000, 1, 1, 128, [1.0, 0.0, 0.0, 0.0], 0.0, 0.0, 0.0,
                                                     0.5).pack(enc)
        msg = parser.parse(sat)[0]
        out = {}
        out["s_parse_set_attitude_target_us"] = _timed(lambda: parser.parse(sat), 3000)
        out["s_decode_us"] = _timed(lambda: decode(msg, 0.5, sim.lockstep.rate_max, sim.lockstep.stats), 3000)

        def step():
            c.last_setpoint_t = sim.flight.t_sim        # keep the offboard stream alive
            sim.step()
        out["s_step_us"] = _timed(step, 2000)
        v = sim.flight.vehicle
        out["s_vehicle_step_us"] = _timed(lambda: v.step(np.zeros(3), 0.5, True, False), 3000)
        out["s_clearance_us"] = _timed(lambda: sim.flight.world.clearance(v.state.p_ned), 3000)
        out["s_build_odometry_us"] = _timed(lambda: telemetry.build("ODOMETRY", sim.flight, c), 3000)
        m = telemetry.build("ODOMETRY", sim.flight, c)
        out["s_pack_odometry_us"] = _timed(lambda: m.pack(sim.links["api"].mav), 3000)
        return out
    finally:
        sim.close()


if __name__ == "__main__":
    from offboard.config import load_scenario
    from offboard.paths import resolve_config
    sc = load_scenario(str(resolve_config("scenarios", "forest")))
    print(json.dumps({k: round(v, 1) for k, v in parts(sc).items()}))
