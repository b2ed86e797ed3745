"""Bad input gives a clear error and a non-zero exit (no traceback); collisions end the flight;
the nanosatellite flies free; SIGTERM prints the final summary."""
from __future__ import annotations

import json
import subprocess
import sys

import numpy as np

from offboard import px4

from lockstep import Lockstep, read_truth
from simharness import REPO, free_udp_port


def run_cli(*args, timeout=20):
    ports = ["--api-port", "0", "--api-listen", "0", "--gcs-port", "0", "--gcs-listen", "0"]
    return subprocess.run([sys.executable, "-m", "sim", *ports, *args], cwd=REPO, capture_output=True,
                          text=True, timeout=timeout)


def test_bad_inputs_exit_nonzero_naming_the_problem(tmp_path):
    bad_map = tmp_path / "bad_map.yaml"
    bad_map.write_text("version: 1\nframe: ENU\nobstacles:\n  - {type: cone, center: [0, 0, 0]}\n")
    bad_veh = tmp_path / "bad_vehicle.yaml"
    bad_veh.write_text((REPO / "configs/vehicles/px4_sih_quadx.yaml").read_text()
                       .replace("motor_tau_s: 0.05", "motor_tau_s: fast"))
    cases = [(["--map", str(bad_map)], "obstacles[0].type"),
             (["--vehicle", str(bad_veh)], "sim.motor_tau_s"),
             (["--vehicle", "no_such_vehicle"], "no_such_vehicle"),
             (["--param", "COM_OF_LOSS_T=abc"], "COM_OF_LOSS_T"),
             (["--param", "NOT_A_PARAM=1"], "NOT_A_PARAM"),
             (["--airborne", "--start", "0", "0", "-1"], "--start")]
    for args, needle in cases:
        r = run_cli(*args)
        assert r.returncode != 0, args
        assert needle in r.stderr and "Traceback" not in r.stderr, (args, r.stderr)


def test_collision_is_reported_and_ends_the_flight(start_sim, client_factory, tmp_path):
    m = tmp_path / "wall.yaml"
    m.write_text("version: 1\nframe: ENU\nobstacles:\n  - {type: sphere, center: [0, 0, 6.0], radius: 0.5}\n")
    log = tmp_path / "truth.csv"
    port = free_udp_port()
    c = client_factory(f"udpin:127.0.0.1:{port}")
    sim = start_sim("--lockstep", "--map", str(m), "--truth-log", str(log), api_port=port)
    c.wait_heartbeat()
    ls = Lockstep(c)
    ls.enter_offboard_and_arm()
    ls.hold(3.0, thrust=0.75)                 # climbs straight into the sphere at 5.25 m
    s = sim.stop()
    assert s["collisions"] == 1
    t = read_truth(log)
    hit = t["collision"] >= 0
    assert hit.sum() == 1 and t["clearance_m"][hit][0] < 0
    assert t["armed"][-1] == 0 and abs(t["z_ned"][-1] - t["z_ned"][hit][0]) < 1e-9
    assert any("Crash: collision with sphere obstacles[0]" in x for x in ls.texts), ls.texts


def test_nanosat_free_floating_rates_and_thruster(start_sim, client_factory, tmp_path):
    log = tmp_path / "sat.csv"
    port = free_udp_port()
    c = client_factory(f"udpin:127.0.0.1:{port}")
    sim = start_sim("--lockstep", "--vehicle", "nanosat", "--start", "1", "2", "3", "--truth-log", str(log),
                    api_port=port)
    hb = c.wait_heartbeat()
    assert not px4.is_armed(hb.base_mode)
    ls = Lockstep(c)
    ls.enter_offboard_and_arm()
    ls.hold(4.0, r=0.2)
    ls.hold(2.0, thrust=1.0)
    sim.stop()
    t = read_truth(log)
    assert np.allclose([t["x_ned"][0], t["y_ned"][0], t["z_ned"][0]], [2, 1, -3], atol=1e-6)  # no fall
    assert abs(t["r_frd"][np.searchsorted(t["t_s"], 4.5)] - 0.2) < 0.03
    v = np.array([t["vx_ned"][-1], t["vy_ned"][-1], t["vz_ned"][-1]])
    assert np.linalg.norm(v) > 0.02 and abs(v[2]) < 1e-6   # accelerated in the horizontal plane


def test_sigterm_prints_summary(start_sim, client_factory):
    sim = start_sim()
    c = client_factory(f"udpout:127.0.0.1:{sim.ready['api_listen']}")
    c.m.mav.ping_send(1, 1, 0, 0)                 # a peer: the simulator answers it with telemetry
    c.wait_heartbeat()
    s = sim.stop()
    assert s is not None and s["collisions"] == 0 and s["sim_time_s"] > 0
    assert json.loads(json.dumps(s))["event"] == "exit"
