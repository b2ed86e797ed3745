"""A sensed map's refit enters the law's rates bumplessly (Controller.set_map(..., transfer=True),
the gains' map_transfer_s): on the refit's tick the rates are those on the previous map, and the
jump decays with the time constant to the rates on the new map."""
import dataclasses
import math

import numpy as np
import pytest

from offboard.config import load_gains, load_vehicle
from offboard.config.maps import parse_map
from offboard.mission.controller import Controller
from tests.conftest import CONFIGS

Q = np.array([1.0, 0.0, 0.0, 0.0])
GOAL = np.array([10.0, 0.0, -2.0])
DT = 0.01


def _map(x_box: float):
    return parse_map({"version": 2, "frame": "NED", "ground": None, "obstacles": [
        {"type": "box", "center": [x_box, 0.3, -2.0], "size": [0.6, 0.6, 4.0]}]}, "<test>")


def _ctl(tau: float) -> Controller:
    gains = dataclasses.replace(load_gains(CONFIGS / "gains" / "sih_rate.yaml"), map_transfer_s=tau)
    return Controller(load_vehicle(CONFIGS / "vehicles" / "px4_sih_quadx.yaml"), gains, _map(4.0), margin_m=0.5)


def _fly(ctl: Controller, n: int, refit_at: int | None, transfer: bool = True):
    """n ticks at 1 m/s north toward the box; at tick refit_at the box is refitted 0.6 m nearer."""
    out = []
    for k in range(n):
        if k == refit_at:
            ctl.set_map(_map(3.4), transfer=transfer)
        p = np.array([k * DT * 1.0, 0.0, -2.0])
        out.append(ctl.step(p, np.array([1.0, 0.0, 0.0]), Q, GOAL, DT, False).setpoint.omega_frd.copy())
    return np.array(out)


def test_the_refit_tick_keeps_the_old_rates_then_the_jump_decays():
    tau, k0 = 0.1, 20
    old = _fly(_ctl(tau), 80, None)                      # never refitted
    at_once = _fly(_ctl(0.0), 80, k0)                    # the refit at once (the gains' 0)
    a = _ctl(tau)
    bumpless = _fly(a, 80, k0)
    assert a.transfers == 1
    jump = at_once[k0] - old[k0]
    assert np.linalg.norm(jump) > 0.05                   # the refit moves the rates (else no test)
    assert np.allclose(bumpless[:k0 + 1], old[:k0 + 1], atol=1e-9)   # the refit's tick: the old rates
    for k in (k0 + 10, k0 + 30, k0 + 59):                # then the new map's, less a decaying jump
        left = bumpless[k] - at_once[k]
        assert np.linalg.norm(left) == pytest.approx(np.linalg.norm(jump) * math.exp(-(k - k0) * DT / tau), rel=1e-6)
    assert np.linalg.norm(bumpless[-1] - at_once[-1]) < 0.01 * np.linalg.norm(jump)


def test_no_transfer_when_not_asked_or_the_constant_is_zero():
    at_once = _fly(_ctl(0.0), 40, 10)
    c = _ctl(0.1)
    assert np.array_equal(_fly(c, 40, 10, transfer=False), at_once)
    assert c.transfers == 0


def test_a_map_set_before_the_first_tick_is_not_a_transfer():
    c = _ctl(0.1)
    c.set_map(_map(3.4), transfer=True)
    ref = _ctl(0.0)
    ref.set_map(_map(3.4))
    assert np.array_equal(_fly(c, 5, None), _fly(ref, 5, None))
    assert c.transfers == 0
