"""Mesh pieces the primitives' viewer builders share (docs/VIEWER.md): `MeshGroup` (one triangle
template per kind, `stride` vertices per instance) and pure-geometry shapes. numpy only;
offboard/viewer/meshes.py draws the registered primitives with them.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class MeshGroup:
    label: str
    vertices: np.ndarray     # (n * stride, 3), map frame
    faces: np.ndarray        # (F, 3) vertex indices into one instance, 0..stride-1
    stride: int
    color: str
    opacity: float

    @property
    def instances(self) -> int:
        return len(self.vertices) // self.stride if self.stride else 0


def basis(axis: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    a = axis / np.linalg.norm(axis)
    n1 = np.cross(a, [1.0, 0.0, 0.0] if abs(a[0]) < 0.9 else [0.0, 1.0, 0.0])
    n1 /= np.linalg.norm(n1)
    return n1, np.cross(a, n1)


def uv_sphere(n_lon: int = 10, n_lat: int = 6) -> tuple[np.ndarray, np.ndarray]:
    """Unit sphere: vertices (2 poles + (n_lat-1) rings of n_lon) and triangles, outward."""
    rings = []
    for k in range(1, n_lat):
        th = np.pi * k / n_lat
        ph = 2 * np.pi * np.arange(n_lon) / n_lon
        rings.append(np.column_stack([np.sin(th) * np.cos(ph), np.sin(th) * np.sin(ph),
                                      np.full(n_lon, np.cos(th))]))
    v = np.vstack([[0.0, 0.0, 1.0], *rings, [0.0, 0.0, -1.0]])
    f = []
    south = len(v) - 1
    for j in range(n_lon):
        jn = (j + 1) % n_lon
        f.append((0, 1 + j, 1 + jn))
        for k in range(n_lat - 2):
            a, b = 1 + k * n_lon + j, 1 + k * n_lon + jn
            c, d = a + n_lon, b + n_lon
            f += [(a, c, b), (b, c, d)]
        last = 1 + (n_lat - 2) * n_lon
        f.append((last + j, south, last + jn))
    return v, np.array(f, dtype=int)


def tube(n: int = 16) -> np.ndarray:
    """Triangles of an open tube: ring 0 (vertices 0..n-1) to ring 1 (n..2n-1)."""
    f = []
    for j in range(n):
        jn = (j + 1) % n
        f += [(j, jn, n + j), (jn, n + jn, n + j)]
    return np.array(f, dtype=int)


def clip_line(o: np.ndarray, a: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> tuple[float, float] | None:
    """Parameter range [s0, s1] of the line o + s a inside the box [lo, hi] (slab method)."""
    s0, s1 = -np.inf, np.inf
    for k in range(3):
        if abs(a[k]) < 1e-12:
            if not lo[k] <= o[k] <= hi[k]:
                return None
            continue
        t0, t1 = sorted(((lo[k] - o[k]) / a[k], (hi[k] - o[k]) / a[k]))
        s0, s1 = max(s0, t0), min(s1, t1)
    return (float(s0), float(s1)) if s1 > s0 else None


def cylinder_segment(o, a, r, s0, s1, n: int = 16) -> np.ndarray:
    """2n vertices: the ring at o + s0 a, then the ring at o + s1 a."""
    a = np.asarray(a, float) / np.linalg.norm(a)
    n1, n2 = basis(a)
    ph = 2 * np.pi * np.arange(n) / n
    ring = r * (np.outer(np.cos(ph), n1) + np.outer(np.sin(ph), n2))
    return np.vstack([o + s0 * a + ring, o + s1 * a + ring])


FAN6 = np.array([(0, 1, 2), (0, 2, 3), (0, 3, 4), (0, 4, 5)])
CUBE = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
CUBE_FACES = np.array([(0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5), (0, 4, 5), (0, 5, 1),
                       (2, 3, 7), (2, 7, 6), (0, 2, 6), (0, 6, 4), (1, 5, 7), (1, 7, 3)])


def box_ned(m, lo, hi):
    a, b = m.from_map_frame(lo), m.from_map_frame(hi)
    return np.minimum(a, b), np.maximum(a, b)


def plane_patch(o, n, lo, hi) -> np.ndarray | None:
    """The plane through o with normal n cut to the box [lo, hi]: 6 vertices (a convex polygon,
    the last repeated when it has fewer), or None when the plane misses the box."""
    c = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
    s = (c - o) @ n
    pts = []
    for i in range(8):
        for j in range(i + 1, 8):
            if bin(i ^ j).count("1") == 1 and s[i] * s[j] <= 0 and s[i] != s[j]:
                pts.append(c[i] + (c[j] - c[i]) * s[i] / (s[i] - s[j]))
    if len(pts) < 3:
        return None
    p = np.unique(np.round(np.array(pts), 9), axis=0)
    if len(p) < 3:
        return None
    u, w = basis(n)
    ctr = p.mean(0)
    p = p[np.argsort(np.arctan2((p - ctr) @ w, (p - ctr) @ u))]
    return np.vstack([p, np.repeat(p[-1:], 6 - len(p), axis=0)])[:6]


def rounded_box(h, r, steps=(0.25, 0.6)) -> tuple[np.ndarray, np.ndarray]:
    """Local vertices and triangles of {x : dist(x, box of half-extents h) = r} (r > 0): a grid on
    the cube of half-extents h + r, each point moved to the box's closest point plus r along the
    way back out. Exact on the surface; faces, rounded edges and corners (a capsule: h = (0,0,L/2))."""
    h = np.asarray(h, float)
    verts, faces = [], []
    for k in range(3):                  # the two faces normal to axis k
        i, j = [a for a in range(3) if a != k]
        gi = grid_steps(h[i], r, steps)
        gj = grid_steps(h[j], r, steps)
        for sgn in (-1.0, 1.0):
            base = len(verts)
            for a in gi:
                for b in gj:
                    q = np.zeros(3)
                    q[i], q[j], q[k] = a, b, sgn * (h[k] + r)
                    cl = np.clip(q, -h, h)
                    d = q - cl
                    verts.append(cl + r * d / np.linalg.norm(d))
            nb = len(gj)
            for a in range(len(gi) - 1):
                for b in range(nb - 1):
                    v0 = base + a * nb + b
                    faces += [(v0, v0 + nb, v0 + 1), (v0 + 1, v0 + nb, v0 + nb + 1)]
    return np.array(verts), np.array(faces, dtype=int)


def grid_steps(h: float, r: float, steps) -> np.ndarray:
    out = [-(h + r)] + [-(h + s * r) for s in reversed(steps)] + [-h, h] + [h + s * r for s in steps] + [h + r]
    return np.array(out)
