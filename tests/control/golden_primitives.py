"""Golden values of everything the obstacle primitives feed (issue 19: the primitives' registry
must change no number): the map's exact distances, the law's inflated arrays, its steering jets
(compiled and numpy), torque and rate commands, the spatial indexes, an in-process flight, the
simulator's collision check, the viewer's meshes and the route's occupancy grid, on
tests/data/primitives/golden_map.yaml (every obstacle type).

`python -m tests.control.golden_primitives` rewrites tests/data/primitives/golden.npz (recorded on
main before the registry, 9cc7bf0); tests/control/test_primitives_golden.py compares bit for bit.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from offboard import geometry as geo
from offboard.config import load_map
from offboard.control import LawParams, ObstacleParams, ObstacleSet, rate_command, torque_command
from offboard.control.law import rate_command_reference, torque_command_reference
from offboard.control.obstacles import gyro_terms, gyro_terms_reference
from offboard.dynamics import so3_exp

HERE = Path(__file__).resolve().parents[1] / "data" / "primitives"
MAP = HERE / "golden_map.yaml"
GOLDEN = HERE / "golden.npz"
OP = ObstacleParams(kobs=1.5, katt=1.0, kreg=0.1, lam=0.1, delta=0.05, eps=0.5, k_d=10.0, k_e=5.0, rd=3.0)


def law_params(tilt=0.0):
    m = 0.5
    return LawParams(mass=m, J=np.array([0.003, 0.003, 0.005]), e=np.array([0.0, 0.0, -1.0]),
                     f0_ned=np.array([0.0, 0.0, m * 9.81]), c_drag=0.1, kp=0.3, goal_saturation_m=2.0, kv=0.8,
                     kz1=18.0, kz2=2.2, u_floor=0.2 * m * 9.81, observer_bw=0.0, f_hat_max=0.0, obstacle=OP,
                     tilt_max_rad=tilt)


def _states(obs, n, seed):
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        p = rng.uniform([-1.0, -6.0, -8.0], [21.0, 6.0, -0.3])
        ip, cp = obs.nearby_prims(p, 40.0)
        _, _, cc, cs = obs.nearby(p, 40.0)
        c = min([np.inf, *cc, *cs, *cp])
        if not 0.1 < c < 2.5:
            continue
        v = rng.normal(size=3)
        v *= rng.uniform(0.0 if len(out) % 7 == 0 else 0.3, 4.0) / np.linalg.norm(v)
        out.append((p, v, rng.normal(size=3), rng.normal(size=3), so3_exp(rng.normal(size=3) * 0.4),
                    rng.normal(size=3) * 0.5, rng.uniform(3.0, 7.0), rng.normal() * 2.0))
    return out


def compute() -> dict[str, np.ndarray]:
    m = load_map(MAP).with_ground_default(9.81)
    out: dict[str, np.ndarray] = {}
    rng = np.random.default_rng(3)
    pts = rng.uniform([-2.0, -8.0, -10.0], [22.0, 8.0, 0.5], size=(200, 3))
    out["clearances"] = np.array([m.clearances_ned(p) for p in pts])
    pr = m.prims
    out["prim_distances"] = np.array([geo.prim_distances(p, pr.kind, pr.center, pr.axes, pr.half, pr.radius)
                                      for p in pts])
    out["bounding_radius"] = geo.prim_bounding_radius(pr.kind, pr.half, pr.radius)
    out["kind"] = pr.kind.astype(float)
    out["center"], out["axes"], out["half"], out["radius"] = pr.center, pr.axes, pr.half, pr.radius
    obs = ObstacleSet.from_map(m, inflate_m=0.3)
    for name in ("pr_kind", "pr_center", "pr_axes", "pr_half", "pr_radius", "pr_offset"):
        out["law_" + name] = np.asarray(getattr(obs, name), float)
    near = []
    for p in pts:
        for s in (0.5, 3.0, 40.0):
            try:
                ip, cp = obs.nearby_prims(p, s)
                ipb, cpb = obs.prim_index.brute_force(p, s)
            except Exception:           # noqa: BLE001  (a point inside: recorded as nan)
                near.append(np.full(8, np.nan))
                continue
            near.append([len(ip), ip.sum(), cp.sum() if len(cp) else 0.0, cp.min() if len(cp) else np.inf,
                         len(ipb), ipb.sum(), cpb.sum() if len(cpb) else 0.0, s])
    out["nearby_prims"] = np.array(near)
    states = _states(obs, 40, 11)
    P = law_params()
    Pt = law_params(tilt=0.6)
    goal = np.array([20.0, 0.0, -2.0])
    g_c, g_r, tq, tq_r, rt, rt_r, rte = [], [], [], [], [], [], []
    for p, v, a, j, R, w, u, ud in states:
        phi, near_c = gyro_terms(obs, p, v, a, j, OP)
        phi_r, near_r = gyro_terms_reference(obs, p, v, a, j, OP)
        g_c.append(np.append(phi.ravel(), near_c))
        g_r.append(np.append(phi_r.ravel(), near_r))
        for fn, acc in ((torque_command, tq), (torque_command_reference, tq_r)):
            c = fn(p, v, R, w, u, ud, goal, P, obs)
            acc.append(np.concatenate([c.tau_frd, [c.u_ddot, c.V2, c.Vdot2, c.clearance], c.z1, c.z2]))
        for fn, acc, PP in ((rate_command, rt, P), (rate_command_reference, rt_r, P), (rate_command, rte, Pt)):
            c = fn(p, v, R, u, goal, PP, obs)
            acc.append(np.concatenate([c.omega_frd, [c.u_dot, c.V1, c.Vdot1, c.clearance, c.envelope],
                                       c.z1, c.g_d]))
    out["gyro"], out["gyro_ref"] = np.array(g_c), np.array(g_r)
    out["torque"], out["torque_ref"] = np.array(tq), np.array(tq_r)
    out["rate"], out["rate_ref"], out["rate_env"] = np.array(rt), np.array(rt_r), np.array(rte)
    out["flight"] = _flight(m, obs, P)
    out["world"] = _world(m, pts)
    out["meshes"] = _meshes(m)
    out["grid"] = _grid(m)
    return out


def _flight(m, obs, P):
    from offboard.inprocess import run
    tr = run(np.array([-0.5, 0.0, -2.0]), np.array([21.0, 0.0, -2.0]), P, obs, 0.002, 6.0)
    return np.concatenate([tr.p_ned[::50].ravel(), tr.tau_frd[::50].ravel(), tr.u[::50], tr.V2[::50],
                           [len(tr.t), float(tr.reached)]])


def _world(m, pts):
    from sim.world import World
    w = World(m, 0.25)
    rows = []
    for p in pts:
        c, i, label = w.clearance(p)
        rows.append([c, i, len(label)])
    return np.array(rows)


def _meshes(m):
    from offboard.viewer.meshes import finite_bounds, obstacle_meshes
    groups = obstacle_meshes(m, np.array([-5.0, -10.0, -1.0]), np.array([25.0, 10.0, 12.0]))
    parts = [np.array([len(groups)], float)]
    for g in groups:
        parts += [np.array([len(g.label), g.stride, g.opacity, len(g.faces)]), g.vertices.ravel(),
                  g.faces.ravel().astype(float)]
    lo, hi = finite_bounds(m)
    parts += [lo, hi]
    return np.concatenate(parts)


def _grid(m):
    from offboard.route.grid import build_grid, grid_extent
    lo, hi = grid_extent(m, np.array([[0.0, 0.0, -2.0], [20.0, 0.0, -2.0]]), 4.0, 3.0)
    n = len(m.clearances_ned(np.zeros(3)))
    g = build_grid(m, np.full(n, 0.3), lo, hi, 0.25, 0.3, 0.5)
    return np.concatenate([lo, hi, np.array(g.occ.shape, float), g.occ.ravel().astype(float)])


if __name__ == "__main__":
    np.savez_compressed(GOLDEN, **compute())
    print(f"wrote {GOLDEN}")
