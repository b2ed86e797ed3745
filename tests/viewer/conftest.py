"""Flights the viewer tests replay, made once per test run (shared between xdist workers).

- the Quickstart: `offboard fly --scenario configs/scenarios/forest.yaml --log --summary --plot`
  (the bundled simulator, lockstep; ~15-30 s), so `fly --plot` writing replay.html is exercised;
- the debris scene: in-process `offboard reproduce --scenario configs/scenarios/debris.yaml` (~5 s).
"""
from __future__ import annotations

import fcntl
import json
import subprocess
import sys
from pathlib import Path

import pytest

from offboard.summary import FlightSummary

ROOT = Path(__file__).resolve().parents[2]
CONFIGS = ROOT / "configs"
sys.path.insert(0, str(Path(__file__).resolve().parent))


def _once(tmp_path_factory, name: str, make) -> Path:
    """Run `make(dir)` once across xdist workers (a lock file in the shared base temp dir)."""
    shared = tmp_path_factory.getbasetemp()
    if "PYTEST_XDIST_WORKER" in __import__("os").environ:
        shared = shared.parent
    out = shared / f"viewer-{name}"
    with open(shared / f"viewer-{name}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            if not (out / "done").exists():
                out.mkdir(exist_ok=True)
                make(out)
                (out / "done").write_text("ok")
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)
    return out


def _fly_quickstart(out: Path) -> None:
    cmd = [sys.executable, "-m", "offboard", "fly", "--scenario", str(CONFIGS / "scenarios" / "forest.yaml"),
           "--summary", str(out / "forest_summary.json"), "--log", str(out / "forest_log.csv"),
           "--plot", str(out), "--quiet"]
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=240)
    assert r.returncode == 0, r.stderr[-3000:]


def _fly_sensed(out: Path) -> None:
    cmd = [sys.executable, "-m", "offboard", "fly", "--scenario", str(CONFIGS / "scenarios" / "forest.yaml"),
           "--sense", "range", "--summary", str(out / "sensed_summary.json"), "--log", str(out / "sensed_log.csv"),
           "--quiet"]
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=240)
    assert r.returncode == 0, r.stderr[-3000:]
    r = subprocess.run([sys.executable, "-m", "offboard", "view", str(out / "sensed_log.csv"), "--out",
                        str(out / "sensed.html")], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr[-3000:]


def _reproduce_debris(out: Path) -> None:
    from offboard.reproduce import main
    assert main(["--out", str(out), "--scenario", str(CONFIGS / "scenarios" / "debris.yaml")]) == 0


@pytest.fixture(scope="session")
def quickstart(tmp_path_factory) -> dict:
    d = _once(tmp_path_factory, "quickstart", _fly_quickstart)
    return {"dir": d, "log": d / "forest_log.csv", "summary": d / "forest_summary.json",
            "replay": d / "replay.html", "doc": FlightSummary.read((d / "forest_summary.json")).to_json_dict()}


@pytest.fixture(scope="session")
def sensed(tmp_path_factory) -> dict:
    d = _once(tmp_path_factory, "sensed", _fly_sensed)
    return {"dir": d, "log": d / "sensed_log.csv", "record": d / "sensed_log.sensed.npz", "replay": d / "sensed.html"}


@pytest.fixture(scope="session")
def debris(tmp_path_factory) -> dict:
    d = _once(tmp_path_factory, "debris", _reproduce_debris)
    return {"dir": d, "log": d / "debris.csv", "summary": d / "debris.json", "replay": d / "debris_replay.html",
            "doc": json.loads((d / "debris.json").read_text())}


@pytest.fixture
def chromium_page():
    from browser import browser_page, why_unavailable
    why = why_unavailable()
    if why:
        pytest.skip(why)
    with browser_page() as page:
        yield page
