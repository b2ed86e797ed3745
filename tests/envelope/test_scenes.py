"""Issue 17: the scenes near surfaces, flown by the companion on its defaults through the bundled
simulator with its EKF2-like estimator (separate processes, MAVLink, lockstep), judged on the
simulator's truth log with the map's exact geometry (not the controller's): reached, no
collision or ground strike, never a rate-saturated setpoint, clearance above the vehicle's radius,
never tilted past MPC_TILTMAX_AIR, never below 0.3 m after the climb, the runtime certificate clean."""
from __future__ import annotations

import csv
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from offboard import frames
from offboard.config import load_map, load_scenario, load_vehicle
from offboard.summary import FlightSummary

REPO = Path(__file__).resolve().parents[2]
CONFIGS = REPO / "configs"
CLI = [sys.executable, "-m", "offboard"]
VEHICLE = load_vehicle(CONFIGS / "vehicles" / "px4_sih_quadx.yaml")
SCENES = ["double_pillar", "wall_gap", "wall_square", "ceiling_room", "headon_trunk"]


def fly(tmp_path: Path, *args, timeout=240, quiet=True) -> tuple[int, dict, list[dict], str]:
    summary, truth = tmp_path / "summary.json", tmp_path / "truth.csv"
    r = subprocess.run([*CLI, "fly", *args, *(["--quiet"] if quiet else []), "--summary", str(summary),
                        "--sim-truth-log", str(truth)],
                       capture_output=True, text=True, timeout=timeout, cwd=REPO)
    assert "Traceback" not in r.stderr, r.stderr[-3000:]
    rows = []
    if truth.exists():
        with open(truth, newline="") as fh:
            rows = list(csv.DictReader(fh))
    return r.returncode, FlightSummary.read(summary).to_json_dict(), rows, r.stderr


def truth_arrays(rows):
    p = np.array([[float(r["x_ned"]), float(r["y_ned"]), float(r["z_ned"])] for r in rows])
    q = np.array([[float(r["qw"]), float(r["qx"]), float(r["qy"]), float(r["qz"])] for r in rows])
    mode = np.array([r["mode"] for r in rows])
    return p, q, mode


@pytest.mark.slow
@pytest.mark.parametrize("scene", SCENES)
def test_scene_is_flown_inside_the_envelope(tmp_path, scene):
    sc = load_scenario(CONFIGS / "scenarios" / f"{scene}.yaml")
    rc, s, rows, _ = fly(tmp_path, "--scenario", scene)
    assert rc == 0 and s["outcome"] == "reached", s["reason"]
    assert s["sim"]["collisions"] == 0 and s["sim"]["ground_strikes"] == 0, s["sim"]
    assert s["rate_saturated_ticks"] == 0, s["rate_saturated_ticks"]
    assert s["certificate"]["cert_clean"], s["certificate"]
    m = load_map(sc.map_path).with_ground_default(VEHICLE.gravity_mps2)
    p, q, mode = truth_arrays(rows)
    off = np.flatnonzero(mode == "OFFBOARD")
    air = off[p[off, 2] < p[0, 2] - 0.3]             # offboard and off the pad
    clear = np.array([m.clearance_ned(x) for x in p[air][::4]])
    assert clear.min() > VEHICLE.radius_m, clear.min()
    tilt = np.array([frames.tilt_deg(x) for x in q[air]])
    assert tilt.max() <= VEHICLE.tilt_max_deg, tilt.max()
    # after the climb (the companion's `fly` phase starts once it is done): never near the ground
    start_ned = m.from_map_frame(sc.start_map)
    climbed = air[np.argmax(np.linalg.norm(p[air] - start_ned, axis=1) < 0.5):]
    assert float((p[0, 2] - p[climbed, 2]).min()) >= 0.3
    # the estimate stays within the goal tolerance through the hand-over to Hold (truth adds EKF2-like error)
    assert s["route"]["min_clear_m"] > 0.0 and s["final_error_m"] < 0.5
    # the height was the rangefinder's (the simulator's SIH-like DISTANCE_SENSOR); it sees only the
    # ground, so over the wall's top (mapped below) its samples are refused, a few
    rh = s["range_height"]
    assert rh["active"] and rh["used"] > 50 and rh["gated"] + rh["no_surface"] < 0.1 * rh["used"], rh


@pytest.mark.slow
def test_bare_law_stalls_or_hits_where_the_route_flies(tmp_path):
    """The same wall square with --no-route: the law alone presses against the wall (the goal
    straight behind it) and is stopped by the stall detector, the margin check or the envelope
    hand-over; the routed flight above reaches."""
    rc, s, _, _ = fly(tmp_path, "--scenario", "wall_square", "--no-route", "--t-max", "40")
    assert rc != 0 and not s["reached"], s
    # pressed against the face, its rates saturate there: the envelope hand-over (Hold) may end it first
    assert s["outcome"] in ("stalled", "clearance_below_margin", "envelope_exceeded", "timeout", "crashed"), s["outcome"]


@pytest.mark.slow
def test_thrust_loss_is_a_crash_never_a_pilot_override(tmp_path):
    """Every motor stops mid-flight (a simulator fault): the vehicle falls, strikes the ground and
    is disarmed; the companion reports `crashed` (exit 15) with what the vehicle said. (A mode
    change while armed stays `pilot_override`: tests/companion/test_stale.py.)"""
    rc, s, rows, _ = fly(tmp_path, "--scenario", "headon_trunk", "--sim-arg=--thrust-loss=12")
    assert rc == 15 and s["outcome"] == "crashed", s
    assert s["crash"]["simulator"]["ground_strikes"] == 1, s["crash"]
    assert "ground strike" in (s["crash"]["vehicle"] or "").lower(), s["crash"]
    assert not s["reached"]


def test_grid_forest_margin_follows_the_telemetry(tmp_path):
    """RotorPy-style grid forest, 1.5 m between pillars: with the estimator off the margin is the
    radius (0.25 m) and it flies; with it on (0.75 m) it is refused before take-off, with the
    narrowest passage, where it is, the margin that fits and the flag that changes it."""
    world = CONFIGS / "worlds" / "grid_forest_1p5.json"
    rc, s, _, err = fly(tmp_path, "--map", str(world), quiet=False)
    assert rc == 13 and s["outcome"] == "no_route" and s["setpoints_sent"] == 0, s
    assert "safety margin 0.75 m" in err
    for words in ("1.50 m wide", "box blocks[", "at (", "--clearance-margin", "--estimator off"):
        assert words in s["reason"], (words, s["reason"])
    rc, s, rows, err = fly(tmp_path, "--map", str(world), "--estimator", "off", quiet=False)
    assert "safety margin 0.25 m" in err and s["safety_margin_m"] == 0.25
    assert rc == 0 and s["reached"] and s["sim"]["collisions"] == 0, s.get("reason")


@pytest.mark.slow
def test_rates_saturated_near_a_surface_hand_over_to_hold(tmp_path):
    """The envelope hand-over (docs/ENVELOPE.md, section 7). A vehicle file whose rate limit is
    0.5 rad/s saturates the law's rates from 0.19 m of the 2 m gap's grown edges onward; with the
    band widened to 1 m the companion hands the vehicle to Hold within envelope_abort_s of the first
    such run of ticks (exit 17), the truth touches nothing; with the hand-over off (0 s) the same
    flight reaches the goal, saturated for longer."""
    slow = tmp_path / "slow.yaml"
    slow.write_text((CONFIGS / "vehicles" / "px4_sih_quadx.yaml").read_text().replace(
        "rate_max_radps: [3.84, 3.84, 3.49]", "rate_max_radps: [0.5, 0.5, 0.5]"))
    assert "[0.5, 0.5, 0.5]" in slow.read_text()
    base = (CONFIGS / "gains" / "sih_rate.yaml").read_text()
    wide, off = tmp_path / "wide.yaml", tmp_path / "off.yaml"
    wide.write_text(base + "\nenvelope_abort_band_m: 1.0\n")
    off.write_text(base + "\nenvelope_abort_band_m: 1.0\nenvelope_abort_s: 0.0\n")
    args = ["--scenario", "wall_gap", "--vehicle", str(slow), "--lockstep"]
    (tmp_path / "wide").mkdir()
    (tmp_path / "off").mkdir()
    rc, s, rows, _ = fly(tmp_path / "wide", *args, "--gains", str(wide))
    assert rc == 17 and s["outcome"] == "envelope_exceeded", (rc, s["outcome"], s["reason"])
    assert "rates saturated for 0.1" in s["reason"] and "from a grown surface" in s["reason"], s["reason"]
    assert s["hold_confirmed"] is True and s["sim"]["collisions"] == 0, s
    held_ticks = s["rate_saturated_ticks"]
    _, _, mode = truth_arrays(rows)
    assert mode[-1] == "AUTO.LOITER", mode[-1]
    rc, s, _, _ = fly(tmp_path / "off", *args, "--gains", str(off))
    assert rc == 0 and s["outcome"] == "reached", (s["outcome"], s["reason"])
    assert s["rate_saturated_ticks"] > held_ticks, (s["rate_saturated_ticks"], held_ticks)
