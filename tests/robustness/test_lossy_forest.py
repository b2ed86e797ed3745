"""Forest in lockstep through a lossy, delayed link (sim/faults.py; figures in docs/ROBUSTNESS.md).

10 % loss in both directions plus 20 +- 10 ms delay per direction (in lockstep: simulated-time
latency of each setpoint, 20-60 ms in all): 20 seeds of the fault pattern on a segment across the
densest part of the forest (airborne start (-7,-7,3.6) to (-4,-4,4.2), past the closest trunks of
the straight line (0.21 m from (-5.5,-5.5)), 50 Hz, re-send after 10 ms of wall time), plus one full forest flight (the scenario, 100 Hz). 30 % loss: never a
collision, either the goal or a clean abort with its outcome code."""
from __future__ import annotations

import json
from concurrent.futures import ThreadPoolExecutor

import pytest

from tests.companion.harness import assert_setpoints_clean, truth_clearance
from tests.robustness.rbharness import FAULTS_10, FOREST, FOREST_MAP, PAPER, FaultSim, csv_all_finite, fly, truth_finite

SEGMENT_START, SEGMENT_GOAL = (-7, -7, 3.6), (-4, -4, 4.2)
OUTCOME_EXIT = {"reached": 0, "clearance_below_margin": 5, "stale_telemetry": 6, "link_lost": 8,
                "timeout": 9, "refused": 4, "pilot_override": 7}


def _flight(tmp, seed, spec, *, start=SEGMENT_START, goal=SEGMENT_GOAL, rate=50, full=False):
    extra = ["--fault-in", spec, "--fault-out", spec, "--fault-seed", seed]
    if full:
        sim = FaultSim(tmp, *extra, start=(-20, -20, 1), tag=f"s{seed}")
        args = ["--scenario", FOREST, "--lockstep"]
    else:
        sim = FaultSim(tmp, *extra, "--airborne", start=start, tag=f"s{seed}")
        args = ["--scenario", FOREST, "--goal", *goal, "--lockstep", "--t-max", 90]
    try:
        rc, s, ss, log = fly(tmp, sim, *args, "--rate", rate, "--lockstep-resend-ms", 10, tag=f"s{seed}")
    finally:
        sim.proc.kill()
    rows = sim.truth_rows()
    truth_finite(rows)
    csv_all_finite(log)
    clr = truth_clearance(rows, FOREST_MAP)
    return {"seed": seed, "rc": rc, "outcome": s["outcome"], "time_to_goal": s["time_to_goal"],
            "min_clearance_truth": round(clr, 3), "collisions": ss["collisions"], "sim": ss,
            "setpoint_rate_hz": s["setpoint_rate_hz"], "wall_s": s["wall_s"],
            "dropped": {d: ss["faults"]["api"][d]["dropped_loss"] / max(1, ss["faults"]["api"][d]["offered"])
                        for d in ("in", "out")}}


def _report(name, results):
    rows = [{k: v for k, v in r.items() if k != "sim"} for r in results]
    print(f"\n{name}: " + json.dumps(rows))


def _segment_10pct(tmp_path, seeds):
    # two flights at a time (four processes on the two cores CI has): five at once starved each
    # lockstep pair of CPU under a parallel suite; the flights are lockstep, so only wall time grows
    with ThreadPoolExecutor(max_workers=2) as ex:
        results = list(ex.map(lambda sd: _flight(tmp_path, sd, FAULTS_10), seeds))
    _report("segment 10% loss", results)
    for r in results:
        assert r["rc"] == 0 and r["outcome"] == "reached", r
        assert r["collisions"] == 0 and r["min_clearance_truth"] > 0.0, r
        assert_setpoints_clean(r["sim"], PAPER)
        assert r["sim"]["nonfinite_state"] == 0
        assert 0.07 < r["dropped"]["in"] < 0.13 and 0.07 < r["dropped"]["out"] < 0.13, r["dropped"]


@pytest.mark.timeout(240)
def test_segment_10pct_loss_20ms_delay_6_seeds(tmp_path):
    """Six loss seeds in CI (~6 s a flight); the twenty of the robustness study: the soak below."""
    _segment_10pct(tmp_path, range(1, 7))


@pytest.mark.soak
@pytest.mark.timeout(480)
def test_segment_10pct_loss_20ms_delay_20_seeds(tmp_path):
    _segment_10pct(tmp_path, range(1, 21))


@pytest.mark.timeout(240)
def test_full_forest_10pct_loss_20ms_delay(tmp_path):
    r = _flight(tmp_path, 0, FAULTS_10, rate=100, full=True)
    _report("full forest 10% loss", [r])
    assert r["rc"] == 0 and r["outcome"] == "reached", r
    assert r["collisions"] == 0 and r["min_clearance_truth"] > 0.0
    assert_setpoints_clean(r["sim"], PAPER)


@pytest.mark.timeout(240)
def test_segment_30pct_loss_never_collides(tmp_path):
    spec = "loss=0.3,delay_ms=20,jitter_ms=10"
    with ThreadPoolExecutor(max_workers=2) as ex:
        results = list(ex.map(lambda sd: _flight(tmp_path, 100 + sd, spec), range(2)))
    _report("segment 30% loss", results)
    for r in results:
        assert r["collisions"] == 0 and r["min_clearance_truth"] > 0.0, r
        assert r["outcome"] in OUTCOME_EXIT and r["rc"] == OUTCOME_EXIT[r["outcome"]], r
        assert r["sim"]["rejected_nonfinite"] == 0 and r["sim"]["nonfinite_state"] == 0
