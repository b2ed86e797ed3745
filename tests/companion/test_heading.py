"""The heading error from the returns (offboard/sense/heading.py): a static world seen with the
estimate's heading off by e looks rotated about the sensor, and the correction that makes the
captures of the last seconds agree is -e, observed through the displacement flown."""
import math
from types import SimpleNamespace

import numpy as np
import pytest

from offboard import frames
from offboard.sense.heading import HeadingCorrection, rot_z

R_TRUNK = 0.25


def _trunks(seed):
    rng = np.random.default_rng(seed)
    t = np.column_stack([rng.uniform(2.0, 30.0, 25), rng.uniform(-5.0, 5.0, 25)])
    return t[np.abs(t[:, 1]) > 0.8]


def _scan_ranges(p_ned, R_true, trunks, max_m=12.0):
    """72 bins of 5 deg from the true pose: each bin's range to the nearest trunk (exact: the ray's
    horizontal part against the circles) or the ground (NED z = 0), inf beyond max_m."""
    b = np.radians(5.0 * np.arange(72))
    d = np.stack([np.cos(b), np.sin(b), np.zeros_like(b)], -1) @ R_true.T        # (72, 3) NED
    hz = np.hypot(d[:, 0], d[:, 1])
    u = d[:, :2] / hz[:, None]
    c = trunks[None, :, :] - p_ned[None, None, :2]                               # (72, T, 2)
    along = np.einsum("bk,btk->bt", u, c)
    miss2 = np.einsum("btk,btk->bt", c, c) - along ** 2
    inside = (along > 0) & (miss2 < R_TRUNK ** 2)
    r = np.where(inside, (along - np.sqrt(np.maximum(R_TRUNK ** 2 - miss2, 0.0))) / hz[:, None], np.inf).min(1)
    ground = np.where(d[:, 2] > 1e-9, -p_ned[2] / np.where(d[:, 2] > 1e-9, d[:, 2], 1.0), np.inf)
    r = np.minimum(r, ground)
    return b, np.where(r <= max_m, r, np.inf)


def _flight(err_rad, seed=0, n=200, speed_mps=1.5, noise=0.01):
    """(HeadingCorrection after a 10 Hz flight, returns placed with the estimate's heading)."""
    rng = np.random.default_rng(seed + 100)
    trunks = _trunks(seed)
    hc = HeadingCorrection()
    for k in range(n):
        t = 0.1 * k
        p = np.array([0.1 * speed_mps * k, 0.6 * math.sin(0.3 * t), -2.0])
        R_true = frames.rot_from_euler(0.0, math.radians(10.0) * math.sin(math.pi * t), 0.3 * math.sin(0.2 * t))
        R_est = rot_z(err_rad) @ R_true                  # the estimate's heading off by err
        b, r = _scan_ranges(p, R_true, trunks)
        hit = np.isfinite(r)
        pts = p + (r[hit] * (1.0 + noise * rng.standard_normal(hit.sum())))[:, None] * \
            (np.stack([np.cos(b), np.sin(b), np.zeros_like(b)], -1)[hit] @ R_est.T)
        hc.add(t, p, pts[pts[:, 2] < -0.25])             # the ground's returns are told apart before
        hc.update(t)
    return hc


@pytest.mark.parametrize("err_deg", [-15.0, -4.0, 0.0, 9.5, 20.0])
def test_the_correction_is_the_heading_error_seen_through_the_displacement(err_deg):
    hc = _flight(math.radians(err_deg))
    assert hc.counts["estimates"] >= 20
    assert abs(math.degrees(hc.d_rad) + err_deg) < 1.0, (math.degrees(hc.d_rad), hc.counts)


def test_hovering_gives_no_evidence_and_keeps_the_correction():
    """Rotation about the sensor is unobservable without displacement: no estimate."""
    hc = _flight(math.radians(9.5), speed_mps=0.0, n=80)
    assert hc.d_rad == 0.0 and hc.counts["estimates"] == 0 and hc.counts["no_baseline"] > 0


def test_nothing_seen_gives_no_evidence():
    hc = HeadingCorrection()
    for k in range(100):
        t = 0.1 * k
        hc.add(t, np.array([0.2 * k, 0.0, -2.0]), np.zeros((0, 3)))
        hc.update(t)
    assert hc.d_rad == 0.0 and hc.counts["estimates"] == 0 and hc.counts["too_few"] > 0


def test_the_correction_stays_within_its_span():
    hc = HeadingCorrection(span_deg=10.0)
    hc.add(0.0, np.zeros(3), np.array([[3.0, 0.0, 0.0]]))
    assert hc.estimate() is None                          # too few points: never a guess
    h2 = _flight(math.radians(20.0))
    assert abs(h2.d_rad) <= math.radians(25.0)


def test_the_onboard_map_places_a_trunk_where_it_is_with_the_heading_9_5_deg_off():
    """The planar map with the correction: after 6.4 m flown at a trunk with the estimate's heading
    9.5 deg off, the boxes the law flies on are about the trunk where it truly is (without the
    correction they are where the rotated scans put it, 1.2 m away at 7 m range)."""
    from offboard.config.maps import empty_map
    from offboard.sense.onboard import OnboardMap
    from offboard.sense.stream import PlanarScan
    from tests.companion.test_sensing import _Scans as Scans
    trunks, err = _trunks(3), math.radians(9.5)
    boxes = {}
    for corrected in (True, False):
        src = Scans()
        ob = OnboardMap(src, empty_map("NED").with_ground_default(9.81), every_s=0.0, extrude=True,
                        heading=HeadingCorrection() if corrected else None)
        for k in range(120):
            t = 1.0 + 0.1 * k
            p = np.array([0.15 * k, 0.0, -2.0])
            R_true = frames.rot_from_euler(0.0, math.radians(8.0) * math.sin(math.pi * t), 0.0)
            q_est = frames.rot_to_quat(rot_z(err) @ R_true)
            b, r = _scan_ranges(p, R_true, trunks)
            src.queue.append(("planar", PlanarScan(t, "body_frd", b, r, 0.2, 12.0)))
            m = ob.tick(SimpleNamespace(has_position=True, has_attitude=True, t_pos_vehicle=t, p_ned=p, q_wxyz=q_est))
        boxes[corrected] = m.prims
        if corrected:
            assert abs(math.degrees(ob.heading.d_rad) + 9.5) < 1.0
            assert ob.summary()["heading"]["estimates"] > 10

    def worst_centre_error(prims):
        """Each box's centre to the nearest true trunk's axis, less the trunk's radius."""
        c = prims.center[:, :2]
        return float(np.max(np.min(np.linalg.norm(c[:, None] - trunks[None], axis=2), axis=1)))

    assert len(boxes[True]) >= 3
    assert worst_centre_error(boxes[True]) < 0.4, boxes[True].center
    assert worst_centre_error(boxes[False]) > 0.6


def _mission_with_camera(vox=None):
    """What Mission._view_cap reads: the camera's view (87 x 58 deg), the on-board voxel map and
    the vehicle's radius (0.25 m)."""
    from offboard.mission.runner import Mission
    m = SimpleNamespace(onboard=SimpleNamespace(camera_hfov_rad=math.radians(87.0),
                                                camera_vfov_rad=math.radians(58.0), vox=vox),
                        ctl=SimpleNamespace(vehicle=SimpleNamespace(radius_m=0.25)),
                        view_ticks={"outside": 0, "capped": 0})
    m._unseen_ahead = lambda s, v: Mission._unseen_ahead(m, s, v)
    return m


def test_moving_outside_the_cameras_view_into_unknown_space_caps_the_routes_speed():
    """Mission._view_cap: the velocity within the camera's view (the body's x axis, 87 x 58 deg) or
    near it is not capped; well outside it (sideways, backwards, climbing steeply: past a
    half-angle by 30 deg) into space the map has not seen it is held to VIEW_CRAWL_MPS; slower
    than that, or before a frame, no cap. The follower takes it as v_cap."""
    from offboard.mission.runner import VIEW_CRAWL_MPS, Mission
    from offboard.sense.voxmap import VoxelMap
    yaw = math.radians(30.0)
    vox = VoxelMap(0.2)
    vox.recentre(np.zeros(3))              # a map that has seen nothing yet

    def cap(v_ned, m=None):
        m = m or _mission_with_camera(vox)
        s = SimpleNamespace(v_ned=np.array(v_ned, float), has_attitude=True, has_position=True,
                            p_ned=np.zeros(3), t_pos_vehicle=10.0,
                            q_wxyz=frames.rot_to_quat(frames.rot_from_euler(0.0, 0.0, yaw)))
        return Mission._view_cap(m, s)

    ahead = [math.cos(yaw), math.sin(yaw), 0.0]
    assert cap([1.5 * x for x in ahead]) == math.inf
    side = [-math.sin(yaw), math.cos(yaw), 0.0]                   # 90 deg off the nose
    assert cap([1.5 * x for x in side]) == VIEW_CRAWL_MPS
    assert cap([-1.5 * x for x in ahead]) == VIEW_CRAWL_MPS       # backwards
    assert cap([0.4 * ahead[0], 0.4 * ahead[1], -1.0]) == VIEW_CRAWL_MPS   # climbing 68 deg up
    assert cap([0.9 * ahead[0], 0.9 * ahead[1], -0.8]) == math.inf        # 42 deg up: near the view
    assert cap([1.2 * ahead[0], 1.2 * ahead[1], -0.5]) == math.inf        # 23 deg up: in view
    assert cap([0.3 * x for x in side]) == math.inf               # a crawl already
    no_frame = _mission_with_camera(vox)
    no_frame.onboard.camera_hfov_rad = no_frame.onboard.camera_vfov_rad = None
    assert cap([1.5 * x for x in side], no_frame) == math.inf
    # the camera looked along the side earlier (rays from 0.5 m behind to 4 m out, a fan 4 m wide
    # and high there): flying there is flying into seen space, not capped; backwards still is
    u, n = np.array(side), np.array([math.cos(yaw), math.sin(yaw), 0.0])
    ends = np.array([4.0 * u + a * n + [0.0, 0.0, c] for a in np.linspace(-2.0, 2.0, 41)
                     for c in np.linspace(-2.0, 2.0, 41)])
    vox.carve(-0.5 * u, ends, 9.0, stop_short_m=0.2)
    assert cap([1.5 * x for x in side]) == math.inf
    assert cap([-1.5 * x for x in ahead]) == VIEW_CRAWL_MPS
    # ... unless what it saw there is now occupied: known, so the law steers round it (no cap)
    assert vox.unknown_count(2.0 * u[None, :], 10.0) == 0
    vox.insert(np.array([2.0 * u]), 10.0)
    assert vox.unknown_count(2.0 * u[None, :], 10.0) == 0
    # ... and 30 s later it is forgotten (DECAY_TAU_S): unknown again
    assert vox.unknown_count(1.0 * u[None, :], 45.0) == 1


def test_the_nose_follows_a_slow_slide_into_unseen_space_and_not_into_seen_space():
    """Mission._camera_aim: above FACE_VELOCITY_MPS the nose follows the velocity; slower (above
    FACE_UNSEEN_MPS) only into space the map has not seen, else it stays on the subgoal. Sensed
    forest 10 (bundled simulator, depth camera): the law slid sideways at 0.3-0.5 m/s with the nose
    on the subgoal, into a trunk 60-90 deg off it that the camera never saw (a collision)."""
    from offboard.mission.runner import FACE_UNSEEN_MPS, FACE_VELOCITY_MPS, FLY, Mission
    from offboard.sense.voxmap import VoxelMap
    vox = VoxelMap(0.2)
    vox.recentre(np.zeros(3))
    m = _mission_with_camera(vox)
    m.phase, m.target_ned, m.goal_ned = FLY, np.array([10.0, 0.0, -1.5]), np.array([10.0, 0.0, -1.5])

    def aim(v_ned):
        s = SimpleNamespace(v_ned=np.array(v_ned, float), has_position=True, p_ned=np.array([0.0, 0.0, -1.5]),
                            t_pos_vehicle=10.0)
        d, along = Mission._camera_aim(m, s)
        return np.round(d / np.linalg.norm(d), 6).tolist(), along

    assert aim([0.0, 0.35, 0.0]) == ([0.0, 1.0], True)          # a slow slide east, unseen: east
    assert aim([0.0, 1.0, 0.0]) == ([0.0, 1.0], True)           # fast: along it, seen or not
    assert aim([0.0, 0.5 * FACE_UNSEEN_MPS, 0.0]) == ([1.0, 0.0], False)   # hovering: the subgoal
    assert FACE_UNSEEN_MPS < 0.35 < FACE_VELOCITY_MPS
    ends = np.array([[a, 4.0, c] for a in np.linspace(-2.0, 2.0, 41) for c in np.linspace(-3.5, 0.5, 41)])
    vox.carve(np.array([0.0, -0.5, -1.5]), ends, 9.0, stop_short_m=0.2)     # it looked east before
    assert aim([0.0, 0.35, 0.0]) == ([1.0, 0.0], False)         # seen: the nose stays on the subgoal


def test_the_follower_settles_at_no_more_than_its_cap():
    from offboard.config.maps import empty_map
    from offboard.control import ObstacleSet
    from offboard.mission.routing import plan_for
    from offboard.route.follow import RouteFollower
    m = empty_map("NED").with_ground_default(9.81)
    a, b = np.array([0.0, 0.0, -2.0]), np.array([20.0, 0.0, -2.0])
    route, _ = plan_for(m, 0.5, a, b)
    f = RouteFollower(route, ObstacleSet.from_map(m), kp=1.0, L=1.0, kv=1.5, v_max=2.0)
    g_free = f.update(a)
    assert f.v_lim == pytest.approx(2.0)
    f2 = RouteFollower(route, ObstacleSet.from_map(m), kp=1.0, L=1.0, kv=1.5, v_max=2.0)
    f2.v_cap = 0.5
    g_cap = f2.update(a)
    assert f2.v_lim == pytest.approx(0.5)
    assert np.linalg.norm(g_cap - a) < np.linalg.norm(g_free - a)    # the subgoal nearer: a slower pull
