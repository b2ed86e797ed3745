"""Auto modes (Takeoff, Hold, Land, Return, emergency descent) with a simple PX4-like cascade:
position P -> velocity PID -> thrust vector -> attitude P -> body-rate setpoint (the same rate
loop offboard uses). Multicopters only; a satellite's Hold just stops its rotation and thrust.
"""
from __future__ import annotations

import numpy as np

from offboard import frames

ATT_P = np.array([6.5, 6.5, 2.8])          # MC_ROLL_P, MC_PITCH_P, MC_YAW_P
POS_P = np.array([0.95, 0.95, 1.0])        # MPC_XY_P, MPC_Z_P
VEL_P = np.array([1.8, 1.8, 4.0])          # MPC_XY_VEL_P_ACC, MPC_Z_VEL_P_ACC
VEL_I = np.array([0.4, 0.4, 2.0])          # MPC_XY_VEL_I_ACC, MPC_Z_VEL_I_ACC
TILT_MAX = np.radians(45.0)                # MPC_TILTMAX_AIR
RATE_LIM = np.radians([220.0, 220.0, 200.0])


def attitude_rates(R: np.ndarray, R_sp: np.ndarray, yaw_rate_ff: float = 0.0) -> np.ndarray:
    """Body-rate setpoint (FRD) that turns R towards R_sp (quaternion P law, as mc_att_control)."""
    q = frames.rot_to_quat(R)
    q_sp = frames.rot_to_quat(R_sp)
    q_inv = q * np.array([1.0, -1.0, -1.0, -1.0])
    qe = frames.quat_mul(q_inv, q_sp)
    if qe[0] < 0:
        qe = -qe
    rates = 2.0 * ATT_P * qe[1:]
    rates[2] += yaw_rate_ff
    return np.clip(rates, -RATE_LIM, RATE_LIM)


def thrust_to_attitude(f_ned: np.ndarray, yaw: float) -> tuple[np.ndarray, float]:
    """R_sp whose body -z is along the demanded thrust vector f (normalized units), and the
    collective thrust (f along the current body axis is applied by the caller)."""
    n = float(np.linalg.norm(f_ned))
    z_b = -f_ned / n if n > 1e-6 else np.array([0.0, 0.0, 1.0])
    y_c = np.array([-np.sin(yaw), np.cos(yaw), 0.0])
    x_b = np.cross(y_c, z_b)
    x_b /= np.linalg.norm(x_b)
    y_b = np.cross(z_b, x_b)
    return np.column_stack([x_b, y_b, z_b]), n


class Navigator:
    def __init__(self, params, gravity: float, is_multicopter: bool):
        self.params = params
        self.g = gravity
        self.mc = is_multicopter
        self._reposition = None
        self.reset("")

    def reset(self, mode: str) -> None:
        self.mode = mode
        self.hold_p = None
        self.speed_mps = None          # a reposition's speed (else MPC_XY_CRUISE)
        self.hold_yaw = 0.0
        self.vel_int = np.zeros(3)
        self.rtl_phase = "climb"
        self.target = np.zeros(3)

    def reposition(self, target_ned, speed_mps: float | None) -> None:
        """DO_REPOSITION: Hold flies to target (NED, on the estimate) at speed_mps and holds there,
        from the next step (a mode change to Hold, entered then, keeps it)."""
        self._reposition = (np.array(target_ned, float), speed_mps)

    def idle(self) -> None:
        """Not flying (OFFBOARD, disarmed, crashed): forget the auto mode, so the next one is entered
        afresh at the vehicle's state then. Without this, Hold after an airborne start (Hold there) and
        an OFFBOARD flight kept the old Hold point and integral and flew back to the start."""
        if self.mode:
            self.reset("")

    def _enter(self, mode: str, p: np.ndarray, yaw: float) -> None:
        after_takeoff = self.mode == "AUTO.TAKEOFF" and mode == "AUTO.LOITER"
        target, vel_int = self.target, self.vel_int
        self.reset(mode)
        self.hold_p = target.copy() if after_takeoff else p.copy()   # Hold at the takeoff altitude
        self.vel_int = vel_int if after_takeoff else self.vel_int
        self.hold_yaw = yaw

    def _velocity_control(self, v_sp, v, R, dt, hover):
        err = v_sp - v
        self.vel_int = np.clip(self.vel_int + VEL_I * err * dt, -3.0, 3.0)
        a_sp = VEL_P * err + self.vel_int
        # limit tilt: horizontal accel at most g*tan(TILT_MAX)
        a_h = a_sp[:2]
        lim = self.g * np.tan(TILT_MAX)
        nh = float(np.linalg.norm(a_h))
        if nh > lim:
            a_sp[:2] = a_h * lim / nh
        f = (a_sp - np.array([0.0, 0.0, self.g])) * hover / self.g   # normalized thrust vector
        return f

    def fly(self, nav: str, t: float, dt: float, s, home_ned: np.ndarray, landed_state: int):
        """-> (rate_sp (3,), thrust 0..1, done) for the mode `nav`; `done` ends TAKEOFF."""
        p, v, R = s.p_ned, s.v_ned, s.R_ned_frd
        yaw = float(frames.euler_frd_from_rot(R)[2])
        if nav != self.mode:
            self._enter(nav, p, yaw)
        if self._reposition is not None and nav == "AUTO.LOITER":
            self.hold_p, self.speed_mps = self._reposition
            self._reposition = None
        if not self.mc:
            return -2.0 * s.omega_frd, 0.0, False
        hover = float(self.params["MPC_THR_HOVER"])
        if landed_state == 1 and nav in ("AUTO.LOITER", "AUTO.LAND", "AUTO.RTL", "descend"):
            self.vel_int[:] = 0.0
            return np.zeros(3), 0.0, False
        done = False
        land_v = float(self.params["MPC_LAND_SPEED"])
        if nav == "descend":  # level attitude, vertical speed only (PX4 Descend)
            f = self._velocity_control(np.array([v[0], v[1], land_v]), v, R, dt, hover)
            R_sp, _ = thrust_to_attitude(np.array([0.0, 0.0, f[2]]), self.hold_yaw)
            thrust = max(0.0, -f[2]) / max(R[2, 2], 0.5)
            return attitude_rates(R, R_sp), float(np.clip(thrust, 0.0, 1.0)), False
        target = self.hold_p.copy()
        vz_max_up = float(self.params["MPC_Z_VEL_MAX_UP"])
        vz_lim = (vz_max_up, 1.5)
        if nav == "AUTO.TAKEOFF":
            alt = float(self.params["MIS_TAKEOFF_ALT"])
            target[2] = home_ned[2] - alt
            vz_lim = (float(self.params["MPC_TKO_SPEED"]), 1.5)
            done = abs(p[2] - target[2]) < 0.15 and abs(v[2]) < 0.3
        self.target = target
        v_sp = POS_P * (target - p)
        if nav == "AUTO.LAND":
            v_sp[2] = 1.5 if (home_ned[2] - p[2]) > 10.0 else land_v
        if nav == "AUTO.RTL":
            v_sp = self._rtl(p, home_ned, land_v)
        xy_max = float(self.params["MPC_XY_CRUISE"]) if self.speed_mps is None else float(self.speed_mps)
        nh = float(np.linalg.norm(v_sp[:2]))
        if nh > xy_max:
            v_sp[:2] *= xy_max / nh
        v_sp[2] = float(np.clip(v_sp[2], -vz_lim[0], max(vz_lim[1], land_v)))
        f = self._velocity_control(v_sp, v, R, dt, hover)
        R_sp, _ = thrust_to_attitude(f, self.hold_yaw)
        thrust = float(-(R.T @ f)[2])          # projection on the current body -z axis
        return attitude_rates(R, R_sp), float(np.clip(thrust, 0.0, 1.0)), done

    def _rtl(self, p, home, land_v):
        """Climb to RTL_RETURN_ALT (never descend), fly home, land (PX4 RTL, simplified)."""
        rtl_z = min(self.hold_p[2], home[2] - float(self.params["RTL_RETURN_ALT"]))
        d_xy = float(np.linalg.norm(home[:2] - p[:2]))
        if self.rtl_phase == "climb":
            if d_xy < 1.0:
                self.rtl_phase = "land"
            elif p[2] <= rtl_z + 0.3:
                self.rtl_phase = "return"
            return POS_P * (np.array([self.hold_p[0], self.hold_p[1], rtl_z]) - p)
        if self.rtl_phase == "return":
            if d_xy < 0.5:
                self.rtl_phase = "land"
            return POS_P * (np.array([home[0], home[1], rtl_z]) - p)
        v = POS_P * (np.array([home[0], home[1], p[2]]) - p)
        v[2] = 1.5 if (home[2] - p[2]) > 10.0 else land_v
        return v
