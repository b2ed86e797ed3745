"""The daemon as a service: its config file, the shipped systemd unit, journald's lines, systemd's
notify protocol, and the bounded log directory (with the bundled simulator)."""
from __future__ import annotations

import json
import os
import shlex
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from offboard.cli import build_parser
from offboard.daemon.config import expand
from offboard.summary import FlightSummary

from harness import CONFIGS, ROOT, Sim, companion

UNIT = ROOT / "packaging" / "systemd" / "offboard-daemon.service"
EXAMPLE = ROOT / "packaging" / "systemd" / "daemon.yaml"
SIH = CONFIGS / "vehicles" / "px4_sih_quadx.yaml"
FOREST_MAP = CONFIGS / "maps" / "forest.yaml"


def unit_settings() -> dict:
    out = {}
    for line in UNIT.read_text().splitlines():
        if "=" in line and not line.startswith("#"):
            k, v = line.split("=", 1)
            out.setdefault(k.strip(), v.strip())
    return out


def test_the_unit_restarts_on_failure_and_runs_the_daemon_with_its_config():
    u = unit_settings()
    assert u["Restart"] == "on-failure" and u["Type"] == "notify" and u["KillSignal"] == "SIGTERM"
    assert float(u["RestartSec"].rstrip("s")) <= 5 and "WatchdogSec" in u
    argv = shlex.split(u["ExecStart"])
    assert argv[0] == "/usr/local/bin/offboard" and argv[1] == "daemon"
    assert argv[argv.index("--config") + 1] == "/etc/offboard/daemon.yaml"
    # the command line parses with the shipped config (the example's paths are the vehicle's)
    full = expand([*argv[1:-1], str(EXAMPLE)])
    a = build_parser().parse_args(full)
    assert a.connect == "serial:///dev/ttyS1:921600" and a.log_dir == "/var/log/offboard"
    assert a.log_dir_max_mb == 200 and a.rate == 100 and a.control.startswith("unix:///run/offboard/")
    assert "COMPANION.md" in UNIT.read_text()                    # documented


@pytest.mark.skipif(shutil.which("systemd-analyze") is None, reason="systemd-analyze not installed")
def test_systemd_accepts_the_unit(tmp_path):
    unit = tmp_path / "offboard-daemon.service"
    unit.write_text(UNIT.read_text().replace("/usr/local/bin/offboard", str(Path(sys.executable).parent / "offboard")))
    p = subprocess.run(["systemd-analyze", "verify", str(unit)], capture_output=True, text=True, timeout=60)
    assert p.returncode == 0, p.stderr


@pytest.mark.parametrize("doc, words", [
    ({"conect": "udpin://127.0.0.1:1"}, "conect: not a daemon option (did you mean 'connect'?)"),
    ({"rate": "fast"}, "rate: 'fast' is not a number"),
    ({"rate": 1000}, "rate: 1000 Hz is outside 1..250"),
    ({"start": [1, 2]}, "start: expected 3 values"),
    ({"lockstep": "yes"}, "lockstep: expected true or false"),
    ({"backend": "ros"}, "backend: 'ros' is not one of pymavlink, mavsdk"),
    ({"config": "other.yaml"}, "config: not a daemon option"),
    ({"baseline_gain": [["apf_eta", 1]]}, "baseline_gain: expected one value"),
    (["connect"], "expected a mapping"),
])
def test_a_bad_config_file_is_one_line_naming_the_file_and_key(tmp_path, doc, words):
    cfg = tmp_path / "daemon.yaml"
    cfg.write_text(yaml.safe_dump(doc))
    p = subprocess.run([sys.executable, "-m", "offboard", "daemon", "--config", str(cfg), "--map", str(FOREST_MAP)],
                       cwd=ROOT, capture_output=True, text=True, timeout=60)
    lines = [x for x in p.stderr.splitlines() if x.strip()]
    assert p.returncode == 2 and len(lines) == 1, p.stderr
    assert str(cfg) in lines[0] and words in lines[0], lines[0]


def test_the_command_line_wins_over_the_file(tmp_path):
    cfg = tmp_path / "daemon.yaml"
    cfg.write_text(yaml.safe_dump({"connect": "udpin://127.0.0.1:5", "rate": 50, "map": "forest"}))
    a = build_parser().parse_args(expand(["daemon", "--config", str(cfg), "--rate", "80"]))
    assert a.rate == 80 and a.connect == "udpin://127.0.0.1:5" and a.map == "forest"


def test_a_repeatable_option_is_a_list_in_the_file(tmp_path):
    cfg = tmp_path / "daemon.yaml"
    cfg.write_text(yaml.safe_dump({"connect": "udpin://127.0.0.1:5", "method": "apf",
                                   "baseline_gain": ["apf_eta=0.8", "apf_rho0=2"], "start": [1, 2, 3]}))
    a = build_parser().parse_args(expand(["daemon", "--config", str(cfg)]))
    assert a.baseline_gain == ["apf_eta=0.8", "apf_rho0=2"] and a.method == "apf" and a.start == [1.0, 2.0, 3.0]


def _notify_socket(tmp_path):
    s = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
    path = tmp_path / "notify.sock"
    s.bind(str(path))
    s.settimeout(0.2)
    return s, path


def _recv_all(s, until, timeout_s):
    got, end = [], time.monotonic() + timeout_s
    while time.monotonic() < end and not until(got):
        try:
            got.append(s.recv(4096).decode())
        except socket.timeout:
            pass
    return got


def test_journal_lines_notify_and_a_bounded_log_directory(tmp_path):
    """Under systemd's environment: every stderr line is `<priority>` + one JSON object, READY=1
    and WATCHDOG=1 reach the notify socket, and each mission's log and summary land in --log-dir,
    the oldest deleted beyond --log-dir-max-mb."""
    sim = Sim(tmp_path, FOREST_MAP, SIH, [-20, -20, 1], lockstep=True)
    ns, npath = _notify_socket(tmp_path)
    err_path = tmp_path / "journal.txt"
    logdir = tmp_path / "flights"
    cfg = tmp_path / "daemon.yaml"
    cfg.write_text(yaml.safe_dump({"connect": sim.connect, "map": str(FOREST_MAP), "vehicle": str(SIH),
                                   "start": [-20, -20, 1], "control": "tcp://127.0.0.1:0", "lockstep": True,
                                   "log_dir": str(logdir), "log_dir_max_mb": 0.25}))
    err = open(err_path, "w")
    st = os.fstat(err.fileno())
    env = {**os.environ, "JOURNAL_STREAM": f"{st.st_dev}:{st.st_ino}", "NOTIFY_SOCKET": str(npath),
           "WATCHDOG_USEC": "400000"}
    d = subprocess.Popen([sys.executable, "-m", "offboard", "daemon", "--config", str(cfg)], cwd=ROOT, stderr=err,
                         stdout=subprocess.DEVNULL, env=env, start_new_session=True)
    try:
        msgs = _recv_all(ns, lambda g: "READY=1" in g and g.count("WATCHDOG=1") >= 3, 60)   # READY after the kernels compile
        assert "READY=1" in msgs and msgs.count("WATCHDOG=1") >= 3, msgs
        addr = _wait_event(err_path, "ready", 60)["control"]
        for goal in ([-20, -17, 2], [-20, -14, 2], [-20, -11, 2]):
            assert _ask(addr, {"cmd": "goto", "goal": goal})["ok"]
            _wait_until(lambda: _ask(addr, {"cmd": "status"})["status"].get("reached"), 90)
            n = len(_events(err_path, "flight_logged"))
            assert _ask(addr, {"cmd": "hold"})["ok"]
            _wait_until(lambda: len(_events(err_path, "flight_logged")) > n, 30)
        status = _ask(addr, {"cmd": "status"})["status"]
        assert status["preflight"]["refused"] is False and "landed_state" in status
    finally:
        try:
            if d.poll() is None:
                d.terminate()
                try:
                    d.wait(20)
                except subprocess.TimeoutExpired:
                    d.kill()
                    d.wait(5)
        finally:
            err.close()
            sim.proc.kill()
            ns.close()
    lines = [x for x in err_path.read_text().splitlines() if x.strip()]
    assert lines and all(x[0] == "<" and x[2] == ">" and isinstance(json.loads(x[3:]), dict) for x in lines), lines[:3]
    prio = {json.loads(x[3:])["event"]: int(x[1]) for x in lines}
    assert prio["ready"] == 6
    logged = _events(err_path, "flight_logged")
    assert len(logged) == 3 and logged[-1]["deleted_total"] >= 2, logged
    files = sorted(p.name for p in logdir.iterdir())
    assert len(files) <= 4 and Path(logged[-1]["log"]).name in files and Path(logged[-1]["summary"]).name in files
    assert sum(p.stat().st_size for p in logdir.iterdir()) <= 0.25e6 or len(files) == 2
    summary = FlightSummary.read(Path(logged[-1]["summary"])).to_json_dict()
    assert summary["outcome"] == "held" and summary["reached"] is True
    header = Path(logged[-1]["log"]).read_text().splitlines()[0].split(",")
    from offboard.mission.recorder import COLUMNS
    assert header == COLUMNS


def _events(path, name):
    out = []
    for x in Path(path).read_text().splitlines():
        x = x[3:] if x.startswith("<") else x
        try:
            doc = json.loads(x)
        except ValueError:
            continue
        if doc.get("event") == name:
            out.append(doc)
    return out


def _wait_event(path, name, timeout_s):
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        ev = _events(path, name)
        if ev:
            return ev[0]
        time.sleep(0.05)
    raise AssertionError(f"no {name} event in {timeout_s} s: {Path(path).read_text()[-2000:]}")


def _wait_until(pred, timeout_s):
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if pred():
            return
        time.sleep(0.2)
    raise AssertionError("condition not met in time")


def _ask(addr, req):
    from offboard.daemon.control import request
    return request(addr, req, 10.0)


def test_status_before_a_vehicle_reports_no_link(tmp_path):
    """No vehicle at all: the held requests are answered after the start window, saying so."""
    d = companion("daemon", "--connect", "udpin://127.0.0.1:0", "--map", FOREST_MAP, "--control", "tcp://127.0.0.1:0")
    try:
        addr = d.wait_line(lambda x: x.get("event") == "ready", 60)["control"]
        st = _ask(addr, {"cmd": "status"})["status"]
        assert st["phase"] == "no_link" and st["link"] is False
    finally:
        d.kill()
