"""Take-off from the ground, a seeded forest laid around home, goal, PX4 Hold: on real PX4 SITL with
the companion's defaults, judged on SIH's ground truth."""
from __future__ import annotations

import json
import os

import numpy as np
import pytest

from offboard.config import load_vehicle

from .conftest import REPO, fly

VEHICLE = load_vehicle(REPO / "configs" / "vehicles" / "px4_sih_quadx.yaml")
RADIUS_M = VEHICLE.radius_m
MIN_HEIGHT_M = 0.3            # truth, after the climb: issue 17's bound
FAILSAFE_MODES = {"POSCTL", "ALTCTL", "AUTO.LAND", "AUTO.RTL", "AUTO.PRECLAND", "STABILIZED", "MANUAL"}


def figures(f) -> dict:
    """What the README's table and the closing notes quote, from the truth."""
    s = f.summary
    air = f.airborne()
    clear = f.clearances()
    t_exit = f.meta["t_companion_exit"]
    after = f.window(t_exit + 1.0, None)
    fly_t = f.companion_phase_time("fly")
    in_fly = f.window(fly_t, t_exit) & air
    yaw = f.yaw_deg()
    t_reached = f.companion_event_time("reached")
    doc = {"seed": f.meta["seed"], "backend": f.meta["backend"], "outcome": s["outcome"],
           "time_to_goal_s": s["time_to_goal"], "estimate_min_clearance_m": s["min_clearance"],
           "truth_min_clearance_m": round(float(clear[air].min()), 3),
           # the approach: past the goal before the criteria were met (the vehicle then hovers:
           # its wander there is EKF2's position error plus the hover figure of test_hover_...)
           "overshoot_m": round(f.overshoot_m(fly_t, t_reached), 3),
           "excursion_past_goal_holding_m": round(f.overshoot_m(t_reached, t_exit), 3),
           "truth_goal_error_in_hold_m": round(float(f.distance_to_goal()[after].max()), 3) if after.any() else None,
           "truth_yaw_range_deg": round(float(np.ptp(yaw[in_fly])), 1) if in_fly.any() else None,
           "modes": [m for _, m, _ in f.gcs["modes"]], "setpoints": len(f.setpoints),
           "rate_saturated_ticks": s["rate_saturated_ticks"], "scene": f.meta.get("scene", "forest"),
           "estimate_max_tilt_deg": s.get("max_tilt_deg"), "estimate_lowest_height_m": s.get("lowest_height_m"),
           "envelope_ticks": s.get("envelope_ticks"), "cert_clean": (s.get("certificate") or {}).get("cert_clean"),
           # the climb's first sample onward (tilt) and the flight after the climb (height), truth
           "truth_max_tilt_deg": f.envelope(f.companion_phase_time("climb"), t_exit)["truth_max_tilt_deg"],
           "truth_lowest_height_m": f.envelope(fly_t, t_exit)["truth_lowest_height_m"],
           "setpoint_rate_hz": s.get("setpoint_rate_hz"), "realtime_clock": s.get("realtime_clock")}
    (f.out / "figures.json").write_text(json.dumps(doc, indent=1) + "\n")
    print(json.dumps(doc))
    return doc


def check_forest_flight(f) -> None:
    doc = figures(f)
    s = f.summary
    assert s["outcome"] == "reached" and s["exit_code"] == 0, s["reason"]
    assert doc["truth_lowest_height_m"] >= MIN_HEIGHT_M, doc        # never near the ground after the climb
    assert doc["truth_max_tilt_deg"] <= VEHICLE.tilt_max_deg, doc   # never tilted past MPC_TILTMAX_AIR
    assert doc["rate_saturated_ticks"] == 0, doc
    assert f.companion_event_time("reached") is not None
    assert f.setpoints_ok(), "a setpoint out of range or not finite reached PX4"
    assert doc["truth_min_clearance_m"] > RADIUS_M, doc
    assert doc["overshoot_m"] <= 0.5, doc
    assert not FAILSAFE_MODES & set(doc["modes"]), f"PX4 failsafe: {doc['modes']}"
    assert f.gcs["modes"][-1][1:] == ["AUTO.LOITER", True], "not left armed in Hold"
    assert s["hold_confirmed"] is True
    # after the hand-over PX4's own Hold wanders (its truth range -1.62..+1.06 m: docs/SIMULATOR.md)
    assert doc["truth_goal_error_in_hold_m"] < 2.0, doc


# Six seeded forests in CI (each ~42 s of PX4 time); PX4_FORESTS=10 flies the ten of the README's
# table, and scripts/px4_envelope_study.py flies them all with the head-on and envelope scenes.
FOREST_SEEDS = range(int(os.environ.get("PX4_FORESTS", "6")))


@pytest.mark.parametrize("seed", FOREST_SEEDS)
def test_forest_pymavlink(seed):
    check_forest_flight(fly(f"forest_{seed}", "forest", seed=seed))


def test_forest_mavsdk():
    check_forest_flight(fly("forest_mavsdk_10", "forest", seed=10, backend="mavsdk"))


def test_hover_wander_within_pxs_own_hold():
    """The companion holding its take-off point for 30 s: PX4's estimate stays within 0.3 m rms of
    it (PX4's own Hold, measured the same way: 0.32 m rms about its mean in the estimate)."""
    f = fly("hover", "hover", hover_s=30.0)
    phases = {e["phase"]: e["t_rx"] for e in f.events if e.get("event") == "phase"}
    w = f.hover_wander(phases["at_goal"] + 5.0, phases["exit_hold"], f.meta["goal_ned"])
    (f.out / "figures.json").write_text(json.dumps(w, indent=1) + "\n")
    print(json.dumps(w))
    assert f.summary["outcome"] == "reached"
    assert w["estimate_rms_m"] <= 0.3, w
    assert w["truth_rms_m"] <= 0.6, w      # EKF2's own position error is 0.26 m rms east
    assert f.setpoints_ok()
