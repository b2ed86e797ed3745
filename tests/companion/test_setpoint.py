"""setpoint.py both ways: newtons <-> normalized thrust, rate saturation, nothing non-finite out."""
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from offboard.config import load_vehicle
from offboard.setpoint import SetpointMapper

VEHICLES = Path(__file__).resolve().parents[2] / "configs" / "vehicles"
SIH = load_vehicle(VEHICLES / "px4_sih_quadx.yaml")
SAT = load_vehicle(VEHICLES / "nanosat.yaml")
anything = st.floats(allow_nan=True, allow_infinity=True, width=64)


def test_hover_maps_to_believed_hover_thrust_and_back():
    m = SetpointMapper(SIH)
    assert m.newtons_to_thrust(SIH.mass_kg * 9.81) == pytest.approx(0.49)
    assert m.thrust_to_newtons(0.49) == pytest.approx(9.81)
    wrong = SetpointMapper(SIH, hover_thrust=0.49 * 0.95)
    assert wrong.newtons_to_thrust(9.81) == pytest.approx(0.4655)


@given(st.floats(0.0, 1.0))
def test_roundtrip_normalized_newtons(thr):
    for v in (SIH, SAT):
        m = SetpointMapper(v)
        assert m.newtons_to_thrust(m.thrust_to_newtons(thr)) == pytest.approx(thr, abs=1e-12)


def test_satellite_has_no_hover_scaling():
    m = SetpointMapper(SAT)
    assert m.newtons_to_thrust(0.05) == pytest.approx(0.5)
    assert m.neutral().thrust == pytest.approx(SAT.thrust_min)


def test_rates_saturate_keeping_direction():
    m = SetpointMapper(SIH)
    sp = m.setpoint(np.array([10.0, -5.0, 0.0]), 9.81)
    assert sp.rate_saturated and not sp.sanitized
    assert abs(sp.omega_frd[0]) == pytest.approx(SIH.rate_max_radps[0])
    assert sp.omega_frd[1] / sp.omega_frd[0] == pytest.approx(-0.5)
    small = m.setpoint(np.array([0.1, 0.2, -0.3]), 9.81)
    assert not small.rate_saturated and np.allclose(small.omega_frd, [0.1, 0.2, -0.3])


@settings(max_examples=300)
@given(st.lists(anything, min_size=3, max_size=3), anything, anything, anything)
def test_whatever_comes_in_the_setpoint_is_finite_and_in_range(w, u, u_dot, dt):
    m = SetpointMapper(SIH)
    u_next = m.integrate_thrust(u, u_dot, dt)
    assert math.isfinite(u_next) and m.u_min_n <= u_next <= m.u_max_n
    for sp in (m.setpoint(w, u), m.setpoint(w, u_next)):
        assert np.all(np.isfinite(sp.omega_frd)) and math.isfinite(sp.thrust)
        assert np.all(np.abs(sp.omega_frd) <= SIH.rate_max_radps)
        assert SIH.thrust_min <= sp.thrust <= SIH.thrust_max
    if not all(math.isfinite(x) for x in w):
        assert m.setpoint(w, 9.81).sanitized


def test_thrust_integration_clamps_to_vehicle_range():
    m = SetpointMapper(SIH)
    assert m.integrate_thrust(9.81, 1e6, 1.0) == pytest.approx(m.u_max_n)
    assert m.integrate_thrust(9.81, -1e6, 1.0) == pytest.approx(m.u_min_n)
    assert m.integrate_thrust(9.81, 2.0, 0.01) == pytest.approx(9.83)


def test_mavsdk_fields_are_degrees_per_second():
    sp = SetpointMapper(SIH).setpoint(np.array([math.pi / 4, 0.0, -math.pi / 8]), 9.81)
    r, p, y, thr = sp.mavsdk_deg_s()
    assert (r, p, y) == pytest.approx((45.0, 0.0, -22.5))
    assert thr == pytest.approx(0.49)
