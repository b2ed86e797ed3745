#!/usr/bin/env python3
"""On demand (not CI): many real-PX4 SITL flights on the companion's defaults, judged on SIH's
truth, for issue 17's envelope figures. Each flight boots PX4 afresh through scripts/px4_sitl.sh
and runs tests/px4/driver.py (the real-PX4 suite's rig), then is judged with tests/px4/judge.py.

  .venv/bin/python scripts/px4_envelope_study.py --out out/px4_envelope [--headon 20] [--forests 10]
      [--scenes double_pillar,wall_gap,wall_square,ceiling_room,headon_trunk] [--repeat 1]
      [--methods gyro,apf,cbf,mpc]     # each flight once per method (`offboard fly --method M`)

Writes OUT/rows.json (one row per flight: outcome, truth clearance, lowest height after the climb,
largest tilt, rate-saturated ticks, time to goal, certificate) and prints the summary table.
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from offboard.config import load_vehicle  # noqa: E402
from tests.px4.judge import Flight  # noqa: E402

VEHICLE = load_vehicle(REPO / "configs" / "vehicles" / "px4_sih_quadx.yaml")


def one(out: Path, scene: str, seed: int, method: str = "gyro") -> dict:
    if out.exists():
        import shutil
        shutil.rmtree(out)
    out.mkdir(parents=True)
    cmd = [str(REPO / "scripts" / "px4_sitl.sh"), "--log-dir", str(out / "px4"), "--", sys.executable, "-m",
           "tests.px4.driver", "--case", "forest", "--scene", scene, "--seed", str(seed), "--out", str(out)]
    if method != "gyro":
        cmd += [f"--extra=--method {method}"]
    t0 = time.monotonic()
    with open(out / "driver.log", "w") as log:
        rc = subprocess.run(cmd, cwd=REPO, stdout=log, stderr=subprocess.STDOUT, timeout=300).returncode
    row = {"scene": scene, "seed": seed, "method": method, "driver_rc": rc, "wall_s": round(time.monotonic() - t0, 1)}
    if rc != 0:
        return row
    f = Flight.load(out)
    s = f.summary or {}
    air = f.airborne()
    t_exit = f.meta.get("t_companion_exit")
    fly_t = f.companion_phase_time("fly")
    env_fly = f.envelope(fly_t, t_exit)
    env_all = f.envelope(f.companion_phase_time("climb"), t_exit)
    clear = f.clearances()
    row.update(outcome=s.get("outcome"), reason=s.get("reason"), time_to_goal_s=s.get("time_to_goal"),
               truth_min_clearance_m=round(float(clear[air].min()), 3) if air.any() else None,
               estimate_min_clearance_m=s.get("min_clearance"),
               truth_lowest_height_m=env_fly["truth_lowest_height_m"], truth_max_tilt_deg=env_all["truth_max_tilt_deg"],
               rate_saturated_ticks=s.get("rate_saturated_ticks"), envelope_ticks=s.get("envelope_ticks"),
               cert_clean=(s.get("certificate") or {}).get("cert_clean"),
               route_length_m=(s.get("route") or {}).get("length_m"),
               compute_p99_us=(s.get("method_stats") or {}).get("compute_p99_us"))
    return row


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(REPO / "out" / "px4_envelope"))
    ap.add_argument("--headon", type=int, default=20, help="seeded head-on trunks (seeds FIRST..FIRST+N-1)")
    ap.add_argument("--first-seed", type=int, default=0, help="the first head-on seed")
    ap.add_argument("--forests", type=int, default=10, help="seeded forests (seeds F..F+N-1; CI flies 0-5)")
    ap.add_argument("--first-forest", type=int, default=0, help="the first forest seed F")
    ap.add_argument("--scenes", default="double_pillar,wall_gap,wall_square,ceiling_room,headon_trunk")
    ap.add_argument("--repeat", type=int, default=1, help="fly each scene this many times")
    ap.add_argument("--methods", default="gyro", help="comma-separated: gyro, apf, cbf, mpc (docs/BASELINES.md)")
    a = ap.parse_args(argv)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    plan = [("headon", a.first_seed + k) for k in range(a.headon)] + [("forest", a.first_forest + k) for k in range(a.forests)]
    plan += [(s, r) for s in a.scenes.split(",") if s for r in range(a.repeat)]
    rows = []
    for (scene, seed), method in ((x, m) for x in plan for m in a.methods.split(",") if m):
        row = one(out / (f"{scene}_{seed}" + ("" if method == "gyro" else f"_{method}")), scene, seed, method)
        rows.append(row)
        (out / "rows.json").write_text(json.dumps(rows, indent=1) + "\n")
        print(json.dumps(row), flush=True)
    ok = [r for r in rows if r.get("outcome") == "reached"]
    flown = [r for r in rows if r.get("outcome")]
    summary = {
        "flights": len(rows), "reached": len(ok),
        "margin_aborts": sum(r.get("outcome") == "clearance_below_margin" for r in rows),
        "crashed": sum(r.get("outcome") == "crashed" for r in rows),
        "envelope_handovers": sum(r.get("outcome") == "envelope_exceeded" for r in rows),
        "saturated_flights": sum((r.get("rate_saturated_ticks") or 0) > 0 for r in flown),
        "truth_min_clearance_m": min((r["truth_min_clearance_m"] for r in flown if r.get("truth_min_clearance_m") is not None), default=None),
        "truth_lowest_height_m": min((r["truth_lowest_height_m"] for r in flown if r.get("truth_lowest_height_m") is not None), default=None),
        "truth_max_tilt_deg": max((r["truth_max_tilt_deg"] for r in flown if r.get("truth_max_tilt_deg") is not None), default=None),
        "radius_m": VEHICLE.radius_m, "tilt_max_deg": VEHICLE.tilt_max_deg,
        "cert_clean": sum(bool(r.get("cert_clean")) for r in flown),
    }
    (out / "summary.json").write_text(json.dumps(summary, indent=1) + "\n")
    print(json.dumps(summary, indent=1))
    return 0 if summary["reached"] == len(rows) else 1


if __name__ == "__main__":
    sys.exit(main())
