#!/usr/bin/env python3
"""On demand (not CI): the delay from the companion's last setpoint to PX4's offboard-loss
failsafe, seen on the GCS link as test_px4_faults.py sees it, over N kills of the companion
mid-flight (issue 19: the real-PX4 suite's wall-clock bounds come from measured distributions).

  .venv/bin/python scripts/px4_kill_study.py --out out/px4_kill --n 20

Prints the distribution (min, median, p95, max) of failsafe_after_last_setpoint_s and writes
OUT/rows.json.
"""
from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from tests.px4.judge import Flight  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(REPO / "out" / "px4_kill"))
    ap.add_argument("--n", type=int, default=20)
    a = ap.parse_args(argv)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for k in range(a.n):
        d = out / f"kill_{k}"
        if d.exists():
            shutil.rmtree(d)
        d.mkdir()
        cmd = [str(REPO / "scripts" / "px4_sitl.sh"), "--log-dir", str(d / "px4"), "--", sys.executable, "-m",
               "tests.px4.driver", "--case", "kill", "--seed", "4", "--out", str(d)]
        with open(d / "driver.log", "w") as log:
            rc = subprocess.run(cmd, cwd=REPO, stdout=log, stderr=subprocess.STDOUT, timeout=300).returncode
        row = {"run": k, "driver_rc": rc}
        if rc == 0:
            f = Flight.load(d)
            t_kill = f.meta["t_action"]
            last_sp = float(f.setpoints[-1, 0])
            fs = next(((t, m) for t, m, _ in f.gcs["modes"] if t > t_kill and m != "OFFBOARD"), None)
            row.update(last_setpoint_after_kill_s=round(last_sp - t_kill, 4),
                       failsafe_mode=fs[1] if fs else None,
                       failsafe_after_last_setpoint_s=round(fs[0] - last_sp, 4) if fs else None)
        rows.append(row)
        print(json.dumps(row), flush=True)
        (out / "rows.json").write_text(json.dumps(rows, indent=1) + "\n")
    x = np.array([r["failsafe_after_last_setpoint_s"] for r in rows if r.get("failsafe_after_last_setpoint_s")])
    if len(x):
        print(json.dumps({"n": len(x), "min": round(float(x.min()), 3), "median": round(float(np.median(x)), 3),
                          "p95": round(float(np.percentile(x, 95)), 3), "max": round(float(x.max()), 3)}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
