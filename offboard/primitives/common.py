"""Helpers the primitive modules share: the numpy reference's local frame and direction (the jets
of offboard/primitives/jets.py), and the map schema's common keys and rotation (offboard.tables)."""
from __future__ import annotations

import numpy as np

from .. import frames
from ..tables import Param
from .jets import jdot, jfun, jrecip, jscale, jsqrt


# --- the numpy reference of the law's surfaces ---------------------------------------------------
def local(p_jet, center, axes):
    """(3, N, 3): A^T (p - c) per order (c only in the value)."""
    x = np.einsum("nji,kj->kni", axes, p_jet)
    x[0] -= np.einsum("nji,nj->ni", axes, center)
    return x


def world_dir(g, axes):
    """-A g / |g| for local vector jets g (3, N, 3)."""
    u = jscale(jrecip(jsqrt(jdot(g, g))), g)
    return -np.einsum("nij,knj->kni", axes, u)


# --- the map schema ------------------------------------------------------------------------------
def type_param(kind: str) -> Param:
    return Param("type", "str", "", f"`{kind}`", choices=(kind,))


def vec_param(name: str, doc: str, **kw) -> Param:
    return Param(name, "float[3]", "m", doc, **kw)


YAW = Param("yaw_deg", "float", "deg", "rotation about the map's z axis, right-handed (or q_wxyz; neither: "
            "aligned)", default=None)
QUAT = Param("q_wxyz", "float[4]", "-", "unit quaternion, local -> map (or yaw_deg)", default=None, nonzero=True)
RADIUS = Param("radius", "float", "m", "radius", min=0.0, gt=True)


def axes_to_ned(A_map: np.ndarray, frame: str) -> np.ndarray:
    """Local axes (columns, in the map frame) to NED columns. ENU -> NED is a reflection, so the
    local frame may come out left-handed: boxes and ellipsoids are symmetric, nothing changes."""
    return frames.map_to_ned(np.asarray(A_map, float).T, frame).T


def rotation(f, T) -> np.ndarray:
    """Local axes (columns) in the map frame: `yaw_deg` about the map's z axis (right-handed),
    or a unit quaternion `q_wxyz` (local -> map); neither: aligned with the map's axes."""
    if f.has("yaw_deg") and f.has("q_wxyz"):
        f.fail("q_wxyz", "give either yaw_deg or q_wxyz, not both")
    if f.has("yaw_deg"):
        y = np.radians(T.get(f, "yaw_deg"))
        c, s = np.cos(y), np.sin(y)
        return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    if f.has("q_wxyz"):
        q = T.get(f, "q_wxyz")
        if abs(float(np.linalg.norm(q)) - 1.0) > 1e-6:
            f.fail("q_wxyz", f"must be a unit quaternion, |q| = {float(np.linalg.norm(q)):.6g}")
        return frames.quat_to_rot(q / np.linalg.norm(q))
    return np.eye(3)


def jfun_softplus(a, kappa):
    """The jet of q(a) = log(1 + exp(kappa a)) / kappa (the boxes' smoothed slab distance)."""
    x = a[0]
    q = np.maximum(x, 0.0) + np.log1p(np.exp(-kappa * np.abs(x))) / kappa
    s = 0.5 * (1.0 + np.tanh(0.5 * kappa * x))
    return jfun(a, q, s, kappa * s * (1.0 - s))
