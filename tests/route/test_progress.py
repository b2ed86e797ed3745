"""Stall detection (offboard/mission/progress.py) and replanning round a marked region."""
import numpy as np

from offboard.config import load_scenario
from offboard.mission.progress import ProgressMonitor
from offboard.mission.routing import plan_for

from .test_route import CONFIGS


def test_steady_progress_is_never_a_stall():
    m = ProgressMonitor()
    for k in range(400):                       # 0.3 m/s, the slowest the route follower settles at
        assert not m.update(0.1 * k, 30.0 - 0.03 * k, 0.5)


def test_no_progress_for_the_window_is_a_stall():
    m = ProgressMonitor(window_s=8.0, min_progress_m=0.5)
    stalled = [m.update(0.1 * k, 10.0 - 0.001 * k, 0.5) for k in range(120)]
    assert not any(stalled[:80]) and all(stalled[81:])


def test_near_the_goal_it_takes_a_tenth_of_the_distance_in_the_window():
    m = ProgressMonitor()
    # an exponential approach (time constant 3 s) from 1.9 m: never a stall, down to the tolerance
    assert not any(m.update(0.1 * k, 1.9 * np.exp(-0.1 * k / 3.0), 0.5) for k in range(200))
    m.reset()
    assert any(m.update(0.1 * k, 1.5 - 0.001 * k, 0.5) for k in range(200))     # creeping: 0.08 m in 8 s


def test_within_the_tolerance_is_never_a_stall():
    m = ProgressMonitor()
    assert not any(m.update(0.1 * k, 0.4, 0.5) for k in range(200))


def test_hovering_at_the_goal_with_a_zero_tolerance_is_not_a_stall():
    """A tolerance of 0 (criteria that are never met): the vehicle hovers a few mm off the goal and
    waits for the time limit; 0.15 m off it with no progress is still a stall."""
    m = ProgressMonitor()
    rng = np.random.default_rng(0)
    assert not any(m.update(0.1 * k, 0.004 + 0.002 * rng.random(), 0.0) for k in range(300))
    m.reset()
    assert any(m.update(0.1 * k, 0.15, 0.0) for k in range(300))


def test_replanning_round_a_marked_region_takes_the_other_way():
    """The U-trap: the route goes round one side of the U; mark that side as a stall region and
    the route must go round the other; with both sides marked there is no way."""
    sc = load_scenario(CONFIGS / "scenarios" / "u_trap.yaml")
    m = sc.map.with_ground_default(9.81)
    s, g = m.from_map_frame(sc.start_map), m.from_map_frame(sc.goal_map)
    r0, _ = plan_for(m, 0.75, s, g)
    side = float(np.sign(np.mean(r0.waypoints_ned[1:-1, 1])))      # NED east: the U's east or west side
    mark = np.array([4.0, 4.5 * side, -1.5])                       # beside the U, half way along it
    r1, _ = plan_for(m, 0.75, s, g, avoid=[(mark, 3.0)])
    assert np.sign(np.mean(r1.waypoints_ned[1:-1, 1])) == -side
    other = mark * np.array([1.0, -1.0, 1.0])
    r2, _ = plan_for(m, 0.75, s, g, avoid=[(mark, 3.0), (other, 3.0)])      # both marked: wider round
    for a, b in zip(r2.waypoints_ned[:-1], r2.waypoints_ned[1:]):
        for t in np.linspace(0, 1, 200):
            q = a + t * (b - a)
            assert min(np.linalg.norm(q - mark), np.linalg.norm(q - other)) > 3.0 - 0.3   # a voxel's reach


def test_a_replan_from_inside_the_marked_region_leads_out_of_it():
    """After a stall the mission marks a 1.5 m region 1 m ahead on the route and replans from where
    the vehicle is: inside it, where no line on the route's grid is clear. The follower then aims
    along the new route to its first sample out of the region; before, its subgoal stayed at the
    route's start (the vehicle's place) and the flight stalled again (sensing study, forest 31).
    A point mass flown at 1 m/s toward the subgoal leaves the region and makes progress."""
    from offboard.control import ObstacleSet
    from offboard.mission.controller import fitted_margins
    from offboard.route import RouteFollower
    sc = load_scenario(CONFIGS / "scenarios" / "u_trap.yaml")
    m = sc.map.with_ground_default(9.81)
    s, g = m.from_map_frame(sc.start_map), m.from_map_frame(sc.goal_map)
    growth, _ = fitted_margins(m, 0.75, [s, g])
    obs = ObstacleSet.from_map(m, inflate_m=growth)
    r0, _ = plan_for(m, 0.75, s, g)
    mark = RouteFollower(r0, obs, kp=1.0, L=4.0, kv=2.0).ahead_ned(1.0)
    r1, _ = plan_for(m, 0.75, s, g, avoid=[(mark, 1.5)])
    f = RouteFollower(r1, obs, kp=1.0, L=4.0, kv=2.0)
    assert f._blocked_at(s) and np.linalg.norm(s - mark) < 1.5      # the vehicle starts inside
    p, rem0 = np.array(s, float), None
    for _ in range(60):                                             # 6 s
        goal = f.update(p)
        rem0 = f.remaining_m if rem0 is None else rem0
        d = goal - p
        if np.linalg.norm(d) > 1e-9:
            p = p + 0.1 * d / max(1.0, np.linalg.norm(d))
    assert np.linalg.norm(p - mark) > 1.5 and f.i_g > 0
    assert rem0 - f.remaining_m > 2.0, (rem0, f.remaining_m)


def _stalling_mission(sensing: bool, closes_the_way: bool):
    """What Mission._stalled reads, at a stall 10 m from the goal: `replan` finds no route round
    the newly marked region when `closes_the_way` (a corridor), and one without it."""
    from types import SimpleNamespace

    from offboard.mission.runner import Mission
    from offboard.route import NoRouteError

    class Progress:
        min_progress_m, window_s = 0.5, 8.0

        def update(self, t, remaining, tol):
            return True                            # a stall at every check

        def reset(self):
            pass

    f = SimpleNamespace(follower=SimpleNamespace(remaining_m=10.0, ahead_ned=lambda d: np.array([1.0, 0.0, -1.5]),
                                                 route=SimpleNamespace(waypoints_ned=[0, 1], length_m=10.0)),
                        progress=Progress(), cfg=SimpleNamespace(pos_tol_m=0.5), goal_ned=np.array([10.0, 0.0, -1.5]),
                        map=SimpleNamespace(to_map_frame=lambda p: p), report=SimpleNamespace(stalls=[], replans=0),
                        onboard=object() if sensing else None, _avoid=[], aborted=[], _t_route=0.0, events=[])
    for k in ("MAX_REPLANS", "MAX_REPLANS_SENSING", "STALL_REGION_M"):
        setattr(f, k, getattr(Mission, k))
    f.mission_t = lambda: 0.0
    f.log = lambda event, **kw: f.events.append(event)
    f._abort_with_hold = lambda outcome, why: f.aborted.append((outcome.value, why))

    f._route_map = lambda s: None

    def replan(p, avoid, obstacle_map=None):
        if closes_the_way and avoid:
            raise NoRouteError("no collision-free route on the 0.25 m grid (3 voxels searched)")
        return SimpleNamespace(remaining_m=10.0, ahead_ned=lambda d: np.array([1.0, 0.0, -1.5]),
                               route=SimpleNamespace(waypoints_ned=[0, 1, 2], length_m=11.0))
    f.replan = replan
    return f


def test_a_sensing_stall_whose_marked_region_closes_the_way_replans_on_what_is_seen():
    """Mission._stalled: the region marked after a stall (1.5 m) can close a corridor, the one way
    seen; a sensing flight then replans on what it has seen since, without that region (and
    stalls up to MAX_REPLANS_SENSING times); a map's flight, which has learnt nothing new, stops."""
    from offboard.mission.runner import Mission
    s = type("S", (), {"has_position": True, "p_ned": np.zeros(3)})()
    f = _stalling_mission(sensing=True, closes_the_way=True)
    assert Mission._stalled(f, s) is False and not f.aborted
    assert f.report.replans == 1 and f._avoid == [] and len(f.follower.route.waypoints_ned) == 3
    for _ in range(Mission.MAX_REPLANS_SENSING - 1):
        assert Mission._stalled(f, s) is False
    assert Mission._stalled(f, s) is True and f.aborted[-1][0] == "stalled"
    assert f.report.replans == Mission.MAX_REPLANS_SENSING > Mission.MAX_REPLANS
    m = _stalling_mission(sensing=False, closes_the_way=True)
    assert Mission._stalled(m, s) is True and "no route round it" in m.aborted[-1][1]
    m = _stalling_mission(sensing=False, closes_the_way=False)
    assert [Mission._stalled(m, s) for _ in range(Mission.MAX_REPLANS + 1)] == [False] * Mission.MAX_REPLANS + [True]
