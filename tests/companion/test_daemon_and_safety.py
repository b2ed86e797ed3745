"""Daemon goals and re-goals, killing the companion mid-flight, a pilot taking over."""
import csv
import signal
import time

import numpy as np
import pytest

from offboard.daemon.control import request
from offboard.summary import FlightSummary

from harness import CONFIGS, Gcs, Sim, assert_setpoints_clean, companion, daemon_client as client

SIH = CONFIGS / "vehicles" / "px4_sih_quadx.yaml"
FOREST_MAP = CONFIGS / "maps" / "forest.yaml"


def start_daemon(sim, *extra):
    d = companion("daemon", "--connect", sim.connect, "--map", FOREST_MAP, "--vehicle", SIH,
                  "--start", -20, -20, 1, "--control", "tcp://127.0.0.1:0", *extra)
    # ready comes after the law's and the route's kernels compile: ~19 s on a cold numba cache
    ready = d.wait_line(lambda x: x.get("event") == "ready", 60)
    return d, ready["control"]


def wait_status(addr, pred, timeout_s):
    """Poll the daemon's status over its control socket, in this process: the CLI client (used
    for every command the tests give) takes a process start, and in lockstep a 16 m flight's whole
    `fly` phase once passed between two such polls (a loaded machine)."""
    end, st = time.monotonic() + timeout_s, None
    while time.monotonic() < end:
        st = request(addr, {"cmd": "status"}, 5.0)["status"]
        if pred(st):
            return st
        time.sleep(0.05)
    raise AssertionError(f"status never matched: {st}")


def test_daemon_goal_then_a_second_goal_mid_flight(tmp_path):
    sim = Sim(tmp_path, FOREST_MAP, SIH, [-20, -20, 1], lockstep=True)
    d = None
    try:
        d, addr = start_daemon(sim, "--lockstep")
        wait_status(addr, lambda s: s.get("phase") == "idle", 10)
        assert client(addr, "goto", -20, -4, 3)["ok"]       # 16 m: each status poll is a process start
        # in flight toward it (any distance: lockstep flies as fast as the machine, a poll takes a
        # process start, and a window of 2 m of progress was missed once on a loaded machine)
        st = wait_status(addr, lambda s: s.get("phase") == "fly", 60)
        assert st["goal"] == [-20.0, -4.0, 3.0] and not st["reached"]
        assert client(addr, "goto", -20, -16, 3)["ok"]
        # reached = within pos_tol (0.5 m) below vel_tol for the dwell; the hover then settles: a
        # status poll right after "reached" may see up to 0.5 m, so wait for it to hold close
        st = wait_status(addr, lambda s: s.get("reached") and s["distance_m"] < 0.25, 90)
        assert st["goal"] == [-20.0, -16.0, 3.0]
        assert st["mode"] == "OFFBOARD" and st["phase"] == "at_goal"
        bad = client(addr, "goto", 1e9, "nan", 0)
        assert not bad["ok"]
        reloaded = client(addr, "reload-map")
        assert reloaded["ok"] and reloaded["obstacles"] > 0
        d.signal(signal.SIGHUP)
        d.wait_line(lambda x: x.get("event") == "map_reloaded" and len([
            ln for ln in d.err if '"map_reloaded"' in ln]) >= 2, 10)
        d.signal(signal.SIGTERM)
        assert d.wait(20) == 0
        assert any('"held"' in line or '"interrupted"' in line for line in d.err)
    finally:
        if d:
            d.kill()
        ss = sim.stop()
        sim.proc.kill()
    assert ss["collisions"] == 0
    assert_setpoints_clean(ss, SIH)


@pytest.mark.realtime
def test_companion_killed_mid_flight_failsafe_then_daemon_resumes(tmp_path):
    sim = Sim(tmp_path, FOREST_MAP, SIH, [-20, -20, 1], lockstep=False)
    gcs = Gcs(sim.gcs_port)
    d = d2 = None
    try:
        d, addr = start_daemon(sim)
        assert client(addr, "goto", -17, -20, 3)["ok"]
        wait_status(addr, lambda s: s.get("phase") == "fly", 30)
        gcs.drain()
        assert gcs.mode() == "OFFBOARD"
        d.kill()                                  # SIGKILL: no goodbye
        t_kill = time.monotonic()
        gcs.drain()
        mode, t_fs = "OFFBOARD", None
        while time.monotonic() - t_kill < 6.0:
            mode = gcs.mode()
            if mode != "OFFBOARD":
                t_fs = time.monotonic()
                break
        assert t_fs is not None, "no failsafe after the companion died"
        print(f"failsafe seen {t_fs - t_kill:.2f} s after the kill")
        # COM_OF_LOSS_T = 1 s after the LAST SETPOINT, plus up to 1 s until the next 1 Hz heartbeat.
        # The kill lands some time after that last setpoint: on a loaded machine the daemon may have
        # been descheduled before it (0.86 s after the kill was seen once under load), so the lower
        # bound only rules out a failsafe that does not wait for the timeout at all.
        assert 0.5 <= t_fs - t_kill <= 3.5, t_fs - t_kill
        d2, addr2 = start_daemon(sim)
        wait_status(addr2, lambda s: s.get("phase") == "idle", 10)
        assert client(addr2, "goto", -18, -18, 3)["ok"]
        st = wait_status(addr2, lambda s: s.get("reached"), 90)
        assert st["mode"] == "OFFBOARD" and st["goal"] == [-18.0, -18.0, 3.0]
    finally:
        for p in (d, d2):
            if p:
                p.kill()
        gcs.close()
        ss = sim.stop()
        sim.proc.kill()
    assert ss["collisions"] == 0
    assert_setpoints_clean(ss, SIH)
    fs_rows = [r for r in sim.truth_rows() if "failsafe" in r["events"].lower() or "lost" in r["events"].lower()]
    assert fs_rows, "the simulator logged no failsafe event"


def test_pilot_takeover_stops_streaming_and_reports_override(tmp_path):
    sim = Sim(tmp_path, FOREST_MAP, SIH, [-20, -20, 1], lockstep=True)
    gcs = Gcs(sim.gcs_port)
    log, summary = tmp_path / "log.csv", tmp_path / "s.json"
    c = companion("fly", "--connect", sim.connect, "--lockstep",
                  "--map", FOREST_MAP, "--vehicle", SIH, "--start", -20, -20, 1, "--goal", 0, 0, 5,
                  "--log", log, "--summary", summary, "--quiet")
    try:
        end = time.monotonic() + 30
        while time.monotonic() < end and gcs.mode() != "OFFBOARD":
            pass
        gcs.wait("LOCAL_POSITION_NED", lambda m: m.z < -1.5, 30)     # climbing under the law
        gcs.set_mode("AUTO.LOITER")               # the pilot's ground station takes over
        rc = c.wait(30)
    finally:
        c.kill()
        gcs.close()
        ss = sim.stop()
        sim.proc.kill()
    s = FlightSummary.read(summary).to_json_dict()
    assert rc == 7 and s["outcome"] == "pilot_override", s
    with open(log, newline="") as fh:
        rows = list(csv.DictReader(fh))
    flying = [r for r in rows if r["phase"] in ("climb", "fly")]
    assert flying and all(r["mode"] == "OFFBOARD" for r in flying)   # never sent once it knew
    # nothing reached the simulator after the companion stopped
    assert ss["setpoints_received"] <= s["setpoints_sent"] + 40
    assert_setpoints_clean(ss, SIH)
    truth = sim.truth_rows()
    assert truth[-1]["mode"] == "AUTO.LOITER"
    assert np.isfinite(float(truth[-1]["z_ned"]))
