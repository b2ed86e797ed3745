"""What the simulator reports as its estimate: truth + seeded errors shaped like PX4 EKF2's on SIH.

Measured on real PX4 v1.16 SITL (scripts/px4_ekf_study.py, table in docs/SIMULATOR.md): the errors
are slow (first-order Gauss-Markov, seconds to tens of seconds) with no white part to speak of,
except the body rates, which carry SIH's gyro noise through PX4's 40 Hz gyro filter.

Model (`PX4_SIH`), every process seeded, advanced once per physics step:
- attitude: R_est = R_true exp(hat(d_theta)), d_theta (body FRD, rad) =
  (b_y / g, -b_x / g, 0) + GM(att_sigma, att_tau) per axis. b = EKF2's accel-bias estimate error
  on body x, y: GM(bias_sigma, bias_tau) clipped at EKF2's 0.4 m/s² limit; on PX4 the pitch error
  follows -b_x / g (Hold: correlation -0.87, slope -0.83);
- velocity: e_v = GM(vel_sigma, vel_tau) per NED axis;
- position: a random walk of the velocity error bounded like GPS-aided EKF2,
  de_p/dt = e_v - e_p / tau_r, tau_r solved so that var(e_p) = pos_sigma²
  (var = vel_sigma² tau_r² vel_tau / (tau_r + vel_tau));
- body rates: true + LPF(gyro_cutoff_hz)(white gyro noise, gyro_sigma armed, gyro_sigma_disarmed).
- on the ground the errors fade: every error above is scaled by a level that tends to 1 in flight
  and to ground_level (0.1, SIH's disarmed/armed IMU noise ratio) on the ground, with a 5 s time
  constant (on PX4 the errors are near zero before take-off and build up within seconds of it).
The same raw gyro noise can feed the rate loop (`noise_in_rate_loop`, see docs/SIMULATOR.md).

`px4_sih_boots`: the same, plus a heading offset per flight (one PX4 boot), N(0, 6.4 deg), and a
yaw residual of 3.6 deg. Measured on 22 real-PX4 forest and scene flights, one boot each (EKF2's
heading against SIH's truth over each companion flight, docs/SIMULATOR.md): pooled rms 7.5 deg,
the flights' means rms 6.4 deg, within a flight sd 3.6 deg. PX4_SIH's 5 deg came from two boots
(the EKF study below) and misses the spread between boots. An offset about NED down: the
estimate's attitude only (EKF2's position and velocity come from GNSS in the true frame).

`off`: the estimate is the truth, the same object. The physics, the collision check and the truth
log never see any of this.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from offboard.dynamics import RigidBodyState
from sim.ratectl import LowPass2p

MODELS = ("off", "px4_sih", "px4_sih_boots")
G = 9.80665


@dataclass(frozen=True)
class ErrorModel:
    att_sigma_rad: tuple          # GM sigma of the residual attitude error, body roll/pitch/yaw
    att_tau_s: tuple
    bias_sigma_mps2: float        # accel-bias estimate error, body x and y
    bias_tau_s: float
    bias_limit_mps2: float
    vel_sigma_mps: tuple          # N, E, D
    vel_tau_s: tuple
    pos_sigma_m: tuple            # N, E, D
    gyro_sigma_radps: tuple       # SIH's gyro noise while armed, body p/q/r (white, per physics step)
    gyro_sigma_disarmed_radps: float
    noise_in_rate_loop: bool
    ground_level: float = 0.1
    level_tau_s: float = 5.0
    heading_offset_sigma_rad: float = 0.0   # a constant per flight about NED down (px4_sih_boots)

    def pos_tau_r(self) -> np.ndarray:
        """tau_r per axis from var(e_p) = sv² tr² tv / (tr + tv) = sp²."""
        out = []
        for sp, sv, tv in zip(self.pos_sigma_m, self.vel_sigma_mps, self.vel_tau_s):
            k = (sp / sv) ** 2 / tv                  # tr² - k tr - k tv = 0
            out.append(0.5 * (k + math.sqrt(k * k + 4.0 * k * tv)))
        return np.array(out)


# Figures from scripts/px4_ekf_study.py on PX4 v1.16.0 SITL (Hold 100 s + DO_REPOSITION legs 83 s,
# 2026-12-16), docs/SIMULATOR.md "Estimator": horizontal pos/vel pooled over N, E and both flights.
PX4_SIH = ErrorModel(
    att_sigma_rad=tuple(math.radians(x) for x in (0.87, 0.74, 5.0)),   # roll, pitch residual; yaw
    att_tau_s=(3.0, 2.0, 16.0),
    bias_sigma_mps2=0.15, bias_tau_s=40.0, bias_limit_mps2=0.4,
    vel_sigma_mps=(0.255, 0.255, 0.16), vel_tau_s=(3.2, 3.2, 5.0),
    pos_sigma_m=(0.17, 0.17, 0.29),
    gyro_sigma_radps=(0.14, 0.07, 0.03), gyro_sigma_disarmed_radps=0.01,   # SIH v1.16's source
    noise_in_rate_loop=True,
)


# PX4_SIH with EKF2's heading across boots (22 real-PX4 flights, one boot each: module text)
PX4_SIH_BOOTS = dataclasses.replace(
    PX4_SIH, att_sigma_rad=(PX4_SIH.att_sigma_rad[0], PX4_SIH.att_sigma_rad[1], math.radians(3.6)),
    heading_offset_sigma_rad=math.radians(6.4))


def model_named(name: str) -> ErrorModel | None:
    if name not in MODELS:
        raise ValueError(f"estimator model {name!r}: expected one of {', '.join(MODELS)}")
    return {"px4_sih": PX4_SIH, "px4_sih_boots": PX4_SIH_BOOTS}.get(name)


BLOCK = 1024          # steps of every error process computed at once (one compiled loop)


class Estimator:
    """Seeded error processes on top of the true state. `model=None`: off (estimate is truth).

    The processes do not depend on the vehicle's state, so they are advanced BLOCK steps at a time
    (`_advance`, compiled); `step()` moves to the next row. The flight-dependent level and the
    armed/disarmed gyro sigma scale the outputs."""

    def __init__(self, model: ErrorModel | None, seed: int, dt: float, gyro_cutoff_hz: float = 0.0):
        self.model, self.dt = model, float(dt)
        self.on = model is not None
        self.rng = np.random.default_rng([0x5E57, int(seed)])
        self.gyro_raw = np.zeros(3)               # this step's raw gyro noise (rate loop input)
        self.rate_noise = np.zeros(3)             # the same through the gyro filter (telemetry rates)
        if not self.on:
            return
        m = model
        # GM channels in one vector: att residual (3), accel bias x, y (2), velocity N, E, D (3)
        sig = np.array([*m.att_sigma_rad, m.bias_sigma_mps2, m.bias_sigma_mps2, *m.vel_sigma_mps])
        tau = np.array([*m.att_tau_s, m.bias_tau_s, m.bias_tau_s, *m.vel_tau_s])
        self.a = np.exp(-self.dt / tau)
        self.b = sig * np.sqrt(1.0 - self.a ** 2)
        self._x = sig * self.rng.standard_normal(len(sig))      # start stationary
        self._p = np.asarray(m.pos_sigma_m) * self.rng.standard_normal(3)
        self.inv_tr = 1.0 / m.pos_tau_r()
        self.gyro_sigma = np.asarray(m.gyro_sigma_radps, float)
        lp = LowPass2p(1.0 / self.dt, gyro_cutoff_hz)
        self._lp_on = bool(lp.active)
        self._lp_c = np.array([lp.b0, lp.b1, lp.b2, lp.a1, lp.a2]) if lp.active else np.zeros(5)
        self._lp_d = np.zeros((2, 3))
        self.level = m.ground_level
        self._k_level = 1.0 - math.exp(-self.dt / m.level_tau_s)
        self._k = BLOCK                                    # row of the block in use
        self._cache = None
        self.x, self.e_p, self._g_raw, self._g_lp = self._x, self._p, np.zeros(3), np.zeros(3)
        # the heading offset from its own stream: the other processes' draws stay as they were
        psi = m.heading_offset_sigma_rad * np.random.default_rng([0x5E57, int(seed), 0xB007]).standard_normal() \
            if m.heading_offset_sigma_rad > 0 else 0.0
        self.heading_offset_rad = float(psi)
        self._R_heading = np.array([[math.cos(psi), -math.sin(psi), 0.0], [math.sin(psi), math.cos(psi), 0.0],
                                    [0.0, 0.0, 1.0]])

    def _refill(self) -> None:
        n = self.rng.standard_normal((BLOCK, 11))
        self._bx, self._bp, self._bg = (np.empty((BLOCK, 8)), np.empty((BLOCK, 3)), np.empty((BLOCK, 3)))
        _advance(self.a, self.b, self._x, self._p, self.inv_tr, self.dt,
                                  self.model.bias_limit_mps2, self._lp_on, self._lp_c, self._lp_d, n,
                                  self._bx, self._bp, self._bg)
        self._bn = n[:, 8:11]
        self._k = 0

    # --- the processes ----------------------------------------------------------------------
    def step(self, armed: bool, in_air: bool) -> None:
        """Advance every error process by one physics step."""
        if not self.on:
            return
        target = 1.0 if (armed and in_air) else self.model.ground_level
        self.level += self._k_level * (target - self.level)
        if self._k >= BLOCK - 1:
            self._refill()
        else:
            self._k += 1
        k = self._k
        self.x, self.e_p = self._bx[k], self._bp[k]
        g = self.gyro_sigma if armed else self.model.gyro_sigma_disarmed_radps
        self.gyro_raw = g * self._bn[k]
        self.rate_noise = g * self._bg[k]
        self._cache = None

    def rate_loop_noise(self) -> np.ndarray | None:
        """Raw gyro noise for the rate loop's input, or None (the loop runs on the true gyro)."""
        return self.gyro_raw if self.on and self.model.noise_in_rate_loop else None

    # --- the estimate -------------------------------------------------------------------------
    @property
    def att_error_rad(self) -> np.ndarray:
        """Body-frame attitude error rotation vector (roll, pitch, yaw)."""
        if not self.on:
            return np.zeros(3)
        bx, by = self.x[3], self.x[4]
        return self.level * (self.x[0:3] + np.array([by / G, -bx / G, 0.0]))

    @property
    def pos_error_m(self) -> np.ndarray:
        return self.level * self.e_p if self.on else np.zeros(3)

    @property
    def vel_error_mps(self) -> np.ndarray:
        return self.level * self.x[5:8] if self.on else np.zeros(3)

    @property
    def accel_bias_error_mps2(self) -> np.ndarray:
        return self.level * np.array([self.x[3], self.x[4], 0.0]) if self.on else np.zeros(3)

    def estimate(self, truth: RigidBodyState) -> RigidBodyState:
        """The state as the vehicle's estimator reports it (truth itself when off). Cached per step."""
        if not self.on:
            return truth
        c = self._cache
        if c is not None and c[0] is truth:
            return c[1]
        lv, x = self.level, self.x
        bx, by = float(x[3]), float(x[4])
        R_err = _exp((lv * (float(x[0]) + by / G), lv * (float(x[1]) - bx / G), lv * float(x[2])))
        R_est = truth.R_ned_frd @ R_err
        if self.heading_offset_rad:
            R_est = self._R_heading @ R_est
        est = RigidBodyState(truth.p_ned + lv * self.e_p, truth.v_ned + lv * x[5:8],
                             R_est, truth.omega_frd + self.rate_noise, truth.u, truth.u_dot)
        self._cache = (truth, est)
        return est


def _exp(w) -> np.ndarray:
    """Rodrigues' formula on floats (offboard.dynamics.so3_exp's result, a few times faster)."""
    x, y, z = float(w[0]), float(w[1]), float(w[2])
    th2 = x * x + y * y + z * z
    if th2 < 1e-16:
        return np.array([[1.0, -z, y], [z, 1.0, -x], [-y, x, 1.0]])
    th = math.sqrt(th2)
    a, b = math.sin(th) / th, (1.0 - math.cos(th)) / th2
    return np.array([[1.0 - b * (y * y + z * z), -a * z + b * x * y, a * y + b * x * z],
                     [a * z + b * x * y, 1.0 - b * (x * x + z * z), -a * x + b * y * z],
                     [-a * y + b * x * z, a * x + b * y * z, 1.0 - b * (x * x + y * y)]])


@njit(cache=True, nogil=True)
def _advance(a, b, x, p, inv_tr, dt, lim, lp_on, c, d, n, out_x, out_p, out_g):
    """BLOCK steps of every process (x, p, d updated in place; rows written to out_*). The unit gyro
    noise n[:, 8:11] goes through the gyro low-pass (PX4 math::LowPassFilter2p)."""
    for k in range(n.shape[0]):
        for i in range(8):
            x[i] = a[i] * x[i] + b[i] * n[k, i]
        for i in (3, 4):
            x[i] = min(max(x[i], -lim), lim)
        for i in range(3):
            p[i] = p[i] + dt * (x[5 + i] - p[i] * inv_tr[i])
            g = n[k, 8 + i]
            if lp_on:
                d0 = g - d[0, i] * c[3] - d[1, i] * c[4]
                g = d0 * c[0] + d[0, i] * c[1] + d[1, i] * c[2]
                d[1, i] = d[0, i]
                d[0, i] = d0
            out_g[k, i] = g
        for i in range(8):
            out_x[k, i] = x[i]
        for i in range(3):
            out_p[k, i] = p[i]

