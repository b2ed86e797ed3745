"""Order-2 forward jets: exact first and second time derivatives by truncated Taylor arithmetic.

A jet is an array `x` of shape (3, ...): x[0] the value, x[1] its time derivative, x[2] its
second derivative. Products follow Leibniz's rule, functions the chain rule, so composing them
gives exact derivatives (no finite differences).

>>> import numpy as np
>>> t = np.array([2.0, 1.0, 0.0])          # t itself at t = 2: value 2, rate 1, no curvature
>>> jmul(t, t)                             # t^2 -> (4, 2t, 2)
array([4., 4., 2.])
>>> jsqrt(jmul(t, t))
array([2., 1., 0.])
"""
from __future__ import annotations

import numpy as np


def jmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Elementwise product of two jets (broadcasting over the trailing axes)."""
    return np.stack([a[0] * b[0], a[1] * b[0] + a[0] * b[1], a[2] * b[0] + 2.0 * a[1] * b[1] + a[0] * b[2]])


def jdot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Dot product over the last axis of two vector jets."""
    return jmul(a, b).sum(axis=-1)


def jcross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Cross product over the last axis of two vector jets."""
    c = np.cross
    return np.stack([c(a[0], b[0]), c(a[1], b[0]) + c(a[0], b[1]),
                     c(a[2], b[0]) + 2.0 * c(a[1], b[1]) + c(a[0], b[2])])


def jscale(s: np.ndarray, v: np.ndarray) -> np.ndarray:
    """A scalar jet (3, N) times a vector jet (3, N, 3)."""
    return jmul(s[..., None], v)


def jfun(a: np.ndarray, f0: np.ndarray, f1: np.ndarray, f2: np.ndarray) -> np.ndarray:
    """f(a) given f, f', f'' evaluated at a[0]."""
    return np.stack([f0, f1 * a[1], f2 * a[1] * a[1] + f1 * a[2]])


def jsqrt(a: np.ndarray) -> np.ndarray:
    s = np.sqrt(a[0])
    return jfun(a, s, 0.5 / s, -0.25 / (s * s * s))


def jrecip(a: np.ndarray) -> np.ndarray:
    r = 1.0 / a[0]
    return jfun(a, r, -r * r, 2.0 * r * r * r)


def jexp(a: np.ndarray) -> np.ndarray:
    e = np.exp(a[0])
    return jfun(a, e, e, e)


def jsigmoid(a: np.ndarray, k: float) -> np.ndarray:
    """S_k(a) = 1 / (1 + exp(-k a)), evaluated stably through tanh."""
    s = 0.5 * (1.0 + np.tanh(0.5 * k * a[0]))
    ds = k * s * (1.0 - s)
    return jfun(a, s, ds, k * ds * (1.0 - 2.0 * s))


def jconst(x: np.ndarray) -> np.ndarray:
    """A constant as a jet (zero derivatives)."""
    x = np.asarray(x, dtype=float)
    return np.stack([x, np.zeros_like(x), np.zeros_like(x)])
