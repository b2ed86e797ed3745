"""The global route (offboard/route): collision-free on the map's exact geometry grown by the
margin (checked here with the map's own distances, not the planner's grid), near the shortest
path, `no_route` naming the narrowest passage, and the law flown along it by subgoals with V2
non-increasing between goal changes (in-process, the paper's plant and torque-level law)."""
import math
from pathlib import Path

import numpy as np
import pytest

from offboard.config import load_gains, load_map, load_scenario, load_vehicle
from offboard.control import LawParams, ObstacleSet
from offboard.inprocess import run
from offboard.mission.controller import fitted_margins
from offboard.mission.routing import NoRouteError, plan_for
from offboard.route import RouteFollower

CONFIGS = Path(__file__).resolve().parents[2] / "configs"


def _scenario(name):
    sc = load_scenario(CONFIGS / "scenarios" / f"{name}.yaml")
    m = sc.map.with_ground_default(9.81)
    return m, m.from_map_frame(sc.start_map), m.from_map_frame(sc.goal_map)


def _exact_route_clearance(m, wps, growth, step=0.02) -> float:
    """Smallest (exact distance to each obstacle - its growth) along the route, and the height
    above the ground: the independent check."""
    worst = math.inf
    for a, b in zip(wps[:-1], wps[1:]):
        n = max(2, int(np.ceil(np.linalg.norm(b - a) / step)))
        for t in np.linspace(0, 1, n):
            q = a + t * (b - a)
            worst = min(worst, float(np.min(m.clearances_ned(q) - growth)))
    return worst


@pytest.mark.parametrize("name", ["double_pillar", "wall_gap", "wall_square", "ceiling_room", "headon_trunk",
                                  "forest", "city"])
def test_route_is_collision_free_on_the_exact_geometry(name):
    m, s, g = _scenario(name)
    margin = 0.75 if name not in ("forest", "city") else 0.15
    route, plan_s = plan_for(m, margin, s, g)
    growth, _ = fitted_margins(m, margin, [s, g])
    assert np.allclose(route.waypoints_ned[0], s) and np.allclose(route.waypoints_ned[-1], g)
    assert _exact_route_clearance(m, route.waypoints_ned, growth) > 0.0
    if m.ground_z_ned is not None:     # above the route's floor (0.5 m) except at the two ends
        assert np.all(m.ground_z_ned - route.waypoints_ned[1:-1, 2] >= 0.5 - 1e-9)


def test_route_round_a_wall_is_near_the_shortest():
    """A wall 8 m wide and 4 m tall square across the way, under a 5 m ceiling so that the way is
    round one end: any path must pass beyond the grown end (x >= 4 + margin) or over the grown
    top, so |S C| + |C G| for the nearest such point C bounds the shortest from below."""
    import dataclasses
    m, s, g = _scenario("wall_square")
    margin = 0.75
    lo = np.array([-20.0, -20.0, -5.0])
    hi = np.array([20.0, 20.0, 0.0])
    from offboard.config.maps import bounds_prims
    walls, floor = bounds_prims(lo, hi)
    from offboard.geometry import PrimArrays
    m = dataclasses.replace(m, prims=PrimArrays.concat([m.prims, walls]), bounds_ned=np.stack([lo, hi]))
    route, _ = plan_for(m, margin, s, g)
    # the wall in NED: north -0.15..0.15, east -4..4; the way round is east or west of |east| = 4 + margin
    e_end = 4.0 + margin
    lower = min(math.hypot(e_end - s[1], 0.0 - s[0]) + math.hypot(e_end - g[1], g[0] - 0.0),
                math.hypot(-e_end - s[1], 0.0 - s[0]) + math.hypot(-e_end - g[1], g[0] - 0.0))
    assert route.length_m <= 1.25 * lower, (route.length_m, lower)


def test_no_route_names_the_narrowest_passage():
    m = load_map(CONFIGS / "worlds" / "grid_forest_1p5.json").with_ground_default(9.81)
    s, g = m.from_map_frame(m.start_map), m.from_map_frame(m.goal_map)
    with pytest.raises(NoRouteError) as err:
        plan_for(m, 0.75, s, g, hint="--clearance-margin M changes it")
    n = err.value.narrowest
    assert n["width_m"] == pytest.approx(1.5, abs=0.05)
    assert all(lbl.startswith("box blocks[") for lbl in n["between"]) and len(n["between"]) == 2
    assert 0.6 <= n["margin_that_fits_m"] < 0.75
    assert "1.50 m wide" in str(err.value) and "--clearance-margin" in str(err.value)
    route, _ = plan_for(m, 0.25, s, g)                  # the radius alone: it fits
    assert route.length_m > 0


def test_an_enclosed_goal_has_no_route_even_without_margin():
    import yaml

    from offboard.config.maps import parse_map
    doc = {"version": 2, "frame": "ENU", "ground": {"z": 0.0},
           "obstacles": [{"type": "box", "min": [4, -2, 0], "max": [4.3, 2, 4]}, {"type": "box", "min": [7.7, -2, 0], "max": [8, 2, 4]},
                         {"type": "box", "min": [4, -2, 0], "max": [8, -1.7, 4]}, {"type": "box", "min": [4, 1.7, 0], "max": [8, 2, 4]},
                         {"type": "box", "min": [4, -2, 3.7], "max": [8, 2, 4]}]}
    m = parse_map(yaml.safe_load(yaml.safe_dump(doc)), "<box>").with_ground_default(9.81)
    with pytest.raises(NoRouteError, match="none exists even with no margin"):
        plan_for(m, 0.25, m.from_map_frame(np.array([0.0, 0.0, 1.5])), m.from_map_frame(np.array([6.0, 0.0, 1.5])))


def test_the_law_flies_the_route_with_V2_non_increasing_between_goal_changes():
    """The paper's quadrotor and torque-level law, in-process (dt 0.5 ms), round the wall by the
    route's subgoals: V2 about each goal never rises while that goal holds, the goal moves
    forward finitely often, the flight reaches the final goal clear of the wall."""
    m, s, g = _scenario("wall_square")
    veh = load_vehicle(CONFIGS / "vehicles" / "paper_quadrotor.yaml")
    gains = load_gains(CONFIGS / "gains" / "forest_torque.yaml")
    P = LawParams.from_config(veh, gains)
    margin = veh.radius_m
    route, _ = plan_for(m, margin, s, g)
    growth, _ = fitted_margins(m, margin, [s, g])
    obs = ObstacleSet.from_map(m, inflate_m=growth)
    f = RouteFollower(route, obs, kp=gains.kp, L=gains.goal_saturation_m, kv=gains.kv, v_max=2.0)
    tr = run(s, g, P, obs, 0.0005, 80.0, pos_tol=0.2, vel_tol=0.1, goal_source=f.update, goal_every_s=0.1)
    assert tr.failure is None and tr.reached, tr.failure
    cuts = [0, *tr.goal_changes, len(tr.V2)]
    worst = 0.0
    for a, b in zip(cuts[:-1], cuts[1:]):
        seg = tr.V2[a:b]
        if len(seg) > 1:
            worst = max(worst, float(np.max(np.diff(seg) / np.maximum(1.0, np.abs(seg[:-1])))))
    assert worst <= 1e-9, worst                  # non-increasing between switches (to rounding)
    assert 0 < len(tr.goal_changes) < 1000
    assert min(float(m.clearance_ned(p)) for p in tr.p_ned[::50]) > 0.0


def test_off_centre_in_a_tight_gap_the_follower_still_aims_ahead():
    """The 2 m gap between two walls at the companion's PX4 margin (0.75 m): a vehicle 5 cm from
    the grown wall in the gap is inside the comfort band, so every segment from it starts
    there. The goal must stay ahead along the route (real PX4: with the comfort test alone it fell
    back to the route point beside the vehicle, which stopped in the gap and drifted to the margin),
    and a roof's edge (wall between vehicle and route ahead) must still block it."""
    m, s, g = _scenario("wall_gap")
    margin = 0.75
    route, _ = plan_for(m, margin, s, g)
    growth, _ = fitted_margins(m, margin, [s, g])
    obs = ObstacleSet.from_map(m, inflate_m=growth)
    gains = load_gains(CONFIGS / "gains" / "sih_rate.yaml")
    f = RouteFollower(route, obs, kp=gains.kp, L=gains.goal_saturation_m, kv=gains.kv, v_max=2.0,
                      v_min=gains.route_v_min_mps, c_v=gains.route_speed_per_m)
    wps = route.waypoints_ned
    # the route sample where the route is tightest: the gap
    k = int(np.argmin(f.clear))
    q, along = f.pts[k], f.pts[min(len(f.pts) - 1, k + 1)] - f.pts[max(0, k - 1)]
    from offboard.route.planner import law_clearance
    # the point off the centre line, across the route, 3-8 cm from the grown surfaces
    u = along / np.linalg.norm(along)
    offs = [q + r * (np.cos(a) * e1 + np.sin(a) * e2) for e1, e2 in [tuple(np.linalg.svd(u[None])[2][1:])]
            for r in np.arange(0.02, 0.6, 0.02) for a in np.linspace(0, 2 * np.pi, 24, endpoint=False)]
    near = [x for x in offs if 0.03 <= law_clearance(obs, x, 5.0) <= 0.08]
    assert near, "no point 3-8 cm from the grown surfaces beside the gap"
    p = near[0]
    assert law_clearance(obs, p, 5.0) < f.los_clear_m                   # inside the comfort band
    for x in f.pts[:k:4]:
        f.update(x)                                 # flown up to the gap along the route
    goal = f.update(p)
    ahead = float(np.dot(goal - p, along))
    assert ahead > 0.2, (goal, p)                   # aims forward along the gap, not beside the vehicle
    assert np.linalg.norm(goal - wps[-1]) < np.linalg.norm(p - wps[-1])


def test_the_200_m_city_has_a_route_near_the_straight_line():
    """Issue 18's planning benchmark (offboard.scenes.big_city: 200 x 200 x 30 m, 2.5 m doors), at
    the default margin: a route exists, is collision-free on the map's exact geometry, and is within
    1.25x of the straight line (a lower bound on the shortest path), though the grid is large
    enough for A*'s weighted heuristic. Its planning time is `offboard bench`'s figure."""
    from offboard import scenes
    from offboard.config.maps import parse_map
    m = parse_map(scenes.big_city(7), "<city>").with_ground_default(9.81)
    s = m.from_map_frame(np.array(scenes.BIG_CITY_START, float))
    g = m.from_map_frame(np.array(scenes.BIG_CITY_GOAL, float))
    route, _ = plan_for(m, 0.75, s, g)
    growth, _ = fitted_margins(m, 0.75, [s, g])
    assert route.length_m <= 1.25 * float(np.linalg.norm(g - s)), route.length_m
    assert _exact_route_clearance(m, route.waypoints_ned, growth, step=0.05) > 0.0
