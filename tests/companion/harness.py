"""Test harness: the simulator and the companion as separate processes on free loopback ports.

Everything started here is killed in `close()` (used from fixtures/finally).
"""
from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np

os.environ.setdefault("MAVLINK20", "1")
from pymavlink import mavutil  # noqa: E402

from offboard.mission.simproc import SimProcess, free_udp_port  # noqa: E402,F401

ROOT = Path(__file__).resolve().parents[2]
CONFIGS = ROOT / "configs"
PY = sys.executable


class Proc:
    """A subprocess with its stdout/stderr collected by threads."""

    def __init__(self, args, **kw):
        self.args = [str(a) for a in args]
        self.p = subprocess.Popen(self.args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                  cwd=str(ROOT), start_new_session=True, **kw)
        self.out: list[str] = []
        self.err: list[str] = []
        self._readers = [threading.Thread(target=lambda s=stream, k=sink: [k.append(x) for x in s], daemon=True)
                         for stream, sink in ((self.p.stdout, self.out), (self.p.stderr, self.err))]
        for t in self._readers:
            t.start()

    def wait_line(self, pred, timeout_s: float):
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            for line in list(self.out) + list(self.err):
                try:
                    doc = json.loads(line)
                except ValueError:
                    continue
                if isinstance(doc, dict) and pred(doc):
                    return doc
            if self.p.poll() is not None:
                time.sleep(0.1)
                break
            time.sleep(0.02)
        raise AssertionError(f"no expected line from {self.args[:4]} in {timeout_s} s:\n"
                             + "".join(self.out[-10:] + self.err[-10:]))

    def wait(self, timeout_s: float) -> int:
        """The exit status, once the process has exited AND its output has been read to the end
        (reading `out` right after the exit raced the reader threads under load)."""
        rc = self.p.wait(timeout_s)
        for t in self._readers:
            t.join(timeout=10.0)
        return rc

    def signal(self, sig) -> None:
        if self.p.poll() is None:
            os.killpg(self.p.pid, sig)

    def kill(self) -> None:
        if self.p.poll() is None:
            try:
                os.killpg(self.p.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            self.p.wait(5)

    def stop(self, timeout_s: float = 10.0) -> None:
        if self.p.poll() is None:
            self.signal(signal.SIGINT)
            try:
                self.p.wait(timeout_s)
            except subprocess.TimeoutExpired:
                self.kill()
        time.sleep(0.1)

    def last_json(self) -> dict | None:
        for line in reversed(self.out):
            try:
                doc = json.loads(line)
            except ValueError:
                continue
            if isinstance(doc, dict):
                return doc
        return None


# For px4_sih_quadx the bundled simulator reports PX4 EKF2-like estimates by default
# (sim/estimator.py). These tests check the companion's logic with tolerances set on the
# simulator's true state (0.1 m final errors, V1 on truth, 0.5 m overshoot), so they fly with the
# estimator off; test_fly_estimator.py flies the companion with it on (with it on, these fail:
# overshoot 0.80 m in the lockstep forest, no dwell within 0.1 m / 0.05 m/s).
COMPANION_TESTS_ESTIMATOR: str | None = "off"


class Sim:
    """The bundled simulator (offboard.mission.simproc, the one launcher) with its API link on
    `api_port` and a GCS link for the test."""

    def __init__(self, tmp: Path, map_path, vehicle: str, start, lockstep: bool, airborne=False, params=(),
                 api_port=None, estimator: str | None = COMPANION_TESTS_ESTIMATOR, extra=()):
        self.api_port = api_port or free_udp_port()
        self.truth = tmp / f"truth-{self.api_port}.csv"
        self.proc = SimProcess(api_port=self.api_port, map_path=map_path, vehicle=vehicle, start_map=start,
                               lockstep=lockstep, airborne=airborne, truth_log=self.truth, params=params,
                               estimator=estimator, extra_args=extra)   # estimator None: the vehicle's own
        self.gcs_port = self.proc.gcs_port
        self.ready = self.proc.start(30).ready
        self.summary = None

    @property
    def connect(self) -> str:
        return f"udpin://127.0.0.1:{self.api_port}"

    def stop(self) -> dict:
        self.summary = self.proc.stop()
        assert self.summary is not None, "simulator printed no exit summary: " + "".join(self.proc.stderr[-10:])
        return self.summary

    def truth_rows(self) -> list[dict]:
        with open(self.truth, newline="") as fh:
            return list(csv.DictReader(fh))


class Gcs:
    """A second MAVLink client on the simulator's GCS link, as a pilot's ground station."""

    def __init__(self, port: int):
        self.c = mavutil.mavlink_connection(f"udpin:127.0.0.1:{port}", source_system=245, source_component=190)

    def wait_heartbeat(self, timeout_s=10.0):
        m = self.c.recv_match(type="HEARTBEAT", blocking=True, timeout=timeout_s)
        assert m is not None, "no heartbeat on the GCS link"
        return m

    def wait(self, kind: str, pred, timeout_s: float):
        """The first `kind` message for which pred holds, within timeout_s (AssertionError if none)."""
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            m = self.c.recv_match(type=kind, blocking=True, timeout=min(0.5, max(0.01, end - time.monotonic())))
            if m is not None and m.get_srcSystem() == 1 and pred(m):
                return m
        raise AssertionError(f"no matching {kind} on the GCS link within {timeout_s} s")

    def drain(self) -> None:
        """Drop what is queued, so the next message is a fresh one."""
        while self.c.recv_msg() is not None:
            pass

    def mode(self, timeout_s=3.0) -> str:
        from offboard import px4
        return px4.mode_name(self.wait_heartbeat(timeout_s).custom_mode)

    def set_mode(self, name: str) -> None:
        from offboard import px4
        self.c.mav.command_long_send(1, 1, mavutil.mavlink.MAV_CMD_DO_SET_MODE, 0,
                                     *px4.do_set_mode_params(name), 0, 0, 0, 0)

    def close(self):
        self.c.close()


def companion(*args) -> Proc:
    return Proc([PY, "-m", "offboard", *args])


def daemon_client(addr, *args) -> dict:
    """One daemon client command (`goto X Y Z`, `status`, ...) against the control socket: its JSON reply."""
    c = companion(*args, "--control", addr)
    try:
        c.wait(15)
    finally:
        c.kill()
    return json.loads(c.out[-1])


def assert_setpoints_clean(summary: dict, vehicle_file: Path) -> None:
    """Every setpoint the simulator received: finite, in range (the simulator's own counts)."""
    from offboard.config import load_vehicle
    v = load_vehicle(vehicle_file)
    assert summary["setpoints_received"] > 0
    assert summary["rejected_nonfinite"] == 0 and summary["rejected_out_of_range"] == 0, summary
    assert summary["setpoints_rejected"] == 0, summary
    assert summary["thrust_outside_vehicle_limits"] == 0, summary
    assert np.all(np.array(summary["max_abs_rate_radps"]) <= v.rate_max_radps + 1e-6), summary


def truth_overshoot(rows: list[dict], start_ned, goal_ned) -> float:
    """How far the truth went past the goal along the start -> goal direction (0 if never), m."""
    p = np.array([[float(r["x_ned"]), float(r["y_ned"]), float(r["z_ned"])] for r in rows])
    u = np.asarray(goal_ned, float) - np.asarray(start_ned, float)
    u /= np.linalg.norm(u)
    return float(max(0.0, np.max((p - np.asarray(goal_ned, float)) @ u)))


def truth_clearance(rows: list[dict], map_path) -> float:
    """Minimum clearance along the truth log, recomputed from the map (not the simulator's column)."""
    from offboard.config import load_map
    m = load_map(map_path)
    p = np.array([[float(r["x_ned"]), float(r["y_ned"]), float(r["z_ned"])] for r in rows[::5]])
    return float(min(m.clearance_ned(x) for x in p))
