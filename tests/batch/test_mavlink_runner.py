"""The mavlink runner: offboard fly + the bundled simulator in lockstep (real processes, loopback),
wind and turbulence in the simulator, truth clearance checked against the truth log independently."""
import csv
import json
import textwrap

import numpy as np
import pytest

from offboard.batch.runners import NON_PARAMETER_COLUMNS, run_flight, run_mavlink, scene_map, sim_flags
from offboard.batch.spec import load_spec

SPEC = """\
version: 1
runner: mavlink
scenes:
  - generator: forest
    seeds: [1]
    goal: [-17.5, -17.5, 2.0]
gains:
  grid: {observer_bw_radps: [0.0]}
disturbances:
  wind: {speed_mps: 1.0, from_deg: 45}
  estimator: {estimator: "off"}     # px4_sih_quadx's EKF2-like errors off: this test compares fly's estimate with truth
runner_options: {t_max_s: 40}
"""


def test_one_flight_through_mavlink_with_wind(tmp_path):
    p = tmp_path / "s.yaml"
    p.write_text(textwrap.dedent(SPEC))
    (f,) = load_spec(p).flights
    assert "--wind" in sim_flags(f) and "--turbulence" in sim_flags(f)
    keep = tmp_path / "logs"
    row = run_mavlink(f, keep_log_dir=str(keep))
    # without the force observer the 1 N of wind drag, unknown to the law, holds the vehicle off
    # the goal downwind: reaching is not the point of this test
    assert row["outcome"] in ("reached", "timeout", "stalled"), row   # stalled: held off the goal by the wind
    assert row["collisions"] == 0 and row["setpoints_rejected"] == 0
    assert row["cert_ticks"] > 100 and row["cert_V0"] > 0
    # truth clearance = nearest surface to the body centre over the simulator's truth log, recomputed here
    m = scene_map(f["scene"])
    rows = list(csv.DictReader(open(keep / "truth.csv")))
    p_ned = np.array([[float(r["x_ned"]), float(r["y_ned"]), float(r["z_ned"])] for r in rows])
    ours = min(m.clearance_ned(x) for x in p_ned[::5])
    assert abs(ours - row["min_clearance_m"]) < 0.02
    w = np.array([[float(r["wind_n"]), float(r["wind_e"])] for r in rows])
    toward = np.array([-np.cos(np.radians(45)), -np.sin(np.radians(45))])     # from 45 deg: toward the SW
    assert np.allclose(w.mean(axis=0), toward, atol=0.5)
    goal_ned = m.from_map_frame(np.array(f["scene"]["goal"]))
    off = np.array([r["mode"] == "OFFBOARD" for r in rows])
    last = p_ned[off][-int(5.0 / 0.004):]                                   # the last 5 s in OFFBOARD
    # rate-level equilibrium at rest: kp e = F (1 + kv / (m kz1)) (the law's model acceleration is
    # off by F/m too; the goal potential is ~quadratic at 1.3 m << L = 4 m): 1 / 1 * (1 + 2 / 6) = 1.33 m
    d = (last.mean(axis=0) - goal_ned)[:2]
    assert d @ toward == pytest.approx(1.0 / 1.0 * (1 + 2.0 / 6.0), rel=0.25)
    assert abs(d @ np.array([-toward[1], toward[0]])) < 0.3
    # fly's own certificate (updated every law tick of the flight phases) is what the row carries
    fly = json.load(open(keep / "summary.json"))["certificate"]
    n_law = sum(1 for r in csv.DictReader(open(keep / "log.csv")) if r["phase"] in ("climb", "fly", "at_goal"))
    assert fly["cert_ticks"] == row["cert_ticks"] and abs(fly["cert_ticks"] - n_law) <= 2
    assert fly["cert_min_clearance_m"] == pytest.approx(row["min_clearance_m"], abs=0.05)   # estimate vs truth
    full = run_flight(f)                       # the task wrapper: same flight, parameter columns added
    assert full["key"] and full["wind_speed_mps"] == 1.0
    same = lambda r: {k: r[k] for k in row if k not in NON_PARAMETER_COLUMNS}  # noqa: E731
    assert same(full) == same(row)          # lockstep: the same flight gives the same result
