"""sim/estimator.py: the estimate PX4-like telemetry carries (truth + seeded EKF2-like errors).

In-process on the model itself (statistics, seeds, off), in-process on the Simulator (the collision
check and the truth stay true), and through MAVLink in lockstep (telemetry carries the estimate,
the truth log the truth; a take-off, Hold and landing on the estimate completes)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from offboard import frames, px4
from offboard.dynamics import RigidBodyState
from sim import telemetry
from sim.estimator import PX4_SIH, Estimator, model_named

from lockstep import Lockstep, read_truth
from simharness import free_udp_port


def _acf_time(x: np.ndarray, dt: float) -> float:
    """1/e time of the autocorrelation (written here, apart from the study script's)."""
    x = x - x.mean()
    n = len(x)
    f = np.fft.rfft(x, 2 * n)
    r = np.fft.irfft(f * np.conj(f))[:n]
    return float(np.argmax(r / r[0] < math.exp(-1.0)) * dt)


def _run(model, seed, seconds, dt=0.02):
    e = Estimator(model, seed, dt)
    e.level = 1.0
    n = int(seconds / dt)
    att, pos, vel, bias = (np.empty((n, 3)) for _ in range(4))
    for k in range(n):
        e.step(True, True)
        att[k], pos[k], vel[k], bias[k] = e.att_error_rad, e.pos_error_m, e.vel_error_mps, e.accel_bias_error_mps2
    return att, pos, vel, bias


@pytest.fixture(scope="module")
def long_run():
    return _run(PX4_SIH, 7, 3000.0)      # 150,000 steps of 20 ms; ~100 correlation times of the slowest


def test_statistics_match_the_parameters(long_run):
    att, pos, vel, bias = long_run
    m, dt = PX4_SIH, 0.02
    for i in range(3):
        assert vel[:, i].std() == pytest.approx(m.vel_sigma_mps[i], rel=0.15)
        assert _acf_time(vel[:, i], dt) == pytest.approx(m.vel_tau_s[i], rel=0.3)
        assert pos[:, i].std() == pytest.approx(m.pos_sigma_m[i], rel=0.15)      # tau_r solved for this
    # yaw: pure GM; roll/pitch: residual GM + accel-bias tilt (b / g), independent
    assert att[:, 2].std() == pytest.approx(m.att_sigma_rad[2], rel=0.2)
    assert _acf_time(att[:, 2], dt) == pytest.approx(m.att_tau_s[2], rel=0.35)
    for i in range(2):
        want = math.hypot(m.att_sigma_rad[i], m.bias_sigma_mps2 / 9.80665)
        assert att[:, i].std() == pytest.approx(want, rel=0.2)
    assert np.abs(bias).max() <= m.bias_limit_mps2 + 1e-12
    # the tilt follows the accel-bias estimate as on PX4: pitch ~ -b_x / g, roll ~ +b_y / g
    assert np.corrcoef(att[:, 1], bias[:, 0])[0, 1] < -0.5
    assert np.corrcoef(att[:, 0], bias[:, 1])[0, 1] > 0.5
    # the position error is the bounded walk of the velocity error: strongly correlated with it
    assert np.corrcoef(pos[:, 0], vel[:, 0])[0, 1] > 0.5


def test_tau_r_gives_the_position_sigma():
    tr = PX4_SIH.pos_tau_r()
    for sp, sv, tv, t in zip(PX4_SIH.pos_sigma_m, PX4_SIH.vel_sigma_mps, PX4_SIH.vel_tau_s, tr):
        assert sv ** 2 * t ** 2 * tv / (t + tv) == pytest.approx(sp ** 2, rel=1e-9)


def test_same_seed_same_errors_other_seed_other_errors():
    a, b, c = _run(PX4_SIH, 3, 20.0), _run(PX4_SIH, 3, 20.0), _run(PX4_SIH, 4, 20.0)
    for x, y in zip(a, b):
        assert np.array_equal(x, y)
    assert not np.allclose(a[1], c[1])


def test_off_means_truth():
    e = Estimator(model_named("off"), 1, 0.004)
    s = RigidBodyState(np.array([1.0, 2.0, -3.0]), np.array([0.1, 0.2, 0.3]), frames.rot_from_euler(0.1, 0.2, 0.3),
                       np.array([0.01, 0.02, 0.03]))
    for _ in range(10):
        e.step(True, True)
    assert e.estimate(s) is s and e.rate_loop_noise() is None
    assert not np.any(e.att_error_rad) and not np.any(e.pos_error_m)
    with pytest.raises(ValueError, match="expected one of off, px4_sih"):
        model_named("ekf3")


def test_errors_fade_on_the_ground():
    e = Estimator(PX4_SIH, 5, 0.02)
    e.level = 1.0
    for _ in range(1500):                       # 30 s landed (time constant 5 s)
        e.step(False, False)
    assert e.level == pytest.approx(PX4_SIH.ground_level, abs=0.01)
    assert np.linalg.norm(e.pos_error_m) < 0.1 * 4 * max(PX4_SIH.pos_sigma_m)


# --- the simulator in-process: physics and collision on truth --------------------------------------
def _sim(tmp_path, map_text=None, **kw):
    from sim.app import SimConfig, Simulator
    cfg = dict(vehicle="px4_sih_quadx", api_port=0, api_listen=0, gcs_port=0, gcs_listen=0)
    if map_text:
        p = tmp_path / "map.yaml"
        p.write_text(map_text)
        cfg["map"] = str(p)
    cfg.update(kw)
    return Simulator(SimConfig(**cfg))


def test_vehicle_defaults_and_override(tmp_path):
    assert _sim(tmp_path).flight.estimator.on                              # px4_sih_quadx: on
    assert not _sim(tmp_path, vehicle="paper_quadrotor").flight.estimator.on
    assert not _sim(tmp_path, estimator="off").flight.estimator.on
    assert _sim(tmp_path, vehicle="paper_quadrotor", estimator="px4_sih").flight.estimator.on


class _PushedEast(Estimator):
    """The px4_sih errors plus 1.5 m east on the position estimate (more than the model makes)."""

    def estimate(self, truth):
        est = super().estimate(truth)
        return RigidBodyState(truth.p_ned + np.array([0.0, 1.5, 0.0]), est.v_ned, est.R_ned_frd,
                              est.omega_frd, est.u, est.u_dot)


def test_collision_check_and_truth_log_use_the_truth(tmp_path):
    """A sphere 1 m east of the hovering vehicle; the estimate is 1.5 m east (inside it): no
    collision, the truth log has the true position, telemetry and Hold the estimate."""
    sphere = "version: 1\nframe: ENU\nobstacles:\n  - {type: sphere, center: [1.0, 0, 3], radius: 0.4}\n"
    log = tmp_path / "truth.csv"
    sim = _sim(tmp_path, sphere, airborne=True, start=(0.0, 0.0, 3.0), truth_log=str(log))
    try:
        f = sim.flight                                          # the vehicle part (sim/flight.py)
        f.estimator = _PushedEast(PX4_SIH, 1, f.dt, 40.0)
        f.estimator.level = 1.0
        for _ in range(250):                                     # 1 s of Hold on the estimate
            sim.step()
        est, true = f.estimate(), f.vehicle.state
        assert np.allclose(est.p_ned, true.p_ned + [0, 1.5, 0])
        assert f.collisions == 0 and f.clearance > 0.2
        msg = telemetry.build("LOCAL_POSITION_NED", f, sim.commander)
        assert msg.y == pytest.approx(est.p_ned[1], abs=1e-5)
    finally:
        sim.close()
    rows = read_truth(log)
    assert rows["y_ned"][-1] == pytest.approx(true.p_ned[1], abs=1e-6)
    assert np.abs(rows["y_ned"]).max() < 0.5 and rows["collision"].max() == -1


# --- through MAVLink, lockstep ---------------------------------------------------------------------
def _lockstep(start_sim, client_factory, tmp_path, *args):
    port = free_udp_port()
    c = client_factory(f"udpin:127.0.0.1:{port}")
    log = tmp_path / "truth.csv"
    sim = start_sim("--lockstep", "--truth-log", str(log), *args, api_port=port)
    c.wait_heartbeat()
    return sim, c, Lockstep(c), log


def test_telemetry_carries_the_estimate_truth_log_the_truth(start_sim, client_factory, tmp_path):
    sim, c, ls, log = _lockstep(start_sim, client_factory, tmp_path, "--airborne", "--start", "0", "0", "5",
                                "--estimator-seed", "11")
    ls.hold(0.2, thrust=0.49)
    assert c.command(176, *px4.do_set_mode_params("OFFBOARD"), acks=2) == [0, 0]
    lpn, att = {}, {}
    for _ in range(300):                                        # 6 s
        ls.send(ls.t_ms + 20, thrust=0.49)
        m = ls.last["LOCAL_POSITION_NED"]
        lpn[m.time_boot_ms] = m
        a = ls.last["ATTITUDE_QUATERNION"]
        att[a.time_boot_ms] = a
    o = ls.last["ODOMETRY"]
    last = ls.last["LOCAL_POSITION_NED"]
    assert c.command(512, 33) == 0                               # REQUEST_MESSAGE GLOBAL_POSITION_INT now
    g = c.recv("GLOBAL_POSITION_INT", 3)
    sim.stop()
    tr = read_truth(log)
    t_ms = np.round(tr["t_s"] * 1000).astype(int)
    idx = {t: i for i, t in enumerate(t_ms)}
    dp, dang = [], []
    for t, m in lpn.items():
        i = idx[t]
        dp.append([m.x - tr["x_ned"][i], m.y - tr["y_ned"][i], m.z - tr["z_ned"][i]])
    for t, a in att.items():
        i = idx[t]
        R_t = frames.quat_to_rot([tr["qw"][i], tr["qx"][i], tr["qy"][i], tr["qz"][i]])
        R_e = frames.quat_to_rot([a.q1, a.q2, a.q3, a.q4])
        dang.append(math.degrees(math.acos(min(1.0, (np.trace(R_t.T @ R_e) - 1) / 2))))
    dp = np.array(dp)
    # the error is there and of the model's size (estimator level ramps in over the first seconds)
    assert 0.02 < np.abs(dp).max() < 1.5
    assert 0.2 < max(dang) < 20.0
    # the truth log is the physics: it integrates its own velocity, the estimate does not have to
    assert np.allclose(np.diff(tr["z_ned"][-200:]), tr["vz_ned"][-199:] * 0.004, atol=1e-6)
    # the other estimate messages agree with LOCAL_POSITION_NED, not with the truth
    i = idx[last.time_boot_ms]
    north = math.radians(g.lat * 1e-7 - 47.397742) * 6371000.0      # sim/telemetry.py's origin
    assert abs(north - last.x) < 0.02 and abs(-g.alt * 1e-3 + 488.0 - last.z) < 0.01
    assert abs(last.x - tr["x_ned"][i]) + abs(last.z - tr["z_ned"][i]) > 0.005   # not the truth
    near = lpn[min(lpn, key=lambda k: abs(k - o.time_usec / 1000.0))]     # same estimate, a step apart
    assert abs(o.x - near.x) < 0.02 and abs(o.z - near.z) < 0.02


def test_takeoff_hold_land_on_the_estimate_completes_and_hold_wanders(start_sim, client_factory, tmp_path):
    """PX4's own flight, no companion: AUTO.TAKEOFF, 30 s of Hold on the estimate, Land. The vehicle
    wanders in truth (PX4 SIH: 0.67 m rms horizontal over 100 s) and lands and disarms."""
    sim, c, ls, log = _lockstep(start_sim, client_factory, tmp_path)
    ls.hold(0.5, dt_ms=50)
    assert c.command(400, 1) == 0
    assert c.command(22, 0, 0, 0, float("nan"), float("nan"), float("nan"), float("nan")) == 0
    ls.hold(12.0, dt_ms=50)
    assert px4.mode_name(c.fresh("HEARTBEAT", 3).custom_mode) == "AUTO.LOITER"
    t_hold = ls.t_ms / 1000.0
    ls.hold(30.0, dt_ms=50)
    t_end = ls.t_ms / 1000.0
    assert c.command(21) == 0
    ls.hold(12.0, dt_ms=50)
    summary = sim.stop()
    tr = read_truth(log)
    assert summary["collisions"] == 0
    assert tr["armed"][-1] == 0 and tr["landed_state"][-1] == 1       # landed, auto-disarmed
    m = (tr["t_s"] >= t_hold) & (tr["t_s"] <= t_end)
    p = np.column_stack([tr["x_ned"], tr["y_ned"]])[m]
    rms = float(np.sqrt(np.mean(np.sum((p - p.mean(0)) ** 2, axis=1))))
    assert 0.1 < rms < 1.5, rms
    assert abs(tr["z_ned"][m].mean() + 2.5) < 1.0                      # MIS_TAKEOFF_ALT 2.5 m, in truth


def test_px4_sih_boots_adds_a_heading_offset_per_boot_and_nothing_else():
    """px4_sih_boots: EKF2's heading offset across boots, N(0, 6.4 deg), one per seed (one PX4
    boot), about NED down: the heading moves, the tilt and the position do not. px4_sih's own
    processes are the same draws (the offset has its own stream)."""
    boots = model_named("px4_sih_boots")
    truth = RigidBodyState(np.array([1.0, 2.0, -3.0]), np.zeros(3), frames.rot_from_euler(0.1, -0.05, 0.3),
                           np.zeros(3), 9.81, 0.0)
    offsets = []
    for seed in range(200):
        e = Estimator(boots, seed, 0.02)
        e.level, e._x[:], e._p[:] = 1.0, 0.0, 0.0    # only the offset: the other errors zeroed
        est = e.estimate(truth)
        psi = frames.euler_frd_from_rot(est.R_ned_frd)[2] - frames.euler_frd_from_rot(truth.R_ned_frd)[2]
        assert psi == pytest.approx(e.heading_offset_rad, abs=1e-9)
        assert est.R_ned_frd[2] == pytest.approx(truth.R_ned_frd[2], abs=1e-12)   # the same tilt: only about down
        assert np.array_equal(est.p_ned, truth.p_ned) and np.array_equal(est.v_ned, truth.v_ned)
        offsets.append(e.heading_offset_rad)
    assert math.degrees(np.std(offsets)) == pytest.approx(6.4, rel=0.2)
    assert Estimator(boots, 3, 0.02).heading_offset_rad == Estimator(boots, 3, 0.02).heading_offset_rad
    a, b = Estimator(PX4_SIH, 5, 0.02), Estimator(boots, 5, 0.02)
    assert np.array_equal(a._x[3:], b._x[3:]) and a.heading_offset_rad == 0.0
