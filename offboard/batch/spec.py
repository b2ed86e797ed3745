"""Batch spec (docs/BATCH.md): load, validate, expand into flights.

Every problem is a ConfigError naming the spec file and the dotted key. A flight is a plain,
JSON-able dict of every parameter that can change its result; its key is a hash of that dict,
so the same spec gives the same flights and a re-run can skip those already in the results.
"""
from __future__ import annotations

import hashlib
import itertools
import json
import math
import re
import subprocess
import sys
from dataclasses import dataclass, fields
from pathlib import Path

from .. import defaults, worlds
from ..config import ConfigError
from ..config.fields import Fields, read_yaml, resolve
from ..config.gains import Gains
from ..mission.options import FLY
from ..paths import is_path, resolve_config
from ..scenes import DEBRIS_GOAL, DEBRIS_START, FOREST_GOAL, FOREST_START, GENERATORS
from ..tables import Param, Table

RUNNERS = ("inprocess", "mavlink")
TOP_KEYS = {"version", "name", "runner", "scenes", "vehicles", "gains", "disturbances", "runner_options",
            "methods", "method_options", "sensing"}
METHOD_OPTION_KEYS = {"route", "rate_hz", "baseline_gains"}
METHOD_ENTRY_KEYS = {"name", "gains", "baseline_gains"}   # a `methods` entry given as a mapping
GENERATOR_ENDS = {"forest": (FOREST_START, FOREST_GOAL), "debris": (DEBRIS_START, DEBRIS_GOAL),
                  "poisson_forest": (worlds.FOREST_START, worlds.FOREST_GOAL),
                  "columns_circles": (worlds.CC_START, worlds.CC_GOAL)}
DEFAULT_VEHICLE = {"inprocess": "paper_quadrotor", "mavlink": "px4_sih_quadx"}
DEFAULT_GAINS = {"inprocess": defaults.TORQUE_GAINS, "mavlink": defaults.RATE_GAINS}   # runner -> vehicle -> gains


def _fly(name: str, fly_name: str, default, doc: str | None = None) -> Param:
    """A mavlink-runner option that is a `fly` option: its type, unit and range from fly's
    declaration (offboard/mission/options.py), the batch's own default."""
    o = FLY[fly_name]
    return Param(name, o.type, o.unit, doc or f"`offboard fly --{fly_name.replace('_', '-')}`: {o.doc}", default,
                 min=o.min, max=o.max, gt=o.gt)


# runner_options, one table per runner (docs/PARAMETERS.md, "Batch spec")
RUNNER_OPTIONS = {
    "inprocess": Table("runner_options (inprocess)", "`runner: inprocess`: the paper's torque-level plant, in process", (
        Param("dt_s", "float", "s", "integration step", 0.0005, min=1e-5, max=0.1),
        Param("t_max_s", "float", "s", "flight time limit", 60.0, min=0.1, max=1e5),
        Param("pos_tol_m", "float", "m", "goal reached within this distance", 0.1, min=1e-4, max=100.0),
        Param("vel_tol_mps", "float", "m/s", "... below this speed", 0.05, min=1e-4, max=100.0),
        Param("drag_nspm", "float", "N s/m", "linear drag of the plant, and known to the law (absent: the vehicle's; "
              "the paper's quadrotor has none: wind needs drag to act)", None, min=0.0, max=100.0),
        Param("wind_compensation", "str", "", "steady: the law's known force includes the mean wind's drag (what the "
              "companion's force observer converges to); none: the law knows nothing of the wind", "steady",
              choices=("steady", "none")))),
    "mavlink": Table("runner_options (mavlink)", "`runner: mavlink`: `offboard fly` against the bundled "
                     "simulator, lockstep (its options from fly's declaration)", (
        _fly("t_max_s", "t_max", FLY["t_max"].fallback,
             "`offboard fly --t-max`: time limit of a flight, from the first OFFBOARD request"),
        _fly("rate_hz", "rate", FLY["rate"].default),
        _fly("pos_tol_m", "pos_tol", 0.2),
        _fly("vel_tol_mps", "vel_tol", 0.2),
        Param("airborne", "bool", "", "the simulator starts hovering at the start", True),
        Param("wall_timeout_s", "float", "s", "a flight that runs longer in wall time is stopped and recorded as "
              "`wall_timeout`", 600.0, min=10.0, max=1e5))),
}
# a flight's runner options as the runners read them (the flight itself keeps the JSON-able dict)
RUNNER_RECORDS = {k: t.dataclass(f"{k.capitalize()}Options", __name__) for k, t in RUNNER_OPTIONS.items()}


def runner_options(f: dict):
    """The flight's `options` as its runner's frozen record (InprocessOptions, MavlinkOptions)."""
    return RUNNER_RECORDS[f["runner"]](**f["options"])
WIND_KEYS = {"speed_mps", "from_deg", "vertical_mps", "turbulence", "turbulence_intensity", "seed", "altitude_m"}
FAULT_KEYS = {"in", "out", "seed", "links"}
GAIN_KEYS = [f.name for f in fields(Gains)]
SENSES = ("map", "range", "depth", "both")     # map: the map given, no sensing (the reference)
# sensing axis -> (simulator flag, min, max); None in a list: the sensor's default
SENSING_AXES = {"noise": ("--sensor-noise", 0.0, 0.5), "dropout": ("--sensor-dropout", 0.0, 1.0),
                "latency_ms": ("--sensor-latency-ms", 0.0, 2000.0), "fov_deg": ("--sensor-fov", 5.0, 360.0),
                "rate_hz": ("--sensor-rate", 0.5, 200.0)}
HEADINGS = ("auto", "estimate", "off")     # the companion's --sensed-heading (docs/SENSING.md "Heading")
SENSING_KEYS = {"sense", "prior_map", "seed", "heading", *SENSING_AXES}


@dataclass(frozen=True)
class Spec:
    path: str
    name: str
    runner: str
    flights: list          # list of flight dicts, in spec order

    def __len__(self) -> int:
        return len(self.flights)


def flight_key(flight: dict) -> str:
    """16 hex digits of SHA-1 over the canonical JSON of the flight's parameters."""
    doc = json.dumps(flight, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha1(doc.encode()).hexdigest()[:16]


def _err(path, key, problem):
    raise ConfigError(path, key, problem)


def _check_keys(d, allowed, path, prefix):
    if not isinstance(d, dict):
        _err(path, prefix, f"must be a mapping, got {type(d).__name__}")
    for k in d:
        if k not in allowed:
            _err(path, f"{prefix}.{k}" if prefix else str(k),
                 f"unknown key (expected one of: {', '.join(sorted(allowed))})")


def _axis(value, path, key, kind=float, allow_str=False):
    """A grid axis: a scalar (one value) or a non-empty list of values."""
    vals = value if isinstance(value, list) else [value]
    if not vals:
        _err(path, key, "empty grid: give at least one value")
    out = []
    for i, v in enumerate(vals):
        k = f"{key}[{i}]" if isinstance(value, list) else key
        if allow_str and isinstance(v, str):
            out.append(v)
            continue
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            _err(path, k, f"{v!r} is not a number")
        if not math.isfinite(float(v)):
            _err(path, k, f"{v!r} is not finite")
        out.append(kind(v))
    return out


def _point(v, path, key):
    if not (isinstance(v, list) and len(v) == 3):
        _err(path, key, "must be a list of 3 numbers [x, y, z] (map frame)")
    return [float(x) for x in _axis(v, path, key)]


def _seeds(v, path, key):
    if isinstance(v, dict):
        _check_keys(v, {"from", "to"}, path, key)
        if "from" not in v or "to" not in v:
            _err(path, key, "a seed range needs both 'from' and 'to' (inclusive)")
        a, b = v["from"], v["to"]
        for k, x in (("from", a), ("to", b)):
            if isinstance(x, bool) or not isinstance(x, int) or x < 0:
                _err(path, f"{key}.{k}", f"{x!r} is not a non-negative integer")
        if b < a:
            _err(path, key, f"seed range reversed: from {a} > to {b}")
        return list(range(a, b + 1))
    seeds = v if isinstance(v, list) else [v]
    if not seeds:
        _err(path, key, "empty seed list")
    for i, x in enumerate(seeds):
        if isinstance(x, bool) or not isinstance(x, int) or x < 0:
            _err(path, f"{key}[{i}]", f"{x!r} is not a non-negative integer")
    return [int(x) for x in seeds]


def _scenes(doc, path):
    scenes = doc.get("scenes")
    if not isinstance(scenes, list) or not scenes:
        _err(path, "scenes", "must be a non-empty list of scenes (generator + seeds, or map + start + goal)")
    out = []
    for i, s in enumerate(scenes):
        key = f"scenes[{i}]"
        if not isinstance(s, dict):
            _err(path, key, "must be a mapping")
        if "generator" in s:
            _check_keys(s, {"generator", "seeds", "start", "goal"}, path, key)
            gen = s["generator"]
            if gen not in GENERATORS:
                _err(path, f"{key}.generator", f"unknown generator {gen!r} (expected {', '.join(GENERATORS)})")
            start, goal = GENERATOR_ENDS[gen]
            start = _point(s["start"], path, f"{key}.start") if "start" in s else list(start)
            goal = _point(s["goal"], path, f"{key}.goal") if "goal" in s else list(goal)
            for seed in _seeds(s.get("seeds", 0), path, f"{key}.seeds"):
                out.append({"kind": gen, "seed": seed, "map": None, "start": start, "goal": goal})
        elif "map" in s:
            _check_keys(s, {"map", "start", "goal", "name"}, path, key)
            mp = resolve(path, str(s["map"]))
            if not mp.is_file():
                _err(path, f"{key}.map", f"no such file: {mp}")
            for k in ("start", "goal"):
                if k not in s:
                    _err(path, f"{key}.{k}", "missing: a map scene needs start and goal (map frame)")
            out.append({"kind": "map", "seed": 0, "map": str(mp.resolve()), "name": s.get("name", mp.stem),
                        "start": _point(s["start"], path, f"{key}.start"),
                        "goal": _point(s["goal"], path, f"{key}.goal")})
        else:
            _err(path, key, "a scene needs 'generator' (with 'seeds') or 'map' (with 'start' and 'goal')")
    return out


def _vehicles(doc, path, runner):
    v = doc.get("vehicles", [DEFAULT_VEHICLE[runner]])
    vals = v if isinstance(v, list) else [v]
    if not vals:
        _err(path, "vehicles", "empty grid: give at least one vehicle")
    out = []
    for i, name in enumerate(vals):
        key = f"vehicles[{i}]" if isinstance(v, list) else "vehicles"
        if not isinstance(name, str):
            _err(path, key, f"{name!r}: expected a vehicle name or file")
        if is_path(name):      # as written (cwd), else beside the spec
            p = Path(name) if Path(name).is_absolute() or Path(name).exists() else resolve(path, name)
        else:
            p = resolve_config("vehicles", name, path, key)
        if not p.is_file():
            _err(path, key, f"no such vehicle {name!r} ({p})")
        from ..config import load_vehicle
        out.append((name, str(p.resolve()), load_vehicle(p)))
    return out


def _gain_cases(doc, path, runner, vehicles):
    g = doc.get("gains", {}) or {}
    _check_keys(g, {"file", "grid", "cases"}, path, "gains")
    grid = g.get("grid", {}) or {}
    _check_keys(grid, set(GAIN_KEYS), path, "gains.grid")
    axes = [(k, _axis(vals, path, f"gains.grid.{k}", allow_str=False)) for k, vals in grid.items()]
    cases = g.get("cases", [{}])
    if not isinstance(cases, list) or not cases:
        _err(path, "gains.cases", "empty list: give at least one case (a mapping of gain keys)")
    for i, c in enumerate(cases):
        _check_keys(c, set(GAIN_KEYS), path, f"gains.cases[{i}]")
    combos = []
    for c in cases:
        for vals in itertools.product(*[a[1] for a in axes]):
            combos.append({**c, **dict(zip([a[0] for a in axes], vals))})
    out = []
    from ..config.gains import parse_gains
    for vname, vpath, veh in vehicles:
        if g.get("file"):
            gp = resolve(path, str(g["file"]))
        else:
            dflt = DEFAULT_GAINS[runner].get(veh.name)
            if dflt is None:
                _err(path, "gains.file", f"no default gains for vehicle {veh.name} with runner {runner}: name a file")
            gp = resolve_config("gains", dflt, path, "gains.file")
        if not gp.is_file():
            _err(path, "gains.file", f"no such file: {gp}")
        base = read_yaml(gp)
        for combo in combos:
            doc_g = {**base, **combo}
            parse_gains(doc_g, f"{path}: gains {combo} over {gp}")     # validates the values
            out.append((vname, vpath, veh, str(gp.resolve()), combo, doc_g))
    return out


def _wind_cases(d, path):
    if d is None:
        return [None]
    _check_keys(d, WIND_KEYS, path, "disturbances.wind")
    if "turbulence" in d and "turbulence_intensity" in d:
        _err(path, "disturbances.wind.turbulence_intensity", "give turbulence or turbulence_intensity, not both")
    speeds = _axis(d.get("speed_mps", 0.0), path, "disturbances.wind.speed_mps")
    dirs = _axis(d.get("from_deg", 0.0), path, "disturbances.wind.from_deg")
    vert = _axis(d.get("vertical_mps", 0.0), path, "disturbances.wind.vertical_mps")
    tkey = "turbulence_intensity" if "turbulence_intensity" in d else "turbulence"
    turb = _axis(d.get(tkey, 0.0), path, f"disturbances.wind.{tkey}", allow_str=(tkey == "turbulence"))
    for i, t in enumerate(turb):
        if isinstance(t, str) and t not in ("light", "moderate", "severe"):
            _err(path, f"disturbances.wind.{tkey}", f"{t!r}: expected a sigma in m/s or light|moderate|severe")
        if not isinstance(t, str) and t < 0:
            _err(path, f"disturbances.wind.{tkey}", f"{t!r} is negative")
    for k, vals in (("speed_mps", speeds),):
        if any(x < 0 or x > 50 for x in vals):
            _err(path, f"disturbances.wind.{k}", "wind speed must be within 0..50 m/s")
    seed = d.get("seed", "scene")
    if seed != "scene" and (isinstance(seed, bool) or not isinstance(seed, int) or seed < 0):
        _err(path, "disturbances.wind.seed", f"{seed!r}: expected 'scene' (the scene's seed) or an integer >= 0")
    alt = _axis(d.get("altitude_m", 5.0), path, "disturbances.wind.altitude_m")[0]
    out = []
    for s, fr, vz, t in itertools.product(speeds, dirs, vert, turb):
        sigma = t if (isinstance(t, str) or tkey == "turbulence") else round(t * s, 9)
        out.append({"speed_mps": s, "from_deg": fr, "vertical_mps": vz, "turbulence": sigma,
                    "turbulence_intensity": None if tkey == "turbulence" else t, "seed": seed, "altitude_m": alt})
    return out


def _fault_cases(d, path):
    if d is None:
        return [None]
    _check_keys(d, FAULT_KEYS, path, "disturbances.faults")
    ins = d.get("in", "")
    outs = d.get("out", "")
    ins, outs = (ins if isinstance(ins, list) else [ins]), (outs if isinstance(outs, list) else [outs])
    if not ins or not outs:
        _err(path, "disturbances.faults", "empty grid")
    for k, vals in (("in", ins), ("out", outs)):
        for v in vals:
            problem = _fault_problem(str(v))
            if problem:
                _err(path, f"disturbances.faults.{k}", f"{v!r}: {problem}")
    seed = d.get("seed", "scene")
    if seed != "scene" and (isinstance(seed, bool) or not isinstance(seed, int) or seed < 0):
        _err(path, "disturbances.faults.seed", f"{seed!r}: expected 'scene' or an integer >= 0")
    links = str(d.get("links", "api"))
    return [{"in": str(a), "out": str(b), "seed": seed, "links": links} for a, b in itertools.product(ins, outs)]


# the simulator's --fault-in/--fault-out keys (sim/faults.py validates ranges when it starts)
FAULT_SPEC_KEYS = ("loss", "burst", "delay_ms", "jitter_ms", "dup", "reorder")


def _fault_problem(text: str) -> str | None:
    for part in filter(None, (p.strip() for p in text.split(","))):
        k, sep, v = part.partition("=")
        if not sep or k.strip() not in FAULT_SPEC_KEYS:
            return f"{part!r}: expected KEY=VALUE with KEY in {', '.join(FAULT_SPEC_KEYS)}"
        try:
            x = float(v)
        except ValueError:
            return f"{k.strip()}: {v!r} is not a number"
        if not math.isfinite(x) or x < 0:
            return f"{k.strip()}: {v!r} must be finite and >= 0"
    return None


def simulator_flags() -> str:
    """`python -m sim --help` text (the flags the simulator has; read, never imported)."""
    r = subprocess.run([sys.executable, "-m", "sim", "--help"], capture_output=True, text=True, timeout=60)
    return r.stdout


def _estimator_cases(d, path):
    """Estimator-error model (the simulator's): {flag: value or [values]} -> --flag value."""
    if d is None:
        return [None]
    if not isinstance(d, dict) or not d:
        _err(path, "disturbances.estimator", "must be a non-empty mapping of simulator flags to values")
    helptext = simulator_flags()
    axes = []
    for k, v in d.items():
        flag = "--" + str(k).replace("_", "-")
        if not re.search(rf"(^|\s){re.escape(flag)}(\s|=|$)", helptext, re.M):
            _err(path, f"disturbances.estimator.{k}", f"the simulator has no flag {flag} (python -m sim --help)")
        axes.append((flag, _axis(v, path, f"disturbances.estimator.{k}", kind=lambda x: x, allow_str=True)))
    return [dict(zip([a[0] for a in axes], vals)) for vals in itertools.product(*[a[1] for a in axes])]


def _options(doc, path, runner):
    o = doc.get("runner_options", {}) or {}
    return RUNNER_OPTIONS[runner].read(Fields(o, path, "runner_options"))


def _methods(doc, path, runner, dist):
    """The `methods` axis (docs/BASELINES.md): [None] when absent (the runner's own law, as before);
    else one {name, route, rate_hz, baseline_gains} per method."""
    if "methods" not in doc:
        if "method_options" in doc:
            _err(path, "method_options", "given without methods")
        return [None]
    from ..baselines import METHODS, BaselineGains
    from ..mission.methods import CONTROLLERS
    entries = doc["methods"] if isinstance(doc["methods"], list) else [doc["methods"]]
    if not entries:
        _err(path, "methods", "empty list: give at least one of " + ", ".join(METHODS))
    names, own = [], []     # own: an entry's {gains, baseline_gains} (a mapping entry), else None
    for i, e in enumerate(entries):
        key = f"methods[{i}]" if isinstance(doc["methods"], list) else "methods"
        if isinstance(e, dict):     # {name, gains: {...}, baseline_gains: {...}}: one method with its own gains
            _check_keys(e, METHOD_ENTRY_KEYS, path, key)
            if "name" not in e:
                _err(path, f"{key}.name", "missing: a method entry needs a name")
            for k in ("gains", "baseline_gains"):
                if not isinstance(e.get(k, {}) or {}, dict):
                    _err(path, f"{key}.{k}", "must be a mapping")
            _check_keys(e.get("gains", {}) or {}, set(GAIN_KEYS), path, f"{key}.gains")
            own.append({"gains": dict(e.get("gains", {}) or {}), "baseline_gains": dict(e.get("baseline_gains", {}) or {}),
                        "key": key})
            e = e["name"]
        else:
            own.append(None)
        names.append(e)
        if e not in METHODS:
            _err(path, key, f"unknown method {e!r} (expected {', '.join(METHODS)})")
        if e not in CONTROLLERS:
            _err(path, key, f"{e}: not implemented yet (docs/BASELINES.md)")
    o = doc.get("method_options", {}) or {}
    _check_keys(o, METHOD_OPTION_KEYS, path, "method_options")
    bg = o.get("baseline_gains", {}) or {}
    try:
        BaselineGains().with_overrides(bg)
    except (ValueError, TypeError) as exc:
        _err(path, "method_options.baseline_gains", str(exc))
    for ow in own:
        if ow is not None:
            try:
                BaselineGains().with_overrides({**bg, **ow["baseline_gains"]})
            except (ValueError, TypeError) as exc:
                _err(path, f"{ow['key']}.baseline_gains", str(exc))
    route = o.get("route", True)
    if not isinstance(route, bool):
        _err(path, "method_options.route", f"{route!r}: expected true or false")
    rate = o.get("rate_hz", defaults.RATE_HZ)
    if isinstance(rate, bool) or not isinstance(rate, (int, float)) or not 1.0 <= rate <= 1000.0:
        _err(path, "method_options.rate_hz", f"{rate!r}: expected a number within 1..1000")
    if runner == "inprocess" and dist.get("wind") is not None:
        _err(path, "disturbances.wind", "the rate-level in-process loop (methods) has no wind yet: use runner mavlink")
    out = []
    for n, ow in zip(names, own):
        b = {**bg, **(ow["baseline_gains"] if ow else {})}
        m = {"name": n, "route": route, "rate_hz": float(rate), "baseline_gains": {k: float(v) for k, v in b.items()}}
        if ow is not None and ow["gains"]:
            m["gains"] = {k: float(v) for k, v in ow["gains"].items()}     # over the spec's gain case
            m["gains_key"] = ow["key"]
        out.append(m)
    return out


def _sensing_cases(d, path, runner, key="sensing"):
    """The `sensing` axes (docs/SENSING.md, docs/BATCH.md): [None] when absent; else one
    {sense, prior_map, seed, heading, noise, dropout, latency_ms, fov_deg, rate_hz} per combination."""
    if d is None:
        return [None]
    if runner != "mavlink":
        _err(path, "sensing", "the sensors are the bundled simulator's: use runner mavlink")
    if isinstance(d, list):             # a list of cases: each expanded, in turn
        if not d:
            _err(path, "sensing", "empty list: give at least one case")
        out = []
        for i, c in enumerate(d):
            for x in _sensing_cases(c, f"{path}", runner, f"sensing[{i}]"):
                if x not in out:
                    out.append(x)
        return out
    _check_keys(d, SENSING_KEYS, path, key)
    senses = d.get("sense", "range")
    senses = senses if isinstance(senses, list) else [senses]
    if not senses:
        _err(path, f"{key}.sense", "empty grid: give at least one of " + ", ".join(SENSES))
    for i, x in enumerate(senses):
        if x not in SENSES:
            _err(path, f"{key}.sense[{i}]", f"{x!r}: expected one of {', '.join(SENSES)}")
    prior = d.get("prior_map", False)
    if not isinstance(prior, bool):
        _err(path, f"{key}.prior_map", f"{prior!r}: expected true (the map and the sensors) or false (sensors only)")
    seed = d.get("seed", "scene")
    if seed != "scene" and (isinstance(seed, bool) or not isinstance(seed, int) or seed < 0):
        _err(path, f"{key}.seed", f"{seed!r}: expected 'scene' (the scene's seed) or an integer >= 0")
    heads = d.get("heading", "auto")
    # YAML 1.1 reads a bare `off` as false: taken as "off" (true is no heading mode: refused)
    heads = ["off" if x is False else x for x in (heads if isinstance(heads, list) else [heads])]
    if not heads:
        _err(path, f"{key}.heading", "empty grid: give at least one of " + ", ".join(HEADINGS))
    for i, x in enumerate(heads):
        if x not in HEADINGS:
            _err(path, f"{key}.heading", f"{x!r}: expected one of {', '.join(HEADINGS)}")
    axes = []
    for k, (_, lo, hi) in SENSING_AXES.items():
        v = d.get(k, None)
        vals = v if isinstance(v, list) else [v]
        if not vals:
            _err(path, f"{key}.{k}", "empty grid: give at least one value (null: the sensor's default)")
        for i, x in enumerate(vals):
            where = f"{key}.{k}[{i}]" if isinstance(v, list) else f"{key}.{k}"
            if x is None:
                continue
            if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(float(x)) or not lo <= x <= hi:
                _err(path, where, f"{x!r}: expected a number within {lo:g}..{hi:g} (or null: the sensor's default)")
        axes.append((k, [None if x is None else float(x) for x in vals]))
    out = []
    for sense in senses:
        for head, vals in itertools.product(heads, itertools.product(*[a[1] for a in axes])):
            case = {"sense": sense, "prior_map": prior if sense != "map" else True, "seed": seed,
                    "heading": head if sense != "map" else "off", **dict(zip([a[0] for a in axes], vals))}
            if case not in out:
                out.append(case)
    return out


def load_spec(path: str | Path) -> Spec:
    path = str(path)
    doc = read_yaml(path)
    _check_keys(doc, TOP_KEYS, path, "")
    if doc.get("version", 1) != 1:
        _err(path, "version", f"{doc.get('version')!r}: this release reads version 1")
    runner = doc.get("runner")
    if runner not in RUNNERS:
        _err(path, "runner", f"unknown runner {runner!r} (expected {' or '.join(RUNNERS)})")
    scenes = _scenes(doc, path)
    vehicles = _vehicles(doc, path, runner)
    gains = _gain_cases(doc, path, runner, vehicles)
    dist = doc.get("disturbances", {}) or {}
    _check_keys(dist, {"wind", "faults", "estimator"}, path, "disturbances")
    winds = _wind_cases(dist.get("wind"), path)
    faults = _fault_cases(dist.get("faults"), path)
    estim = _estimator_cases(dist.get("estimator"), path)
    if runner == "inprocess":
        for k in ("faults", "estimator"):
            if dist.get(k) is not None:
                _err(path, f"disturbances.{k}", "the inprocess runner has no link and no estimator: use runner mavlink")
    opts = _options(doc, path, runner)
    methods = _methods(doc, path, runner, dist)
    sensing = _sensing_cases(doc.get("sensing"), path, runner)
    flights = []
    for scene, (vname, vpath, veh, gpath, combo, gdoc), wind, fault, est, meth, sens in itertools.product(
            scenes, gains, winds, faults, estim, methods, sensing):
        if wind is not None and wind["seed"] == "scene":
            wind = {**wind, "seed": scene["seed"]}
        if fault is not None and fault["seed"] == "scene":
            fault = {**fault, "seed": scene["seed"]}
        if est is not None and est.get("--estimator-seed") == "scene":     # one PX4 boot a scene
            est = {**est, "--estimator-seed": scene["seed"]}
        flights.append({"runner": runner, "scene": scene, "vehicle": vname, "vehicle_file": vpath,
                        "gains_file": gpath, "gains_override": combo,
                        "gains": {k: gdoc[k] for k in GAIN_KEYS if k in gdoc},
                        "wind": wind, "faults": fault, "estimator": est, "options": opts})
        if meth is not None:            # only when the spec names methods: older specs keep their keys
            meth = dict(meth)
            mg, mkey = meth.pop("gains", None), meth.pop("gains_key", None)
            if mg:                      # a method entry's own gains, over the case (the rows' gain_* columns)
                doc_m = {**gdoc, **mg}
                from ..config.gains import parse_gains
                parse_gains(dict(doc_m), f"{path}: {mkey}.gains")     # validates the values (ConfigError)
                flights[-1]["gains_override"] = {**combo, **mg}
                flights[-1]["gains"] = {k: doc_m[k] for k in GAIN_KEYS if k in doc_m}
            flights[-1]["method"] = meth
        if sens is not None:            # only when the spec names sensing: older specs keep their keys
            flights[-1]["sensing"] = {**sens, "seed": scene["seed"] if sens["seed"] == "scene" else sens["seed"]}
    return Spec(path, str(doc.get("name", Path(path).stem)), runner, flights)
