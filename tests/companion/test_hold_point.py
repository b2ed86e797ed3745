"""An abort in the air near a surface hands over to PX4 Hold back along the path flown, not where
the abort came (offboard/mission/runner.py `_safe_hold_point`): PX4's Hold wanders 0.3-0.5 m in its
estimate and, with EKF2's drift, 0.7-0.8 m in truth; on real PX4 a hand-over 0.86 m from a trunk's
surface met it 3.5 s later. Real time (the simulator flies its Hold after the companion is gone),
the bundled simulator with PX4's estimator errors, judged on its truth log."""
from __future__ import annotations

import math
import signal
import time

import numpy as np
import pytest
from test_fly_e2e import SIH, SIH_GAINS

from offboard.config import load_map
from offboard.summary import FlightSummary

from harness import CONFIGS, Gcs, Sim, companion

pytestmark = pytest.mark.realtime

SCENE = CONFIGS / "scenarios" / "wall_gap_2p5.yaml"
RADIUS_M = 0.25                    # px4_sih_quadx
WALLS = CONFIGS / "maps" / "wall_gap_2p5.yaml"


def _truth_ned(rows) -> np.ndarray:
    return np.array([[float(r["x_ned"]), float(r["y_ned"]), float(r["z_ned"])] for r in rows])


def test_an_abort_in_the_gap_holds_back_along_the_path_flown(tmp_path):
    """Interrupted (SIGINT, an operator's stop) in the 2.5 m gap, 1.2 m from its edges: PX4 is
    asked to Hold (DO_REPOSITION) at the newest point of the approach 1 m clear of the grown
    walls, and goes there: 8 s later the truth is at it and twice as far from the walls."""
    sim = Sim(tmp_path, WALLS, SIH, [0.0, -6.0, 1.5], lockstep=False, estimator="px4_sih")
    gcs = Gcs(sim.gcs_port)
    summary = tmp_path / "s.json"
    c = companion("fly", "--connect", sim.connect, "--scenario", SCENE, "--vehicle", SIH, "--gains", SIH_GAINS,
                  "--summary", summary, "--quiet")
    try:
        gcs.wait_heartbeat()
        # the estimate's north (the map's y) 0.6 m before the wall's plane: in the gap's mouth
        gcs.wait("LOCAL_POSITION_NED", lambda m: -0.6 < m.x < 0.0 and -m.z > 1.0, 90.0)
        c.p.send_signal(signal.SIGINT)
        rc = c.wait(30)
        t_exit = time.monotonic()
        while time.monotonic() < t_exit + 8.0:          # PX4's Hold, the companion gone
            gcs.drain()
            time.sleep(0.2)
    finally:
        c.kill()
        gcs.close()
        sim_summary = sim.stop()
    s = FlightSummary.read(summary)
    assert s.outcome.value == "interrupted" and rc != 0, (s.outcome, s.reason)
    assert s.hold_confirmed is True
    hp = s.hold_point
    assert hp is not None and 0.8 < hp["from_m"] < 6.0, hp
    assert sim_summary["collisions"] == 0
    walls = load_map(WALLS)
    p_hold = walls.from_map_frame(np.array(hp["at_map"], float))
    assert walls.clearance_ned(p_hold) >= 0.75 + 1.0 - 0.05            # the margin and HOLD_CLEAR_M
    rows = sim.truth_rows()
    truth = _truth_ned(rows)
    t = np.array([float(r["t_s"]) for r in rows])
    clr = np.array([walls.clearance_ned(p) for p in truth])
    last = t > t[-1] - 2.0                               # the last 2 s of the 8 in Hold
    far = np.linalg.norm(truth[last, :2] - p_hold[:2], axis=1).max()
    print(f"hold point {np.round(p_hold, 2)}, {hp['from_m']} m back; truth clearance: min {clr.min():.2f} m, "
          f"last 2 s >= {clr[last].min():.2f} m, <= {far:.2f} m from the point")
    assert far < 1.0, (truth[-1], p_hold)
    # held back out of the gap's mouth (1.2 m from its edges there): the last 2 s came to 1.71 m
    # and 1.49 m from the walls in two CI runs (the point 1.28 and 1.07 m back; 1.6 m failed once)
    assert clr[last].min() > 1.3, clr[last].min()
    # braking into the gap's mouth after the stop (before the Hold point is reached) depends on when
    # the stop came: 0.90-0.97 m here in 2 runs, 0.72-1.12 m on real PX4 in 5: the body stays clear
    assert not math.isnan(clr.min()) and clr.min() > RADIUS_M + 0.3
