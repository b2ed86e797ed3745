"""The envelope on the desired thrust vector (offboard/control/envelope.py): compiled == numpy,
the law untouched inside 70 % of each limit, the tilt and the descent floor never exceeded, and
the returned derivative exact (against central differences along a trajectory)."""
import math

import numpy as np
import pytest

from offboard.control import LawParams, ObstacleSet, rate_command, rate_command_reference
from offboard.control.envelope import KNEE, envelope_kernel, envelope_reference

M, G = 1.0, 9.81
TILT = math.radians(45.0)
ARGS = dict(m=M, grav=G, tilt_max=TILT, a_down_max=4.9, h_stop=0.5, up_max=17.0)


def _env(gd, gdd, p, v, acc, ground_z=0.0, **kw):
    a = dict(ARGS, **kw)
    out = envelope_kernel(tuple(gd), tuple(gdd), tuple(p), tuple(v), tuple(acc), a["m"], a["grav"], a["tilt_max"],
                          a["a_down_max"], ground_z, a["h_stop"], a["up_max"])
    return np.array(out[0]), np.array(out[1]), out[2]


def _ref(gd, gdd, p, v, acc, ground_z=0.0, **kw):
    a = dict(ARGS, **kw)
    return envelope_reference(gd, gdd, p, v, acc, a["m"], a["grav"], a["tilt_max"], a["a_down_max"], ground_z,
                              a["h_stop"], a["up_max"])


def _random_state(rng):
    gd = np.array([rng.normal(0, 8), rng.normal(0, 8), -rng.uniform(0.0, 18.0)])
    return (gd, rng.normal(0, 20, 3), np.array([0, 0, -rng.uniform(0.0, 4.0)]), rng.normal(0, 2, 3),
            rng.normal(0, 3, 3))


def test_compiled_equals_numpy():
    rng = np.random.default_rng(3)
    for _ in range(500):
        st = _random_state(rng)
        a, b = _env(*st), _ref(*st)
        assert np.allclose(a[0], b[0], atol=1e-12) and np.allclose(a[1], b[1], atol=1e-10)
        assert a[2] == pytest.approx(b[2], abs=1e-12)


def test_identity_inside_the_knee():
    rng = np.random.default_rng(4)
    for _ in range(300):
        up = rng.uniform(M * (G - 4.9) + 1.0, 16.0)                 # above the floor and its band
        h = rng.uniform(0, KNEE * up * math.tan(TILT) * 0.999)
        ang = rng.uniform(0, 2 * math.pi)
        gd = np.array([h * math.cos(ang), h * math.sin(ang), -up])
        gdd = rng.normal(0, 10, 3)
        out, outd, act = _env(gd, gdd, [0, 0, -3.0], [0, 0, -0.5], [0, 0, 0])   # climbing: no ground term
        assert np.array_equal(out, gd) and np.array_equal(outd, gdd) and act == 0.0


def test_tilt_and_floor_never_exceeded():
    rng = np.random.default_rng(5)
    for _ in range(1000):
        gd, gdd, p, v, acc = _random_state(rng)
        gd[:2] *= 10.0                                              # asks far past 45 degrees
        out, _, _ = _env(gd, gdd, p, v, acc)
        up = -out[2]
        assert up > M * (G - 4.9) - 1e-9
        assert math.hypot(out[0], out[1]) <= up * math.tan(TILT) * (1 + 1e-12)   # within the tilt limit


def test_descent_near_the_ground_keeps_the_thrust_that_stops_it():
    """Falling at 3 m/s 1.5 m above the ground: the upward thrust kept is at least m (g + v^2 /
    (2 (h - h_stop))), whatever the law asked (here: nothing)."""
    v = np.array([0.0, 0.0, 3.0])
    out, _, act = _env(np.zeros(3), np.zeros(3), [0, 0, -1.5], v, [0, 0, 0], ground_z=0.0)
    need = M * (G - 4.9) + M * 9.0 / (2 * (1.5 - 0.5))
    assert -out[2] >= need and act > 0.0
    # climbing away, or with no ground, only the base floor applies
    out_up, _, _ = _env(np.zeros(3), np.zeros(3), [0, 0, -1.5], -v, [0, 0, 0])
    out_ng, _, _ = _env(np.zeros(3), np.zeros(3), [0, 0, -1.5], v, [0, 0, 0], ground_z=math.nan)
    assert -out_up[2] < need and -out_ng[2] < need


@pytest.mark.parametrize("seed", range(6))
def test_derivative_is_exact_along_a_trajectory(seed):
    """d/dt of the limited g_d, with g_d(t) = g0 + t g1 and the vehicle p(t) = p0 + v t + a t^2/2:
    the returned derivative equals the central difference (to O(h^2))."""
    rng = np.random.default_rng(10 + seed)
    g0 = np.array([rng.normal(0, 12), rng.normal(0, 12), -rng.uniform(2.0, 9.0)])   # tilted, near the floor
    g1 = rng.normal(0, 5, 3)
    p0, v0, a0 = np.array([0, 0, -rng.uniform(0.8, 3.0)]), np.array([0, 0, rng.uniform(0.2, 2.0)]), rng.normal(0, 1, 3)

    def at(t):
        return _env(g0 + t * g1, g1, p0 + v0 * t + 0.5 * a0 * t * t, v0 + a0 * t, a0)

    h = 1e-6
    _, d, _ = at(0.0)
    fd = (at(h)[0] - at(-h)[0]) / (2 * h)
    assert np.allclose(d, fd, rtol=1e-5, atol=1e-5), (d, fd)


def test_the_law_with_the_envelope_compiled_equals_numpy():
    from pathlib import Path

    from offboard.config import load_gains, load_vehicle
    CONFIGS = Path(__file__).resolve().parents[2] / "configs"
    P = LawParams.from_config(load_vehicle(CONFIGS / "vehicles" / "px4_sih_quadx.yaml"),
                              load_gains(CONFIGS / "gains" / "sih_rate.yaml"))
    assert P.tilt_max_rad == pytest.approx(math.radians(45.0))
    obs = ObstacleSet.empty()
    rng = np.random.default_rng(7)
    n_active = 0
    for _ in range(200):
        p = np.array([rng.normal(0, 5), rng.normal(0, 5), -rng.uniform(0.5, 5)])
        v, goal = rng.normal(0, 3, 3), p + rng.normal(0, 30, 3)
        th = rng.normal(0, 0.6, 3)
        c, s = np.cos(th), np.sin(th)
        R = (np.array([[c[2], -s[2], 0], [s[2], c[2], 0], [0, 0, 1]]) @
             np.array([[c[1], 0, s[1]], [0, 1, 0], [-s[1], 0, c[1]]]) @ np.array([[1, 0, 0], [0, c[0], -s[0]], [0, s[0], c[0]]]))
        u = rng.uniform(3, 18)
        a = rate_command(p, v, R, u, goal, P, obs)
        b = rate_command_reference(p, v, R, u, goal, P, obs)
        assert np.allclose(a.omega_frd, b.omega_frd, atol=1e-9) and a.u_dot == pytest.approx(b.u_dot, abs=1e-9)
        assert a.Vdot1 == pytest.approx(b.Vdot1, rel=1e-9, abs=1e-9) and a.envelope == pytest.approx(b.envelope)
        n_active += a.envelope > 0
    assert n_active > 20          # the random states do reach the envelope
