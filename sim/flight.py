"""The vehicle part: the physical flight on the simulator's clock. It owns the body
(sim/vehicle.py), the estimator (sim/estimator.py), the world it may hit (sim/world.py), the wind,
the clock (`n_steps`, `t_sim`, `dt`), the last command applied, home, and the counts a flight's
summary reports (collisions, ground strikes, clearance, non-finite steps).

It sees no commander, no link and no telemetry: what it needs of the modes comes in as arguments
(armed, landed, what the navigator flies), and a crash is returned as the STATUSTEXT text for the
commander (`Commander.crash`), after the body is stopped and the truth log told.
"""
from __future__ import annotations

import math

import numpy as np

from offboard import frames
from sim import commander as cmdr


class Flight:
    def __init__(self, profile, params, vehicle, estimator, world, log, *, home_ned, ground_z: float,
                 frame: str, wind=None, thrust_loss_at_s: float | None = None, thrust_loss_s: float = math.inf):
        self.profile, self.params, self.log = profile, params, log
        self.vehicle, self.estimator, self.world, self.wind = vehicle, estimator, world, wind
        self.home_ned = home_ned
        self.ground_z, self.frame = ground_z, frame
        self.is_multicopter = profile.is_multicopter
        self.rangefinder_max_m = profile.rangefinder_max_m
        self.thrust_loss_at_s, self.thrust_loss_s = thrust_loss_at_s, thrust_loss_s
        self.dt = profile.physics_dt_s
        self.n_steps = 0
        self.t_sim = 0.0
        self.thrust_cmd = 0.0
        self.rates_cmd = np.zeros(3)
        self.nonfinite_state = 0                 # physics steps with a non-finite state or command
        self.collisions = 0
        self.ground_strikes = 0
        self.clearance = float("inf")
        self.collision_idx = -1
        self.contact_s = 0.0
        self.flight_s = 0.0
        self._thrust_lost = False

    @property
    def grounded(self) -> bool:
        return self.vehicle.grounded

    # --- what telemetry reads ----------------------------------------------------------------
    def estimate(self):
        """The state as telemetry reports it (sim/estimator.py): truth + errors, or the truth."""
        return self.estimator.estimate(self.vehicle.state)

    def rangefinder_cm(self) -> int:
        """The downward rangefinder as SIH's (v1.16) reads it: the true height above the flat ground
        along the body's z axis, exact, clipped to [0, max] (cm). It sees no obstacle."""
        st = self.vehicle.state
        cos_tilt = float(st.R_ned_frd[2, 2])
        h = self.ground_z - float(st.p_ned[2])
        d = h / cos_tilt if cos_tilt > 0.05 else self.rangefinder_max_m
        return int(round(min(max(d, 0.0), self.rangefinder_max_m) * 100))

    def battery_pct(self) -> int:
        return int(max(5, 100 - self.flight_s / 18.0))

    def battery_mv(self) -> int:
        return int(16800 - (100 - self.battery_pct()) * 24)

    # --- one physics step, in the order Simulator.step calls them --------------------------------
    def thrust_fault(self, thrust: float) -> float:
        """--thrust-loss: every motor stops in its window (a fault only the simulator knows of)."""
        t_loss = self.thrust_loss_at_s
        if t_loss is not None and t_loss <= self.t_sim < t_loss + self.thrust_loss_s:
            if not self._thrust_lost:
                self._thrust_lost = True
                self.log.event(f"fault: thrust lost at {self.t_sim:.3f} s")
            return 0.0
        return thrust

    def command(self, rates: np.ndarray, thrust: float) -> None:
        """This step's command (crashed or not: the truth log shows it) and the wind now."""
        self.rates_cmd, self.thrust_cmd = rates, thrust
        if self.wind is not None:
            self.vehicle.wind_ned = self.wind.at(self.t_sim)

    def physics(self, armed: bool, landed: bool) -> str | None:
        """Integrate one step on the command (the body stands still once crashed: the caller
        skips this). Returns a crash's text (a touchdown too fast), else None."""
        was_grounded, v_before = self.vehicle.grounded, self.vehicle.state.v_ned.copy()
        self.vehicle.step(self.rates_cmd, self.thrust_cmd, armed, landed, self.estimator.rate_loop_noise())
        if self.vehicle.grounded and not was_grounded:
            return self._check_touchdown(v_before)
        return None

    def tick(self, armed: bool) -> None:
        """The clock: one step on."""
        self.n_steps += 1
        self.t_sim = self.n_steps * self.dt
        if armed:
            self.flight_s += self.dt

    def _check_touchdown(self, v_ned: np.ndarray) -> str | None:
        """A touchdown faster than a landing is a crash (docs/SIMULATOR.md, "Ground strikes"):
        descending faster than MPC_Z_VEL_MAX_DN (the fastest descent PX4 commands in any mode; a
        landing comes down at MPC_LAND_SPEED 0.7 m/s) or moving faster than LNDMC_XY_VEL_MAX
        horizontally (PX4's land detector never calls a vehicle that fast landed)."""
        vz, vxy = float(v_ned[2]), float(np.linalg.norm(v_ned[:2]))
        z_max, xy_max = float(self.params["MPC_Z_VEL_MAX_DN"]), float(self.params["LNDMC_XY_VEL_MAX"])
        if vz <= z_max and vxy <= xy_max:
            return None
        self.collisions += 1
        self.ground_strikes += 1
        self.collision_idx = -1
        self.clearance = min(self.clearance, 0.0)
        p_map = frames.ned_to_map(self.vehicle.state.p_ned, self.frame)
        self.log.event(f"ground strike at {', '.join(f'{x:.2f}' for x in p_map)} ({self.frame}): descending "
                       f"{vz:.2f} m/s (max {z_max:g}), horizontal {vxy:.2f} m/s (max {xy_max:g}): crashed")
        self.vehicle.disable()
        return f"Crash: ground strike, {vz:.1f} m/s down {vxy:.1f} m/s across"   # STATUSTEXT: 50 chars

    def check_collision(self) -> str | None:
        """The clearance of the true position; a collision's text (the body stopped), else None.
        The caller skips this once crashed."""
        clr, idx, kind = self.world.clearance(self.vehicle.state.p_ned)
        self.clearance = clr
        if clr < 0.0:
            self.collisions += 1
            self.collision_idx = idx
            p_map = frames.ned_to_map(self.vehicle.state.p_ned, self.frame)
            self.log.event(f"collision with {kind} at {', '.join(f'{x:.2f}' for x in p_map)} ({self.frame}): crashed")
            self.vehicle.disable()
            return f"Crash: collision with {kind}"[:50]
        return None

    def land_detector(self, armed: bool, landed_state: int, nav: str) -> int:
        """The landed state PX4's land detector would report (MAV_LANDED_STATE)."""
        v = self.vehicle
        if not self.is_multicopter:
            return cmdr.IN_AIR
        if v.grounded:
            if landed_state == cmdr.ON_GROUND:
                hover = v.mass * v.g / self.profile.true_max_thrust_n
                lifting = armed and self.thrust_cmd >= hover
                return cmdr.IN_AIR if lifting else cmdr.ON_GROUND
            self.contact_s += self.dt
            if self.contact_s >= self.profile.land_detect_s or not armed:
                return cmdr.ON_GROUND
            return cmdr.LANDING if nav in ("AUTO.LAND", "descend", "AUTO.RTL") else cmdr.IN_AIR
        self.contact_s = 0.0
        if nav == "AUTO.TAKEOFF" and armed:
            return cmdr.TAKEOFF
        if nav in ("AUTO.LAND", "descend") and armed:
            return cmdr.LANDING
        return cmdr.IN_AIR

    def log_row(self, mode: str, armed: bool, landed_state: int) -> None:
        """The truth log's row of this step (the events of the step ride along)."""
        if self.log.w is not None:
            q = frames.rot_to_quat(self.vehicle.state.R_ned_frd)
            self.log.row(self.t_sim, self.vehicle.state, q, self.vehicle.thrust_n,
                         [self.thrust_cmd, *self.rates_cmd], mode, armed, landed_state,
                         self.clearance, self.collision_idx, self.vehicle.wind_ned)
        self.collision_idx = -1

    def count_nonfinite(self) -> None:
        st = self.vehicle.state
        # one finiteness test of the sum (inf - inf and nan propagate), exact per element only when it fails
        if not math.isfinite(sum(st.p_ned.tolist()) + sum(st.v_ned.tolist()) + sum(self.rates_cmd.tolist())
                             + self.thrust_cmd):
            if not (np.all(np.isfinite(st.p_ned)) and np.all(np.isfinite(st.v_ned)) and
                    np.all(np.isfinite(self.rates_cmd)) and math.isfinite(self.thrust_cmd)):
                self.nonfinite_state += 1
