"""PX4-like control allocation for SIH's quad X: normalized torque + thrust -> motor commands 0..1.

Motor signs follow SIH's torque formula (sih.cpp): roll (-u0+u1+u2-u3), pitch (+u0-u1+u2-u3),
yaw (+u0+u1-u2-u3). Airmode off: thrust is only ever reduced to make room for roll/pitch; yaw has
the lowest priority (PX4 ControlAllocationSequentialDesaturation).
"""
from __future__ import annotations

import numpy as np

S_ROLL = np.array([-1.0, 1.0, 1.0, -1.0])
S_PITCH = np.array([1.0, -1.0, 1.0, -1.0])
S_YAW = np.array([1.0, 1.0, -1.0, -1.0])
ONES = np.ones(4)


def _gain(vec: np.ndarray, u: np.ndarray) -> float:
    """Scalar k such that u + k*vec leaves [0, 1] least (PX4 computeDesaturationGain)."""
    k_min, k_max = 0.0, 0.0
    for ui, vi in zip(u, vec):
        if abs(vi) < 1e-6:
            continue
        if ui < 0.0:
            k = -ui / vi
            k_min, k_max = (max(k_min, k), k_max) if k > 0 else (k_min, min(k_max, k))
        if ui > 1.0:
            k = (1.0 - ui) / vi
            k_min, k_max = (max(k_min, k), k_max) if k > 0 else (k_min, min(k_max, k))
    return k_min + k_max


def _desaturate(u: np.ndarray, vec: np.ndarray, reduce_only_thrust: bool = False) -> np.ndarray:
    k = _gain(vec, u)
    if reduce_only_thrust:
        k = min(k, 0.0)
    u = u + k * vec
    k = 0.5 * _gain(vec, u)
    if reduce_only_thrust:
        k = min(k, 0.0)
    return u + k * vec


class QuadXMixer:
    def __init__(self, mix_rp: float, mix_yaw: float):
        self.v_roll, self.v_pitch, self.v_yaw = mix_rp * S_ROLL, mix_rp * S_PITCH, mix_yaw * S_YAW

    def mix(self, torque_n: np.ndarray, thrust: float):
        """-> (motor commands (4,) in [0,1], saturated_positive (3,), saturated_negative (3,))."""
        tr, tp, ty = (float(x) for x in torque_n)
        u = thrust * ONES + tr * self.v_roll + tp * self.v_pitch
        u = _desaturate(u, ONES, reduce_only_thrust=True)
        u = _desaturate(u, self.v_roll)
        u = _desaturate(u, self.v_pitch)
        u = u + ty * self.v_yaw
        u = _desaturate(u, self.v_yaw)
        u = _desaturate(u, ONES, reduce_only_thrust=True)
        u = np.clip(u, 0.0, 1.0)
        achieved = np.array([u @ self.v_roll, u @ self.v_pitch, u @ self.v_yaw]) / np.array(
            [self.v_roll @ self.v_roll, self.v_pitch @ self.v_pitch, self.v_yaw @ self.v_yaw])
        unalloc = np.array([tr, tp, ty]) - achieved
        return u, unalloc > 1e-4, unalloc < -1e-4
