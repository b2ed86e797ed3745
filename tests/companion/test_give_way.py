"""A sensed surface that moves in on the vehicle by a little gives way (offboard/mission/runner.py
`Mission._sensed_growth`): the sensed objects are grown less, so the law steers off instead of the
flight ending; never by more than GIVE_WAY_MAX_M, back as the vehicle leaves, and never lowered
because the vehicle flew closer."""
from __future__ import annotations

import dataclasses
from types import SimpleNamespace

import numpy as np

from offboard import geometry as geo
from offboard.config.maps import empty_map
from offboard.control import clearance
from offboard.mission.controller import inflated
from offboard.mission.runner import FLY, Mission

MARGIN, RADIUS = 0.75, 0.25


def _map_with_box(face_n: float):
    """The empty map plus one sensed box whose near face (north) is at face_n, the vehicle at 0."""
    box = geo.PrimArrays(np.array([geo.BOX]), np.array([[face_n + 1.0, 0.0, -2.0]]), np.eye(3)[None],
                         np.array([[1.0, 1.0, 2.0]]), np.zeros(1), ("a sensed object",))
    m = empty_map("NED").with_ground_default(9.81)
    return dataclasses.replace(m, prims=geo.PrimArrays.concat([m.prims, box]))


def _mission():
    ctl = SimpleNamespace(vehicle=SimpleNamespace(radius_m=RADIUS), obstacles=None)
    ctl.set_map = lambda m, g=None, transfer=False: setattr(ctl, "obstacles", inflated(m, MARGIN if g is None else g))
    f = SimpleNamespace(margin=MARGIN, phase=FLY, onboard=SimpleNamespace(n_sensed=1, counts={}), ctl=ctl,
                        t=0.0, _g_sensed=MARGIN, _t_g_sensed=0.0, events=[], goal_ned=np.array([-20.0, 0.0, -2.0]))
    for k in ("GIVE_WAY_SLACK_M", "GIVE_WAY_MAX_M", "GIVE_WAY_RECOVER_MPS"):
        setattr(f, k, getattr(Mission, k))
    f.mission_t = lambda: f.t
    f.log = lambda event, **kw: f.events.append((event, kw))
    f._growth_array = lambda m, n: Mission._growth_array(f, m, n)
    return f


def _refit(f, face_n: float, dt: float = 0.1):
    """One refit as Mission._sense does it: the growth coming back, then the give-way check;
    returns the sensed object's growth (the margin when none is given)."""
    f.t += dt
    s = SimpleNamespace(has_position=True, p_ned=np.array([0.0, 0.0, -2.0]))
    m = _map_with_box(face_n)
    before = clearance.at(f.ctl.obstacles, s.p_ned, 1.0) if f.ctl.obstacles is not None else np.inf
    f.ctl.set_map(m, Mission._sensed_growth(f, s, m))
    Mission._give_way(f, s, m, before)
    return f._g_sensed


def _law(f) -> float:
    return clearance.at(f.ctl.obstacles, np.array([0.0, 0.0, -2.0]), 2.0)


def test_a_surface_moving_in_by_a_little_gives_way_and_the_margin_comes_back():
    f = _mission()
    assert _refit(f, 0.90) == MARGIN and _law(f) > 0.1       # outside the grown surface: the margin
    g = _refit(f, 0.73)                                      # a refit 2 cm inside: give way
    assert 0.6 <= g < 0.7 and f.onboard.counts["give_way"] == 1, g
    assert _law(f) >= 0.05                                   # the law runs again, the vehicle outside
    seen = [g]
    for face in (0.73, 0.72, 0.74, 0.73, 0.9, 1.2, 1.2, 1.2, 1.2, 1.2, 1.2, 1.2):   # nothing moves in deeper
        seen.append(_refit(f, face))
        assert _law(f) >= 0.0, (face, seen)
    assert all(b >= a - 1e-12 for a, b in zip(seen, seen[1:])), seen   # never lower without a new incursion
    assert seen[-1] == MARGIN and f.onboard.counts["give_way"] == 1


def test_a_surface_moving_in_deeper_than_the_give_is_not_given_way_to():
    f = _mission()
    _refit(f, 0.90)
    assert _refit(f, 0.50) == MARGIN                         # 0.40 would be below 0.75 - 0.3
    assert "give_way" not in f.onboard.counts                # the margin abort ends it, as before


def test_a_voxels_jump_inside_is_given_way_to():
    """Forests 14 and 89 of the camera study: a refit moved a trunk's face in by a voxel, the
    vehicle 0.05-0.11 m inside the margin; at GIVE_WAY_MAX_M 0.15 the flights ended there. A refit
    0.09 m inside now gives way (to 0.56)."""
    f = _mission()
    _refit(f, 0.90)
    g = _refit(f, 0.66)
    assert 0.5 <= g < 0.6 and f.onboard.counts["give_way"] == 1, g
    assert _law(f) >= 0.05


def test_a_sensed_object_near_the_goal_grows_no_more_than_leaves_the_goal_outside():
    """Mission._growth_array: as fitted_margins does for a map's obstacles, a sensed object grows
    no more than leaves the goal MARGIN_SLACK_M outside it (double_pillar with no map: the wall
    behind the goal, fitted 0.42 m from it, held the vehicle 0.8-1.5 m short until it stalled)."""
    from offboard.mission.controller import MARGIN_SLACK_M
    f = _mission()
    m = _map_with_box(2.0)                                   # the box's near face 2 m north
    f.goal_ned = np.array([1.6, 0.0, -2.0])                  # the goal 0.4 m in front of it
    s = SimpleNamespace(has_position=True, p_ned=np.array([0.0, 0.0, -2.0]))
    g = Mission._sensed_growth(f, s, m)
    assert g is not None and abs(g[-1] - (0.4 - MARGIN_SLACK_M)) < 1e-9 and np.all(g[:-1] == MARGIN)
    f.ctl.set_map(m, g)
    # the law can get there: outside the grown box (its distance runs up to 0.05 m under the true one)
    assert clearance.at(f.ctl.obstacles, f.goal_ned, 1.0) >= MARGIN_SLACK_M - 0.05
    f.goal_ned = np.array([-20.0, 0.0, -2.0])                # a goal far from it: the whole margin
    assert Mission._sensed_growth(f, s, m) is None
