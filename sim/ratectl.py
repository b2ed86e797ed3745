"""A PX4-like multicopter rate controller (mc_rate_control's RateControl) and its gyro filters.

torque_n = P*e + I_state - D*angular_accel + FF*rate_sp, normalized (-1..1 per axis).
The integrator freezes while landed, and in the direction the allocator saturates.
"""
from __future__ import annotations

import math

import numpy as np


class LowPass2p:
    """Second-order Butterworth low-pass (PX4 math::LowPassFilter2p), vector valued."""

    def __init__(self, sample_hz: float, cutoff_hz: float, n: int = 3):
        self.n = n
        self.active = cutoff_hz > 0 and cutoff_hz < 0.5 * sample_hz
        if self.active:
            ohm = math.tan(math.pi * cutoff_hz / sample_hz)
            c = 1.0 + 2.0 * math.cos(math.pi / 4.0) * ohm + ohm * ohm
            self.b0 = ohm * ohm / c
            self.b1, self.b2 = 2.0 * self.b0, self.b0
            self.a1 = 2.0 * (ohm * ohm - 1.0) / c
            self.a2 = (1.0 - 2.0 * math.cos(math.pi / 4.0) * ohm + ohm * ohm) / c
        self.reset(np.zeros(n))

    def reset(self, value: np.ndarray) -> None:
        if self.active:
            dval = np.asarray(value, float) / (self.b0 + self.b1 + self.b2)
            self.d1, self.d2 = dval.copy(), dval.copy()
        self.out = np.asarray(value, float).copy()

    def apply(self, x: np.ndarray) -> np.ndarray:
        if not self.active:
            self.out = np.asarray(x, float).copy()
            return self.out
        d0 = x - self.d1 * self.a1 - self.d2 * self.a2
        self.out = d0 * self.b0 + self.d1 * self.b1 + self.d2 * self.b2
        self.d2, self.d1 = self.d1, d0
        return self.out


class RateController:
    def __init__(self, pid, dt: float, gyro_cutoff_hz: float = 0.0, dgyro_cutoff_hz: float = 0.0):
        self.kp = np.array([a.p for a in pid])
        self.ki = np.array([a.i for a in pid])
        self.kd = np.array([a.d for a in pid])
        self.kff = np.array([a.ff for a in pid])
        self.int_lim = np.array([a.int_lim for a in pid])
        self.dt = dt
        self.gyro_lp = LowPass2p(1.0 / dt, gyro_cutoff_hz)
        self.dgyro_lp = LowPass2p(1.0 / dt, dgyro_cutoff_hz)
        self.reset()

    def set_gains(self, kp, ki, kd) -> None:
        self.kp, self.ki, self.kd = np.array(kp, float), np.array(ki, float), np.array(kd, float)

    def reset(self) -> None:
        self.integral = np.zeros(3)
        self.last_rate = np.zeros(3)
        self.gyro_lp.reset(np.zeros(3))
        self.dgyro_lp.reset(np.zeros(3))

    def update(self, rate_sp: np.ndarray, gyro: np.ndarray, landed: bool,
               sat_pos: np.ndarray, sat_neg: np.ndarray) -> np.ndarray:
        rate = self.gyro_lp.apply(gyro)
        accel = self.dgyro_lp.apply((gyro - self.last_rate) / self.dt)
        self.last_rate = np.array(gyro, float)
        err = rate_sp - rate
        torque = self.kp * err + self.integral - self.kd * accel + self.kff * rate_sp
        if not landed:
            e = np.where(sat_pos, np.minimum(err, 0.0), err)
            e = np.where(sat_neg, np.maximum(e, 0.0), e)
            i_factor = np.maximum(0.0, 1.0 - (e / math.radians(400.0)) ** 2)
            new = self.integral + i_factor * self.ki * e * self.dt
            self.integral = np.clip(new, -self.int_lim, self.int_lim)
        return torque
