"""Compiled (numba) jet arithmetic shared by the control law's kernels (offboard/control/kernels.py)
and the primitives' law surfaces (offboard/primitives/*.py): unboxed tuples, one obstacle at a time.

Scalar jet: (x, x', x''). Vector jet: (v, v', v'') with each a 3-tuple; plain 3-vectors are
3-tuples. `jets.py` is the numpy (array) version of the same arithmetic.
"""
from __future__ import annotations

import math

from numba import njit

_OPT = dict(cache=True, fastmath=False, nogil=True)


@njit(**_OPT)
def add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


@njit(**_OPT)
def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


@njit(**_OPT)
def scl(s, a):
    return (s * a[0], s * a[1], s * a[2])


@njit(**_OPT)
def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@njit(**_OPT)
def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


@njit(**_OPT)
def smul(a, b):
    return (a[0] * b[0], a[1] * b[0] + a[0] * b[1], a[2] * b[0] + 2.0 * a[1] * b[1] + a[0] * b[2])


@njit(**_OPT)
def sfun(a, f0, f1, f2):
    return (f0, f1 * a[1], f2 * a[1] * a[1] + f1 * a[2])


@njit(**_OPT)
def ssqrt(a):
    s = math.sqrt(a[0])
    return sfun(a, s, 0.5 / s, -0.25 / (s * s * s))


@njit(**_OPT)
def srecip(a):
    r = 1.0 / a[0]
    return sfun(a, r, -r * r, 2.0 * r * r * r)


@njit(**_OPT)
def sexp(a):
    e = math.exp(a[0])
    return sfun(a, e, e, e)


@njit(**_OPT)
def ssig(a, k):
    s = 0.5 * (1.0 + math.tanh(0.5 * k * a[0]))
    ds = k * s * (1.0 - s)
    return sfun(a, s, ds, k * ds * (1.0 - 2.0 * s))


@njit(**_OPT)
def vdot(A, B):
    return (dot(A[0], B[0]), dot(A[1], B[0]) + dot(A[0], B[1]),
            dot(A[2], B[0]) + 2.0 * dot(A[1], B[1]) + dot(A[0], B[2]))


@njit(**_OPT)
def vcross(A, B):
    return (cross(A[0], B[0]), add(cross(A[1], B[0]), cross(A[0], B[1])),
            add(add(cross(A[2], B[0]), scl(2.0, cross(A[1], B[1]))), cross(A[0], B[2])))


@njit(**_OPT)
def svmul(s, V):
    return (scl(s[0], V[0]), add(scl(s[1], V[0]), scl(s[0], V[1])),
            add(add(scl(s[2], V[0]), scl(2.0 * s[1], V[1])), scl(s[0], V[2])))


@njit(**_OPT)
def mv(R, x):
    """R @ x for a 3x3 array and a 3-tuple."""
    return (R[0, 0] * x[0] + R[0, 1] * x[1] + R[0, 2] * x[2],
            R[1, 0] * x[0] + R[1, 1] * x[1] + R[1, 2] * x[2],
            R[2, 0] * x[0] + R[2, 1] * x[1] + R[2, 2] * x[2])


@njit(**_OPT)
def mtv(R, x):
    """R^T @ x."""
    return (R[0, 0] * x[0] + R[1, 0] * x[1] + R[2, 0] * x[2],
            R[0, 1] * x[0] + R[1, 1] * x[1] + R[2, 1] * x[2],
            R[0, 2] * x[0] + R[1, 2] * x[1] + R[2, 2] * x[2])


@njit(**_OPT)
def ssoftplus(a, kappa):
    """q(a) = log(1 + exp(kappa a)) / kappa (C-infinity, > max(a, 0)), stably."""
    x = a[0]
    q = max(x, 0.0) + math.log1p(math.exp(-kappa * abs(x))) / kappa
    s = 0.5 * (1.0 + math.tanh(0.5 * kappa * x))
    return sfun(a, q, s, kappa * s * (1.0 - s))


@njit(**_OPT)
def slin(a, c0, c1):
    """c0 + c1 a for constants."""
    return (c0 + c1 * a[0], c1 * a[1], c1 * a[2])


@njit(**_OPT)
def sadd(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


@njit(**_OPT)
def local_jet(P, c, A):
    """Per order: A^T (p - c) for the value, A^T p^(k) for the derivatives, as scalar jets."""
    X = (mtv(A, sub(P[0], c)), mtv(A, P[1]), mtv(A, P[2]))
    return ((X[0][0], X[1][0], X[2][0]), (X[0][1], X[1][1], X[2][1]), (X[0][2], X[1][2], X[2][2]))


@njit(**_OPT)
def world_dir(g0, g1, g2, A):
    """Unit world vector jet -A g / |g| from local component jets g0, g1, g2."""
    n2 = sadd(sadd(smul(g0, g0), smul(g1, g1)), smul(g2, g2))
    inv = srecip(ssqrt(n2))
    u0, u1, u2 = smul(g0, inv), smul(g1, inv), smul(g2, inv)
    return (scl(-1.0, mv(A, (u0[0], u1[0], u2[0]))), scl(-1.0, mv(A, (u0[1], u1[1], u2[1]))),
            scl(-1.0, mv(A, (u0[2], u1[2], u2[2]))))


@njit(**_OPT)
def local_point(p, o, A):
    """A^T (p - o): the point in the primitive's local axes."""
    d0, d1, d2 = p[0] - o[0], p[1] - o[1], p[2] - o[2]
    return (A[0, 0] * d0 + A[1, 0] * d1 + A[2, 0] * d2,
            A[0, 1] * d0 + A[1, 1] * d1 + A[2, 1] * d2,
            A[0, 2] * d0 + A[1, 2] * d1 + A[2, 2] * d2)
