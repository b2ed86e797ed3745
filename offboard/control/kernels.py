"""Compiled (numba) kernels of the obstacle terms: the same jets as `jets.py`/`obstacles.py`,
one obstacle at a time on unboxed tuples, so a control step costs microseconds, not a millisecond.

Scalar jet: (x, x', x''). Vector jet: (v, v', v'') with each a 3-tuple.
`obstacles.gyro_terms_reference` is the readable numpy version; tests hold the two equal.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..primitives.dispatch import prim_law_surface
from ..primitives.kjets import (  # noqa: F401  (the kernels' arithmetic, shared)
    add as _add,
    cross as _cross,
    dot as _dot,
    local_jet as _local_jet,
    mtv as _mtv,
    mv as _mv,
    sadd as _sadd,
    scl as _scl,
    sexp as _sexp,
    sfun as _sfun,
    slin as _slin,
    smul as _smul,
    srecip as _srecip,
    ssig as _ssig,
    ssoftplus as _ssoftplus,
    ssqrt as _ssqrt,
    sub as _sub,
    svmul as _svmul,
    vcross as _vcross,
    vdot as _vdot,
    world_dir as _world_dir,
)
from .envelope import envelope_kernel

_OPT = dict(cache=True, fastmath=False, nogil=True)


@njit(**_OPT)
def _sramp(a, delta):
    """Quintic smoothstep of (a - delta)/delta: 0 below delta, 1 above 2 delta, C2 between."""
    x = (a[0] - delta) / delta
    if x <= 0.0:
        return (0.0, 0.0, 0.0)
    if x >= 1.0:
        return (1.0, 0.0, 0.0)
    s = x * x * x * (10.0 + x * (-15.0 + 6.0 * x))
    ds = 30.0 * x * x * (x - 1.0) * (x - 1.0) / delta
    dds = 60.0 * x * (x - 1.0) * (2.0 * x - 1.0) / (delta * delta)
    return _sfun(a, s, ds, dds)


@njit(**_OPT)
def _proj_perp(V, a):
    """Per order: v - (a.v) a, for a constant unit a."""
    return (_sub(V[0], _scl(_dot(a, V[0]), a)), _sub(V[1], _scl(_dot(a, V[1]), a)),
            _sub(V[2], _scl(_dot(a, V[2]), a)))


@njit(**_OPT)
def _k1k2(theta, rho, r, kobs, katt, eps, k_d, rd):
    k1 = _sexp((katt * theta[0] - katt, katt * theta[1], katt * theta[2]))
    sig = _ssig((rd + r - rho[0] - eps, -rho[1], -rho[2]), k_d)
    k2 = _smul(sig, _srecip((rho[0] - r, rho[1], rho[2])))
    return _smul(k1, (kobs * k2[0], kobs * k2[1], kobs * k2[2]))


@njit(**_OPT)
def _cylinder(P, V, o, a, r, kobs, katt, lam, eps, k_d, k_e, rd):
    v = _proj_perp(V, a)
    delta = (_sub(o, P[0]), _scl(-1.0, P[1]), _scl(-1.0, P[2]))
    d = _proj_perp(delta, a)
    rho = _ssqrt(_vdot(d, d))
    vv = _vdot(v, v)
    nv = _ssqrt((vv[0] + lam * lam, vv[1], vv[2]))
    theta = _smul(_vdot(d, v), _srecip(_smul(rho, nv)))
    vxd = _vcross(v, d)
    side = (_dot(a, vxd[0]), _dot(a, vxd[1]), _dot(a, vxd[2]))
    s = _ssig(side, k_e)
    sigma = (2.0 * s[0] - 1.0, 2.0 * s[1], 2.0 * s[2])
    gain = _smul(_k1k2(theta, rho, r, kobs, katt, eps, k_d, rd), sigma)
    axp = (_cross(a, V[0]), _cross(a, V[1]), _cross(a, V[2]))
    return _svmul(gain, axp)


@njit(**_OPT)
def _sphere(P, V, o, r, kobs, katt, kreg, eps, k_d, rd, ramp, delta):
    d = (_sub(o, P[0]), _scl(-1.0, P[1]), _scl(-1.0, P[2]))
    rho2 = _vdot(d, d)
    rho = _ssqrt(rho2)
    vv = _vdot(V, V)
    dv = _vdot(d, V)
    nv = _ssqrt(vv)
    theta = _smul(dv, _srecip(_smul(rho, nv)))
    a = _smul(rho2, vv)
    b = _smul(dv, dv)
    nreg2 = ((1.0 + kreg) * a[0] - b[0], (1.0 + kreg) * a[1] - b[1], (1.0 + kreg) * a[2] - b[2])
    gain = _smul(_k1k2(theta, rho, r, kobs, katt, eps, k_d, rd), _srecip(_ssqrt(nreg2)))
    if ramp:
        gain = _smul(gain, _sramp(nv, delta))
    return _svmul(gain, _vcross(_vcross(V, d), V))


@njit(**_OPT)
def _acc(out, T):
    for k in range(3):
        for j in range(3):
            out[k, j] += T[k][j]


@njit(**_OPT)
def gyro_kernel(p, v, a, jk, cyl_point, cyl_axis, cyl_radius, ic, sph_center, sph_radius, isp,
                spheres_on, kobs, katt, kreg, lam, eps, k_d, k_e, rd, ramp, delta, prims):
    """Sum of the G_i p_dot jets over the cylinders `ic` and (if spheres_on) the spheres `isp`;
    `ramp` multiplies the sphere terms by a smooth 0-1 ramp of |v| over [delta, 2 delta]."""
    P = ((p[0], p[1], p[2]), (v[0], v[1], v[2]), (a[0], a[1], a[2]))
    V = ((v[0], v[1], v[2]), (a[0], a[1], a[2]), (jk[0], jk[1], jk[2]))
    out = np.zeros((3, 3))
    for n in range(ic.shape[0]):
        i = ic[n]
        o = (cyl_point[i, 0], cyl_point[i, 1], cyl_point[i, 2])
        ax = (cyl_axis[i, 0], cyl_axis[i, 1], cyl_axis[i, 2])
        _acc(out, _cylinder(P, V, o, ax, cyl_radius[i], kobs, katt, lam, eps, k_d, k_e, rd))
    if spheres_on:
        for n in range(isp.shape[0]):
            i = isp[n]
            o = (sph_center[i, 0], sph_center[i, 1], sph_center[i, 2])
            _acc(out, _sphere(P, V, o, sph_radius[i], kobs, katt, kreg, eps, k_d, rd, ramp, delta))
    if prims[6].shape[0] > 0:          # format-2 primitives in range (docs/OBSTACLES.md)
        out += prim_kernel(P, V, V, prims, kobs, katt, lam, eps, k_d, rd)
    return out


@njit(**_OPT)
def _t(a):
    return (a[0], a[1], a[2])


@njit(**_OPT)
def _guard(u, u_floor):
    if abs(u) >= u_floor:
        return u
    return u_floor if u >= 0.0 else -u_floor


@njit(**_OPT)
def goal_kernel(ep, v, acc, kp, L):
    """Goal potential Phi_g(e), e = p - p_goal: its gradient, the gradient's first two time
    derivatives along (e' = p', e'' = p''), and Phi_g itself (law.goal_potential is the numpy
    statement). L <= 0: the paper's kp |e|^2 / 2. L > 0: pseudo-Huber kp L^2 (sqrt(1 + |e|^2/L^2) - 1)."""
    if L <= 0.0:
        return _scl(kp, ep), _scl(kp, v), _scl(kp, acc), 0.5 * kp * _dot(ep, ep)
    il2 = 1.0 / (L * L)
    s = math.sqrt(1.0 + _dot(ep, ep) * il2)
    w = 1.0 / s
    a1 = _dot(ep, v) * il2
    a2 = (_dot(v, v) + _dot(ep, acc)) * il2
    w1 = -w * w * w * a1
    w2 = -3.0 * w * w * w1 * a1 - w * w * w * a2
    grad = _scl(kp * w, ep)
    grad1 = _add(_scl(kp * w1, ep), _scl(kp * w, v))
    grad2 = _add(_add(_scl(kp * w2, ep), _scl(2.0 * kp * w1, v)), _scl(kp * w, acc))
    return grad, grad1, grad2, kp * L * L * (s - 1.0)


@njit(**_OPT)
def law_kernel(full, p_a, v_a, R, w_a, u, ud, goal_a, fhat_a, m, J_a, e_a, f0_a, c_d, kp, goal_sat,
               kv, kz1, kz2, u_floor, cyl_point, cyl_axis, cyl_radius, ic, sph_center, sph_radius, isp,
               delta, kobs, katt, kreg, lam, eps, k_d, k_e, rd, ramp, prims, env):
    """The law in one compiled call (see law.py for the equations).

    full=True: the paper's chain -> (tau[3], u_ddot, V2, Vdot2, z1[3], z2[3]).
    full=False: mapping (c) -> (omega[3], u_dot, V1, Vdot1, z1[3], g_d[3]); w_a, ud ignored; with
    env[0] > 0 the envelope (envelope.py) limits g_d: env = (on, g, tilt_max, a_down_max, ground_z,
    h_stop, up_max).
    Returned as one flat array of 14 numbers; out[12] = 1 when an input was not finite, out[13]
    the envelope's activity (0: g_d untouched).
    """
    out = np.empty(14)
    ok = math.isfinite(u) and math.isfinite(ud)
    for k in range(3):
        ok = ok and math.isfinite(p_a[k]) and math.isfinite(v_a[k]) and math.isfinite(w_a[k])
        ok = ok and math.isfinite(goal_a[k]) and math.isfinite(fhat_a[k])
        for j in range(3):
            ok = ok and math.isfinite(R[k, j])
    if not ok:                       # out[12] = 1 flags a non-finite input; the caller names it
        out[:] = 0.0
        out[12] = 1.0
        return out
    p, v, w, goal, fhat = _t(p_a), _t(v_a), _t(w_a), _t(goal_a), _t(fhat_a)
    J, e, f0 = _t(J_a), _t(e_a), _t(f0_a)
    g = _mv(R, _scl(u, e))
    f = _add(_sub(f0, _scl(c_d, v)), fhat)
    acc = _scl(1.0 / m, _add(g, f))
    if full:
        wxe = _cross(w, e)
        g_dot = _mv(R, _add(_scl(u, wxe), _scl(ud, e)))
        jerk = _scl(1.0 / m, _sub(g_dot, _scl(c_d, acc)))
    else:
        wxe = (0.0, 0.0, 0.0)
        g_dot = (0.0, 0.0, 0.0)
        jerk = (0.0, 0.0, 0.0)
    speed = math.sqrt(_dot(v, v))
    phi = gyro_kernel(np.array(p), np.array(v), np.array(acc), np.array(jerk), cyl_point, cyl_axis,
                      cyl_radius, ic, sph_center, sph_radius, isp, speed > delta, kobs, katt,
                      kreg, lam, eps, k_d, k_e, rd, ramp, delta, prims)
    ep = _sub(p, goal)
    grad, grad1, grad2, phi_goal = goal_kernel(ep, v, acc, kp, goal_sat)
    f_dot = _scl(-c_d, acc)
    g_d = _sub(_sub(_scl(-1.0, grad), _scl(kv, v)), _add(f, _t(phi[0])))
    g_d_dot = _sub(_sub(_scl(-1.0, grad1), _scl(kv, acc)), _add(f_dot, _t(phi[1])))
    activity, extra = 0.0, 0.0
    if not full and env[0] > 0.0:      # the envelope (envelope.py): the rate-level chain only
        gd_s, gdd_s, activity = envelope_kernel(g_d, g_d_dot, p, v, acc, m, env[1], env[2], env[3], env[4],
                                                env[5], env[6])
        extra = _dot(v, _sub(gd_s, g_d))       # p_dot . (g_d_sat - g_d): the envelope's share of dV1/dt
        g_d, g_d_dot = gd_s, gdd_s
    z1 = _sub(g, g_d)
    a_d = _sub(_sub(g_d_dot, v), _scl(kz1, z1))
    if full:
        f_ddot = _scl(-c_d, jerk)
        g_d_ddot = _sub(_sub(_scl(-1.0, grad2), _scl(kv, jerk)), _add(f_ddot, _t(phi[2])))
        z2 = _sub(g_dot, a_d)
        b_d = _sub(_sub(_sub(_sub(g_d_ddot, acc), _scl(kz1, _sub(g_dot, g_d_dot))), z1),
                   _scl(kz2, z2))
        c = _sub(_sub(_mtv(R, b_d), _scl(u, _cross(w, wxe))), _scl(2.0 * ud, wxe))
        u_ddot = _dot(e, c)
        wd = _scl(1.0 / _guard(u, u_floor), _cross(e, c))
        Jw = (J[0] * w[0], J[1] * w[1], J[2] * w[2])
        gyro = _cross(Jw, w)
        tau = (J[0] * wd[0] - gyro[0], J[1] * wd[1] - gyro[1], J[2] * wd[2] - gyro[2])
        V = phi_goal + 0.5 * (m * _dot(v, v) + _dot(z1, z1) + _dot(z2, z2))
        Vd = -kv * _dot(v, v) - kz1 * _dot(z1, z1) - kz2 * _dot(z2, z2)
        first, scalar, last = tau, u_ddot, z2
    else:
        c1 = _mtv(R, a_d)
        first = _scl(1.0 / _guard(u, u_floor), _cross(e, c1))
        scalar = _dot(e, c1)
        V = phi_goal + 0.5 * (m * _dot(v, v) + _dot(z1, z1))
        Vd = -kv * _dot(v, v) - kz1 * _dot(z1, z1) + extra
        last = g_d
    for k in range(3):
        out[k] = first[k]
        out[6 + k] = z1[k]
        out[9 + k] = last[k]
    out[3], out[4], out[5] = scalar, V, Vd
    out[12] = 0.0
    out[13] = activity
    return out


# --- the kinded primitives (offboard/primitives: plane, rounded box / capsule, ellipsoid) ----------
# Each gives the jets of its smooth surface distance s and of the unit direction d toward it
# (its module's `law_surface`, called by kind through offboard/primitives/dispatch.py);
# `_prim_term_m` turns (s, d) into the jet of G_i p_dot. `primitives.py` is the numpy reference.
ESCAPE_FRACTION = 0.25     # primitives.ESCAPE_FRACTION


prim_surface = prim_law_surface   # (s, d) by kind: offboard/primitives/dispatch.py


@njit(**_OPT)
def prim_kernel(P, V, M, prims, kobs, katt, lam, eps, k_d, rd):
    """Sum of the G_i p_dot jets over the primitives in range; M is the jet G multiplies."""
    kind, center, axes, half, radius, offset, ip, bias, kappa, v0, kobs = prims
    b = (bias[0], bias[1], bias[2])
    out = np.zeros((3, 3))
    for n in range(ip.shape[0]):
        i = ip[n]
        c = (center[i, 0], center[i, 1], center[i, 2])
        h = (half[i, 0], half[i, 1], half[i, 2])
        s, d = prim_surface(P, kind[i], c, axes[i], h, radius[i], offset[i], kappa)
        _acc(out, _prim_term_m(V, M, s, d, b, kobs, katt, lam, eps, k_d, rd, v0))
    return out


@njit(**_OPT)
def _prim_term_m(V, M, s, d, bias, kobs, katt, lam, eps, k_d, rd, v0):
    """G_i built on V, applied to the jet M (M = V for the full term): k1 k2 (w x M) / N with
    w = (v + eta beta (sqrt(|v|^2 + v0^2) - v0) b) x d, N = sqrt(|w|^2 + v0^2) (primitives.py)."""
    dv = _vdot(d, V)
    vv = _vdot(V, V)
    theta = _smul(dv, _srecip(_ssqrt((vv[0] + lam * lam, vv[1], vv[2]))))
    k1 = _sexp((katt * theta[0] - katt, katt * theta[1], katt * theta[2]))
    sig = _ssig((rd - s[0] - eps, -s[1], -s[2]), k_d)
    k2 = _smul(sig, _srecip(s))
    beta = _ssig(dv, 5.0 / v0)
    sp = _ssqrt((vv[0] + v0 * v0, vv[1], vv[2]))
    mu = _smul(beta, (ESCAPE_FRACTION * (sp[0] - v0), ESCAPE_FRACTION * sp[1], ESCAPE_FRACTION * sp[2]))
    q = (_add(V[0], _scl(mu[0], bias)), _add(V[1], _scl(mu[1], bias)), _add(V[2], _scl(mu[2], bias)))
    w = _vcross(q, d)
    ww = _vdot(w, w)
    inv_n = _srecip(_ssqrt((ww[0] + v0 * v0, ww[1], ww[2])))
    k = _smul(_smul(k1, k2), inv_n)
    gain = (kobs * k[0], kobs * k[1], kobs * k[2])
    return _svmul(gain, _vcross(w, M))
