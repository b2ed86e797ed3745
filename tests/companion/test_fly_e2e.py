"""End to end: `offboard fly` and the simulator as separate processes over UDP loopback."""
import csv

import numpy as np
import pytest

from offboard import frames
from offboard.summary import FlightSummary

from harness import CONFIGS, Sim, assert_setpoints_clean, companion, truth_clearance, truth_overshoot
from test_law_on_truth import assert_nearly_monotone, fly_start_time, v1_on_truth

FOREST = CONFIGS / "scenarios" / "forest.yaml"
DEBRIS = CONFIGS / "scenarios" / "debris.yaml"
SIH = CONFIGS / "vehicles" / "px4_sih_quadx.yaml"
SIH_GAINS = CONFIGS / "gains" / "sih_rate.yaml"


def fly(tmp_path, sim, *args, timeout_s=240):
    summary = tmp_path / "summary.json"
    log = tmp_path / "log.csv"
    c = companion("fly", "--connect", sim.connect, "--summary", summary, "--log", log, "--quiet", *args)
    try:
        rc = c.wait(timeout_s)
    finally:
        c.kill()
    sim_summary = sim.stop()
    assert summary.exists(), "".join(c.err[-20:])
    return rc, FlightSummary.read(summary).to_json_dict(), sim_summary, log


def check_flight(rc, s, sim_summary, sim, map_path, vehicle):
    print(f"outcome {s['outcome']}: time to goal {s['time_to_goal']} s, min clearance {s['min_clearance']} m, "
          f"setpoint rate {s['setpoint_rate_hz']} Hz, backend {s['backend']}, lockstep {s['lockstep']}")
    assert rc == 0 and s["outcome"] == "reached" and s["reached"], s
    assert sim_summary["collisions"] == 0
    assert truth_clearance(sim.truth_rows(), map_path) > 0.0
    assert_setpoints_clean(sim_summary, vehicle)


@pytest.mark.parametrize("vehicle, gains", [
    ("paper_quadrotor", CONFIGS / "gains" / "forest_rate.yaml"),
    ("px4_sih_quadx", SIH_GAINS),
])
def test_forest_lockstep(tmp_path, vehicle, gains):
    vfile = CONFIGS / "vehicles" / f"{vehicle}.yaml"
    sim = Sim(tmp_path, CONFIGS / "maps" / "forest.yaml", vfile, [-20, -20, 1], lockstep=True)
    try:
        rc, s, ss, log = fly(tmp_path, sim, "--scenario", FOREST, "--vehicle", vfile, "--gains", gains,
                             "--lockstep")
    finally:
        sim.proc.kill()
    check_flight(rc, s, ss, sim, CONFIGS / "maps" / "forest.yaml", vfile)
    overshoot = truth_overshoot(sim.truth_rows(), frames.enu_to_ned(np.array([-20.0, -20.0, 1.0])),
                                frames.enu_to_ned(np.array([0.0, 0.0, 5.0])))
    print(f"{vehicle}: time to goal {s['time_to_goal']} s, min clearance {s['min_clearance']} m, "
          f"overshoot {overshoot:.3f} m (truth)")
    assert overshoot <= 0.5        # the force observer cannot wind up (issue 9)
    yaw = np.degrees(np.unwrap([float(r["yaw"]) for r in csv.DictReader(open(log)) if r["phase"] in ("fly", "at_goal")]))
    print(f"{vehicle}: heading held within {np.abs(yaw - yaw[0]).max():.1f} deg")
    assert np.abs(yaw - yaw[0]).max() < 6.0      # heading hold (the law leaves the yaw rate free)
    V1 = v1_on_truth(sim.truth_rows(), fly_start_time(log), [0.0, 0.0, 5.0], vfile, gains)
    assert_nearly_monotone(V1)


def test_debris_lockstep(tmp_path):
    """The satellite among debris with the repository's configs (debris_rate.yaml, nanosat.yaml)."""
    gains = CONFIGS / "gains" / "debris_rate.yaml"
    vfile = CONFIGS / "vehicles" / "nanosat.yaml"
    sim = Sim(tmp_path, CONFIGS / "maps" / "debris.yaml", vfile, [-8.5, -8.5, 0.5], lockstep=True)
    try:
        rc, s, ss, _ = fly(tmp_path, sim, "--scenario", DEBRIS, "--vehicle", vfile, "--gains", gains,
                           "--rate", "10", "--lockstep", "--pos-tol", "0.2", "--vel-tol", "0.05")
    finally:
        sim.proc.kill()
    check_flight(rc, s, ss, sim, CONFIGS / "maps" / "debris.yaml", vfile)
    print(f"debris: time to goal {s['time_to_goal']} s, min clearance {s['min_clearance']} m")


@pytest.mark.realtime
@pytest.mark.parametrize("backend", ["pymavlink", "mavsdk"])
def test_forest_realtime_100hz(tmp_path, backend):
    sim = Sim(tmp_path, CONFIGS / "maps" / "forest.yaml", SIH, [-20, -20, 1], lockstep=False)
    try:
        rc, s, ss, _ = fly(tmp_path, sim, "--scenario", FOREST, "--vehicle", SIH, "--gains", SIH_GAINS,
                           "--rate", "100", "--backend", backend)
    finally:
        sim.proc.kill()
    check_flight(rc, s, ss, sim, CONFIGS / "maps" / "forest.yaml", SIH)
    assert s["range_height"]["active"] and s["range_height"]["used"] > 20, s["range_height"]   # DISTANCE_SENSOR heard
    # the clock ticks on the state's arrival (250 Hz) on a grid at the asked rate: the median tick
    # on a state under 1 ms old, the median period the asked 10 ms within 15 % (a clock ticking on
    # every arrival gives 4 ms). The mean rate is only held to half the asked one: this VM stalls
    # whole processes (a bare 1 ms sleep loop: p99 6.6 ms, up to 54 ms, 2026-12-25), and the grid
    # drops the windows a stall spans rather than burst them (measured 76-100 Hz; CI 94.5 Hz)
    rc_ = s["realtime_clock"]
    print("realtime clock:", rc_)
    assert rc_["state_age_ms_p50"] < 1.0, rc_
    assert 8.5 < rc_["period_ms_p50"] < 11.5, rc_
    assert s["setpoint_rate_hz"] > 50.0, (s["setpoint_rate_hz"], rc_)


def test_bundled_simulator_default_path(tmp_path):
    """No --connect: the companion starts the simulator itself and reports its collisions."""
    summary, truth = tmp_path / "s.json", tmp_path / "truth.csv"
    c = companion("fly", "--map", CONFIGS / "maps" / "forest.yaml", "--start", -20, -20, 1,
                  "--goal", -18, -20, 3, "--summary", summary, "--sim-truth-log", truth, "--quiet",
                  "--plot", tmp_path / "plots")
    try:
        rc = c.wait(120)
    finally:
        c.kill()
    s = FlightSummary.read(summary).to_json_dict()
    assert rc == 0 and s["reached"] and s["collisions"] == 0, s
    assert s["lockstep"] is True and s["sim"]["event"] == "exit"
    assert (tmp_path / "plots" / "lyapunov.png").exists()
