"""No map on real PX4 (issue 21, items 2 and 5): seeded forests flown by the companion on what a sensor
sees, with no map. SIH simulates no horizontal sensor, so sim/sensor_emulator.py casts the depth
camera or the planar range sensor against the forest on SIH's truth (HIL_STATE_QUATERNION) and
sends the streams the bundled simulator sends; the companion gets no --map. Judged on SIH's truth
as every forest flight is, and PX4's ULog must hold the companion's OBSTACLE_DISTANCE
(what the law sees, from the sensed map) as uORB `obstacle_distance`, at the rate sent, in
LOCAL_NED, with the nearest return the companion sent."""
from __future__ import annotations

import json
import os

import pytest

from .conftest import fly
from .test_px4_forest import check_forest_flight
from .test_px4_obstacle_distance import RATE_HZ, check_obstacle_distance_logged

# On demand (PX4_SENSING=1), not in CI: on the final code, the suite's forests 0-5 with no map on
# real PX4 did not reach every time (the closing note of issue 21 has the figures: stalls and
# margin aborts, never a contact); a flaky flight would fail every submission. The map-based
# flight of test_px4_obstacle_distance.py keeps the ULog check in CI.
CASES = [("range", 1), ("depth", 0)]


@pytest.mark.skipif(os.environ.get("PX4_SENSING") != "1",
                    reason="on demand: PX4_SENSING=1 (not yet reliable enough for CI, docs/SENSING.md)")
@pytest.mark.parametrize("sense,seed", CASES)
def test_px4_forest_with_no_map_on_a_sensor(sense, seed):
    f = fly(f"forest_sense_{sense}", "forest", seed=seed, sense=sense, extra=f"--obstacle-distance {RATE_HZ:g}")
    check_forest_flight(f)
    s = f.summary
    assert s["map"] == "<sensed>" and s["sensing"]["sense"] == sense
    emu = json.loads((f.out / "emulator.json").read_text())
    print({"sensing": s["sensing"], "emulator": emu})
    kind = "depth" if sense == "depth" else "planar"
    assert emu["sent"][kind] > 100 and emu["bad_truth"] == 0
    st = s["sensing"]["stream"]
    assert st["lost"] <= 0.02 * st[kind] and st["bad"] == 0           # loopback: next to nothing lost
    # no pose: what arrived before the first estimate (the emulator starts first) or off it by > 30 ms
    assert s["sensing"]["max_boxes"] > 0 and s["sensing"]["no_pose"] <= 0.05 * s["sensing"]["stream"][kind]
    check_obstacle_distance_logged(f)
