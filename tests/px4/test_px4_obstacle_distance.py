"""Shown to PX4 (issue 21, item 5): a seeded forest flown on real PX4 SITL with
`--obstacle-distance`: the flight is judged on SIH's truth as the forest tests judge it, and PX4's
own ULog must hold the companion's OBSTACLE_DISTANCE as uORB `obstacle_distance`, at the rate sent,
in LOCAL_NED, with the nearest return the companion sent."""
from __future__ import annotations

import numpy as np
import pytest

from mavlink_px4 import mavlink

from .conftest import fly
from .test_px4_forest import RADIUS_M, check_forest_flight

RATE_HZ = 10.0
SDLOG_VISION_AND_AVOIDANCE = 1 << 7      # PX4's logger profile bit that logs obstacle_distance


def test_px4_logs_what_the_companion_shows_it():
    f = fly("forest_obstacle_distance", "forest", seed=2, extra=f"--obstacle-distance {RATE_HZ:g}")
    check_forest_flight(f)
    check_obstacle_distance_logged(f)


def check_obstacle_distance_logged(f) -> None:
    """PX4's ULog holds the companion's OBSTACLE_DISTANCE at the rate sent, LOCAL_NED, nearest as sent."""
    from pyulog import ULog
    mine = f.summary["obstacle_distance"]
    (ulg,) = sorted((f.out / "px4").rglob("*.ulg"))
    u = ULog(str(ulg), ["obstacle_distance"])
    assert int(u.initial_parameters["SDLOG_PROFILE"]) & SDLOG_VISION_AND_AVOIDANCE, u.initial_parameters
    (d,) = u.data_list
    t = d.data["timestamp"] * 1e-6
    cm = np.column_stack([d.data[f"distances[{i}]"] for i in range(72)]).astype(np.int64)
    rate = (len(t) - 1) / (t[-1] - t[0])
    print({"logged": len(t), "sent": mine["sent"], "rate_hz": round(rate, 2), "nearest_sent_m": mine["nearest_m"]})
    assert len(t) >= 0.95 * mine["sent"] and rate == pytest.approx(RATE_HZ, rel=0.05)
    assert set(d.data["frame"].tolist()) == {mavlink.MAV_FRAME_LOCAL_NED}
    assert set(d.data["increment"].round(3).tolist()) == {5.0}
    valid = cm[(cm >= d.data["min_distance"][:, None]) & (cm <= d.data["max_distance"][:, None])]
    assert valid.size and abs(valid.min() / 100.0 - mine["nearest_m"]) <= 0.011
    assert valid.min() / 100.0 > RADIUS_M        # nothing inside the body was ever shown
