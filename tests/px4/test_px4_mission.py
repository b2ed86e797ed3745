"""Issue 18 on real PX4 SITL: a mission uploaded over the GCS link as QGroundControl does
(take-off, five waypoints through three rooms joined by doors on opposite sides, land) is
downloaded by `offboard mission` and flown in OFFBOARD, each leg routed round the walls; judged on
SIH's truth: no wall touched, every waypoint passed, PX4 left as the last item says (landed,
disarmed)."""
from __future__ import annotations

import json

import numpy as np

from .conftest import fly
from .test_px4_forest import MIN_HEIGHT_M, RADIUS_M, VEHICLE

MAV_LANDED_STATE_ON_GROUND = 1


def test_px4_mission_through_rooms_is_flown_with_avoidance():
    f = fly("mission_rooms", "mission", scene="rooms_doors", timeout_s=300.0)
    assert f.meta["mission_ack"] == 0, f.meta.get("mission_ack")          # PX4 accepted the upload
    s = f.summary
    air = f.airborne()
    clear = f.clearances()
    wps = np.array(f.meta["mission_waypoints_ned"], float)
    passed = [float(np.min(np.linalg.norm(f.p_ned[air] - w, axis=1))) for w in wps[:-1]]
    t_exit = f.meta["t_companion_exit"]
    # after the climb and before PX4's landing began (the LAND item): never near the ground
    env = f.envelope(f.companion_phase_time("fly"), f.companion_phase_time("landing") or t_exit)
    doc = {"outcome": s["outcome"], "reason": s["reason"], "truth_min_clearance_m": round(float(clear[air].min()), 3),
           "waypoint_truth_miss_m": [round(x, 3) for x in passed], "legs": (s.get("route") or {}).get("legs"),
           "landed": f.gcs["landed"][-1][1] if f.gcs["landed"] else None, "final_mode": f.gcs["modes"][-1],
           "rate_saturated_ticks": s["rate_saturated_ticks"], **env}
    (f.out / "figures.json").write_text(json.dumps(doc, indent=1) + "\n")
    print(json.dumps(doc))
    assert s["outcome"] == "landed" and s["exit_code"] == 0, s["reason"]
    assert doc["legs"] == len(wps)
    assert doc["truth_min_clearance_m"] > RADIUS_M, doc
    assert max(passed) < 1.5, doc                   # each waypoint: within 0.5 m on the estimate, EKF2 adds ~0.5
    assert doc["landed"] == MAV_LANDED_STATE_ON_GROUND and doc["final_mode"][2] is False, doc
    assert doc["rate_saturated_ticks"] == 0 and doc["truth_max_tilt_deg"] <= VEHICLE.tilt_max_deg, doc
    assert doc["truth_lowest_height_m"] >= MIN_HEIGHT_M, doc
    assert f.setpoints_ok()
