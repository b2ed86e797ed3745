"""A pilot taking over from the GCS link, the companion killed, and stale telemetry, on real PX4
SITL, mid-flight through a forest. Timings are PX4's and the companion's, seen at the relay (every
setpoint the companion sent) and on the GCS link; judged on SIH's ground truth."""
from __future__ import annotations

import json

import numpy as np

from .conftest import fly
from .test_px4_forest import FAILSAFE_MODES, RADIUS_M

CONTROL_PERIOD_S = 0.01          # the companion's default 100 Hz
PX4_HEARTBEAT_S = 1.0            # PX4 sends HEARTBEAT at 1 Hz whatever is asked
COM_OF_LOSS_T_S = 1.0            # PX4 v1.16 default
# PX4's failsafe seen on the GCS link after the companion's last setpoint: COM_OF_LOSS_T, PX4's
# fixed delay, then up to one 1 Hz HEARTBEAT. Measured over 20 kills (scripts/px4_kill_study.py):
# min 1.152, median 1.529, p95 1.896, max 1.986 s; once 2.37 s on a loaded machine (issue 19).
# Bounds: never before the timeout, at most the largest seen + 0.5 s (0.13 s beyond the loaded one).
FAILSAFE_AFTER_LAST_SETPOINT_S = (COM_OF_LOSS_T_S - 0.05, 1.986 + 0.5)


def _first_mode_after(f, t0: float, exclude=("OFFBOARD",)):
    for t, mode, armed in f.gcs["modes"]:
        if t > t0 and mode not in exclude:
            return t, mode, armed
    return None


def _outcome_event_t(f) -> float:
    return next(e["t_rx"] for e in f.events if e.get("event") == "outcome")


def _report(f, **kw) -> dict:
    doc = {"case": f.meta["case"], "outcome": f.summary and f.summary.get("outcome"),
           "modes": [m for _, m, _ in f.gcs["modes"]], **kw}
    (f.out / "figures.json").write_text(json.dumps(doc, indent=1, default=float) + "\n")
    print(json.dumps(doc, default=float))
    return doc


def test_pilot_takes_over_from_the_gcs_link():
    f = fly("takeover", "takeover", seed=3)
    t_act = f.meta["t_action"]
    t_seen = _outcome_event_t(f)
    last_sp = float(f.setpoints[-1, 0])
    hold = _first_mode_after(f, t_act)
    settle = f.window(t_act + 4.0, None)
    speed_after = float(np.linalg.norm(f.v_ned[settle], axis=1).max())
    clear, air = f.clearances(), f.airborne()
    ours = air & f.window(None, t_act)
    theirs = air & f.window(t_act, None)
    doc = _report(f, companion_saw_s=t_seen - t_act, last_setpoint_after_seen_s=last_sp - t_seen,
                  px4_mode=hold[1] if hold else None, truth_speed_4s_after_max=speed_after,
                  truth_min_clearance_m=float(clear[ours].min()),
                  truth_min_clearance_in_px4_hold_m=float(clear[theirs].min()))
    assert f.summary["outcome"] == "pilot_override" and f.summary["exit_code"] == 7
    assert hold is not None and hold[1] == "AUTO.LOITER" and hold[2], f.gcs["modes"]
    # PX4 says so only in its 1 Hz HEARTBEAT: the companion learns it within one heartbeat ...
    assert doc["companion_saw_s"] <= PX4_HEARTBEAT_S + 0.3, doc
    # ... and stops streaming within one control period of learning it.
    assert doc["last_setpoint_after_seen_s"] <= CONTROL_PERIOD_S + 0.01, doc
    assert speed_after < 0.6, doc                  # PX4 holds
    # Until the pilot took over; after it PX4's Hold (which knows no obstacles) brakes and
    # wanders about 1 m: reported, not the companion's to keep.
    assert doc["truth_min_clearance_m"] > RADIUS_M
    assert not FAILSAFE_MODES & set(doc["modes"])
    assert f.setpoints_ok()


def test_companion_killed_mid_flight_px4_failsafe_follows():
    f = fly("kill", "kill", seed=4)
    t_kill = f.meta["t_action"]
    last_sp = float(f.setpoints[-1, 0])
    fs = _first_mode_after(f, t_kill)
    z0 = float(np.interp(t_kill, f.t, f.p_ned[:, 2]))
    descent = float(f.p_ned[-1, 2] - z0)
    doc = _report(f, last_setpoint_after_kill_s=last_sp - t_kill,
                  failsafe_mode=fs[1] if fs else None, failsafe_after_last_setpoint_s=(fs[0] - last_sp) if fs else None,
                  truth_descent_m=descent, truth_min_clearance_m=float(f.clearances()[f.airborne()].min()))
    assert doc["last_setpoint_after_kill_s"] <= CONTROL_PERIOD_S + 0.01, doc
    assert fs is not None, f.gcs["modes"]
    # COM_OF_LOSS_T after the last setpoint, seen in the next 1 Hz heartbeat.
    lo, hi = FAILSAFE_AFTER_LAST_SETPOINT_S
    assert lo <= doc["failsafe_after_last_setpoint_s"] <= hi, doc
    assert descent > 1.0, doc                      # PX4's no-RC failsafe descends (COM_OBL_RC_ACT 0)


def test_stale_telemetry_stops_the_stream_and_px4_takes_over():
    f = fly("stale", "stale", seed=5)
    t_freeze = f.meta["t_action"]
    last_sp = float(f.setpoints[-1, 0])
    fs = _first_mode_after(f, t_freeze)
    doc = _report(f, last_setpoint_after_freeze_s=last_sp - t_freeze,
                  failsafe_mode=fs[1] if fs else None,
                  failsafe_after_last_setpoint_s=(fs[0] - last_sp) if fs else None,
                  reason=f.summary["reason"])
    assert f.summary["outcome"] == "stale_telemetry" and f.summary["exit_code"] == 6, f.summary["reason"]
    stale_s = 0.5                                  # MissionConfig.stale_s, from the last state message
    assert stale_s - 0.05 <= doc["last_setpoint_after_freeze_s"] <= stale_s + 2 * CONTROL_PERIOD_S + 0.05, doc
    assert fs is not None
    lo, hi = FAILSAFE_AFTER_LAST_SETPOINT_S
    assert lo <= doc["failsafe_after_last_setpoint_s"] <= hi, doc
    assert f.setpoints_ok()
