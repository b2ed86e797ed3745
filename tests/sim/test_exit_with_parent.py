"""The bundled simulator started by the companion's launcher goes when that process does
(`--exit-with-parent`, docs/CONTRACTS.md "Simulator CLI"): a companion killed with -9 in
lockstep left a simulator waiting for setpoints that would never come."""
from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]

LAUNCHER = """
import sys, time
from offboard.mission.simproc import SimProcess, free_udp_port
s = SimProcess(api_port=free_udp_port(), lockstep=True).start()
print(s.proc.pid, flush=True)
time.sleep(120)
"""


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/status").read_text()
    except FileNotFoundError:
        return False
    return "\nState:\tZ" not in state             # a zombie no one reaps here has exited


def test_the_simulator_goes_when_the_process_that_started_it_is_killed():
    parent = subprocess.Popen([sys.executable, "-c", LAUNCHER], stdout=subprocess.PIPE, text=True, cwd=REPO)
    sim_pid = None
    try:
        sim_pid = int(parent.stdout.readline())
        assert _alive(sim_pid)
        time.sleep(1.0)
        assert _alive(sim_pid)                    # alive while its parent is
        parent.kill()
        parent.wait(timeout=10)
        deadline = time.monotonic() + 10.0
        while _alive(sim_pid) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not _alive(sim_pid), "the simulator outlived the process that started it"
    finally:
        if parent.poll() is None:
            parent.kill()
        if sim_pid is not None and _alive(sim_pid):
            os.kill(sim_pid, 9)
