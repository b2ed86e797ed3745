"""A dummy obstacle primitive for tests/control/test_primitive_registry.py: an axis-aligned cube
(map type `cube`: centre, edge), kind 7. Everything it needs is in this module; it is added with
one line, `offboard.primitives.registry.register(cube.PRIMITIVE)`, and nothing else is edited.

Its law surface is the cube's circumscribed ball (s = |p - c| - sqrt(3) e / 2: smooth, and a lower
bound of the cube's distance, as the law needs); its exact distance and collision are the cube's.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from offboard import frames
from offboard.primitives.arrays import PrimArrays, prim
from offboard.primitives.common import type_param, vec_param
from offboard.primitives.jets import jdot, jrecip, jscale, jsqrt
from offboard.primitives.kjets import dot, scl, srecip, ssqrt, sub, svmul, vdot
from offboard.primitives.mesh import CUBE, CUBE_FACES, MeshGroup
from offboard.primitives.spec import Primitive
from offboard.tables import Param, Table

KIND = 7


@njit(cache=True)
def distance(p, o, A, h, r):
    q0, q1, q2 = abs(p[0] - o[0]) - h[0], abs(p[1] - o[1]) - h[0], abs(p[2] - o[2]) - h[0]
    m0, m1, m2 = max(q0, 0.0), max(q1, 0.0), max(q2, 0.0)
    return math.sqrt(m0 * m0 + m1 * m1 + m2 * m2) + min(max(q0, max(q1, q2)), 0.0) - r


@njit(cache=True)
def law_surface(P, c, A, h, r, off, kappa):
    d = (sub(c, P[0]), scl(-1.0, P[1]), scl(-1.0, P[2]))         # c - p, per order
    rho = ssqrt(vdot(d, d))
    s = (rho[0] - (math.sqrt(3.0) * h[0] + r), rho[1], rho[2])
    return s, svmul(srecip(rho), d)                               # (c - p) / |c - p|: toward the ball


@njit(cache=True)
def law_distance(p, c, A, h, r, off, kappa):
    d = sub((c[0], c[1], c[2]), (p[0], p[1], p[2]))
    return math.sqrt(dot(d, d)) - (math.sqrt(3.0) * h[0] + r)


def law_surface_ref(p_jet, center, axes, half, radius, offset, kappa):
    d = -np.broadcast_to(p_jet[:, None, :], (3, len(radius), 3)).copy()
    d[0] += center
    rho = jsqrt(jdot(d, d))
    s = rho.copy()
    s[0] -= np.sqrt(3.0) * half[:, 0] + radius
    return s, jscale(jrecip(rho), d)


def inflate(center, axes, half, radius, k):
    return center, half, radius + k


def bounding_radius(half, radius):
    return np.sqrt(3.0) * half[:, 0] + radius


TABLE = Table("obstacle cube", "Axis-aligned cube (a test's dummy primitive).", (
    type_param("cube"), vec_param("center", "centre"), Param("edge", "float", "m", "edge length", min=0.0, gt=True)))


def parse(f, frame, label) -> PrimArrays:
    e = TABLE.get(f, "edge")
    return prim(KIND, frames.map_to_ned(TABLE.get(f, "center"), frame), np.eye(3), [0.5 * e] * 3, 0.0, label)


def mesh(m, idx, lo, hi):
    pr = m.prims
    v = [pr.center[i] + CUBE * pr.half[i] for i in idx]
    return MeshGroup("cubes", m.to_map_frame(np.vstack(v)), CUBE_FACES, 8, "#aa3355", 0.9)


PRIMITIVE = Primitive(name="cube", kind=KIND, doc=__doc__, distance=distance, law_surface=law_surface,
                      law_distance=law_distance, law_surface_ref=law_surface_ref, inflate=inflate,
                      bounding_radius=bounding_radius, schemas=((TABLE, parse),), mesh=mesh)
