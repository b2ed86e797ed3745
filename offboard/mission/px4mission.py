"""`offboard mission --connect URL --map M`: fly the mission PX4 holds, each leg routed and avoided
(docs/ROUTE.md, "PX4 missions").

The mission is downloaded as a ground station does (offboard/link/missionitems.py), its items put
in PX4's local NED frame about EKF2's origin (GPS_GLOBAL_ORIGIN; home for relative altitudes),
and flown by `offboard fly` in OFFBOARD as a take-off point, waypoints and a goal:
  NAV_TAKEOFF            the climb: to its altitude above home, where the vehicle stands;
  NAV_WAYPOINT, NAV_LOITER_*   waypoints, in order (a loiter's time or turns are not flown: noted);
  NAV_LAND               the last leg ends above its point (here, if it gives none), then PX4 lands;
  NAV_RETURN_TO_LAUNCH   the last leg ends above home, at the altitude flown, then PX4 lands (PX4's RTL);
  anything else (DO_*, CONDITION_*)   skipped, and said.
A mission with no LAND or RTL ends in PX4 Hold at its last waypoint (PX4 loiters at a mission's
end). A waypoint inside an obstacle (or nearer than the vehicle's radius) is refused before
take-off, naming the item; so is a leg with no route.
"""
from __future__ import annotations

import dataclasses
import sys
from dataclasses import dataclass, field

import numpy as np

from mavlink_px4 import dialect as mv

from ..frames import geodetic_to_ned

POSITION_CMDS = {mv.MAV_CMD_NAV_WAYPOINT, mv.MAV_CMD_NAV_LOITER_UNLIM, mv.MAV_CMD_NAV_LOITER_TURNS,
                 mv.MAV_CMD_NAV_LOITER_TIME, mv.MAV_CMD_NAV_LOITER_TO_ALT}
GLOBAL_AMSL = {mv.MAV_FRAME_GLOBAL, mv.MAV_FRAME_GLOBAL_INT}
GLOBAL_REL = {mv.MAV_FRAME_GLOBAL_RELATIVE_ALT, mv.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT}
LOCAL = {mv.MAV_FRAME_LOCAL_NED}


class MissionError(ValueError):
    """An item that cannot be flown; the message names it."""


@dataclass
class MissionPlan:
    takeoff_ned: np.ndarray | None        # the climb target (None: the vehicle is expected in the air)
    points_ned: list = field(default_factory=list)   # waypoints then the goal, in order
    labels: list = field(default_factory=list)       # "item 3 (MAV_CMD_NAV_WAYPOINT)" for each point
    end: str = "hold"                     # hold | land (NAV_LAND or NAV_RETURN_TO_LAUNCH)
    notes: list = field(default_factory=list)


def _label(it) -> str:
    return f"mission item {it.seq} ({it.name})"


def item_ned(it, origin, home, here_ned) -> np.ndarray:
    """The item's position in EKF2's local NED; lat/lon 0 means where the vehicle is (PX4's rule)."""
    if it.frame in LOCAL:
        return np.array([it.x * 1e-4, it.y * 1e-4, it.z])
    if it.frame not in GLOBAL_AMSL | GLOBAL_REL:
        raise MissionError(f"{_label(it)}: frame {it.frame} is not a position frame this companion flies")
    if origin is None:
        raise MissionError(f"{_label(it)}: PX4 gave no GPS_GLOBAL_ORIGIN, so its global position has no local frame")
    lat0, lon0, alt0 = origin
    if it.frame in GLOBAL_REL:
        if home is None:
            raise MissionError(f"{_label(it)}: a relative altitude needs PX4's HOME_POSITION, which did not answer")
        alt = home[2] + it.z
    else:
        alt = it.z
    p = np.array(geodetic_to_ned(it.x * 1e-7, it.y * 1e-7, alt, lat0, lon0, alt0), float)
    if it.x == 0 and it.y == 0:
        p[:2] = here_ned[:2]
    return p


def plan_mission(items, origin, home, here_ned) -> MissionPlan:
    """The mission as a take-off point, points to fly through, and its end (module's doc)."""
    here = np.asarray(here_ned, float)
    plan = MissionPlan(None)
    alt_z = None
    for it in items:
        if it.command == mv.MAV_CMD_NAV_TAKEOFF:
            p = item_ned(it, origin, home, here)
            plan.takeoff_ned = np.array([here[0], here[1], p[2]])
            alt_z = p[2]
            continue
        if it.command in POSITION_CMDS:
            p = item_ned(it, origin, home, here)
            plan.points_ned.append(p)
            plan.labels.append(_label(it))
            alt_z = p[2]
            if it.command != mv.MAV_CMD_NAV_WAYPOINT:
                plan.notes.append(f"{_label(it)}: flown as a waypoint (its loiter is PX4's, not flown)")
            continue
        if it.command in (mv.MAV_CMD_NAV_LAND, mv.MAV_CMD_NAV_RETURN_TO_LAUNCH):
            if it.command == mv.MAV_CMD_NAV_LAND:
                p = item_ned(it, origin, home, plan.points_ned[-1] if plan.points_ned else here)
            else:
                h = np.array(home[3:6], float) if home is not None else np.array([0.0, 0.0, 0.0])
                p = h.copy()
            z = alt_z if alt_z is not None else here[2] - 2.0
            plan.points_ned.append(np.array([p[0], p[1], z]))
            plan.labels.append(_label(it))
            plan.end = "land"
            rest = [x for x in items if x.seq > it.seq]
            if rest:
                plan.notes.append(f"items {rest[0].seq}-{rest[-1].seq} after {_label(it)} are not flown")
            break
        plan.notes.append(f"{_label(it)}: skipped (not a navigation item)")
    if not plan.points_ned:
        raise MissionError("the mission has no waypoint, land or return item to fly")
    return plan


def run_mission(a, log) -> int:    # a: FlyOptions (offboard/mission/options.py), without scenario/goal/via/start
    """Download PX4's mission, check it, and fly it with `offboard fly` (its options apply)."""
    from ..config import ConfigError
    from ..link import LinkError
    from ..link.missionitems import download_mission
    from ..outcome import Outcome, exit_code
    from .fly import run_fly
    from .inputs import resolve_inputs
    try:
        inp = resolve_inputs(a, need_goal=False)
    except ConfigError as exc:
        print(f"offboard mission: error: {exc}", file=sys.stderr)
        return exit_code(Outcome.CONFIG_ERROR)
    try:
        got = download_mission(a.connect, wait_heartbeat_s=a.connect_timeout)
    except LinkError as exc:
        print(f"offboard mission: error: {exc}", file=sys.stderr)
        return exit_code(Outcome.CONNECT_FAILED)
    here = np.array(got.home[3:6], float) if got.home is not None else np.zeros(3)
    try:
        plan = plan_mission(got.items, got.origin, got.home, here)
    except MissionError as exc:
        print(f"offboard mission: error: {exc}", file=sys.stderr)
        return exit_code(Outcome.CONFIG_ERROR)
    m = inp.obstacle_map
    for note in plan.notes:
        print(f"offboard mission: note: {note}", file=sys.stderr)
    to_map = m.to_map_frame
    a = dataclasses.replace(
        a, goal=tuple(float(x) for x in to_map(plan.points_ned[-1])),
        via=tuple(tuple(float(x) for x in to_map(p)) for p in plan.points_ned[:-1]),
        start=tuple(float(x) for x in to_map(plan.takeoff_ned)) if plan.takeoff_ned is not None else a.start,
        land=a.land or plan.end == "land")
    if not a.quiet:
        print(f"offboard mission: {len(got.items)} items: take-off {'to ' + str(list(a.start)) if a.start else 'none'}, "
              f"{len(plan.points_ned)} points, then {'land' if a.land else 'Hold'}", file=sys.stderr)
    return run_fly(a, log, labels=plan.labels)
