"""The vehicle's envelope on the law's desired thrust vector g_d (rate-level chain; docs/ENVELOPE.md).

The rate-level law tracks g_d with body rates. Two limits are put on g_d itself, smoothly, with
the exact time derivative, before z1 = g - g_d is formed:

  floor   the upward component g_up = -g_d[2] (NED) stays above
              g_min = m (g - a_down_max) + m v_d^2 / (2 max(h - h_stop, H_EPS))   (v_d > 0: descending)
          with h the height above the ground: the vehicle never accelerates down faster than
          a_down_max, and near the ground it keeps the thrust that stops its descent before h_stop
          (a braking distance v^2 / 2a). g_min is capped at up_max_frac of the thrust limit.
  tilt    the horizontal part h of g_d stays within g_up tan(tilt_max) (PX4's MPC_TILTMAX_AIR).

Both use the same C2 saturation: identity up to KNEE of the limit, then a tanh approach to it,
so inside 70 % of the envelope the law is the paper's exactly. `activity` is how much the
envelope changed g_d (0: not at all). With the envelope active the law's V1 derivative gains
p_dot . (g_d_sat - g_d), which the returned prediction includes.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

_OPT = dict(cache=True, fastmath=False, nogil=True)
KNEE = 0.7          # fraction of a limit below which the envelope is the identity
H_EPS = 0.05        # m: the ground-stop term's smallest stopping height
FLOOR_BAND_N = 1.0  # N: width of the floor's smooth knee


@njit(**_OPT)
def _sat(x):
    """(s(x), s'(x)): identity for x <= KNEE, then KNEE + (1 - KNEE) tanh((x - KNEE)/(1 - KNEE)) -> 1."""
    if x <= KNEE:
        return x, 1.0
    w = 1.0 - KNEE
    t = math.tanh((x - KNEE) / w)
    return KNEE + w * t, 1.0 - t * t


@njit(**_OPT)
def _floor(y, y_min, band):
    """(f, df/dy): y above y_min + band, else y_min + band (1 + tanh((y - y_min)/band - 1)) > y_min."""
    if y >= y_min + band:
        return y, 1.0
    t = math.tanh((y - y_min) / band - 1.0)
    return y_min + band * (1.0 + t), 1.0 - t * t


@njit(**_OPT)
def envelope_kernel(gd, gdd, p, v, acc, m, grav, tilt_max, a_down_max, ground_z, h_stop, up_max):
    """(g_d_sat, d/dt g_d_sat, activity) as 3-tuples and a float. tilt_max <= 0: no tilt limit;
    ground_z NaN: no ground term; a_down_max < 0: no floor."""
    gup, gup_dot = -gd[2], -gdd[2]
    act = 0.0
    if a_down_max >= 0.0:
        g_min = m * (grav - a_down_max)
        g_min_dot = 0.0
        vd = v[2]
        if math.isfinite(ground_z) and vd > 0.0:
            hh = ground_z - p[2] - h_stop
            if hh > H_EPS:
                g_min += m * vd * vd / (2.0 * hh)
                g_min_dot += m * (vd * acc[2] / hh + vd * vd * vd / (2.0 * hh * hh))
            else:
                g_min += m * vd * vd / (2.0 * H_EPS)
                g_min_dot += m * vd * acc[2] / H_EPS
        if g_min > up_max:
            g_min, g_min_dot = up_max, 0.0
        f, df = _floor(gup, g_min, FLOOR_BAND_N)
        if f != gup:
            act = max(act, (f - gup) / (m * grav))
        gup_dot = df * gup_dot + (1.0 - df) * g_min_dot
        gup = f
    hx, hy, hxd, hyd = gd[0], gd[1], gdd[0], gdd[1]
    if tilt_max > 0.0 and gup > 0.0:
        tan_t = math.tan(tilt_max)
        hmax, hmax_dot = gup * tan_t, gup_dot * tan_t
        r = math.sqrt(hx * hx + hy * hy)
        x = r / hmax
        if x > KNEE:
            s, ds = _sat(x)
            ux, uy = hx / r, hy / r
            rd = ux * hxd + uy * hyd
            uxd, uyd = (hxd - ux * rd) / r, (hyd - uy * rd) / r
            xd = (rd * hmax - r * hmax_dot) / (hmax * hmax)
            mag, mag_dot = hmax * s, hmax_dot * s + hmax * ds * xd
            act = max(act, 1.0 - s / x)
            hx, hy = ux * mag, uy * mag
            hxd, hyd = uxd * mag + ux * mag_dot, uyd * mag + uy * mag_dot
    return (hx, hy, -gup), (hxd, hyd, -gup_dot), act


def envelope_reference(g_d, g_d_dot, p, v, acc, m, grav, tilt_max, a_down_max, ground_z, h_stop, up_max):
    """`envelope_kernel` in plain numpy (the readable statement; tests hold the two equal)."""
    g_d, g_d_dot = np.asarray(g_d, float), np.asarray(g_d_dot, float)
    gup, gup_dot, act = -g_d[2], -g_d_dot[2], 0.0
    if a_down_max >= 0.0:
        vd = float(v[2])
        hh = np.inf if not np.isfinite(ground_z) else ground_z - p[2] - h_stop
        g_min, g_min_dot = m * (grav - a_down_max), 0.0
        if vd > 0.0 and np.isfinite(hh):
            he = max(hh, H_EPS)
            g_min += m * vd**2 / (2 * he)
            g_min_dot += m * vd * acc[2] / he + (m * vd**3 / (2 * he**2) if hh > H_EPS else 0.0)
        if g_min > up_max:
            g_min, g_min_dot = up_max, 0.0
        if gup < g_min + FLOOR_BAND_N:
            t = np.tanh((gup - g_min) / FLOOR_BAND_N - 1.0)
            f, df = g_min + FLOOR_BAND_N * (1 + t), 1 - t * t
        else:
            f, df = gup, 1.0
        act = max(act, (f - gup) / (m * grav))
        gup, gup_dot = f, df * gup_dot + (1 - df) * g_min_dot
    h, hd = g_d[:2].copy(), g_d_dot[:2].copy()
    if tilt_max > 0 and gup > 0:
        hmax, hmax_dot = gup * np.tan(tilt_max), gup_dot * np.tan(tilt_max)
        r = float(np.linalg.norm(h))
        x = r / hmax
        if x > KNEE:
            t = np.tanh((x - KNEE) / (1 - KNEE))
            s, ds = KNEE + (1 - KNEE) * t, 1 - t * t
            u = h / r
            rd = float(u @ hd)
            ud = (hd - u * rd) / r
            xd = (rd * hmax - r * hmax_dot) / hmax**2
            mag, mag_dot = hmax * s, hmax_dot * s + hmax * ds * xd
            act = max(act, 1 - s / x)
            h, hd = u * mag, ud * mag + u * mag_dot
    return np.array([h[0], h[1], -gup]), np.array([hd[0], hd[1], -gup_dot]), float(act)
