"""Gyroscopic steering terms G_i p_dot of the obstacle primitives, with exact time derivatives.

Implements IMPLEMENTER_NOTES.md ("Obstacle terms"), errata applied:
  E1  steering axis v x d (not d x v): the vehicle is pushed away from the obstacle;
  E3  cylinder side sign sigma = 2 S_ke(a . (v x d)) - 1 (not S);
  E4  sphere hard switch at |v| = delta kept, as in the paper.
Only the products G_i p_dot are ever formed. They are evaluated on jets p^ = [p, p', p''],
v^ = [p', p'', p'''], so Phi = [G p', d/dt(G p'), d2/dt2(G p')] comes out exact.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..geometry import PLANE, PrimArrays
from ..primitives.jets import jcross, jdot, jexp, jfun, jmul, jrecip, jscale, jsigmoid, jsqrt
from ..primitives.registry import PRIMITIVES
from .errors import InsideObstacleError
from .kernels import gyro_kernel
from .primitives import BOX_KAPPA, ESCAPE_BIAS_NED, SURFACE_SPEED_MPS, prims_reference
from .spatial import PrimIndex, SpatialIndex, brute_force_nearby

# Obstacles farther than rd + SKIP_SIGMOID_UNITS / k_d from their surface contribute below
# exp(-SKIP_SIGMOID_UNITS) of kobs: skipping them is exact to rounding.
SKIP_SIGMOID_UNITS = 20.0
# The law's ground plane lies this far below the map's ground (docs/OBSTACLES.md, "The ground"):
# a vehicle standing on the pad is 0.2 m from it, never inside it, and the steering it gets there
# is small because it only steers motion toward the ground.
GROUND_PAD_DEPTH_M = 0.2


def _ground(map_ground_z: float | None, override: float | None) -> float | None:
    return None if map_ground_z is None else (map_ground_z if override is None else float(override))


@dataclass(frozen=True)
class ObstacleParams:
    kobs: float
    katt: float
    kreg: float
    lam: float
    delta: float
    eps: float
    k_d: float
    k_e: float
    rd: float
    sphere_ramp: bool = False   # E4 option: smooth ramp of the sphere term over |v| in [delta, 2 delta]
    kobs_surface: float = 0.0   # kobs of the format-2 primitives (0: kobs); docs/OBSTACLES.md "Gain"

    @property
    def kobs_prims(self) -> float:
        return self.kobs_surface if self.kobs_surface > 0 else self.kobs

    @property
    def skip_distance(self) -> float:
        """Surface distance beyond which an obstacle is skipped."""
        return self.rd + SKIP_SIGMOID_UNITS / self.k_d


class ObstacleSet:
    """Cylinders (point, unit axis, radius), spheres (centre, radius) and the format-2
    primitives (`geometry.PrimArrays`: planes, rounded boxes and capsules, ellipsoids), all NED,
    as the law sees them (already inflated by `from_map`). `ground_z_ned`: the map's ground; the
    law's ground plane is put GROUND_PAD_DEPTH_M below it and does not count as a clearance."""

    def __init__(self, cyl_point: np.ndarray, cyl_axis: np.ndarray, cyl_radius: np.ndarray,
                 sph_center: np.ndarray, sph_radius: np.ndarray, prims: PrimArrays | None = None,
                 ground_z_ned: float | None = None):
        self.cyl_point = np.asarray(cyl_point, float).reshape(-1, 3)
        axis = np.asarray(cyl_axis, float).reshape(-1, 3)
        self.cyl_axis = axis / np.linalg.norm(axis, axis=1, keepdims=True) if len(axis) else axis
        self.cyl_radius = np.asarray(cyl_radius, float).reshape(-1)
        self.sph_center = np.asarray(sph_center, float).reshape(-1, 3)
        self.sph_radius = np.asarray(sph_radius, float).reshape(-1)
        prims = PrimArrays.empty() if prims is None else prims
        counts = np.ones(len(prims), bool)
        self.ground_z_ned = None if ground_z_ned is None else float(ground_z_ned)
        if self.ground_z_ned is not None:
            g = PrimArrays(np.array([PLANE], np.int64), np.array([[0.0, 0.0, self.ground_z_ned + GROUND_PAD_DEPTH_M]]),
                           np.array([[[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]]]),
                           np.zeros((1, 3)), np.zeros(1), ("ground",))
            prims = PrimArrays.concat([prims, g])
            counts = np.append(counts, False)
        self.pr_kind = np.ascontiguousarray(prims.kind, np.int64)
        self.pr_center = np.ascontiguousarray(prims.center, float).reshape(-1, 3)
        self.pr_axes = np.ascontiguousarray(prims.axes, float).reshape(-1, 3, 3)
        self.pr_half = np.ascontiguousarray(prims.half, float).reshape(-1, 3)
        self.pr_radius = np.ascontiguousarray(prims.radius, float).reshape(-1)
        self.pr_offset = np.zeros(len(self.pr_kind))    # each primitive's `law_offset` (boxes: the smoothing's)
        for p in PRIMITIVES.values():
            sel = self.pr_kind == p.kind
            if p.law_offset is not None and sel.any():
                self.pr_offset[sel] = p.law_offset(self.pr_half[sel], BOX_KAPPA)
        self.pr_counts = counts               # False: the ground (not a clearance, see nearby_prims)
        self.pr_label = tuple(prims.label)
        self.rebuild_index()

    def rebuild_index(self) -> None:
        """(Re)build the spatial index from the arrays (done by the constructor; call it again
        only if the arrays were changed in place). A map reload builds a new ObstacleSet."""
        for name in ("cyl_point", "cyl_axis", "cyl_radius", "sph_center", "sph_radius"):
            setattr(self, name, np.ascontiguousarray(getattr(self, name), dtype=float))
        self.index = SpatialIndex(self.cyl_point, self.cyl_axis, self.cyl_radius,
                                  self.sph_center, self.sph_radius)
        self.pr_offset = np.ascontiguousarray(self.pr_offset, float)
        self.prim_index = PrimIndex(self.pr_kind, self.pr_center, self.pr_axes, self.pr_half,
                                    self.pr_radius, self.pr_offset, BOX_KAPPA)

    @classmethod
    def from_map(cls, m, inflate_m: float = 0.0, ground_z_ned: float | None = None) -> "ObstacleSet":
        """From an `offboard.config.ObstacleMap` (already NED), every obstacle grown by
        `inflate_m` metres (a safety margin; the map keeps its true geometry for clearances):
        cylinders, spheres, capsules and rounded boxes +inflate_m on their radius (exact: the
        Minkowski sum with a ball), planes moved inflate_m into free space, ellipsoids
        +c inflate_m on each semi-axis with c = (h_max + h_min) / (2 sqrt(h_max h_min)) >= 1,
        which contains the Minkowski sum (docs/OBSTACLES.md). `inflate_m` is one number or
        one per obstacle, in `ObstacleMap.clearances_ned`'s order. The ground is not inflated
        (the vehicle stands on it); `ground_z_ned`, when given, replaces the map's ground height
        (a map without a ground keeps none)."""
        ncyl, nsph, pr = len(m.cyl_radius), len(m.sph_radius), m.prims
        k = np.broadcast_to(np.asarray(inflate_m, float), (ncyl + nsph + len(pr.kind),)) \
            if np.ndim(inflate_m) == 0 else np.asarray(inflate_m, float)
        if k.shape != (ncyl + nsph + len(pr.kind),) or not (np.all(np.isfinite(k)) and np.all(k >= 0.0)):
            raise ValueError("inflate_m must be a finite number >= 0, or one per obstacle "
                             f"(cylinders, spheres, prims: {ncyl + nsph + len(pr.kind)}), got {inflate_m!r}")
        kc, ks, kp = k[:ncyl], k[ncyl:ncyl + nsph], k[ncyl + nsph:]
        center, half, radius = pr.center.copy(), pr.half.copy(), pr.radius.copy()
        for p in PRIMITIVES.values():       # each primitive's `inflate` (conservative: docs/OBSTACLES.md)
            sel = pr.kind == p.kind
            if sel.any():
                center[sel], half[sel], radius[sel] = p.inflate(center[sel], pr.axes[sel], half[sel], radius[sel],
                                                                kp[sel])
        inflated = PrimArrays(pr.kind, center, pr.axes, half, radius, pr.label)
        return cls(m.cyl_point_ned, m.cyl_axis_ned, m.cyl_radius + kc, m.sph_center_ned,
                   m.sph_radius + ks, inflated, _ground(getattr(m, "ground_z_ned", None), ground_z_ned))

    @classmethod
    def empty(cls) -> "ObstacleSet":
        z = np.zeros((0, 3))
        return cls(z, z, np.zeros(0), z, np.zeros(0))

    def __repr__(self) -> str:
        return (f"ObstacleSet(cyl_point={self.cyl_point.tolist()}, cyl_axis={self.cyl_axis.tolist()}, "
                f"cyl_radius={self.cyl_radius.tolist()}, sph_center={self.sph_center.tolist()}, "
                f"sph_radius={self.sph_radius.tolist()})")

    def __len__(self) -> int:
        return len(self.cyl_radius) + len(self.sph_radius) + len(self.pr_kind)

    def nearby_prims(self, p_ned: np.ndarray, surface_range: float):
        """Indices (ascending) of the format-2 primitives (and the ground) whose law surface
        distance s is within `surface_range` of p, and those distances: (ip, s)."""
        return self.prim_index.query(p_ned, surface_range)

    def kernel_prims(self, ip, op: "ObstacleParams") -> tuple:
        """The primitives' arrays as `kernels.prim_kernel` takes them."""
        return (self.pr_kind, self.pr_center, self.pr_axes, self.pr_half, self.pr_radius,
                self.pr_offset, np.ascontiguousarray(ip, np.int64), ESCAPE_BIAS_NED, BOX_KAPPA,
                SURFACE_SPEED_MPS, float(op.kobs_prims))

    def nearby(self, p_ned: np.ndarray, surface_range: float):
        """Indices (ascending) of cylinders and spheres whose surface is within `surface_range`
        of p, and the surface distances of those: (ic, isp, c_cyl, c_sph).

        Through the spatial index (`spatial.py`): the cost grows with the obstacles near p, not
        with the map; the result is exactly `nearby_brute_force`'s."""
        return self.index.query(p_ned, surface_range)

    def nearby_brute_force(self, p_ned: np.ndarray, surface_range: float):
        """The reference of `nearby`: every obstacle tested (numpy)."""
        return brute_force_nearby(self.cyl_point, self.cyl_axis, self.cyl_radius, self.sph_center,
                                  self.sph_radius, np.asarray(p_ned, float), surface_range)


def _k2(rho: np.ndarray, r: np.ndarray, op: ObstacleParams) -> np.ndarray:
    """k2 = kobs S_kd(rd + r - rho - eps) / (rho - r), on jets; r constant."""
    arg = -rho.copy()
    arg[0] += op.rd + r - op.eps
    gap = rho.copy()
    gap[0] -= r
    return op.kobs * jmul(jsigmoid(arg, op.k_d), jrecip(gap))


def _k1(theta: np.ndarray, op: ObstacleParams) -> np.ndarray:
    """k1 = exp(katt (theta - 1))."""
    a = op.katt * theta
    a[0] -= op.katt
    return jexp(a)


def _ramp(speed: np.ndarray, delta: float) -> np.ndarray:
    """Quintic smoothstep of x = (|v| - delta)/delta on a jet: 0 for x <= 0, 1 for x >= 1, C2."""
    x = np.clip((speed[0] - delta) / delta, 0.0, 1.0)
    s = x**3 * (10.0 - 15.0 * x + 6.0 * x * x)
    ds = 30.0 * x * x * (x - 1.0) ** 2 / delta
    dds = 60.0 * x * (x - 1.0) * (2.0 * x - 1.0) / delta**2
    return jfun(speed, s, ds, dds)


def cylinder_terms(p_jet, v_jet, point, axis, radius, op: ObstacleParams, m_jet=None) -> np.ndarray:
    """Sum over cylinders of the jet of G_i p_dot. p_jet, v_jet: (3, 3); returns (3, 3).

    `m_jet` is the jet of the vector G multiplies (default v_jet). Passing [p', 0, 0], [0, p'', 0]
    or [0, 0, p(3)] isolates the three terms of Phi2: G'' p', 2 G' p'' and G p(3)."""
    m_jet = v_jet if m_jet is None else m_jet
    a = axis[None]                                          # (1, N, 3), constant
    vj = v_jet[:, None, :]                                  # (3, 1, 3)
    v = vj - np.sum(vj * a, axis=-1, keepdims=True) * a     # projected velocity (17)
    delta = -np.broadcast_to(p_jet[:, None, :], (3, len(radius), 3)).copy()
    delta[0] += point                                       # o - p
    d = delta - np.sum(delta * a, axis=-1, keepdims=True) * a   # (18)
    rho = jsqrt(jdot(d, d))                                 # (19)
    vv = jdot(v, v)
    vv[0] += op.lam ** 2
    theta = jmul(jdot(d, v), jrecip(jmul(rho, jsqrt(vv))))
    side = np.sum(a * jcross(v, d), axis=-1)               # a . (v x d); a is constant
    sigma = 2.0 * jsigmoid(side, op.k_e)
    sigma[0] -= 1.0                                         # E1, E3
    gain = jmul(jmul(_k1(theta, op), _k2(rho, radius, op)), sigma)
    axp = np.cross(a, m_jet[:, None, :])                    # a x p_dot (linear: per order)
    return jscale(gain, axp).sum(axis=1)


def sphere_terms(p_jet, v_jet, center, radius, op: ObstacleParams, m_jet=None) -> np.ndarray:
    """Sum over spheres of the jet of G_i p_dot (zero when |p_dot| <= delta: E4 hard switch,
    optionally smoothed by a ramp). `m_jet` as in cylinder_terms."""
    mj = np.broadcast_to((v_jet if m_jet is None else m_jet)[:, None, :], (3, len(radius), 3))
    vj = np.broadcast_to(v_jet[:, None, :], (3, len(radius), 3))
    d = -np.broadcast_to(p_jet[:, None, :], (3, len(radius), 3)).copy()
    d[0] += center                                          # o - p
    rho2 = jdot(d, d)
    rho = jsqrt(rho2)
    vv = jdot(vj, vj)
    dv = jdot(d, vj)
    theta = jmul(dv, jrecip(jmul(rho, jsqrt(vv))))
    nreg2 = (1.0 + op.kreg) * jmul(rho2, vv) - jmul(dv, dv)
    axis = jcross(vj, d)                                    # E1: v x d
    gain = jmul(jmul(_k1(theta, op), _k2(rho, radius, op)), jrecip(jsqrt(nreg2)))
    if op.sphere_ramp:
        gain = jmul(gain, _ramp(jsqrt(vv), op.delta))
    return jscale(gain, jcross(axis, mj)).sum(axis=1)


def gyro_terms(obs: ObstacleSet, p_ned, v_ned, a_ned, j_ned, op: ObstacleParams):
    """[Phi0, Phi1, Phi2] = [G p', d/dt (G p'), d2/dt2 (G p')] as a (3, 3) array, and the
    smallest surface distance among the obstacles in range (inf if none). Compiled kernel;
    `gyro_terms_reference` is the same computation in numpy.

    Raises InsideObstacleError when p is on or inside an obstacle in range.
    """
    ic, isp, ip, nearest = _in_range(obs, p_ned, op)
    if len(ic) == 0 and len(isp) == 0 and len(ip) == 0:
        return np.zeros((3, 3)), nearest
    phi = gyro_kernel(np.asarray(p_ned, float), np.asarray(v_ned, float), np.asarray(a_ned, float),
                      np.asarray(j_ned, float), obs.cyl_point, obs.cyl_axis, obs.cyl_radius, ic,
                      obs.sph_center, obs.sph_radius, isp,
                      bool(float(np.linalg.norm(v_ned)) > op.delta), op.kobs, op.katt, op.kreg,
                      op.lam, op.eps, op.k_d, op.k_e, op.rd, op.sphere_ramp, op.delta,
                      obs.kernel_prims(ip, op))
    return phi, nearest


def _in_range(obs: ObstacleSet, p_ned, op: ObstacleParams):
    """(ic, isp, ip, nearest): the obstacles in range and the nearest surface among them (the
    ground excluded: it is where the vehicle takes off from). Raises InsideObstacleError on or
    inside any of them (the law's ground plane included: it lies below the pad)."""
    ic, isp, c_cyl, c_sph = obs.nearby(p_ned, op.skip_distance)
    nearest = min(float(c_cyl.min()) if len(c_cyl) else np.inf,
                  float(c_sph.min()) if len(c_sph) else np.inf)
    ip = _NO_PRIMS
    if len(obs.pr_kind):
        ip, c_pr = obs.nearby_prims(p_ned, op.skip_distance)
        if len(ip):
            if not (float(c_pr.min()) > 0.0):
                k = int(np.argmin(c_pr))
                raise InsideObstacleError(f"position {np.asarray(p_ned).tolist()} is on or inside "
                                          f"{obs.pr_label[ip[k]]} (law surface distance {float(c_pr[k]):.3g} m)")
            counted = c_pr[obs.pr_counts[ip]]
            if len(counted):
                nearest = min(nearest, float(counted.min()))
    if not (nearest > 0.0):
        raise InsideObstacleError(f"position {np.asarray(p_ned).tolist()} is on or inside an "
                                  f"obstacle (surface distance {nearest:.3g} m)")
    return ic, isp, ip, nearest


_NO_PRIMS = np.zeros(0, np.int64)


def gyro_terms_reference(obs: ObstacleSet, p_ned, v_ned, a_ned, j_ned, op: ObstacleParams,
                         m_jet=None):
    """The numpy reference of `gyro_terms` (vectorized jets over the obstacles in range)."""
    phi = np.zeros((3, 3))
    ic, isp, ip, nearest = _in_range(obs, p_ned, op)
    if len(ic) == 0 and len(isp) == 0 and len(ip) == 0:
        return phi, nearest
    p_jet = np.stack([p_ned, v_ned, a_ned]).astype(float)
    v_jet = np.stack([v_ned, a_ned, j_ned]).astype(float)
    if len(ic):
        phi += cylinder_terms(p_jet, v_jet, obs.cyl_point[ic], obs.cyl_axis[ic], obs.cyl_radius[ic],
                              op, m_jet)
    if len(isp) and float(np.linalg.norm(v_ned)) > op.delta:
        phi += sphere_terms(p_jet, v_jet, obs.sph_center[isp], obs.sph_radius[isp], op, m_jet)
    if len(ip):
        phi += prims_reference(obs, ip, p_jet, v_jet, op, m_jet)
    return phi, nearest
