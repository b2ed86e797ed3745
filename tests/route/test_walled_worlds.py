"""Issue 18's walled worlds: a U-trap, a courtyard, rooms joined by doors, a corridor with a turn,
a city block, RotorPy's maze. The bare law stalls or hits (shown once, in the U-trap); routed, the
companion reaches every goal through the bundled simulator with its estimator (0 collisions in
the simulator's truth, clearance above the radius on the map's own geometry), and the torque-level
law reaches every goal in-process; the route is within 1.25x of the shortest path at the same
margin, computed independently on a finer grid."""
from __future__ import annotations

import heapq
import math
from pathlib import Path

import numpy as np
import pytest

from offboard.config import load_gains, load_map, load_scenario, load_vehicle
from offboard.control import LawParams, ObstacleSet
from offboard.inprocess import run
from offboard.mission.controller import fitted_margins
from offboard.mission.routing import plan_for
from offboard.route import RouteFollower

from ..envelope.test_scenes import VEHICLE, fly, truth_arrays

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
WORLDS = ["u_trap", "courtyard", "rooms_doors", "corridor_turn", "city_block"]


def _world(name):
    if name == "maze":
        m = load_map(CONFIGS / "worlds" / "maze.json").with_ground_default(9.81)
        return m, m.from_map_frame(m.start_map), m.from_map_frame(m.goal_map)
    sc = load_scenario(CONFIGS / "scenarios" / f"{name}.yaml")
    m = sc.map.with_ground_default(9.81)
    return m, m.from_map_frame(sc.start_map), m.from_map_frame(sc.goal_map)


@pytest.mark.slow
@pytest.mark.parametrize("name", WORLDS + ["maze"])
def test_routed_companion_reaches_the_goal(tmp_path, name):
    args = ["--map", str(CONFIGS / "worlds" / "maze.json")] if name == "maze" else ["--scenario", name]
    rc, s, rows, _ = fly(tmp_path, *args, "--t-max", "150", timeout=400)
    assert rc == 0 and s["reached"], s["reason"]
    assert s["sim"]["collisions"] == 0 and s["sim"]["ground_strikes"] == 0
    assert s["rate_saturated_ticks"] == 0, s["rate_saturated_ticks"]
    m, _, _ = _world(name)
    p, _, mode = truth_arrays(rows)
    air = np.flatnonzero((mode == "OFFBOARD") & (p[:, 2] < p[0, 2] - 0.3))
    assert min(m.clearance_ned(x) for x in p[air][::4]) > VEHICLE.radius_m


@pytest.mark.slow
def test_the_bare_law_is_trapped_in_the_u(tmp_path):
    rc, s, _, _ = fly(tmp_path, "--scenario", "u_trap", "--no-route", "--t-max", "45")
    assert rc != 0 and not s["reached"], s
    assert s["outcome"] in ("clearance_below_margin", "envelope_exceeded", "timeout", "crashed", "stalled"), s["outcome"]


@pytest.mark.parametrize("name", WORLDS + ["maze"])
def test_the_torque_level_law_flies_the_route_in_process(name):
    m, s, g = _world(name)
    veh = load_vehicle(CONFIGS / "vehicles" / "paper_quadrotor.yaml")
    gains = load_gains(CONFIGS / "gains" / "forest_torque.yaml")
    margin = veh.radius_m
    route, _ = plan_for(m, margin, s, g)
    growth, _ = fitted_margins(m, margin, [s, g])
    obs = ObstacleSet.from_map(m, inflate_m=growth)
    f = RouteFollower(route, obs, kp=gains.kp, L=gains.goal_saturation_m, kv=gains.kv, v_max=2.0)
    tr = run(s, g, LawParams.from_config(veh, gains), obs, 0.001, 150.0, pos_tol=0.3, vel_tol=0.2,
             goal_source=f.update, goal_every_s=0.1)
    assert tr.failure is None and tr.reached, (tr.failure, tr.p_ned[-1])
    assert min(float(m.clearance_ned(p)) for p in tr.p_ned[::100]) > 0.0


def _shortest_2d(m, growth, s, g, z, h=0.1):
    """Shortest path length from s to g at height z (NED), on a 2-D grid of h with 16 neighbours,
    free where every obstacle's exact distance exceeds its growth: Dijkstra, written here
    independently of offboard.route."""
    pts = np.array([s[:2], g[:2]])
    lo, hi = pts.min(axis=0) - 12.0, pts.max(axis=0) + 12.0
    if m.bounds_ned is not None:
        lo, hi = np.maximum(lo, m.bounds_ned[0][:2]), np.minimum(hi, m.bounds_ned[1][:2])
    nx, ny = int((hi[0] - lo[0]) / h) + 1, int((hi[1] - lo[1]) / h) + 1
    free = np.zeros((nx, ny), bool)
    for i in range(nx):
        for j in range(ny):
            q = np.array([lo[0] + i * h, lo[1] + j * h, z])
            free[i, j] = bool(np.all(m.clearances_ned(q) > growth))
    steps = [(a, b) for a in range(-2, 3) for b in range(-2, 3) if (a, b) != (0, 0) and math.gcd(abs(a), abs(b)) == 1]
    si = (int(round((s[0] - lo[0]) / h)), int(round((s[1] - lo[1]) / h)))
    gi = (int(round((g[0] - lo[0]) / h)), int(round((g[1] - lo[1]) / h)))
    dist = {si: 0.0}
    heap = [(0.0, si)]
    while heap:
        d, (i, j) = heapq.heappop(heap)
        if (i, j) == gi:
            return d * h
        if d > dist.get((i, j), math.inf):
            continue
        for a, b in steps:
            u, v = i + a, j + b
            if 0 <= u < nx and 0 <= v < ny and free[u, v]:
                if abs(a) == 2 or abs(b) == 2:           # the knight's move must not jump a wall
                    if not (free[i + a // 2 if abs(a) == 2 else i, j + b // 2 if abs(b) == 2 else j]):
                        continue
                nd = d + math.hypot(a, b)
                if nd < dist.get((u, v), math.inf):
                    dist[(u, v)] = nd
                    heapq.heappush(heap, (nd, (u, v)))
    return math.inf


@pytest.mark.slow
@pytest.mark.parametrize("name", ["u_trap", "courtyard", "rooms_doors", "corridor_turn"])
def test_route_length_is_within_a_quarter_of_the_shortest(name):
    """These worlds have a ceiling (or the U's roof and a low limit) and start and goal at the same
    height, so the shortest way is level: its length on a 0.1 m 16-neighbour grid (within ~3 % of
    the true shortest, from above) bounds the route's."""
    m, s, g = _world(name)
    margin = 0.75
    route, _ = plan_for(m, margin, s, g)
    growth, _ = fitted_margins(m, margin, [s, g])
    ref = _shortest_2d(m, growth, s, g, float(s[2]))
    assert math.isfinite(ref)
    assert route.length_m <= 1.25 * ref, (route.length_m, ref)
