"""Vehicle physics: rate loop + actuators + rigid body (sim.dynamics) in NED/FRD.

quad_x follows PX4 SIH (sih.cpp): per-rotor thrust T_MAX*u_i along -z, torques from the
rotor layout, first-order motor lag, linear drag -KDV*v, angular drag -KDW*omega, a flat
ground at NED z = 0 that stops the vehicle. satellite: one thruster along its thrust axis,
reaction-wheel torques (first-order lag), no gravity, no drag, no ground.
The physics step is the profile's physics_dt_s (4 ms = SIH's 250 Hz by default).
"""
from __future__ import annotations

import numpy as np

from sim.dynamics import RigidBodyState, step_semi_implicit
from sim.mixer import S_PITCH, S_ROLL, S_YAW, QuadXMixer
from sim.profile import SimProfile
from sim.ratectl import RateController

OMEGA_MAX = 6.0 * np.pi  # SIH clamps body rates to this


class VehicleModel:
    def __init__(self, profile: SimProfile, p_ned: np.ndarray, R_ned_frd: np.ndarray | None = None):
        self.prof = profile
        v = profile.vehicle
        self.dt = profile.physics_dt_s
        self.mass, self.J = v.mass_kg, np.asarray(v.inertia_kgm2, float)
        self.g = v.gravity_mps2
        self.axis = np.asarray(v.thrust_axis_frd, float)
        self.state = RigidBodyState(np.array(p_ned, float), np.zeros(3),
                                    np.eye(3) if R_ned_frd is None else np.array(R_ned_frd, float))
        self.rates = RateController(profile.pid, self.dt, profile.gyro_cutoff_hz, profile.dgyro_cutoff_hz)
        self.mixer = QuadXMixer(profile.mix_roll_pitch, profile.mix_yaw) if profile.is_multicopter else None
        n_act = 4 if profile.is_multicopter else 4  # satellite: 3 wheels + 1 thruster
        self.act = np.zeros(n_act)       # actuator states (motors 0..1, or wheel torque n + thrust)
        self.act_cmd = np.zeros(n_act)
        self.sat_pos = np.zeros(3, bool)
        self.sat_neg = np.zeros(3, bool)
        self.grounded = profile.is_multicopter and self.state.p_ned[2] >= 0.0
        self.accel_ned = np.zeros(3)
        self.thrust_n = 0.0
        self.torque_frd = np.zeros(3)

    # --- forces ---------------------------------------------------------------------------
    def _wrench(self):
        p = self.prof
        if p.is_multicopter:
            u = self.act
            thrust = p.rotor_thrust_max_n * float(np.sum(u))
            torque = np.array([p.arm_length_m * p.rotor_thrust_max_n * (S_ROLL @ u),
                               p.arm_length_m * p.rotor_thrust_max_n * (S_PITCH @ u),
                               p.rotor_torque_max_nm * (S_YAW @ u)])
            torque -= p.drag_angular_nmsprad * self.state.omega_frd
            f_ext = np.array([0.0, 0.0, self.mass * self.g]) - p.drag_linear_nspm * self.state.v_ned
        else:
            thrust = self.prof.vehicle.max_thrust_n * float(self.act[3])
            torque = self.act[:3] * p.torque_max_nm
            f_ext = np.array([0.0, 0.0, self.mass * self.g])
        return thrust, torque, f_ext

    def _actuators(self):
        tau = self.prof.motor_tau_s
        if tau <= 0:
            self.act = self.act_cmd.copy()
        else:
            self.act = self.act + min(1.0, self.dt / tau) * (self.act_cmd - self.act)

    # --- one physics step -------------------------------------------------------------------
    def step(self, rate_sp: np.ndarray, thrust_sp: float, armed: bool, landed: bool) -> None:
        """Advance one physics step with the given setpoint (FRD rad/s, normalized thrust)."""
        self._actuators()
        thrust, torque, f_ext = self._wrench()
        self.thrust_n, self.torque_frd = thrust, torque
        s = self.state
        s.u, s.u_dot = thrust, 0.0
        new = step_semi_implicit(s, torque, 0.0, self.dt, self.mass, self.J, self.axis, f_ext)
        new.omega_frd = np.clip(new.omega_frd, -OMEGA_MAX, OMEGA_MAX)
        self.accel_ned = (new.v_ned - s.v_ned) / self.dt
        if self.prof.is_multicopter and new.p_ned[2] >= 0.0 and (new.v_ned[2] > 0.0 or self.grounded):
            new.p_ned[2] = 0.0
            new.v_ned[:] = 0.0
            new.omega_frd[:] = 0.0
            new.R_ned_frd = s.R_ned_frd
            self.accel_ned[:] = 0.0
            self.grounded = True
        else:
            self.grounded = False
        self.state = new
        self._control(np.asarray(rate_sp, float), float(thrust_sp), armed, landed)

    def _control(self, rate_sp, thrust_sp, armed, landed):
        if not armed:
            self.rates.reset()
            self.act_cmd[:] = 0.0
            return
        torque_n = self.rates.update(rate_sp, self.state.omega_frd, landed, self.sat_pos, self.sat_neg)
        if self.mixer is not None:
            self.act_cmd, self.sat_pos, self.sat_neg = self.mixer.mix(torque_n, thrust_sp)
        else:
            t = np.clip(torque_n, -1.0, 1.0)
            self.sat_pos, self.sat_neg = torque_n > 1.0, torque_n < -1.0
            self.act_cmd = np.concatenate([t, [np.clip(thrust_sp, 0.0, 1.0)]])

    def disable(self) -> None:
        """Crash: motors off, the body stops where it is."""
        self.act[:] = 0.0
        self.act_cmd[:] = 0.0
        self.state.v_ned[:] = 0.0
        self.state.omega_frd[:] = 0.0
