"""Steering terms of the kinded primitives (offboard/primitives: plane, rounded box / capsule,
ellipsoid): numpy reference of `kernels.prim_kernel`, vectorized over the primitives in range
(docs/OBSTACLES.md).

Every primitive gives, on jets (value, first, second time derivative), its smooth surface
distance s (a lower bound of the true distance, within `BOX_SMOOTHING_M` of it for boxes and
capsules, exact for planes) and the unit direction d toward it (minus the gradient of s). The
common term is then

    theta = d.v / sqrt(|v|^2 + lam^2)              k1 = exp(katt (theta - 1))
    k2    = kobs_s S_kd(rd - s - eps) / s          beta = S_{5/v0}(d.v)   (1 approaching, 0 leaving)
    mu    = eta beta (sqrt(|v|^2 + v0^2) - v0)     (~eta |v| fast and approaching, 0 at rest)
    w     = (v + mu b) x d                         N = sqrt(|w|^2 + v0^2)
    G_i p' = k1 k2 (w x p') / N                    (G_i = k1 k2 [w]x / N: skew by construction)

with b the fixed escape direction `ESCAPE_BIAS_NED` (its component along the surface picks the
side when the vehicle flies square at the surface, where v x d = 0) and v0 = SURFACE_SPEED_MPS
the speed below which the steering fades out (G -> 0 as v -> 0, like the paper's cylinder).
"""
from __future__ import annotations

import numpy as np

from ..primitives.box import BOX_KAPPA, BOX_SMOOTHING_M, box_offset  # noqa: F401  (the law's box constants)
from ..primitives.jets import jcross, jdot, jexp, jmul, jrecip, jscale, jsigmoid, jsqrt
from ..primitives.registry import PRIMITIVES, by_kind

# escape direction (NED): nearly horizontal (north-north-east, 6 degrees up); it is parallel to no
# axis-aligned, vertical or horizontal face normal, so a head-on approach to any such face (a
# wall, the ground, a ceiling, a building) has a defined escape side, and it stays mostly level.
ESCAPE_BIAS_NED = np.array([1.0, 2.0, -0.25]) / np.linalg.norm([1.0, 2.0, -0.25])
SURFACE_SPEED_MPS = 0.5     # v0: steering at full strength above ~v0, fading to 0 at rest
ESCAPE_FRACTION = 0.25      # eta: the bias decides the side only within ~14 deg of head-on


def prim_surfaces(p_jet, kind, center, axes, half, radius, offset, kappa=BOX_KAPPA):
    """Jets s (3, N) and d (3, N, 3) of the primitives (all of one `kind`): its module's
    `law_surface_ref`."""
    return by_kind(int(kind)).law_surface_ref(p_jet, center, axes, half, radius, offset, kappa)


def prim_terms(p_jet, v_jet, s, d, op, m_jet=None, bias=ESCAPE_BIAS_NED) -> np.ndarray:
    """Sum over primitives of the jet of G_i p_dot, from their (s, d) jets; (3, 3)."""
    n = s.shape[1]
    vj = np.broadcast_to(v_jet[:, None, :], (3, n, 3))
    mj = np.broadcast_to((v_jet if m_jet is None else m_jet)[:, None, :], (3, n, 3))
    lam = op.lam
    dv = jdot(d, vj)
    vv = jdot(vj, vj)
    vv[0] += lam * lam
    theta = jmul(dv, jrecip(jsqrt(vv)))
    a = op.katt * theta
    a[0] -= op.katt
    k1 = jexp(a)
    arg = -s.copy()
    arg[0] += op.rd - op.eps
    k2 = op.kobs_prims * jmul(jsigmoid(arg, op.k_d), jrecip(s))
    v0 = SURFACE_SPEED_MPS
    beta = jsigmoid(dv, 5.0 / v0)
    vv0 = jdot(vj, vj)
    vv0[0] += v0 * v0
    mu = jsqrt(vv0)
    mu[0] -= v0
    mu = jmul(beta, ESCAPE_FRACTION * mu)
    q = vj + mu[..., None] * bias
    w = jcross(q, d)
    ww = jdot(w, w)
    ww[0] += v0 * v0
    gain = jmul(jmul(k1, k2), jrecip(jsqrt(ww)))
    return jscale(gain, jcross(w, mj)).sum(axis=1)


def prims_reference(obs, ip, p_jet, v_jet, op, m_jet=None) -> np.ndarray:
    """Sum of the terms of the primitives `ip` of an ObstacleSet (numpy)."""
    out = np.zeros((3, 3))
    for prim in PRIMITIVES.values():      # the registry's order: the sum's order
        sel = ip[obs.pr_kind[ip] == prim.kind]
        if len(sel):
            s, d = prim.law_surface_ref(p_jet, obs.pr_center[sel], obs.pr_axes[sel], obs.pr_half[sel],
                                        obs.pr_radius[sel], obs.pr_offset[sel], BOX_KAPPA)
            out += prim_terms(p_jet, v_jet, s, d, op, m_jet)
    return out
