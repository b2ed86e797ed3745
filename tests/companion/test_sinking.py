"""The sinking guard (offboard/mission/runner.py `Mission._sinking`): a vehicle sinking near the
ground under an aim well above it hands over to Hold before the ground stops it; not when it
climbs, not above the guard's height, and not when the aim itself is down there."""
from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from offboard.mission.runner import Mission, MissionConfig


def _mission(aim_up_m: float):
    f = SimpleNamespace(cfg=MissionConfig(goal_ned=np.zeros(3)), target_ned=np.array([5.0, 0.0, -aim_up_m]))
    for k in ("SINK_MPS", "AIM_ABOVE_M"):
        setattr(f, k, getattr(Mission, k))
    f._aim_above = lambda s: Mission._aim_above(f, s)
    return f


def _state(h: float, v_down: float):
    return SimpleNamespace(p_ned=np.array([0.0, 0.0, -h]), v_ned=np.array([0.5, 0.0, v_down]))


@pytest.mark.parametrize("h, v_down, aim_up, sinking", [
    (0.20, 0.25, 0.8, True),      # the wall gap's flight: 0.6 m under its subgoal, creeping down
    (0.24, 0.06, 0.45, True),
    (0.30, 0.25, 0.8, False),     # above the guard (the route's floor is 0.5 m)
    (0.20, 0.04, 0.8, False),     # not sinking
    (0.20, -0.3, 0.8, False),     # climbing back
    (0.20, 0.25, 0.3, False),     # the aim is only 0.1 m above: a goal set that low
    (0.20, float("nan"), 0.8, False),
])
def test_sinking_under_the_aim_near_the_ground(h, v_down, aim_up, sinking):
    f = _mission(aim_up)
    assert f.cfg.sinking_guard_m == pytest.approx(0.25)
    assert Mission._sinking(f, _state(h, v_down), h) is sinking
