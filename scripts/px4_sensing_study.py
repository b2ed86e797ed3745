"""Real PX4 SITL with no map (issue 21): the real-PX4 suite's seeded forests flown on the emulated
sensors (sim/sensor_emulator.py on SIH's truth), one PX4 boot a flight, judged on SIH's truth as
the suite judges them. Prints one JSON line a flight and writes them to OUT/rows.json.

  python scripts/px4_sensing_study.py --out out/px4_sensing --sense range,depth --forests 6
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def _companion_clearance(f) -> float | None:
    """Truth clearance while the companion flew (airborne, up to its exit)."""
    m = f.airborne() & f.window(None, f.meta["t_companion_exit"])
    return round(float(f.clearances()[m].min()), 3) if m.any() else None


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True)
    ap.add_argument("--sense", default="range,depth")
    ap.add_argument("--forests", type=int, default=6)
    ap.add_argument("--first-forest", type=int, default=0)
    a = ap.parse_args(argv)
    import os
    os.environ["PX4_TEST_OUT"] = a.out
    from tests.px4 import conftest
    from tests.px4.test_px4_forest import RADIUS_M, figures
    conftest.ARTIFACTS = Path(a.out)
    rows = []
    for sense in a.sense.split(","):
        for seed in range(a.first_forest, a.first_forest + a.forests):
            try:
                f = conftest.fly(f"{sense}_{seed}", "forest", seed=seed, sense=sense)
                doc = figures(f)
                s = f.summary
                row = {"sense": sense, "seed": seed, "outcome": s["outcome"], "time_to_goal_s": s["time_to_goal"],
                       "truth_min_clearance_m": doc["truth_min_clearance_m"], "radius_m": RADIUS_M,
                       # the companion's own flight, up to its exit (the figure above includes PX4's Hold after it)
                       "truth_min_clearance_companion_m": _companion_clearance(f),
                       "truth_lowest_height_m": doc["truth_lowest_height_m"], "truth_max_tilt_deg": doc["truth_max_tilt_deg"],
                       "rate_saturated_ticks": doc["rate_saturated_ticks"], "replans": s["sensing"].get("replans", 0),
                       "to_setpoint_ms_p50": s["sensing"].get("to_setpoint_ms_p50"),
                       "to_setpoint_ms_p99": s["sensing"].get("to_setpoint_ms_p99")}
            except Exception as exc:      # a driver failure is a row too
                row = {"sense": sense, "seed": seed, "outcome": "driver_failed", "error": str(exc)[-300:]}
            print(json.dumps(row), flush=True)
            rows.append(row)
            Path(a.out).mkdir(parents=True, exist_ok=True)
            (Path(a.out) / "rows.json").write_text(json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
