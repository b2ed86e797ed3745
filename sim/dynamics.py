"""Rigid-body dynamics and the paper's semi-implicit integrator.

World frame NED, body frame FRD (docs/CONTRACTS.md). Pure functions on numpy arrays; no I/O.

The paper's scheme (Garimella et al. 2016, Sec. V):
    omega+ = omega + h J^-1 ((J omega) x omega + tau)
    R+     = R expm(h hat(omega+))
    v+     = v + h (R e u + f) / m
    p+     = p + h v+
with the dynamic extension u_dot+ = u_dot + h u_ddot, u+ = u + h u_dot+.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


def hat(w: np.ndarray) -> np.ndarray:
    """Skew matrix: hat(w) @ y == cross(w, y)."""
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def so3_exp(w: np.ndarray) -> np.ndarray:
    """Rodrigues' formula: the rotation matrix exp(hat(w))."""
    th = float(np.linalg.norm(w))
    K = hat(w)
    if th < 1e-8:
        return np.eye(3) + K + 0.5 * K @ K
    return np.eye(3) + (np.sin(th) / th) * K + ((1.0 - np.cos(th)) / th**2) * (K @ K)


def reorthonormalize(R: np.ndarray) -> np.ndarray:
    """Nearest rotation matrix (SVD); keeps R on SO(3) over long runs."""
    U, _, Vt = np.linalg.svd(R)
    Rn = U @ Vt
    if np.linalg.det(Rn) < 0:
        U[:, -1] *= -1
        Rn = U @ Vt
    return Rn


@dataclass
class RigidBodyState:
    """State of the extended plant. p_ned, v_ned (m, m/s); R_ned_frd; omega_frd (rad/s);
    u (N, thrust magnitude along the body thrust axis) and u_dot (N/s)."""

    p_ned: np.ndarray
    v_ned: np.ndarray
    R_ned_frd: np.ndarray = field(default_factory=lambda: np.eye(3))
    omega_frd: np.ndarray = field(default_factory=lambda: np.zeros(3))
    u: float = 0.0
    u_dot: float = 0.0

    def copy(self) -> "RigidBodyState":
        return RigidBodyState(self.p_ned.copy(), self.v_ned.copy(), self.R_ned_frd.copy(),
                              self.omega_frd.copy(), float(self.u), float(self.u_dot))


def step_semi_implicit(s: RigidBodyState, tau_frd: np.ndarray, u_ddot: float, h: float,
                       mass: float, J_diag: np.ndarray, e_frd: np.ndarray,
                       f_ext_ned: np.ndarray) -> RigidBodyState:
    """One step of the paper's semi-implicit scheme with the dynamic extension (u, u_dot states).

    `f_ext_ned` is the external force (gravity, drag) evaluated at the current state.
    Returns a new state; `s` is not modified.
    """
    J = np.asarray(J_diag, dtype=float)
    w = s.omega_frd
    w_new = w + h * (np.cross(J * w, w) + tau_frd) / J
    R_new = s.R_ned_frd @ so3_exp(h * w_new)
    thrust_ned = s.R_ned_frd @ (e_frd * s.u)
    v_new = s.v_ned + h * (thrust_ned + f_ext_ned) / mass
    p_new = s.p_ned + h * v_new
    ud_new = s.u_dot + h * u_ddot
    u_new = s.u + h * ud_new
    return RigidBodyState(p_new, v_new, R_new, w_new, u_new, ud_new)
