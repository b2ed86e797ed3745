"""The gyroscopic backstepping law (Garimella, Sheckells, Kobilarov, CDC 2016), pure functions.

Frames: world NED, body FRD (docs/CONTRACTS.md); the law itself is frame-agnostic given the body
thrust axis e and the known external force f. Equations as in IMPLEMENTER_NOTES.md, with E2
(the -G p''' term of g_dd) included through the exact jets of `obstacles.gyro_terms`.

Two closures are provided:
  torque_command  the paper's full chain: inputs tau and u_ddot, Lyapunov function V2 (13);
  rate_command    the chain stopped one stage early (mapping (c) of the rate-loop study, ../shared/paper/RATE_LOOP_NOTES.md):
                  inputs omega (perpendicular to e) and u_dot, Lyapunov function V1.
Known external force: f = m g_vec - c_d p_dot (+ an estimate f_hat of the unmodelled force for the
rate-level companion: observer.py). Drag makes the law cancel c_d p_dot, so the damping applied
is kv.

Goal potential (a deviation from the paper, off unless `goal_saturation_m` > 0): the paper's
kp (p - p_d) is the gradient of Phi_g = kp |p - p_d|^2 / 2. With L = goal_saturation_m > 0 the law
uses the pseudo-Huber potential Phi_g = kp L^2 (sqrt(1 + |e|^2/L^2) - 1) instead: the stiffness kp
near the goal, a pull bounded by kp L far from it (a stiff kp must not saturate the thrust 25 m
out). The proof is unchanged: it needs Phi_g C^3, positive definite and radially unbounded, and
V = Phi_g + m|p'|^2/2 + |z1|^2/2 (+ |z2|^2/2) has the same derivative (14).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .envelope import envelope_reference
from .errors import ControlLawError, NonFiniteCommandError, NonFiniteStateError
from .kernels import law_kernel
from .obstacles import ObstacleParams, ObstacleSet, _in_range, gyro_terms

UP_MAX_FRAC = 0.9   # the envelope's floor never asks more than this share of the thrust limit


@dataclass(frozen=True)
class LawParams:
    mass: float               # kg
    J: np.ndarray             # (3,) diagonal inertia, kg m^2, body FRD
    e: np.ndarray             # (3,) unit thrust axis, body FRD
    f0_ned: np.ndarray        # (3,) constant external force (gravity), N
    c_drag: float             # linear drag the law cancels, N/(m/s)
    kp: float
    goal_saturation_m: float  # L of the pseudo-Huber goal potential; 0: the paper's quadratic
    kv: float
    kz1: float
    kz2: float
    u_floor: float            # N: floor of u in the divisions omega = e x c / u
    observer_bw: float        # companion force observer bandwidth, rad/s (0: no observer)
    f_hat_max: float          # bound on the force estimate, N
    obstacle: ObstacleParams
    # the envelope on g_d (envelope.py; rate-level chain only): tilt_max_rad 0 turns it off
    tilt_max_rad: float = 0.0
    a_down_max: float = -1.0  # m/s^2: fastest downward acceleration asked (< 0: no floor)
    h_stop_m: float = 0.5     # m above the ground: a descent is stopped before this
    up_max_n: float = math.inf  # N: the floor's cap (a share of the thrust limit)
    gravity: float = 0.0

    @classmethod
    def from_config(cls, vehicle, gains) -> "LawParams":
        """From `offboard.config` Vehicle and Gains."""
        m = vehicle.mass_kg
        g = vehicle.gravity_mps2
        floor_ref = m * g if g > 0 else vehicle.max_thrust_n
        op = ObstacleParams(kobs=gains.kobs, katt=gains.katt, kreg=gains.kreg, lam=gains.lam,
                            delta=gains.delta, eps=gains.eps, k_d=gains.k_d, k_e=gains.k_e,
                            rd=gains.rd, sphere_ramp=gains.sphere_ramp,
                            kobs_surface=getattr(gains, "kobs_surface", 0.0))
        env = {}
        if g > 0 and getattr(gains, "envelope", True):
            env = dict(tilt_max_rad=math.radians(vehicle.tilt_max_deg), a_down_max=gains.a_down_max_mps2,
                       h_stop_m=gains.h_stop_m, gravity=g,
                       up_max_n=UP_MAX_FRAC * vehicle.normalized_to_thrust_n(vehicle.thrust_max))
        return cls(**env, mass=m, J=np.asarray(vehicle.inertia_kgm2, float),
                   e=np.asarray(vehicle.thrust_axis_frd, float),
                   f0_ned=np.array([0.0, 0.0, m * g]), c_drag=vehicle.linear_drag_nspm,
                   kp=gains.kp, goal_saturation_m=gains.goal_saturation_m, kv=gains.kv, kz1=gains.kz1, kz2=gains.kz2,
                   u_floor=gains.u_floor_frac * floor_ref, observer_bw=gains.observer_bw_radps,
                   f_hat_max=gains.force_limit_n, obstacle=op)


@dataclass(frozen=True)
class TorqueCommand:
    tau_frd: np.ndarray   # N m
    u_ddot: float         # N/s^2
    V2: float
    Vdot2: float          # predicted: -kv |v|^2 - kz1 |z1|^2 - kz2 |z2|^2
    z1: np.ndarray
    z2: np.ndarray
    clearance: float      # nearest surface among obstacles in range (inf if none), m


@dataclass(frozen=True)
class RateCommand:
    omega_frd: np.ndarray  # rad/s, component along e is zero
    u_dot: float           # N/s
    V1: float
    Vdot1: float           # predicted with an ideal rate actuator: -kv |v|^2 - kz1 |z1|^2
    z1: np.ndarray
    g_d: np.ndarray        # desired thrust vector, NED, N (after the envelope)
    clearance: float
    envelope: float = 0.0  # how much the envelope changed g_d (0: untouched; envelope.py)


def _check_finite(**arrays) -> None:
    for name, x in arrays.items():
        if not np.all(np.isfinite(x)):
            raise NonFiniteStateError(f"{name} is not finite: {np.asarray(x).tolist()}")


def _guarded(u: float, u_floor: float) -> float:
    """u for the divisions omega = e x c / u, kept at least u_floor in magnitude (sign kept).

    The satellite's u -> 0 at the goal makes (11) singular; the floor applies to the division
    only, so the thrust itself can still go to zero."""
    return u if abs(u) >= u_floor else (u_floor if u >= 0 else -u_floor)


def goal_potential(ep, v, acc, kp: float, L: float):
    """(grad Phi_g, d/dt grad, d2/dt2 grad, Phi_g) at e = p - p_goal, along e' = v, e'' = acc.

    >>> g, _, _, V = goal_potential(np.array([3.0, 0, 0]), np.zeros(3), np.zeros(3), 1.0, 0.0)
    >>> g.tolist(), V
    ([3.0, 0.0, 0.0], 4.5)
    >>> g, _, _, V = goal_potential(np.array([300.0, 0, 0]), np.zeros(3), np.zeros(3), 1.0, 4.0)
    >>> round(float(g[0]), 3)          # the pull saturates at kp L = 4 N
    3.999
    """
    ep, v, acc = (np.asarray(x, float) for x in (ep, v, acc))
    if L <= 0.0:
        return kp * ep, kp * v, kp * acc, 0.5 * kp * float(ep @ ep)
    s = np.sqrt(1.0 + ep @ ep / L**2)
    w = 1.0 / s
    a1, a2 = ep @ v / L**2, (v @ v + ep @ acc) / L**2
    w1 = -w**3 * a1
    w2 = -3.0 * w**2 * w1 * a1 - w**3 * a2
    return (kp * w * ep, kp * (w1 * ep + w * v), kp * (w2 * ep + 2.0 * w1 * v + w * acc),
            float(kp * L**2 * (s - 1.0)))


def _translational(p, v, acc, jerk, p_goal, P: LawParams, obs: ObstacleSet, f_hat):
    """g_d and its first two time derivatives along the actual trajectory, Phi_g, the clearance."""
    phi, clearance = gyro_terms(obs, p, v, acc, jerk, P.obstacle)
    f = P.f0_ned - P.c_drag * v + f_hat
    f_dot = -P.c_drag * acc
    f_ddot = -P.c_drag * jerk
    grad, grad1, grad2, phi_goal = goal_potential(p - p_goal, v, acc, P.kp, P.goal_saturation_m)
    g_d = -grad - P.kv * v - f - phi[0]                 # (8)
    g_d_dot = -grad1 - P.kv * acc - f_dot - phi[1]
    g_d_ddot = -grad2 - P.kv * jerk - f_ddot - phi[2]   # E2: phi[2] holds the -G p''' term
    return g_d, g_d_dot, g_d_ddot, phi_goal, clearance


def torque_command(p_ned, v_ned, R_ned_frd, omega_frd, u, u_dot, p_goal_ned,
                   P: LawParams, obs: ObstacleSet) -> TorqueCommand:
    """The paper's law (11)-(12): torque and thrust acceleration for the extended plant.

    Compiled; `torque_command_reference` is the same law written in numpy."""
    args = _as_arrays(p_ned, v_ned, R_ned_frd, omega_frd, u, u_dot, p_goal_ned, _ZERO3)
    ic, isp, ip, clearance = _in_range(obs, args[0], P.obstacle)
    out = _kernel(True, args, P, obs, ic, isp, ip)
    if out[12] != 0.0:
        _pack(*args)                 # raises NonFiniteStateError naming the input
    if not np.all(np.isfinite(out)):
        raise NonFiniteCommandError(f"non-finite torque command {out[:4].tolist()}")
    return TorqueCommand(out[0:3], float(out[3]), float(out[4]), float(out[5]), out[6:9],
                         out[9:12], clearance)


_ZERO3 = np.zeros(3)   # never written to


def _vec(x, shape):
    """x as a C-contiguous float64 array of `shape`; arrays already so pass through untouched."""
    if type(x) is np.ndarray and x.dtype == np.float64 and x.shape == shape and x.flags.c_contiguous:
        return x
    return np.ascontiguousarray(np.asarray(x, dtype=float).reshape(shape))


def _as_arrays(p_ned, v_ned, R_ned_frd, omega_frd, u, u_dot, p_goal_ned, f_hat_ned):
    """Inputs for the kernel, which checks finiteness itself (cheap path)."""
    return (_vec(p_ned, (3,)), _vec(v_ned, (3,)), _vec(R_ned_frd, (3, 3)), _vec(omega_frd, (3,)),
            float(u), float(u_dot), _vec(p_goal_ned, (3,)), _vec(f_hat_ned, (3,)))


def _pack(p_ned, v_ned, R_ned_frd, omega_frd, u, u_dot, p_goal_ned, f_hat_ned):
    """Inputs as float arrays, refused if any is not finite."""
    arrs = (np.asarray(p_ned, float).reshape(3), np.asarray(v_ned, float).reshape(3),
            np.asarray(R_ned_frd, float).reshape(3, 3), np.asarray(omega_frd, float).reshape(3),
            float(u), float(u_dot), np.asarray(p_goal_ned, float).reshape(3),
            np.zeros(3) if f_hat_ned is None else np.asarray(f_hat_ned, float).reshape(3))
    names = ("p_ned", "v_ned", "R_ned_frd", "omega_frd", "u", "u_dot", "p_goal_ned", "f_hat_ned")
    for name, x in zip(names, arrs):
        if not np.all(np.isfinite(x)):
            raise NonFiniteStateError(f"{name} is not finite: {np.asarray(x).tolist()}")
    return arrs


def _kernel(full, args, P: LawParams, obs: ObstacleSet, ic, isp, ip):
    p, v, R, w, u, ud, goal, fhat = args
    op = P.obstacle
    return law_kernel(full, p, v, R, w, u, ud, goal, fhat, P.mass, P.J, P.e, P.f0_ned, P.c_drag,
                      P.kp, P.goal_saturation_m, P.kv, P.kz1, P.kz2, P.u_floor, obs.cyl_point, obs.cyl_axis,
                      obs.cyl_radius, ic, obs.sph_center, obs.sph_radius, isp, op.delta, op.kobs,
                      op.katt, op.kreg, op.lam, op.eps, op.k_d, op.k_e, op.rd, op.sphere_ramp,
                      obs.kernel_prims(ip, op), _env(P, obs))


def _env(P: LawParams, obs: ObstacleSet) -> tuple:
    """The envelope's parameters as law_kernel takes them (the ground is the obstacle set's)."""
    gz = math.nan if obs.ground_z_ned is None else float(obs.ground_z_ned)
    return (1.0 if P.tilt_max_rad > 0.0 else 0.0, P.gravity, P.tilt_max_rad, P.a_down_max, gz, P.h_stop_m,
            P.up_max_n)


def torque_command_reference(p_ned, v_ned, R_ned_frd, omega_frd, u, u_dot, p_goal_ned,
                             P: LawParams, obs: ObstacleSet) -> TorqueCommand:
    """`torque_command` in plain numpy: the readable statement of the law."""
    _check_finite(p_ned=p_ned, v_ned=v_ned, R_ned_frd=R_ned_frd, omega_frd=omega_frd,
                  u=u, u_dot=u_dot, p_goal_ned=p_goal_ned)
    R, w, e, m = R_ned_frd, omega_frd, P.e, P.mass
    g = R @ (e * u)
    acc = (g + P.f0_ned - P.c_drag * v_ned) / m
    w_x_e = np.cross(w, e)
    g_dot = R @ (w_x_e * u + e * u_dot)
    jerk = (g_dot - P.c_drag * acc) / m
    g_d, g_d_dot, g_d_ddot, phi_goal, clearance = _translational(
        p_ned, v_ned, acc, jerk, p_goal_ned, P, obs, 0.0)
    z1 = g - g_d
    a_d = g_d_dot - v_ned - P.kz1 * z1
    z2 = g_dot - a_d
    b_d = g_d_ddot - acc - P.kz1 * (g_dot - g_d_dot) - z1 - P.kz2 * z2
    c = R.T @ b_d - np.cross(w, w_x_e) * u - 2.0 * w_x_e * u_dot
    u_ddot = float(e @ c)                                        # (12)
    w_dot = np.cross(e, c) / _guarded(u, P.u_floor)
    tau = P.J * w_dot - np.cross(P.J * w, w)                     # (11)
    V2 = phi_goal + 0.5 * (m * v_ned @ v_ned + z1 @ z1 + z2 @ z2)            # (13)
    Vdot2 = -P.kv * v_ned @ v_ned - P.kz1 * z1 @ z1 - P.kz2 * z2 @ z2         # (14)
    if not (np.all(np.isfinite(tau)) and np.isfinite(u_ddot) and np.isfinite(V2)):
        raise NonFiniteCommandError(f"non-finite torque command {tau.tolist()}, {u_ddot}")
    return TorqueCommand(tau, u_ddot, float(V2), float(Vdot2), z1, z2, clearance)


def lyapunov_v2(p_ned, v_ned, R_ned_frd, omega_frd, u, u_dot, p_goal_ned, P, obs) -> float:
    """V2 (13) of a state (for checks along the flow)."""
    return torque_command(p_ned, v_ned, R_ned_frd, omega_frd, u, u_dot, p_goal_ned, P, obs).V2


def rate_command(p_ned, v_ned, R_ned_frd, u, p_goal_ned, P: LawParams, obs: ObstacleSet,
                 f_hat_ned=None) -> RateCommand:
    """Mapping (c): omega = e x c1 / u, u_dot = e . c1 with c1 = R^T a_d (the rate-loop study, ../shared/paper/RATE_LOOP_NOTES.md).

    `u` is the companion's own thrust state (N), `f_hat_ned` an estimate of the unmodelled
    force (observer.py), treated as constant. Compiled; `rate_command_reference`
    is the numpy statement.
    """
    args = _as_arrays(p_ned, v_ned, R_ned_frd, _ZERO3, u, 0.0, p_goal_ned,
                      _ZERO3 if f_hat_ned is None else f_hat_ned)
    ic, isp, ip, clearance = _in_range(obs, args[0], P.obstacle)
    out = _kernel(False, args, P, obs, ic, isp, ip)
    if out[12] != 0.0:
        _pack(*args)
    if not np.all(np.isfinite(out)):
        raise NonFiniteCommandError(f"non-finite rate command {out[:4].tolist()}")
    return RateCommand(out[0:3], float(out[3]), float(out[4]), float(out[5]), out[6:9],
                       out[9:12], clearance, float(out[13]))


def rate_command_reference(p_ned, v_ned, R_ned_frd, u, p_goal_ned, P: LawParams,
                           obs: ObstacleSet, f_hat_ned=None) -> RateCommand:
    """`rate_command` in plain numpy."""
    f_hat = np.zeros(3) if f_hat_ned is None else np.asarray(f_hat_ned, float)
    _check_finite(p_ned=p_ned, v_ned=v_ned, R_ned_frd=R_ned_frd, u=u, p_goal_ned=p_goal_ned,
                  f_hat_ned=f_hat)
    R, e, m = R_ned_frd, P.e, P.mass
    g = R @ (e * u)
    acc = (g + P.f0_ned - P.c_drag * v_ned + f_hat) / m
    g_d, g_d_dot, _, phi_goal, clearance = _translational(
        p_ned, v_ned, acc, np.zeros(3), p_goal_ned, P, obs, f_hat)
    activity, extra = 0.0, 0.0
    if P.tilt_max_rad > 0.0:
        env = _env(P, obs)
        g_s, g_s_dot, activity = envelope_reference(g_d, g_d_dot, np.asarray(p_ned, float), v_ned, acc, m,
                                                    *env[1:])
        extra = float(v_ned @ (g_s - g_d))
        g_d, g_d_dot = g_s, g_s_dot
    z1 = g - g_d
    a_d = g_d_dot - v_ned - P.kz1 * z1
    c1 = R.T @ a_d
    omega = np.cross(e, c1) / _guarded(u, P.u_floor)
    u_dot = float(e @ c1)
    V1 = phi_goal + 0.5 * (m * v_ned @ v_ned + z1 @ z1)
    Vdot1 = -P.kv * v_ned @ v_ned - P.kz1 * z1 @ z1 + extra
    if not (np.all(np.isfinite(omega)) and np.isfinite(u_dot) and np.isfinite(V1)):
        raise NonFiniteCommandError(f"non-finite rate command {omega.tolist()}, {u_dot}")
    return RateCommand(omega, u_dot, float(V1), float(Vdot1), z1, g_d, clearance, activity)


def warm_up(P: LawParams, obs: ObstacleSet) -> None:
    """Compile the kernels (or load them from numba's cache) now, before a real-time loop needs
    them: a first call can take seconds, which a 100-250 Hz loop would see as stale telemetry."""
    far, zero = np.array([1e4, 1e4, -1e4]), np.zeros(3)
    for o in (obs, ObstacleSet.empty()):   # far may be inside a map's half-space (a ceiling):
        try:                               # the empty set compiles the same specializations
            rate_command(far, zero, np.eye(3), 1.0, zero, P, o, zero)
            torque_command(far, zero, np.eye(3), zero, 1.0, 0.0, zero, P, o)
            return
        except ControlLawError:
            continue
