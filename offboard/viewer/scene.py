"""What a replay is about: scene name, vehicle, frame (checked against the map), goal, outcome.

Everything comes from the log, its summary (fly's or reproduce's JSON) and the map; nothing is
guessed except where docs/VIEWER.md says so (a missing vehicle: gravity 9.81 m/s^2 assumed).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..paths import PACKAGE_DATA, REPO_ROOT
from .errors import ViewerError
from .flightlog import FlightLog


@dataclass
class Scene:
    name: str
    frame: str | None
    vehicle: object | None            # offboard.config.Vehicle, if its file could be read
    vehicle_name: str | None
    goal: np.ndarray | None           # map frame
    start: np.ndarray                 # map frame
    reached: bool | None
    t_reached: float | None           # log time of the goal-reached instant
    time_to_goal: float | None
    outcome: str                      # one short phrase for titles
    summary_path: str | None
    notes: list[str] = field(default_factory=list)
    routes: list = field(default_factory=list)     # [(name, (n, 3) map-frame waypoints)]: planned, flown
    stalls: list = field(default_factory=list)     # map-frame points where the flight stalled

    def title(self, min_clearance: float | None) -> str:
        parts = [self.name, self.vehicle_name or "vehicle unknown", self.outcome]
        if min_clearance is not None and np.isfinite(min_clearance):
            parts.append(f"min clearance {min_clearance:.2f} m")
        return " · ".join(parts)


def find_file(name: str | None, summary: dict | None) -> Path | None:
    """A path from a summary: as written (relative to the cwd), else beside the summary, else in the
    repository or the package's data (`configs/...`)."""
    if not name:
        return None
    p = Path(name)
    cands = [p]
    if not p.is_absolute():
        if summary and summary.get("_path"):
            cands.append(Path(summary["_path"]).parent / p)
        cands += [REPO_ROOT / p, PACKAGE_DATA / p]      # a checkout's configs/..., the bundled ones
    for c in cands:
        if c.is_file():
            return c
    return None


def _vector(summary: dict, *keys: str) -> np.ndarray | None:
    for k in keys:
        v = summary.get(k)
        if isinstance(v, list) and len(v) == 3:
            try:
                a = np.array(v, dtype=float)
            except (TypeError, ValueError):
                raise ViewerError(f"{summary.get('_path', 'summary')}: field '{k}' must be 3 numbers") from None
            if np.all(np.isfinite(a)):
                return a
    return None


def resolve_frame(log: FlightLog, summary: dict | None, obstacle_map, frame_flag: str | None) -> str | None:
    """The log's frame from every source that states one; they must agree, and agree with the map."""
    stated = []
    if log.frame:
        stated.append((log.frame, f"{log.source} (column 'frame')"))
    if summary and summary.get("frame"):
        stated.append((str(summary["frame"]), f"{summary.get('_path', 'summary')} (field 'frame')"))
    if frame_flag:
        stated.append((frame_flag, "--frame"))
    if len({f for f, _ in stated}) > 1:
        raise ViewerError("the log's frame is stated differently: "
                          + ", ".join(f"{f} in {w}" for f, w in stated))
    frame = stated[0][0] if stated else None
    if obstacle_map is not None:
        if frame is None:
            raise ViewerError(f"{log.source}: the log does not say its frame (no 'frame' column, no "
                              f"summary with a 'frame' field), so it cannot be checked against the map "
                              f"{obstacle_map.path} ({obstacle_map.frame}); pass --frame ENU|NED or --summary")
        if frame != obstacle_map.frame:
            raise ViewerError(f"the map {obstacle_map.path} is in {obstacle_map.frame} but the log "
                              f"{stated[0][1]} is in {frame}: a log and its map must share a frame")
    return frame


def _outcome(summary: dict | None) -> tuple[str, bool | None, float | None]:
    if not summary:
        return "outcome unknown (no summary)", None, None
    reached = summary.get("reached")
    ttg = summary.get("time_to_goal")
    ttg = float(ttg) if isinstance(ttg, (int, float)) else None
    if reached and ttg is not None:
        text = f"reached in {ttg:.1f} s"
    elif reached:
        text = "reached"
    else:
        why = summary.get("outcome") or summary.get("failure") or "not reached"
        text = f"{why}" if why != "reached" else "not reached"
    coll = summary.get("collisions")
    if isinstance(coll, int) and coll > 0:
        text += f", {coll} collision{'s' if coll > 1 else ''}"
    return text, (bool(reached) if reached is not None else None), ttg


def resolve_scene(log: FlightLog, obstacle_map, summary: dict | None, frame_flag: str | None = None) -> Scene:
    frame = resolve_frame(log, summary, obstacle_map, frame_flag)
    s = summary or {}
    notes = []
    vehicle, vname = None, None
    vpath = find_file(s.get("vehicle"), summary)
    if vpath is not None:
        from ..config import ConfigError, load_vehicle
        try:
            vehicle = load_vehicle(vpath)
            vname = vehicle.name
        except ConfigError as exc:
            notes.append(f"vehicle file unreadable ({exc})")
    if vname is None and s.get("vehicle"):
        vname = Path(str(s["vehicle"])).stem
    name = s.get("scene") or (Path(s["scenario"]).stem if s.get("scenario") else None)
    if not name and obstacle_map is not None and obstacle_map.path not in ("", "<empty>"):
        name = Path(obstacle_map.path).stem
    name = name or Path(log.source).stem
    goal = _vector(s, "goal_map", "goal")
    start = _vector(s, "start_map", "start")
    if start is None:
        start = log.p_map[0]
    outcome, reached, ttg = _outcome(summary)
    t_reached = None
    if reached and ttg is not None:
        t = log.num["t"]
        base = t[0]
        if "phase" in log.text and "fly" in log.text["phase"]:
            base = t[log.text["phase"].index("fly")]     # fly's time_to_goal counts from the fly phase
        if t[0] <= base + ttg <= t[-1] + 1e-6:
            t_reached = float(base + ttg)
        else:
            notes.append(f"time_to_goal {ttg:g} s falls outside the log")
    routes = [(label, np.asarray(s[k]["waypoints"], float)) for k, label in (("route", "route"),
                                                                             ("route_flown", "route after replanning"))
              if isinstance(s.get(k), dict) and s[k].get("waypoints")]
    stalls = [np.asarray(x["at_map"], float) for x in (s.get("stalls") or []) if x.get("at_map")]
    return Scene(name, frame, vehicle, vname, goal, start, reached, t_reached, ttg, outcome,
                 s.get("_path"), notes, routes, stalls)


def map_from_summary(summary: dict | None):
    """The map a summary names (field 'map'), loaded; None if it names none or it is not found."""
    if not summary or not summary.get("map"):
        return None
    p = find_file(summary["map"], summary)
    if p is None:
        return None
    from ..config import ConfigError, load_map
    try:
        return load_map(p)
    except ConfigError as exc:
        raise ViewerError(str(exc)) from None
