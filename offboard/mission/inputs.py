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
from .options import FLY, FlyOptions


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


def resolve_inputs(a: FlyOptions, need_goal: bool = True, labels: list | None = None) -> FlyInputs:
    """Scenario first, flags override. `labels`: how errors name the --via points (PX4's mission
    items for `offboard mission`). Raises ConfigError naming the file/flag and field."""
    sc = load_scenario(_flag("scenarios", "--scenario", a.scenario)) if a.scenario else None
    map_path = _flag("maps", "--map", a.map) if a.map else (sc.map_path if sc else None)
    sense = a.sense
    world_path = (_flag("maps", "--world", a.world) if a.world else map_path) if sense else None
    if sense and not a.map:
        map_path = None                               # sensing only: the companion knows nothing in advance
    if map_path is None and not sense:
        raise ConfigError("command line", "--map", "a map is required (--map FILE or --scenario FILE)")
    if sense and world_path is None and a.connect is None:
        raise ConfigError("command line", "--world", "--sense with the bundled simulator needs the world its "
                                                     "sensors see (--world FILE, --scenario or --map)")
    if map_path is None:                              # an empty prior in the world's frame (coordinates only)
        frame = a.frame or (load_map(world_path).frame if world_path else "ENU")
        m = dataclasses.replace(empty_map(frame), path="<sensed>")
    else:
        m = load_map(map_path, a.voxel)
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
    goal = np.array(a.goal, float) if a.goal else (sc.goal_map if sc else m.goal_map)
    if goal is None and need_goal:
        raise ConfigError("command line", "--goal", "a goal is required (--goal X Y Z or --scenario FILE)")
    start = np.array(a.start, float) if a.start else (sc.start_map if sc else m.start_map)
    via = [np.array(w, float) for w in a.via]
    labels = list(labels or [f"--via {k}" for k in range(len(via))])
    for name, p in (("--goal", goal), ("--start", start), *zip(labels, via)):
        if p is not None:
            if not np.all(np.isfinite(p)):
                raise ConfigError("command line", name, f"{list(p)} is not a finite point")
            check_point_free(m, p, map_path, name, margin=margin_for_points(a, vehicle))
    t_max = a.t_max if a.t_max else (sc.fly.t_max_s if sc and sc.fly else FLY["t_max"].fallback)
    tol = (sc.position_tol_m, sc.velocity_tol_mps) if sc is not None and sc.tolerance_given else None
    return FlyInputs(map_path or "<sensed>", m, vpath, vehicle, gpath, gains, start, goal, t_max,
                     sc.name if sc else Path(map_path or world_path or "sensed").stem, tol, via, world_path)


def signing_options(a: FlyOptions) -> SigningOptions:
    """--signing-key / --require-signing as typed values; MAVSDK 4 has no MAVLink 2 signing.
    Raises SigningError (docs/ROBUSTNESS.md)."""
    opts = SigningOptions.from_flags(a.signing_key, bool(a.require_signing))
    if opts.enabled and a.backend == "mavsdk":
        raise SigningError("--backend mavsdk cannot be used on a signed link (MAVSDK 4 has no MAVLink 2 "
                           "signing); use --backend pymavlink with --signing-key")
    return opts


def margin_for_points(a: FlyOptions, vehicle) -> float:
    """A start or goal must leave room for the vehicle's body. Nearer than the safety margin is
    accepted: that obstacle's margin shrinks to fit (controller.fitted_margins, a note says so)."""
    return float(vehicle.radius_m)


def baseline_overrides(a: FlyOptions) -> dict:
    """--baseline-gain KEY=VALUE ... as a dict (checked by BaselineGains.with_overrides)."""
    out = {}
    for item in a.baseline_gain:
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


def bundled_estimator(a: FlyOptions, vehicle) -> str:
    """What the bundled simulator's telemetry is: its --estimator (fly's, or one passed with
    --sim-arg), else the vehicle file's sim.estimator (off: the true state)."""
    extra = list(a.sim_arg)
    for i, x in enumerate(extra):
        if x.startswith("--estimator="):
            return x.split("=", 1)[1]
        if x == "--estimator" and i + 1 < len(extra):
            return extra[i + 1]
    if a.estimator:
        return a.estimator
    return str((getattr(vehicle, "sim", None) or {}).get("estimator", "off"))


def margin_parts(a: FlyOptions, vehicle) -> tuple[float, str]:
    """(margin m, how it was made): --clearance-margin, else the vehicle's radius plus the bound on
    its position estimate's error, which the bundled simulator with its estimator off does not have
    (its telemetry is the true state)."""
    if a.clearance_margin is not None:
        return float(a.clearance_margin), "--clearance-margin"
    r, e = float(vehicle.radius_m), float(vehicle.position_error_m)
    if a.connect is None and bundled_estimator(a, vehicle) == "off":
        return r, f"radius {r:g} m; the bundled simulator's telemetry is the truth (--estimator off)"
    if e <= 0:
        return r, f"radius {r:g} m; the vehicle file gives no position-error bound"
    return r + e, f"radius {r:g} m + position-estimate error bound {e:g} m"


def safety_margin(a: FlyOptions, vehicle) -> float:
    """Obstacles grow by this (margin_parts)."""
    return margin_parts(a, vehicle)[0]


# The goal tolerance an estimated state can meet: hovering on PX4 the estimate's distance to the
# point has p99 0.39 m and the blended speed p99 0.50 m/s (docs/COMPANION.md, "Goal and climb criteria").
ESTIMATE_TOL = (0.5, 0.5)


def goal_tolerance(a: FlyOptions, inp, estimated: bool):
    """A scenario's stated tolerance, no tighter than an estimated state can meet (said once)."""
    tol = inp.tolerance
    if tol is None or not estimated:
        return tol
    wide = (max(tol[0], ESTIMATE_TOL[0]), max(tol[1], ESTIMATE_TOL[1]))
    if wide != tuple(tol) and not a.quiet:
        print(f"offboard fly: note: the scenario's goal tolerance {tol[0]:g} m / {tol[1]:g} m/s is tighter than an "
              f"estimated state holds still; using {wide[0]:g} m / {wide[1]:g} m/s (--pos-tol/--vel-tol set it)",
              file=sys.stderr)
    return wide


def criteria(a: FlyOptions, tolerance=None) -> dict:
    """The goal and climb criteria: the command line's, else a scenario's stated tolerance
    (position, velocity), else MissionConfig's defaults."""
    out = {}
    if tolerance is not None:
        out["pos_tol_m"], out["vel_tol_mps"] = float(tolerance[0]), float(tolerance[1])
    given = {"pos_tol_m": a.pos_tol, "vel_tol_mps": a.vel_tol, "dwell_s": a.dwell, "climb_timeout_s": a.climb_timeout}
    out.update({key: float(v) for key, v in given.items() if v is not None})
    return out
