"""Signs and structure of the gyroscopic steering (errata E1, E3)."""
import numpy as np
import pytest

from offboard.control import ObstacleSet, gyro_terms, torque_command
from offboard.control.obstacles import gyro_terms_reference

from .helpers import OP, quad_params, random_state, scene

Z = np.zeros(3)


def steering_force(obs, p, v):
    """The obstacle part of g_d: -G p_dot."""
    phi, _ = gyro_terms(obs, np.asarray(p, float), np.asarray(v, float), Z, Z, OP)
    return -phi[0]


@pytest.mark.parametrize("side", [+1.0, -1.0])
@pytest.mark.parametrize("axis_sign", [+1.0, -1.0])
def test_passing_beside_a_cylinder_pushes_away(side, axis_sign):
    # vertical trunk at y = side * 1.5 m; the vehicle flies north past it
    obs = ObstacleSet([[0.0, side * 1.5, 0.0]], [[0.0, 0.0, axis_sign]], [0.3], np.zeros((0, 3)), [])
    f = steering_force(obs, [-1.0, 0.0, -2.0], [2.0, 0.0, 0.0])
    away = np.array([0.0, -side, 0.0])
    assert f @ away > 0.1 * np.linalg.norm(f) and np.linalg.norm(f) > 1e-3
    assert abs(f @ [2.0, 0.0, 0.0]) < 1e-12          # no work: orthogonal to the velocity


@pytest.mark.parametrize("offset", [[0.0, 1.5, 0.0], [0.0, -1.5, 0.0], [0.0, 0.0, -1.5], [0.0, 1.0, 1.0]])
def test_passing_beside_a_sphere_pushes_away(offset):
    offset = np.array(offset)
    obs = ObstacleSet(np.zeros((0, 3)), np.zeros((0, 3)), [], [offset + [0.0, 0.0, -3.0]], [0.5])
    f = steering_force(obs, [-1.0, 0.0, -3.0], [2.0, 0.0, 0.0])
    away = -offset / np.linalg.norm(offset)
    assert f @ away > 0.5 * np.linalg.norm(f) and np.linalg.norm(f) > 1e-3


def test_steering_does_no_work_anywhere():
    rng = np.random.default_rng(5)
    obs = scene()
    for _ in range(200):
        p, v, *_ = random_state(rng, obs)
        phi, _ = gyro_terms(obs, p, v, rng.normal(size=3), rng.normal(size=3), OP)
        assert abs(v @ phi[0]) <= 1e-12 * max(1.0, np.linalg.norm(v) * np.linalg.norm(phi[0]))


def test_compiled_terms_equal_the_numpy_reference():
    rng = np.random.default_rng(9)
    obs = scene()
    for _ in range(100):
        p, v, *_ = random_state(rng, obs)
        a, j = rng.normal(size=3), rng.normal(size=3)
        fast, n1 = gyro_terms(obs, p, v, a, j, OP)
        ref, n2 = gyro_terms_reference(obs, p, v, a, j, OP)
        assert np.allclose(fast, ref, rtol=1e-11, atol=1e-11) and n1 == n2


def test_quadrotor_never_commands_yaw_torque():
    rng = np.random.default_rng(6)
    P, obs = quad_params(), scene()
    for _ in range(100):
        x = random_state(rng, obs)
        c = torque_command(*x, np.array([5.0, 5.0, -5.0]), P, obs)
        assert abs(c.tau_frd[2]) < 1e-12


def test_far_obstacles_are_skipped_exactly():
    obs_near = scene()
    far = ObstacleSet(np.vstack([obs_near.cyl_point, [[400.0, 0, 0]]]),
                      np.vstack([obs_near.cyl_axis, [[0, 0, 1.0]]]), np.append(obs_near.cyl_radius, 0.3),
                      np.vstack([obs_near.sph_center, [[0, 400.0, 0]]]), np.append(obs_near.sph_radius, 1.0))
    rng = np.random.default_rng(8)
    for _ in range(20):
        p, v, *_ = random_state(rng, obs_near)
        a = gyro_terms(obs_near, p, v, Z, Z, OP)[0]
        b = gyro_terms(far, p, v, Z, Z, OP)[0]
        assert np.array_equal(a, b)
