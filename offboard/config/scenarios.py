"""Scenario files: map, start, goal, and per-use vehicle/gains (docs/CONTRACTS.md)."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .errors import ConfigError
from .fields import Fields, read_yaml, resolve
from .gains import Gains, load_gains
from .maps import ObstacleMap, check_point_free, load_map
from .vehicles import Vehicle, load_vehicle


@dataclass(frozen=True)
class RunSpec:
    """One way of running a scenario (in-process `reproduce`, or `fly` through MAVLink)."""

    vehicle: Vehicle
    gains: Gains
    vehicle_path: str
    gains_path: str
    dt_s: float
    t_max_s: float


@dataclass(frozen=True)
class Scenario:
    path: str
    name: str
    map: ObstacleMap
    map_path: str
    start_map: np.ndarray   # in the map's frame
    goal_map: np.ndarray
    position_tol_m: float
    velocity_tol_mps: float
    reproduce: RunSpec | None
    fly: RunSpec | None


def _run_spec(f: Fields, key: str, path: str) -> RunSpec | None:
    if not f.has(key):
        return None
    r = f.mapping(key)
    vpath = str(resolve(path, r.string("vehicle")))
    gpath = str(resolve(path, r.string("gains")))
    return RunSpec(vehicle=load_vehicle(vpath), gains=load_gains(gpath), vehicle_path=vpath,
                   gains_path=gpath, dt_s=r.number("dt_s", 0.01, positive=True),
                   t_max_s=r.number("t_max_s", positive=True))


def load_scenario(path: str | Path) -> Scenario:
    path = str(path)
    f = Fields(read_yaml(path), path)
    if f.raw("version") != 1:
        f.fail("version", f"unsupported scenario version {f.raw('version')!r}; this release reads 1")
    map_path = str(resolve(path, f.string("map")))
    m = load_map(map_path)
    start, goal = f.vector("start"), f.vector("goal")
    check_point_free(m, start, path, "start")
    check_point_free(m, goal, path, "goal")
    tol = f.mapping("tolerance", {"position_m": 0.1, "velocity_mps": 0.05})
    sc = Scenario(path=path, name=f.string("name"), map=m, map_path=map_path, start_map=start,
                  goal_map=goal, position_tol_m=tol.number("position_m", positive=True),
                  velocity_tol_mps=tol.number("velocity_mps", positive=True),
                  reproduce=_run_spec(f, "reproduce", path), fly=_run_spec(f, "fly", path))
    if sc.reproduce is None and sc.fly is None:
        raise ConfigError(path, "reproduce", "a scenario needs a `reproduce` or a `fly` section")
    return sc
