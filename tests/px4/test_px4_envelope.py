"""Issue 17 on real PX4 SITL: scenes near surfaces flown on the companion's defaults, judged on
SIH's truth (reached, clearance > the vehicle's radius, never below 0.3 m after the climb, never
tilted past MPC_TILTMAX_AIR, no rate-saturated setpoint). The bundled simulator flies the same
scenes in tests/envelope/; scripts/px4_envelope_study.py flies many more, on demand.

The gap here is 2.5 m (0.5 m either side of its centre line once grown). The 2 m gap leaves 0.25 m,
less than EKF2's own creep on SIH: on real PX4 it ended in a rate burst at the grown edge once in
17 flights (docs/ENVELOPE.md, section 7), so it is flown on demand
(`scripts/px4_envelope_study.py --scenes wall_gap`) and in the bundled simulator's suite."""
from __future__ import annotations

import pytest

from .conftest import fly
from .test_px4_forest import check_forest_flight


@pytest.mark.parametrize("scene", ["double_pillar", "wall_gap_2p5"])
def test_scene_around_home(scene):
    check_forest_flight(fly(f"scene_{scene}", "forest", scene=scene))


def test_headon_trunk_at_cruise_speed():
    check_forest_flight(fly("headon_0", "forest", seed=0, scene="headon"))
