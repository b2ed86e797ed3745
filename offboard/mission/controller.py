"""The companion's controller: the rate-level law (mapping (c)), its thrust state and integral.

State in NED/FRD from the link; goal in NED. Keeps u (N) and f_hat_ned (N) between ticks.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..control import LawParams, ObstacleSet, RateCommand, integrate_f_hat, rate_command, warm_up
from ..frames import quat_to_rot
from ..setpoint import RateThrustSetpoint, SetpointMapper


@dataclass(frozen=True)
class Tick:
    """One control period's result, for logs and checks."""

    setpoint: RateThrustSetpoint
    cmd: RateCommand
    u_n: float
    f_hat_ned: np.ndarray


class Controller:
    def __init__(self, vehicle, gains, obstacle_map, hover_thrust: float | None = None):
        self.vehicle = vehicle
        self.params = LawParams.from_config(vehicle, gains)
        self.mapper = SetpointMapper(vehicle, hover_thrust)
        self.obstacles = ObstacleSet.from_map(obstacle_map)
        self.u_n = self.mapper.hover_u_n if self.mapper.hover_u_n > 0 else self.mapper.u_min_n
        self.f_hat_ned = np.zeros(3)
        warm_up(self.params, self.obstacles)      # compile before any loop is timed

    def reset_thrust(self) -> None:
        """Back to the believed hover thrust (new flight); the integral is kept (same vehicle)."""
        self.u_n = self.mapper.hover_u_n if self.mapper.hover_u_n > 0 else self.mapper.u_min_n

    def set_map(self, obstacle_map) -> None:
        self.obstacles = ObstacleSet.from_map(obstacle_map)

    def step(self, p_ned, v_ned, q_wxyz, goal_ned, dt_s: float, integrate: bool,
             integral_boost: float = 1.0) -> Tick:
        """Law at the measured state; u += dt u_dot (clamped) is sent; f_hat only while `integrate`,
        `integral_boost` times faster (taking off: the vehicle cannot move until the deficit is met).

        Raises ControlLawError (inside an obstacle, non-finite): the caller aborts.
        """
        R_ned_frd = quat_to_rot(q_wxyz)
        cmd = rate_command(p_ned, v_ned, R_ned_frd, self.u_n, goal_ned, self.params,
                           self.obstacles, self.f_hat_ned)
        self.u_n = self.mapper.integrate_thrust(self.u_n, cmd.u_dot, dt_s)
        sp = self.mapper.setpoint(cmd.omega_frd, self.u_n)   # u at the end of the period
        if integrate:
            self.f_hat_ned = integrate_f_hat(self.f_hat_ned, p_ned, goal_ned, dt_s * integral_boost,
                                             self.params)
        return Tick(sp, cmd, self.u_n, self.f_hat_ned.copy())
