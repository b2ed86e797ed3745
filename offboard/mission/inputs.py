"""What a flight is given, resolved once for `fly`, the daemon and `mission`: the scenario, map,
vehicle and gains from the command line (FlyInputs), the safety margin and how it was made, the
goal criteria, signing, the baselines' gains, and the route follower. Raises ConfigError naming
the file or flag and the field; prints nothing but the notes it says it prints."""
from __future__ import annotations

import dataclasses
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from mavlink_px4.signing import SigningError, SigningOptions

from .. import defaults
from ..config import ConfigError, check_point_free, load_gains, load_map, load_scenario, load_vehicle
from ..config.maps import empty_map
from ..paths import resolve_config


def _flag(kind: str, flag: str, value: str) -> str:
    """A --scenario/--map/--vehicle/--gains value: a file path, or a bundled config's name."""
    return str(resolve_config(kind, value, "command line", flag))


@dataclass
class FlyInputs:
    map_path: str
    obstacle_map: object
    vehicle_path: str
    vehicle: object
    gains_path: str
    gains: object
    start_map: np.ndarray | None
    goal_map: np.ndarray
    t_max_s: float
    scene: str = ""          # the scenario's name, else the map file's stem (titles of figures)
    tolerance: tuple | None = None   # (position m, velocity m/s) a scenario file states, else None
    via: list = ()                   # waypoints before the goal (map frame), flown in turn
    world_path: str | None = None    # --sense: the world the bundled simulator's sensors see


def resolve_inputs(a, need_goal: bool = True) -> FlyInputs:
    """Scenario first, flags override. Raises ConfigError naming the file/flag and field."""
    sc = load_scenario(_flag("scenarios", "--scenario", a.scenario)) if getattr(a, "scenario", None) else None
    map_path = _flag("maps", "--map", a.map) if a.map else (sc.map_path if sc else None)
    sense = getattr(a, "sense", None)
    world_path = (_flag("maps", "--world", a.world) if getattr(a, "world", None) else map_path) if sense else None
    if sense and not a.map:
        map_path = None                               # sensing only: the companion knows nothing in advance
    if map_path is None and not sense:
        raise ConfigError("command line", "--map", "a map is required (--map FILE or --scenario FILE)")
    if sense and world_path is None and a.connect is None:
        raise ConfigError("command line", "--world", "--sense with the bundled simulator needs the world its "
                                                     "sensors see (--world FILE, --scenario or --map)")
    if map_path is None:                              # an empty prior in the world's frame (coordinates only)
        frame = getattr(a, "frame", None) or (load_map(world_path).frame if world_path else "ENU")
        m = dataclasses.replace(empty_map(frame), path="<sensed>")
    else:
        m = load_map(map_path, getattr(a, "voxel", None))
    if a.vehicle:
        vpath = _flag("vehicles", "--vehicle", a.vehicle)
    elif sc and sc.fly:
        vpath = sc.fly.vehicle_path
    else:
        vpath = str(resolve_config("vehicles", defaults.VEHICLE))
    vehicle = load_vehicle(vpath)
    m = m.with_ground_default(vehicle.gravity_mps2)      # the ground: docs/OBSTACLES.md
    if a.gains:
        gpath = _flag("gains", "--gains", a.gains)
    elif sc and sc.fly and not a.vehicle:
        gpath = sc.fly.gains_path
    else:
        gpath = str(resolve_config("gains", defaults.RATE_GAINS.get(vehicle.name, defaults.FALLBACK_RATE_GAINS)))
    gains = load_gains(gpath)
    goal = np.array(a.goal, float) if getattr(a, "goal", None) else (sc.goal_map if sc else m.goal_map)
    if goal is None and need_goal:
        raise ConfigError("command line", "--goal", "a goal is required (--goal X Y Z or --scenario FILE)")
    start = np.array(a.start, float) if a.start else (sc.start_map if sc else m.start_map)
    via = [np.array(w, float) for w in (getattr(a, "waypoints", None) or getattr(a, "via", None) or [])]
    labels = list(getattr(a, "waypoint_labels", None) or [f"--via {k}" for k in range(len(via))])
    for name, p in (("--goal", goal), ("--start", start), *zip(labels, via)):
        if p is not None:
            if not np.all(np.isfinite(p)):
                raise ConfigError("command line", name, f"{list(p)} is not a finite point")
            check_point_free(m, p, map_path, name, margin=margin_for_points(a, vehicle))
    t_max = a.t_max if getattr(a, "t_max", None) else (sc.fly.t_max_s if sc and sc.fly else defaults.T_MAX_S)
    tol = (sc.position_tol_m, sc.velocity_tol_mps) if sc is not None and sc.tolerance_given else None
    return FlyInputs(map_path or "<sensed>", m, vpath, vehicle, gpath, gains, start, goal, t_max,
                     sc.name if sc else Path(map_path or world_path or "sensed").stem, tol, via, world_path)


def signing_options(a) -> SigningOptions:
    """--signing-key / --require-signing as typed values; MAVSDK 4 has no MAVLink 2 signing.
    Raises SigningError (docs/ROBUSTNESS.md)."""
    opts = SigningOptions.from_flags(getattr(a, "signing_key", None), bool(getattr(a, "require_signing", False)))
    if opts.enabled and getattr(a, "backend", "pymavlink") == "mavsdk":
        raise SigningError("--backend mavsdk cannot be used on a signed link (MAVSDK 4 has no MAVLink 2 "
                           "signing); use --backend pymavlink with --signing-key")
    return opts


def margin_for_points(a, vehicle) -> float:
    """A start or goal must leave room for the vehicle's body. Nearer than the safety margin is
    accepted: that obstacle's margin shrinks to fit (controller.fitted_margins, a note says so)."""
    return float(vehicle.radius_m)


def baseline_overrides(a) -> dict:
    """--baseline-gain KEY=VALUE ... as a dict (checked by BaselineGains.with_overrides)."""
    out = {}
    for item in getattr(a, "baseline_gain", None) or []:
        k, sep, v = item.partition("=")
        if not sep:
            raise ValueError(f"--baseline-gain {item!r}: expected KEY=VALUE")
        out[k.strip()] = float(v)
    return out


def follower_for(route, ctl, g):
    """The route follower for a route, with the gains' speed governor (docs/ROUTE.md)."""
    from ..route import RouteFollower
    return RouteFollower(route, ctl.obstacles, kp=g.kp, L=g.goal_saturation_m, kv=g.kv, v_max=g.route_v_max_mps,
                         c_v=g.route_speed_per_m, v_min=g.route_v_min_mps)


def bundled_estimator(a, vehicle) -> str:
    """What the bundled simulator's telemetry is: its --estimator (fly's, or one passed with
    --sim-arg), else the vehicle file's sim.estimator (off: the true state)."""
    extra = list(getattr(a, "sim_arg", None) or [])
    for i, x in enumerate(extra):
        if x.startswith("--estimator="):
            return x.split("=", 1)[1]
        if x == "--estimator" and i + 1 < len(extra):
            return extra[i + 1]
    if getattr(a, "estimator", None):
        return a.estimator
    return str((getattr(vehicle, "sim", None) or {}).get("estimator", "off"))


def margin_parts(a, vehicle) -> tuple[float, str]:
    """(margin m, how it was made): --clearance-margin, else the vehicle's radius plus the bound on
    its position estimate's error, which the bundled simulator with its estimator off does not have
    (its telemetry is the true state)."""
    if getattr(a, "clearance_margin", None) is not None:
        return float(a.clearance_margin), "--clearance-margin"
    r, e = float(vehicle.radius_m), float(vehicle.position_error_m)
    if getattr(a, "connect", None) is None and bundled_estimator(a, vehicle) == "off":
        return r, f"radius {r:g} m; the bundled simulator's telemetry is the truth (--estimator off)"
    if e <= 0:
        return r, f"radius {r:g} m; the vehicle file gives no position-error bound"
    return r + e, f"radius {r:g} m + position-estimate error bound {e:g} m"


def safety_margin(a, vehicle) -> float:
    """Obstacles grow by this (margin_parts)."""
    return margin_parts(a, vehicle)[0]


# The goal tolerance an estimated state can meet: hovering on PX4 the estimate's distance to the
# point has p99 0.39 m and the blended speed p99 0.50 m/s (docs/COMPANION.md, "Goal and climb criteria").
ESTIMATE_TOL = (0.5, 0.5)


def goal_tolerance(a, inp, estimated: bool):
    """A scenario's stated tolerance, no tighter than an estimated state can meet (said once)."""
    tol = inp.tolerance
    if tol is None or not estimated:
        return tol
    wide = (max(tol[0], ESTIMATE_TOL[0]), max(tol[1], ESTIMATE_TOL[1]))
    if wide != tuple(tol) and not getattr(a, "quiet", False):
        print(f"offboard fly: note: the scenario's goal tolerance {tol[0]:g} m / {tol[1]:g} m/s is tighter than an "
              f"estimated state holds still; using {wide[0]:g} m / {wide[1]:g} m/s (--pos-tol/--vel-tol set it)",
              file=sys.stderr)
    return wide


def criteria(a, tolerance=None) -> dict:
    """The goal and climb criteria: the command line's, else a scenario's stated tolerance
    (position, velocity), else MissionConfig's defaults."""
    names = {"pos_tol": "pos_tol_m", "vel_tol": "vel_tol_mps", "dwell": "dwell_s",
             "climb_timeout": "climb_timeout_s"}
    out = {}
    if tolerance is not None:
        out["pos_tol_m"], out["vel_tol_mps"] = float(tolerance[0]), float(tolerance[1])
    out.update({key: float(getattr(a, flag)) for flag, key in names.items() if getattr(a, flag, None) is not None})
    return out
