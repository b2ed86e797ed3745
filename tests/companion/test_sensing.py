"""Sensing (issue 21, first slice): the companion's sensor port drops and counts what it cannot
use, the on-board map turns returns into occupied voxels and vertical boxes, and a forest flown
through the bundled simulator with the planar range sensor and no map reaches the goal without
touching a tree (truth)."""
from __future__ import annotations

import math
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from mavlink_px4 import adapter, mavlink, obstacle_distance as od
from offboard.sense import objects, points, wire
from offboard.sense.stream import SensorStream
from offboard.sense.voxmap import VoxelMap
from offboard.summary import FlightSummary

REPO = Path(__file__).resolve().parents[2]


def _send(port, data):
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.sendto(data, ("127.0.0.1", port))


def _poll(stream, n, timeout=2.0):
    out, t_end = [], time.monotonic() + timeout
    while len(out) < n and time.monotonic() < t_end:
        out += stream.poll()
        time.sleep(0.01)
    return out


def test_the_sensor_port_drops_and_counts_bad_input():
    st = SensorStream()
    try:
        mav = adapter.encoder(1, 158)
        good = od.encode(np.full(72, 3.0), 5.0, 0.0, 0.2, 12.0, 2_000_000)
        _send(st.port, bytes(good.pack(mav)))
        old = od.encode(np.full(72, 3.0), 5.0, 0.0, 0.2, 12.0, 1_000_000)          # older than the last
        _send(st.port, bytes(old.pack(mav)))
        ned = od.encode(np.full(72, 3.0), 5.0, 0.0, 0.2, 12.0, 3_000_000, frame=mavlink.MAV_FRAME_GLOBAL)
        _send(st.port, bytes(ned.pack(mav)))                                        # a frame it does not know
        _send(st.port, b"\x00garbage")
        img = np.full((4, 6), 1500, np.uint16)
        frame = wire.encode_depth(1, 2_500_000, 3.0, 3.0, 3.0, 2.0, 0.2, 10.0, img)
        _send(st.port, frame[:-2])                                                 # truncated
        _send(st.port, frame)
        got = _poll(st, 2)
        time.sleep(0.1)
        got += st.poll()
        assert [k for k, _ in got] == ["planar", "depth"]
        assert st.counts == {"planar": 1, "depth": 1, "bad": 2, "wrong_frame": 1, "out_of_order": 1, "lost": 0}
        for seq in (2, 5):                                                          # 3 and 4 never came
            _send(st.port, wire.encode_depth(seq, 2_600_000 + seq, 3.0, 3.0, 3.0, 2.0, 0.2, 10.0, img))
        got = _poll(st, 2)
        assert len(got) == 2 and st.counts["lost"] == 2
    finally:
        st.close()


def test_returns_become_voxels_and_a_column_of_them_one_box():
    vm = VoxelMap(0.2)
    z = np.linspace(-2.99, -1.01, 30)
    vm.insert(np.column_stack([np.full(30, 2.05), np.full(30, 0.05), z]), t=0.0)
    c = vm.occupied(0.0)
    assert len(c) == 10 and np.allclose(c[:, :2], [2.1, 0.1])
    b = objects.fit(vm.occupied_keys(0.0), vm.h)
    assert len(b) == 1 and b.half[0] == pytest.approx([0.05, 0.05, 1.0])       # horizontally h/4
    assert b.center[0] == pytest.approx([2.1, 0.1, -2.0])
    g = objects.fit(vm.occupied_keys(0.0), vm.h, ground_z_ned=0.0)       # lowest voxel 1 m up: to the ground
    assert g.center[0][2] - g.half[0][2] == pytest.approx(-3.0) and g.center[0][2] + g.half[0][2] == pytest.approx(0.0)
    high = objects.fit(vm.occupied_keys(0.0), vm.h, ground_z_ned=2.5)    # 1.5 m up: its underside stays
    assert high.center[0][2] + high.half[0][2] == pytest.approx(-1.0)
    assert len(vm.occupied(200.0)) == 0                              # decayed after ~7 time constants


def test_a_box_with_unknown_space_over_its_top_goes_up_through_it():
    """OnboardMap._up_into_unknown: a trunk seen from 1 to 3 m (the camera's view ends there) is not
    a box with a top: over it nothing was seen, so it goes up to the band's top (6 m here). Where
    rays passed over its top (seen past it), the top stays. Degraded camera, forests 59, 83, 98:
    the law climbed over such a top into the trunk's unseen part (contacts in truth)."""
    from types import SimpleNamespace

    from offboard.sense.onboard import OnboardMap
    vm = VoxelMap(0.2)
    z = np.linspace(-2.99, -1.01, 30)
    vm.insert(np.column_stack([np.full(30, 2.05), np.full(30, 0.05), z]), t=0.0)
    b = objects.fit(vm.occupied_keys(0.0), vm.h, ground_z_ned=0.0)
    me = SimpleNamespace(vox=vm, counts={})
    up = OnboardMap._up_into_unknown(me, b, 0.0, -6.0)
    assert up.center[0][2] - up.half[0][2] == pytest.approx(-6.0, abs=0.2)        # to the band's top
    assert up.center[0][2] + up.half[0][2] == pytest.approx(0.0)                 # the bottom as it was
    assert me.counts["up_into_unknown"] == 1
    ends = np.array([[6.0, y, -3.0 - dz] for y in np.linspace(-1.0, 1.0, 21) for dz in np.linspace(0.1, 3.0, 30)])
    vm.carve(np.array([-2.0, 0.0, -3.0]), ends, 0.0, stop_short_m=0.2)          # looked past its top
    me.counts.clear()
    same = OnboardMap._up_into_unknown(me, b, 0.0, -6.0)
    assert same is b and not me.counts


def test_a_trunk_under_its_canopy_and_an_l_shaped_wall_are_four_boxes():
    h, K = 0.2, []
    for i in range(-3, 4):
        for j in range(-3, 4):
            if (i * h) ** 2 + (j * h) ** 2 <= 0.09:
                K += [(i, j, k) for k in range(-25, -2)]          # a trunk 0.3 m in radius, 0.4-5 m up
    for i in range(-10, 11):
        for j in range(-10, 11):
            if (i * h) ** 2 + (j * h) ** 2 <= 4.0:
                K += [(i, j, k) for k in range(-40, -32)]         # a canopy 2 m in radius on it
    K += [(i, 30, k) for i in range(20, 40) for k in range(-15, 0)]   # an L of two walls, one voxel thick
    K += [(20, j, k) for j in range(30, 50) for k in range(-15, 0)]
    b = objects.fit(np.array(K), h, ground_z_ned=0.0)
    assert len(b) == 4
    pts = (np.array(K) + 0.5) * h                                 # every voxel centre inside an object
    inside = np.zeros(len(pts), bool)
    for c, A, hh, r in zip(b.center, b.axes, b.half, b.radius):
        x = (pts - c) @ A
        inside |= np.linalg.norm(np.maximum(np.abs(x) - hh, 0.0), axis=1) <= r + 1e-9
    assert inside.all()
    assert (b.radius == 0).all()                                  # a 3 x 3 square of cells is a box
    trunk = b.half[np.argmin(np.prod(b.half, axis=1))]            # through its outer voxels' centres
    assert trunk == pytest.approx([0.2, 0.2, 2.5])
    vol = float((np.prod(2 * b.half, axis=1) + np.pi * b.radius ** 2 * 2 * b.half[:, 2]).sum())
    assert vol < 2.5 * len(K) * h ** 3                            # and not much more than them


def test_a_trunk_seen_from_one_side_is_a_disc_round_what_was_seen():
    """Half a trunk's outline (what a camera sees of it) fits a disc about the trunk's axis: a box
    through those voxels would stand out at its corners and stop at the chord."""
    h, r, c = 0.2, 0.366, np.array([1.03, 2.11])
    ang = np.linspace(np.pi / 2, 3 * np.pi / 2, 60)
    surf = c + r * np.column_stack([np.cos(ang), np.sin(ang)])
    K = {(int(np.floor(x / h)), int(np.floor(y / h)), k) for x, y in surf for k in range(-25, 0)}
    b = objects.fit(np.array(sorted(K)), h, ground_z_ned=0.0)
    assert len(b) == 1 and b.radius[0] > 0
    assert np.hypot(*(b.center[0, :2] - c)) < 0.5 * h             # about the trunk's axis
    assert np.hypot(*(surf - b.center[0, :2]).T).max() <= b.radius[0]   # covers what was seen
    assert b.radius[0] < r + 0.5 * h                              # and stands out less than a box


def test_walls_and_blocks_stay_boxes():
    h = 0.2
    wall = [(i, 3, k) for i in range(0, 15) for k in range(-10, 0)]             # 3 m long, 1 voxel
    blocks = [(i, j, k) for i in range(20, 30) for j in range(20, 30) for k in range(-10, 0)]  # 2 m square
    blocks += [(i, j, k) for i in range(40, 45) for j in range(20, 25) for k in range(-10, 0)]  # 1 m square
    blocks += [(i, 40, k) for i in range(40, 45) for k in range(-10, 0)]          # a block's face seen
    blocks += [(44, j, k) for j in range(40, 45) for k in range(-10, 0)]          # with its side: an L
    b = objects.fit(np.array(wall + blocks), h, ground_z_ned=0.0)
    assert len(b) >= 4 and (b.radius == 0).all()


def test_the_window_rolls_with_the_vehicle_and_keeps_what_is_in_both():
    vm = VoxelMap(0.2, size_m=(8.0, 8.0, 4.0))
    vm.recentre(np.zeros(3))
    vm.insert(np.array([[1.05, 0.05, -1.0], [-3.5, 0.05, -1.0]]), 0.0)
    assert len(vm.occupied(0.0)) == 2
    assert vm.recentre(np.array([2.5, 0.0, 0.0]))                 # moved: the far one left the window
    assert np.allclose(vm.occupied(0.0), [[1.1, 0.1, -0.9]])
    vm.insert(np.array([[40.0, 0.0, 0.0]]), 0.0)
    assert vm.outside == 1


def test_the_window_rolls_keeping_what_is_in_both_and_a_jump_past_it_clears_it():
    rng = np.random.default_rng(5)
    moved = 0
    for _ in range(20):
        vm = VoxelMap(0.2, size_m=(6.0, 4.0, 3.0))
        vm.recentre(np.zeros(3))
        vm.carve(np.zeros(3), rng.uniform(-3, 3, (300, 3)), 0.5, 0.2)
        vm.insert(rng.uniform(-3, 3, (2000, 3)), 1.0)
        o0, n = vm.o.copy(), vm.shape.copy()
        keys = [tuple(o0 + d) for d in np.ndindex(*n)]
        before = {k: vm.cell(k) for k in keys}
        assert sum(c[0] > 0 for c in before.values()) > 100 and sum(c[2] > 0 for c in before.values()) > 100
        moved += vm.recentre(rng.uniform(-2.5, 2.5, 3) * [1.0, 0.6, 0.4])
        now = {tuple(vm.o + d) for d in np.ndindex(*n)}
        for k in now:                                    # every voxel of the new window, by its key
            assert vm.cell(k) == before.get(k, (0.0, 0.0, -math.inf)), k
        assert all(vm.cell(k) is None for k in keys if k not in now)
    assert moved >= 10
    vm.recentre(np.array([9.0, 0.0, -5.0]))              # an estimate reset past the window: nothing kept
    assert vm.count == 0 and not len(vm.occupied(1.0))


def test_a_planar_ray_through_a_voxel_clears_it():
    vm = VoxelMap(0.2)
    vm.insert(np.array([[1.05, 0.05, -1.0]]), 0.0)
    for t in (0.1, 0.2):                                             # two rays pass through to 3 m
        vm.carve(np.array([0.0, 0.05, -1.0]), np.array([[3.0, 0.05, -1.0]]), t, stop_short_m=0.2)
    assert len(vm.occupied(0.2)) == 0


def _camera(depth_m, hfov_deg=90.0):
    """fx, fy, cx, cy of a square-pixel pinhole whose image is `depth_m`'s shape."""
    h, w = depth_m.shape
    fx = (w / 2) / math.tan(math.radians(hfov_deg) / 2)
    return fx, fx, w / 2, h / 2


def test_a_depth_frame_clears_the_voxels_it_looked_through_and_keeps_the_rest():
    vm = VoxelMap(0.2)
    # the camera at the origin looking north (FRD = NED): optical x north, y east, z down
    here = [[3.05, 0.05, 0.05], [3.05, 1.05, 0.05], [6.05, 0.05, 0.05], [0.05, 4.05, 0.05]]
    for _ in range(3):                                # seen in 3 frames: score 3
        vm.insert(np.array(here), 0.0)
    keys = vm.occupied_keys(0.0)
    d = np.full((60, 80), np.inf)                     # nothing within range ...
    fx, fy, cx, cy = _camera(d)
    col = lambda east, north: int(round(cx + fx * east / north - 0.5))   # noqa: E731
    d[:, col(1.1, 3.1) - 1:col(1.1, 3.1) + 2] = 3.1   # ... but a return right where the 2nd voxel is
    d[:, col(0.1, 6.1) - 1:col(0.1, 6.1) + 2] = 4.0   # and one in front of the 3rd (a nearer thing hides it)
    for t in (0.1, 0.2, 0.3, 0.4):                    # 4 frames look through it: 3 - 4 x 0.5 < 1
        assert vm.see_through(keys, np.zeros(3), np.eye(3), d, fx, fy, cx, cy, 0.2, 10.0, t) == 1
    left = {tuple(np.round(c, 2)) for c in vm.occupied(0.4)}
    assert left == {(3.1, 1.1, 0.1), (6.1, 0.1, 0.1), (0.1, 4.1, 0.1)}   # the seen one, the hidden, the unseen
    # beyond the camera's range it proves nothing: a voxel at 5 m with a 5 m camera stays
    far = VoxelMap(0.2)
    for _ in range(3):
        far.insert(np.array([[5.05, -0.95, 0.05]]), 0.0)
    assert far.see_through(far.occupied_keys(0.0), np.zeros(3), np.eye(3), np.full((60, 80), np.inf),
                           fx, fy, cx, cy, 0.2, 5.0, 0.1) == 0


def test_a_return_at_a_voxels_edge_keeps_it():
    # the voxel's footprint on the image is all its pixels: one return among them keeps it
    vm = VoxelMap(0.2)
    vm.insert(np.array([[3.05, 0.05, 0.05]]), 0.0)
    vm.insert(np.array([[3.05, 0.05, 0.05]]), 0.0)
    d = np.full((60, 80), np.inf)
    fx, fy, cx, cy = _camera(d)
    u = cx + fx * 0.1 / 3.1 - 0.5
    d[int(round(cy + fy * 0.1 / 3.1 - 0.5)), int(math.ceil(u)) + 2] = 3.0    # at the footprint's edge
    assert vm.see_through(vm.occupied_keys(0.0), np.zeros(3), np.eye(3), d, fx, fy, cx, cy, 0.2, 10.0, 0.1) == 0
    assert len(vm.occupied(0.1)) == 1


def test_depth_points_land_where_the_camera_looks():
    img = np.zeros((3, 3), np.uint16)
    img[1, 1] = 2000                                                 # the centre pixel, 2 m
    f = wire.decode_depth(wire.encode_depth(0, 0, 1.5, 1.5, 1.5, 1.5, 0.2, 10.0, img))
    yaw90 = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])   # nose east
    p = points.depth_points(f, np.array([1.0, 2.0, -3.0]), yaw90, stride=1)
    assert p == pytest.approx(np.array([[1.0, 4.0, -3.0]]))


@pytest.mark.slow
def test_a_forest_flown_with_no_map_on_the_range_sensor(tmp_path):
    summary = tmp_path / "s.json"
    r = subprocess.run([sys.executable, "-m", "offboard", "fly", "--scenario", "forest", "--sense", "range",
                        "--quiet", "--summary", str(summary)], capture_output=True, text=True, timeout=300, cwd=REPO)
    assert "Traceback" not in r.stderr, r.stderr[-2000:]
    s = FlightSummary.read(summary).to_json_dict()
    assert s["outcome"] == "reached" and s["collisions"] == 0, s["reason"]
    assert s["sim"]["sensing"]["sent"]["planar"] > 100 and s["sensing"]["scans"] > 100
    assert s["sensing"]["stream"]["bad"] == 0 and s["sensing"]["max_boxes"] > 0
    assert math.isfinite(s["min_clearance"]) and s["min_clearance"] > 0.25


def test_bad_sensor_input_is_dropped_counted_and_never_an_obstacle_at_the_vehicle():
    from types import SimpleNamespace

    from offboard.config.maps import empty_map
    from offboard.sense.onboard import OnboardMap
    st = SensorStream()
    try:
        ob = OnboardMap(st, empty_map("NED").with_ground_default(9.81), every_s=0.0)
        mav = adapter.encoder(1, 158)
        state = lambda t: SimpleNamespace(has_position=True, has_attitude=True, t_pos_vehicle=t,  # noqa: E731
                                          p_ned=np.array([0.0, 0.0, -2.0]), q_wxyz=np.array([1.0, 0.0, 0.0, 0.0]))
        for k in range(5):                                       # poses at 1.00-1.04 s
            ob.poses.add(1.0 + 0.01 * k, np.array([0.0, 0.0, -2.0]), np.array([1.0, 0.0, 0.0, 0.0]))
        zero = od.encode(np.full(72, 0.0), 5.0, 0.0, 0.0, 12.0, 1_010_000)   # a driver saying 0 m, min 0
        _send(st.port, bytes(zero.pack(mav)))
        stale = wire.encode_depth(0, 100_000, 8.0, 8.0, 8.0, 6.0, 0.2, 10.0, np.full((12, 16), 3000, np.uint16))
        _send(st.port, stale)                                    # captured 0.9 s before any pose: no pose
        img = np.full((12, 16), 1, np.uint16)                    # 1 mm everywhere: below its 0.2 m minimum
        _send(st.port, wire.encode_depth(1, 1_020_000, 8.0, 8.0, 8.0, 6.0, 0.2, 10.0, img))
        glob = od.encode(np.full(72, 3.0), 5.0, 0.0, 0.2, 12.0, 1_030_000, frame=mavlink.MAV_FRAME_GLOBAL)
        _send(st.port, bytes(glob.pack(mav)))                   # a frame it does not know
        _send(st.port, bytes(zero.pack(mav)))                   # out of order (the same capture again)
        _send(st.port, b"\xfd\x00garbage")
        t_end = time.monotonic() + 2.0
        while time.monotonic() < t_end and sum(st.counts.values()) < 6:
            ob.tick(state(1.04))
            time.sleep(0.01)
        ob.tick(state(1.04))
        c = st.counts
        assert (c["planar"], c["depth"], c["wrong_frame"], c["out_of_order"], c["bad"]) == (1, 2, 1, 1, 1), c
        assert ob.counts["no_pose"] == 1 and ob.counts["rejected_points"] > 0, ob.counts
        near = ob.vox.occupied(1.04, np.zeros(3), 1.0)
        assert len(near) == 0                                    # nothing at the vehicle
    finally:
        st.close()


def test_a_planar_sensor_flies_under_a_ceiling_over_the_flights_heights():
    """Nothing above the scanned height is known (offboard/sense/unseen.py): the law gets a plane
    1.5 m over the highest given point, free space below it."""
    from offboard.config.maps import empty_map
    from offboard.sense.unseen import NAME, with_unseen_ceiling
    m = empty_map("NED")
    lid = with_unseen_ceiling(m, [np.array([0.0, 0.0, -1.5]), None, np.array([10.0, 0.0, -3.0])])
    assert len(lid.prims) == len(m.prims) + 1 and lid.prims.label[-1] == NAME
    assert lid.clearance_ned(np.array([5.0, 5.0, -3.0])) == pytest.approx(1.5)      # 1.5 m under it
    assert lid.clearance_ned(np.array([5.0, 5.0, -5.0])) < 0                        # above: inside
    assert with_unseen_ceiling(m, [None]) is m


@pytest.mark.slow
def test_the_planar_sensor_does_not_climb_into_the_u_traps_lid(tmp_path):
    """The U-trap with no map on the planar sensor: its lid (3.0 m up, over the U) is at no height
    the sensor scans. Before the ceiling over the flight's heights the law went up along the back
    wall it saw and met the lid (a crash in the simulator); now it does not get there, whatever
    else the flight does: the body stays clear of every surface in truth by more than half the
    estimator's 0.5 m (a ceiling 2 m over the scan height let a long flight pass 0.27 m under it)."""
    from offboard.batch.runners import _truth_min_clearance
    summary, truth = tmp_path / "s.json", tmp_path / "truth.csv"
    r = subprocess.run([sys.executable, "-m", "offboard", "fly", "--scenario", "u_trap", "--sense", "range",
                        "--estimator", "px4_sih", "--quiet", "--summary", str(summary), "--sim-truth-log", str(truth)],
                       capture_output=True, text=True, timeout=300, cwd=REPO)
    assert "Traceback" not in r.stderr, r.stderr[-2000:]
    s = FlightSummary.read(summary).to_json_dict()
    assert s["outcome"] != "crashed" and s["collisions"] == 0 and s["sim"]["collisions"] == 0, s["reason"]
    assert _truth_min_clearance(truth, 0.25) > 0.25 + 0.25, s["reason"]


@pytest.mark.slow
@pytest.mark.parametrize("scene,sense", [("thin_pole", "depth"), ("edge_on_wall", "range")])
def test_what_a_sensor_barely_sees_is_seen_and_nothing_is_hit(tmp_path, scene, sense):
    """A 5 cm pole (a quarter of a voxel) on the straight line, and a 5 cm wall seen edge-on: the
    on-board map holds them 6 m out (its window) and the vehicle passes clear, judged on the
    simulator's truth (docs/SENSING.md, "At the sensors' limits")."""
    from offboard.batch.runners import _truth_min_clearance
    summary, log, truth = tmp_path / "s.json", tmp_path / "log.csv", tmp_path / "truth.csv"
    r = subprocess.run([sys.executable, "-m", "offboard", "fly", "--scenario", scene, "--sense", sense,
                        "--estimator", "px4_sih", "--quiet", "--summary", str(summary), "--log", str(log),
                        "--sim-truth-log", str(truth)], capture_output=True, text=True, timeout=300, cwd=REPO)
    assert "Traceback" not in r.stderr, r.stderr[-2000:]
    s = FlightSummary.read(summary).to_json_dict()
    assert s["outcome"] == "reached" and s["collisions"] == 0 and s["sim"]["collisions"] == 0, s["reason"]
    assert _truth_min_clearance(truth, 0.25) > 0.25 + 0.5       # the body clear by the estimator's margin
    rec = np.load(tmp_path / "log.sensed.npz")
    assert len(rec["box_update"]) > 0 and s["sensing"]["max_boxes"] >= 1


@pytest.mark.slow
def test_a_sensed_flight_in_lockstep_is_the_same_flight_each_time(tmp_path):
    """Lockstep with a depth camera and the estimator's errors: two runs of one flight write the
    same per-tick log and the same on-board map record, byte for byte (the frames reach the map
    in the same ticks; nothing on the wall clock steers the flight)."""
    logs = []
    for run in ("a", "b"):
        log = tmp_path / f"{run}.csv"
        r = subprocess.run([sys.executable, "-m", "offboard", "fly", "--scenario", "forest", "--sense", "depth",
                            "--estimator", "px4_sih", "--t-max", "12", "--quiet", "--log", str(log)],
                           capture_output=True, text=True, timeout=300, cwd=REPO)
        assert "Traceback" not in r.stderr, r.stderr[-2000:]
        logs.append(log)
    a, b = (p.read_bytes() for p in logs)
    assert len(a.splitlines()) > 500 and a == b
    ra, rb = (np.load(p.with_suffix(".sensed.npz")) for p in logs)
    assert len(ra["t"]) > 50 and sorted(ra.files) == sorted(rb.files)
    for k in ra.files:
        assert np.array_equal(ra[k], rb[k]), k


class _Scans:
    """A stand-in for SensorStream: hands the OnboardMap the scans queued for it."""

    def __init__(self):
        self.queue, self.counts = [], {}

    def poll(self):
        out, self.queue = self.queue, []
        return out


def _planar_scan(t, p_true, R_true, trunk_ne, trunk_r, max_m=12.0):
    """72 bins of 5 deg from the true pose against one upright trunk (exact: the ray's
    horizontal part against the circle); the ground beyond 0 m (NED) returns too."""
    from offboard.sense.stream import PlanarScan
    b = np.radians(5.0 * np.arange(72))
    rng = np.full(72, np.inf)
    for i, bi in enumerate(b):
        d = R_true @ np.array([math.cos(bi), math.sin(bi), 0.0])
        hz = math.hypot(d[0], d[1])
        u = d[:2] / hz
        c = np.asarray(trunk_ne) - p_true[:2]
        along = float(u @ c)
        miss2 = float(c @ c) - along * along
        cand = []
        if along > 0 and miss2 < trunk_r ** 2:
            cand.append((along - math.sqrt(trunk_r ** 2 - miss2)) / hz)
        if d[2] > 1e-9:
            cand.append(-p_true[2] / d[2])                       # the ground
        r = min(cand) if cand else np.inf
        rng[i] = r if r <= max_m else np.inf
    return ("planar", PlanarScan(t, "body_frd", b, rng, 0.2, max_m))


def test_a_planar_map_keeps_what_the_scans_see_now_whatever_the_tilt_and_heading_error():
    """The planar sensor's evidence is 2-D (OnboardMap._flat): with EKF2's heading 9.5 deg off the
    truth (real PX4 SIH boots: 8-10 deg) a trunk's returns move across the map as the vehicle
    flies at it, and the vehicle's pitching puts them at heights 0.2-1.5 m apart. The box the law
    flies on at the end is where the last scans put the trunk, not the smear of the approach
    (0.37 m from its centre as seen now, radius 0.2; in 3-D voxels, where a level ray never
    cleared what a pitched one had put lower, 1.14 m)."""
    from types import SimpleNamespace

    from offboard import frames
    from offboard.config.maps import empty_map
    from offboard.sense.onboard import OnboardMap
    trunk, r_trunk, err = np.array([8.0, 1.2]), 0.2, math.radians(9.5)
    src = _Scans()
    ob = OnboardMap(src, empty_map("NED").with_ground_default(9.81), every_s=0.0, extrude=True)
    boxes = None
    for n in range(80):                                  # 10 Hz, 0.08 m a scan: 6.4 m toward the trunk
        t = 1.0 + 0.1 * n
        p = np.array([0.08 * n, 0.0, -2.0])
        pitch = math.radians(15.0) * math.sin(2 * math.pi * 0.7 * t)
        R_true = frames.rot_from_euler(0.0, pitch, 0.0)
        q_est = frames.rot_to_quat(frames.rot_from_euler(0.0, pitch, err))   # the estimate's heading
        s = SimpleNamespace(has_position=True, has_attitude=True, t_pos_vehicle=t, p_ned=p, q_wxyz=q_est)
        src.queue.append(_planar_scan(t, p, R_true, trunk, r_trunk))
        boxes = ob.tick(s).prims
    # where the last scan puts the trunk: rotated about the vehicle by the heading error
    p_end = np.array([0.08 * 79, 0.0])
    Rz = np.array([[math.cos(err), -math.sin(err)], [math.sin(err), math.cos(err)]])
    seen = p_end + Rz @ (trunk - p_end)
    assert len(boxes) >= 1
    from offboard import geometry as geo
    far = 0.0
    for i in range(len(boxes)):            # how far each box reaches from the trunk as seen now
        c, a, hlf, rad = boxes.center[i], boxes.axes[i], boxes.half[i], boxes.radius[i]
        corners = [c[:2] + a[:2, 0] * sx * hlf[0] + a[:2, 1] * sy * hlf[1] for sx in (-1, 1) for sy in (-1, 1)]
        far = max(far, max(np.linalg.norm(k - seen) for k in corners) + rad)
    assert far <= r_trunk + 0.35, (far, boxes.center, boxes.half)
    assert set(boxes.kind.tolist()) == {geo.BOX}


def test_a_replan_remembers_what_the_law_no_longer_steers_on():
    """OnboardMap.route_map: the law steers on the objects within radius_m (6 m), a replan plans on
    those within ROUTE_RADIUS_M (14 m). A trunk 10 m out is not in the law's map but is in the
    route's, and a route planned on it goes round the trunk where one on the law's map goes
    through it. With 6 m, the courtyard's back wall, seen and then left 8 m behind, was free
    space to the next replan (sensing_walls: the planar sensor reached 2 of 8 walled worlds
    with no map, 5 of 8 with the route's memory)."""
    from types import SimpleNamespace

    from offboard import frames
    from offboard.config.maps import empty_map
    from offboard.mission.routing import plan_for
    from offboard.sense.onboard import ROUTE_RADIUS_M, OnboardMap
    trunk, r_trunk = np.array([10.0, 0.0]), 0.3
    src = _Scans()
    ob = OnboardMap(src, empty_map("NED").with_ground_default(9.81), every_s=0.0, extrude=True)
    p = np.array([0.0, 0.0, -2.0])
    s = SimpleNamespace(has_position=True, has_attitude=True, t_pos_vehicle=1.0, p_ned=p,
                        q_wxyz=frames.rot_to_quat(np.eye(3)))
    src.queue.append(_planar_scan(1.0, p, np.eye(3), trunk, r_trunk))
    law = ob.tick(s)
    assert ob.radius_m < 10.0 - r_trunk < ROUTE_RADIUS_M
    assert ob.n_sensed == 0 and len(law.prims) == 0                    # beyond the law's reach
    route_map = ob.route_map(p, 1.0)
    assert len(route_map.prims) == 1
    goal = np.array([14.0, 0.0, -2.0])
    through, _ = plan_for(law, 0.75, p, goal)
    round_it, _ = plan_for(route_map, 0.75, p, goal)

    def closest(route):
        w = route.waypoints_ned
        pts = np.concatenate([np.linspace(a, b, 200) for a, b in zip(w[:-1], w[1:])])
        return float(np.min(np.linalg.norm(pts[:, :2] - trunk, axis=1)))
    assert closest(through) < r_trunk
    assert closest(round_it) > r_trunk + 0.75
