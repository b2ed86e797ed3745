"""An abort near a surface on real PX4 SITL: the companion is stopped (SIGINT, an operator's stop)
in the 2.5 m wall gap's mouth, and hands over to PX4's Hold at a point back along the path flown
(MAV_CMD_DO_REPOSITION; offboard/mission/runner.py `_safe_hold_point`, docs/COMPANION.md "Hold
point"), not where it was: PX4's Hold wanders 0.7-0.8 m in truth there. Judged on SIH's truth
over the 12 s after the companion's exit."""
from __future__ import annotations

import numpy as np

from offboard.config import load_map

from .conftest import fly
from .test_px4_forest import RADIUS_M

# Measured over the 4 flights of this case before it joined the suite (truth, after the companion's
# exit): the last 3 s within 0.62-0.77 m of the Hold point, clearance there >= 1.26-1.40 m; at the
# stop (the vehicle braking into the gap) 1.04-1.12 m.
HOLD_NEAR_M = 1.2          # PX4's Hold wander about its point in truth (EKF2's error included)
HELD_CLEARANCE_M = 1.1     # from the walls in the last 3 s


def test_an_operators_stop_in_the_gap_holds_back_along_the_path_flown():
    f = fly("hold_point_gap", "interrupt", scene="wall_gap_2p5")
    s = f.summary
    assert s["outcome"] == "interrupted" and s["hold_confirmed"] is True, s["reason"]
    hp = s["hold_point"]
    assert hp is not None and hp["from_m"] > 0.3, hp
    walls = load_map(f.out / "map.yaml")
    p_hold = walls.from_map_frame(np.array(hp["at_map"], float))
    assert walls.clearance_ned(p_hold) >= 0.75 + 1.0 - 0.05       # the margin and HOLD_CLEAR_M
    clr = f.clearances()
    after = f.window(f.meta["t_action"], None) & f.airborne()
    last = f.window(f.t[-1] - 3.0, None)
    far = float(np.linalg.norm(f.p_ned[last, :2] - p_hold[:2], axis=1).max())
    print(f"hold point {hp}: truth in the last 3 s <= {far:.2f} m from it, clearance >= {clr[last].min():.2f} m; "
          f"after the stop >= {clr[after].min():.2f} m")
    assert "AUTO.LOITER" in [m for _, m, _ in f.gcs["modes"]][-1:]
    assert far < HOLD_NEAR_M
    assert clr[last].min() > HELD_CLEARANCE_M
    assert clr[after].min() > RADIUS_M + 0.5
