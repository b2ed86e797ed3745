"""The companion's controller: the rate-level law (mapping (c)), its thrust state, the force
observer and the heading hold.

State in NED/FRD from the link; goal in NED. Keeps u (N), the observer's state and the heading
reference between ticks. The law sees the map's obstacles grown by `margin_m` (the vehicle's
radius plus the estimator's position-error bound, docs/COMPANION.md "Safety margin"), so the
clearance it keeps is measured on the estimate from the grown surfaces.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..control import (
    BlendState,
    ControlLawError,
    LawParams,
    ObserverState,
    ObstacleSet,
    RateCommand,
    blend,
    clearance,
    heading_rates,
    observe,
    rate_command,
    warm_up,
    yaw_of,
)
from ..frames import quat_to_rot
from ..setpoint import RateThrustSetpoint, SetpointMapper


@dataclass(frozen=True)
class Tick:
    """One control period's result, for logs and checks."""

    setpoint: RateThrustSetpoint
    cmd: RateCommand
    u_n: float
    f_hat_ned: np.ndarray
    yaw_rad: float
    v_ned: np.ndarray        # the velocity the law used (velocity.py)


def inflated(obstacle_map, margin_m, ground_z_ned: float | None = None) -> ObstacleSet:
    """The map's obstacles grown by margin_m (one number, or one per obstacle): every primitive
    (docs/OBSTACLES.md, "Inflation"); the ground is not grown (the vehicle stands on it), and
    `ground_z_ned` moves it (see Controller.fit_margin)."""
    return ObstacleSet.from_map(obstacle_map, inflate_m=margin_m, ground_z_ned=ground_z_ned)


MARGIN_SLACK_M = 0.1   # kept between a start/goal and a grown surface (the law's box distance is
                       # up to 0.05 m conservative, docs/OBSTACLES.md)


def fitted_margins(obstacle_map, margin_m: float, points_ned) -> tuple[np.ndarray, list[tuple[str, float]]]:
    """Per-obstacle growth: margin_m, except for an obstacle whose surface is closer than
    margin_m + slack to one of `points_ned` (the take-off point, the start, the goal), which grows
    only up to that point less the slack (never below 0): the law could not reach a point inside
    a grown obstacle, nor leave one. Returns the growths (clearances_ned's order) and, for each
    reduced obstacle, (label, growth)."""
    g = np.full(len(obstacle_map.clearances_ned(np.zeros(3))), float(margin_m))
    for p in points_ned:
        if p is None or not np.all(np.isfinite(p)):
            continue
        c = obstacle_map.clearances_ned(np.asarray(p, float))
        g = np.minimum(g, np.maximum(0.0, c - MARGIN_SLACK_M))
    reduced = [(obstacle_map.label(i), round(float(g[i]), 3)) for i in np.flatnonzero(g < margin_m)]
    return g, reduced


class Controller:
    def __init__(self, vehicle, gains, obstacle_map, hover_thrust: float | None = None,
                 margin_m: float = 0.0):
        self.vehicle = vehicle
        self.gains = gains
        self.params = LawParams.from_config(vehicle, gains)
        self.mapper = SetpointMapper(vehicle, hover_thrust)
        self.margin_m = float(margin_m)
        self.map = obstacle_map
        self._growth = self._ground = None
        self.obstacles = inflated(obstacle_map, self.margin_m)
        self.u_n = self._u_start()
        self.observer = ObserverState.at_rest(np.zeros(3))
        self._observing = False
        self._blend: BlendState | None = None
        self.v_ned: np.ndarray | None = None       # the velocity of the last step (velocity.py)
        self.yaw_ref_rad: float | None = None
        self.yaw_rate_max_radps: float | None = None   # None: the gains' (a camera flight sets its own)
        self.heading_hold = gains.k_yaw > 0.0 and abs(abs(float(vehicle.thrust_axis_frd[2])) - 1.0) < 1e-9
        self.transfer_s = float(gains.map_transfer_s)
        self._prev_obstacles: ObstacleSet | None = None   # the law's obstacles before a refit (set_map)
        self._omega_offset = np.zeros(3)                 # the refits' rate jumps, decaying (step)
        self.transfers = 0                               # refits that entered through the transfer
        warm_up(self.params, self.obstacles)      # compile before any loop is timed
        clearance.warm_up(self.obstacles)         # the route's and the margin checks' queries

    @property
    def f_hat_ned(self) -> np.ndarray:
        return self.observer.d_hat_ned

    def _u_start(self) -> float:
        return self.mapper.hover_u_n if self.mapper.hover_u_n > 0 else self.mapper.u_min_n

    def reset_thrust(self) -> None:
        """Back to the believed hover thrust (new flight); the force estimate is kept (same vehicle)."""
        self.u_n = self._u_start()
        self._blend = self.v_ned = None
        self._prev_obstacles, self._omega_offset = None, np.zeros(3)

    def hold_heading(self, q_wxyz) -> None:
        """Hold the current heading from now on."""
        self.yaw_ref_rad = yaw_of(quat_to_rot(q_wxyz))

    def set_map(self, obstacle_map, growth=None, transfer: bool = False) -> None:
        """A new map (the sensed one at each refit), every obstacle grown by the margin, or by
        `growth` (one number per obstacle, clearances_ned's order: Mission._sensed_growth).
        `transfer`: the change enters the rates bumplessly (step), when the gains' map_transfer_s
        is > 0 and the controller has flown (several calls before a step: the first one's
        obstacles are the ones the transfer starts from)."""
        if transfer and self.transfer_s > 0.0 and self._prev_obstacles is None and self._blend is not None:
            self._prev_obstacles = self.obstacles
        self.map, self._growth, self._ground = obstacle_map, None, None
        self.obstacles = inflated(obstacle_map, self.margin_m if growth is None else np.asarray(growth, float))

    def ground_z_ned(self) -> float | None:
        """The law's ground plane (NED z, m), the map's before the first fit_margin; None: none."""
        return self._ground if self._ground is not None else getattr(self.map, "ground_z_ned", None)

    def fit_margin(self, points_ned, pad_ned=None) -> list[tuple[str, float]]:
        """Grow each obstacle by the safety margin, or less where a take-off point, start or goal
        is nearer (fitted_margins); rebuilds the law's obstacle set only when that changes.
        `pad_ned`: where the estimate puts the vehicle standing on the ground; the law's ground
        goes no higher than it (PX4's EKF2 reads 0.2-0.3 m below the pad: the ground plane must
        not be above the vehicle that stands on it). Returns the obstacles whose margin was
        reduced, as (label, growth m)."""
        g, reduced = fitted_margins(self.map, self.margin_m, points_ned)
        ground = getattr(self.map, "ground_z_ned", None)
        if ground is not None and pad_ned is not None and np.isfinite(pad_ned[2]):
            ground = max(float(ground), float(pad_ned[2]))
        if (self._growth is None or g.shape != self._growth.shape or np.any(g != self._growth)
                or ground != self._ground):
            self.obstacles = inflated(self.map, g, ground)
            self._growth, self._ground = g, ground
        return reduced

    method = "gyro"

    def command(self, p_ned, v_ned, R_ned_frd, goal_ned, dt_s: float) -> RateCommand:
        """The avoidance law at this state: omega_frd and u_dot (the thrust state integrates it).
        The baselines (offboard/mission/methods.py) replace this method only."""
        return rate_command(p_ned, v_ned, R_ned_frd, self.u_n, goal_ned, self.params,
                            self.obstacles, self.observer.d_hat_ned)

    def step(self, p_ned, v_ned, q_wxyz, goal_ned, dt_s: float, observe_force: bool) -> Tick:
        """Law at the measured state; u += dt u_dot (clamped) is sent. The force observer runs only
        while `observe_force` (flying: on the ground the pad's reaction is not a disturbance);
        it restarts from the measured velocity when it resumes.

        Raises ControlLawError (inside a grown obstacle, non-finite): the caller aborts.
        """
        R_ned_frd = quat_to_rot(q_wxyz)
        if self._blend is None:
            self._blend = BlendState.start(p_ned)
        self._blend, v_ned = blend(self._blend, p_ned, v_ned, dt_s, self.gains.velocity_blend_radps)
        self.v_ned = v_ned
        if observe_force:
            if not self._observing:
                self.observer = ObserverState.at_rest(v_ned, self.observer.d_hat_ned)
            P = self.params
            g_ned = R_ned_frd @ (P.e * self.u_n)
            self.observer = observe(self.observer, v_ned, g_ned, P.f0_ned, P.mass, P.c_drag, dt_s,
                                    P.observer_bw, P.f_hat_max)
        self._observing = observe_force
        cmd = self.command(p_ned, v_ned, R_ned_frd, goal_ned, dt_s)
        omega = self._transfer(cmd.omega_frd, p_ned, v_ned, R_ned_frd, goal_ned, dt_s)
        self.u_n = self.mapper.integrate_thrust(self.u_n, cmd.u_dot, dt_s)
        if self.heading_hold and self.yaw_ref_rad is not None:
            omega = heading_rates(omega, R_ned_frd, self.yaw_ref_rad, self.gains.k_yaw,
                                  self.yaw_rate_max_radps or self.gains.yaw_rate_max_radps)
        sp = self.mapper.setpoint(omega, self.u_n)   # u at the end of the period
        return Tick(sp, cmd, self.u_n, self.observer.d_hat_ned.copy(), yaw_of(R_ned_frd), v_ned)

    def _transfer(self, omega_frd, p_ned, v_ned, R_ned_frd, goal_ned, dt_s: float) -> np.ndarray:
        """Bumpless transfer of a refit (set_map with `transfer`): the law's rates on the new
        obstacles, plus the jump the refit made (its rates on the previous obstacles, less those),
        decaying with the time constant map_transfer_s. A sensed map is refitted every 40-90 ms
        and each refit moves its boxes: the law's g_d jumps with them, and the rates jumped to
        PX4's limit on the tick after a refit (real PX4 SITL, depth camera, no map:
        docs/SENSING.md). The gyroscopic law only: a baseline's command may keep state."""
        if self.transfer_s <= 0.0:
            return omega_frd
        self._omega_offset = self._omega_offset * float(np.exp(-dt_s / self.transfer_s))
        prev, self._prev_obstacles = self._prev_obstacles, None
        if prev is not None and self.method == "gyro":
            new, self.obstacles = self.obstacles, prev
            try:
                before = self.command(p_ned, v_ned, R_ned_frd, goal_ned, dt_s).omega_frd
            except ControlLawError:        # inside one of the old obstacles: the new map at once
                before = None
            finally:
                self.obstacles = new
            if before is not None:
                self._omega_offset = self._omega_offset + (before - omega_frd)
                self.transfers += 1
        return omega_frd + self._omega_offset
