"""Real PX4 v1.16 SITL in the loop (issue 9). Every test starts a fresh PX4 through
scripts/px4_sitl.sh (../shared/px4_sitl/run: loopback-only namespace, one PX4 at a time) with
tests/px4/driver.py beside it, and judges the flight on SIH's ground truth (judge.py).

The whole folder is skipped, with the reason, when PX4 SITL is not here (a fresh clone), when not
root (run needs unshare -n), or when PX4_TESTS=0. The main suite ignores this folder
(scripts/test.sh runs it second, serially).
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
import warnings
from pathlib import Path

import pytest

from .judge import Flight

REPO = Path(__file__).resolve().parents[2]
LAUNCHER = REPO / "scripts" / "px4_sitl.sh"
SITL = Path(os.environ.get("PX4_SITL_DIR", REPO.parent / "shared" / "px4_sitl"))
ARTIFACTS = Path(os.environ.get("PX4_TEST_OUT", REPO / "out" / "px4_tests"))


def unavailable() -> str | None:
    """Why real PX4 cannot run here, or None."""
    if os.environ.get("PX4_TESTS", "1") == "0":
        return "PX4_TESTS=0"
    if not (SITL / "run").is_file() or not (SITL / "bin" / "px4").is_file():
        return f"no PX4 SITL at {SITL} (set PX4_SITL_DIR)"
    if os.geteuid() != 0:
        return "px4_sitl/run needs root (unshare -n)"
    if shutil.which("unshare") is None or shutil.which("flock") is None:
        return "unshare/flock not installed"
    return None


HERE = Path(__file__).resolve().parent


def pytest_collection_modifyitems(config, items):
    """Skip this folder's tests (only these: the hook sees the whole session's items)."""
    reason = unavailable()
    if reason:
        skip = pytest.mark.skip(reason=f"real PX4 SITL unavailable: {reason}")
        for item in items:
            if HERE in Path(str(item.fspath)).resolve().parents:
                item.add_marker(skip)


def fly(name: str, case: str, seed: int = 0, backend: str = "pymavlink", timeout_s: float = 240.0,
        extra: str = "", hover_s: float | None = None, env: dict | None = None, scene: str = "forest",
        sense: str | None = None) -> Flight:
    """One PX4 boot + one driver case; returns the recorded flight (artifacts kept in ARTIFACTS)."""
    out = ARTIFACTS / name
    if out.exists():
        shutil.rmtree(out)
    out.mkdir(parents=True)
    cmd = [str(LAUNCHER), "--log-dir", str(out / "px4"), "--", sys.executable, "-m", "tests.px4.driver",
           "--case", case, "--seed", str(seed), "--backend", backend, "--out", str(out), "--scene", scene]
    if extra:
        cmd += [f"--extra={extra}"]
    if hover_s is not None:
        cmd += ["--hover-s", str(hover_s)]
    if sense is not None:
        cmd += ["--sense", sense]
    for attempt in (1, 2):
        with open(out / "driver.log", "w") as log:
            proc = subprocess.run(cmd, cwd=REPO, stdout=log, stderr=subprocess.STDOUT, timeout=timeout_s,
                                  env={**os.environ, **(env or {})})
        assert proc.returncode == 0, f"driver failed ({proc.returncode}): {(out / 'driver.log').read_text()[-2000:]}"
        stall = sih_sensor_stall(out)
        if stall is None:
            return Flight.load(out)
        assert attempt == 1, f"SIH's sensors stalled in the retry too: {stall}"
        # a rig fault, not the companion's: keep the evidence, say so, fly once more
        kept = out.with_name(f"{name}_rig_fault")
        if kept.exists():
            shutil.rmtree(kept)
        out.rename(kept)
        out.mkdir(parents=True)
        warnings.warn(f"{name}: {stall}; artifacts in {kept}; flown again", RigFaultWarning, stacklevel=2)


class RigFaultWarning(UserWarning):
    """The simulator under PX4 failed, not the flight (pytest -ra lists these)."""


def sih_sensor_stall(out: Path) -> str | None:
    """Why this boot's SIH stopped its GNSS while its IMU ran on, from PX4's ULog, or None.

    Seen once in CI's real-PX4 suite (forest 1, on d4607d7): SIH published no sensor_gps,
    sensor_baro or sensor_mag after the arm while sensor_combined went on for 25 s. EKF2 dead-
    reckoned, drifted 2 m by the end of the climb and 6 m later, and the companion, flying that
    estimate as any companion must, met a trunk in the truth. A real vehicle losing GNSS is the
    companion's business; SIH stopping its own sensors is the rig's (the companion has no GNSS
    health check yet: docs/COMPANION.md)."""
    logs = sorted((out / "px4").glob("*.ulg"))
    if not logs:
        return None
    from pyulog import ULog
    try:
        u = ULog(str(logs[-1]), ["sensor_gps", "sensor_combined"])
    except Exception:       # noqa: BLE001 - a truncated log is judged by the flight's own checks
        return None
    last = {d.name: float(d.data["timestamp"][-1]) / 1e6 for d in u.data_list if len(d.data["timestamp"])}
    if "sensor_combined" not in last:
        return None
    gps = last.get("sensor_gps", u.start_timestamp / 1e6)
    if last["sensor_combined"] - gps > 3.0:
        return (f"SIH's GNSS stopped {last['sensor_combined'] - gps:.1f} s before its IMU "
                f"(ULog {logs[-1].name}: last sensor_gps at {gps - u.start_timestamp / 1e6:.1f} s)")
    return None
