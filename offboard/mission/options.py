"""The commands' options, declared once (issue 19): `fly` (and `mission`), the daemon, what the
batch's mavlink runner gives `fly`, and the commands around a flight: `check`, the daemon's
clients (`goto`, `path`, `hold`, `status`, `reload-map`) and `view`.

Each option is an `Option`, a `Param` of offboard/tables.py (name, type, unit, range, default,
one-line doc) with its command-line spelling (`--name-with-dashes`, metavar, repeat, const).
From the declaration come: the argparse flags of offboard/cli.py (help text, default, range and
choices checks; `add_arguments`), the frozen options records the commands run on (`FlyOptions`,
`DaemonOptions`, made by `Table.dataclass`), the conversion of a parsed command line into them
(`from_namespace`; `CheckOptions`, `ClientOptions`, `ViewOptions` too), the command line a
`FlyOptions` stands for (`fly_argv`, the batch's mavlink runner), the batch spec's `runner_options` ranges (offboard/batch/spec.py) and the command
options' section of docs/PARAMETERS.md (scripts/gen_parameters.py).

An option whose absence means "someone else decides" (the scenario, the vehicle file) has the
default None and says what absence means in `absent`; where absence ends in a number, that number
is `fallback`, written here and read by the code that falls back on it (MissionConfig's goal
criteria, the point-cloud voxel).
"""
from __future__ import annotations

import argparse
import dataclasses
import math
from dataclasses import dataclass
from typing import Any

from .. import defaults
from ..baselines.gains import METHODS
from ..config.importers import DEFAULT_VOXEL_M
from ..tables import REQUIRED, Param, Table
from ..viewer.payload import DEFAULT_MAX_SAMPLES

POINT = ("X", "Y", "Z")


@dataclass(frozen=True)
class Option(Param):
    """A Param with its command-line spelling. `repeat`: the flag may be given again, each value
    appended (type `list`, elements of type `item`); a bool is a switch (store_true); a
    `float[3]` takes three numbers; `const`: the value of the flag given without one (nargs '?').
    `absent`: what a None default means; `fallback`: the number it then comes to, if any;
    `positional`: an argument, not a flag (a `float[3]` takes three numbers, a `list` one or more)."""

    item: str | None = None
    metavar: Any = None
    const: Any = None
    absent: str = ""
    fallback: Any = None
    positional: bool = False

    @property
    def flag(self) -> str:
        return self.name if self.positional else "--" + self.name.replace("_", "-")

    # -- for the docs and the help ------------------------------------------------------------
    def type_text(self) -> str:
        if self.type == "list":
            return f"{self.item}, repeatable"
        return super().type_text()

    def default_text(self) -> str:
        if self.default is None and self.absent:
            return "absent: " + self.absent
        if self.default == () and self.type == "list":
            return "none"
        return super().default_text()

    def range_text(self) -> str:
        lo, hi = self.min, self.max
        if lo is None and hi is None:
            return ""
        if lo is not None and hi is not None:
            return f"({_g(lo)}, {_g(hi)}]" if self.gt else f"{_g(lo)}..{_g(hi)}"
        if lo is not None:
            return f"> {_g(lo)}" if self.gt else f">= {_g(lo)}"
        return f"<= {_g(hi)}"

    def help_text(self) -> str:
        bits = [b for b in (self.unit if self.unit not in ("", "1") and self.type not in ("str", "path", "list") else "",
                            self.range_text()) if b]
        if self.type not in ("bool",) and not self.required:
            bits.append(f"default {self.default_text().replace('`', '')}" if not (self.default is None and self.absent)
                        else "default: " + self.absent)
        return self.doc + (f" ({'; '.join(bits)})" if bits else "")

    # -- parsing --------------------------------------------------------------------------------
    def check(self, v: float) -> str | None:
        """What is wrong with number `v` (None: nothing). Without a range anything parses (a point's
        finiteness is checked with its map: offboard/mission/inputs.py)."""
        lo, hi = self.min, self.max
        if lo is None and hi is None:
            return None
        if not math.isfinite(v):
            return "is not a finite number"
        if (lo is not None and (v < lo or (self.gt and v <= lo))) or (hi is not None and v > hi):
            r = self.range_text()
            return f"is outside {r}" if ".." in r or "(" in r else f"must be {r}"
        return None

    def converter(self):
        """The argparse `type` of one value: a number checked against the range, naming the value
        and the unit (argparse names the flag); None for a string."""
        t = self.item if self.type == "list" else self.type
        if t not in ("float", "int", "float[3]"):
            return None

        def conv(text: str):
            if t == "int":
                if not text.strip().lstrip("-").isdigit():
                    raise argparse.ArgumentTypeError(f"{text!r} is not an integer")
                v = int(text)
            else:
                try:
                    v = float(text)
                except ValueError:
                    raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
            problem = self.check(float(v))
            if problem:
                unit = f" {self.unit}" if self.unit and self.unit != "1" else ""
                raise argparse.ArgumentTypeError(f"{_g(v)}{unit} {problem}")
            return v
        conv.__name__ = self.name        # argparse's "invalid NAME value" if ever reached
        return conv


def _g(x) -> str:
    """A number as people write it (300, 0.25, 1e+06), exact when that would round."""
    if not isinstance(x, float):
        return str(x)
    t = f"{x:g}"
    return t if float(t) == x else repr(x)


def opt(name: str, type: str, unit: str, doc: str, default: Any = None, **kw) -> Option:
    if "fallback" in kw:                 # the number absence comes to, written once: in `absent` from here
        kw["absent"] = kw.get("absent", "{fallback}")
    kw["absent"] = kw.get("absent", "").format(fallback=_g(kw.get("fallback")), const=_g(kw.get("const")))
    return Option(name=name, type=type, unit=unit, doc=doc, default=default, **kw)


# -- the declaration ---------------------------------------------------------------------------
# what `fly`, `mission` and the daemon share (the flight: map, vehicle, law, link, lockstep)
FLIGHT = (
    opt("map", "str", "", "obstacle map: a bundled map's name, YAML (format 1 or 2), RotorPy world .json, "
        "point cloud .ply/.xyz/.csv", absent="the scenario's"),
    opt("voxel", "float", "m", "point-cloud maps: voxel size", min=0.0, gt=True, max=100.0,
        fallback=DEFAULT_VOXEL_M),
    opt("vehicle", "str", "", "a bundled vehicle's name (configs/vehicles/NAME.yaml) or a file",
        absent=f"the scenario's, else {defaults.VEHICLE}"),
    opt("gains", "str", "", "a bundled gains set's name (configs/gains/NAME.yaml) or a file",
        absent="the scenario's, else the vehicle's rate gains (offboard/defaults.py)"),
    opt("rate", "float", "Hz", "setpoint rate", defaults.RATE_HZ, min=defaults.RATE_RANGE_HZ[0],
        max=defaults.RATE_RANGE_HZ[1]),
    opt("method", "str", "", "avoidance law: gyro (the paper's), apf, cbf, mpc (docs/BASELINES.md)", "gyro",
        choices=METHODS),
    opt("baseline_gain", "list", "", "a baseline's gain (offboard/baselines/gains.py), e.g. apf_eta=0.8", (),
        item="str", metavar="KEY=VALUE"),
    opt("backend", "str", "", "the MAVLink library the link runs on", "pymavlink", choices=("pymavlink", "mavsdk")),
    opt("hover_thrust", "float", "1", "override the vehicle file's believed hover thrust", min=0.0, max=1.0,
        absent="the vehicle file's"),
    opt("connect_timeout", "float", "s", "seconds to wait for the autopilot", 10.0, min=0.0, gt=True),
    opt("clearance_margin", "float", "m", "safety margin: obstacles are grown by it in the law and the abort "
        "check", min=0.0, absent="the vehicle's radius_m + position_error_m"),
    opt("pos_tol", "float", "m", "goal reached within this distance", min=0.0, max=100.0,
        absent="the scenario's tolerance, else {fallback}", fallback=0.5),
    opt("vel_tol", "float", "m/s", "... below this speed", min=0.0, max=100.0,
        absent="the scenario's tolerance, else {fallback}", fallback=0.5),
    opt("dwell", "float", "s", "... held this long", min=0.0, fallback=1.0),
    opt("climb_timeout", "float", "s", "give up the climb to the start after this", min=0.0, gt=True,
        fallback=30.0),
    opt("quiet", "bool", "", "no status line, no event lines", False),
    opt("signing_key", "path", "", "MAVLink 2 signing key (32 bytes, mode 600; docs/ROBUSTNESS.md)",
        metavar="FILE", absent="unsigned"),
    opt("require_signing", "bool", "", "drop unsigned/wrongly signed/replayed telemetry", False),
    opt("lockstep_resend_ms", "float", "ms", "lockstep: re-send a setpoint after this much wall time without "
        "its step", 100.0, min=0.0, gt=True),
    opt("lockstep_spin_us", "float", "us", "lockstep: poll this long for the step before blocking, while a "
        "core is free; the bundled simulator gets the same (0: always block; docs/BENCHMARKS.md)",
        defaults.LOCKSTEP_SPIN_US, min=0.0, max=1e6),
)
LOCKSTEP = opt("lockstep", "bool", "", "with --connect: the simulator runs lockstep", False)
LOCKSTEP_TOL = opt("lockstep_tolerance_ms", "float", "ms", "accept a lockstep step ending this short of its stamp",
                   0.0, min=0.0)
START = opt("start", "float[3]", "m", "start/climb/take-off point, map frame", metavar=POINT,
            absent="the scenario's, else the map's")
NO_ROUTE = opt("no_route", "bool", "", "fly the bare law straight at the goal (no global route; docs/ROUTE.md)",
               False)
CONNECT = opt("connect", "str", "", "autopilot URL (udpin://0.0.0.0:14540, serial:///dev/X:BAUD ...)",
              absent="the bundled simulator")

FLY_ONLY = (  # `fly`'s own; `mission` drops the first four (PX4's mission items give them)
    opt("scenario", "str", "", "a bundled scenario's name or a scenario file (map, vehicle, gains, start, "
        "goal); flags override", absent="none"),
    opt("goal", "float[3]", "m", "goal, map frame", metavar=POINT, absent="the scenario's, else the map's"),
    opt("via", "list", "m", "a waypoint before the goal, map frame (flown in turn, each leg routed)", (),
        item="float[3]", metavar=POINT),
    START,
    CONNECT,
    LOCKSTEP,
    LOCKSTEP_TOL,
    opt("realtime", "bool", "", "bundled simulator in real time (default lockstep)", False),
    opt("airborne", "bool", "", "bundled simulator starts hovering at --start", False),
    opt("land", "bool", "", "land at the goal instead of holding", False),
    opt("loiter_s", "float", "s", "hold the goal under the companion this long before handing over to PX4",
        0.0, min=0.0),
    opt("t_max", "float", "s", "mission time limit", min=0.0, gt=True, max=1e5,
        absent="the scenario's, else {fallback}", fallback=defaults.T_MAX_S),
    opt("log", "path", "", "per-tick CSV (map frame)", absent="none"),
    opt("summary", "path", "", "summary JSON", absent="none"),
    opt("plot", "path", "", "directory for PNG plots", absent="none"),
    opt("sim_truth_log", "path", "", "bundled simulator: its truth log CSV", absent="none"),
    opt("sim_param", "list", "", "bundled simulator parameter", (), item="str", metavar="NAME=VALUE"),
    opt("sim_arg", "list", "", "bundled simulator: one more flag, e.g. --sim-arg=--no-odometry", (), item="str",
        metavar="FLAG"),
    opt("verbose", "bool", "", "one JSON line per mission event on stderr", False),
    opt("estimator", "str", "", "bundled simulator: its telemetry is the truth (off: the margin is the radius "
        "alone) or carries EKF2-like errors (px4_sih; px4_sih_boots: with EKF2's heading offset across "
        "boots)", choices=("off", "px4_sih", "px4_sih_boots"),
        absent="the vehicle file's sim.estimator"),
    NO_ROUTE,
    opt("sense", "str", "", "fly on what the vehicle's sensors see (docs/SENSING.md): a 72-bin planar range "
        "sensor, a forward depth camera, or both; the companion knows only --map in advance",
        choices=("range", "depth", "both"), absent="no sensing"),
    opt("sensed_heading", "str", "", "with --sense: the estimate's heading error, estimated from how the "
        "returns of the last seconds agree as the vehicle flies (docs/SENSING.md \"Heading\"), corrects where "
        "they are placed; off: placed with the estimate's heading; auto: estimate with the planar range sensor "
        "alone, off with the depth camera (its estimate is no better than EKF2's few degrees)", "auto",
        choices=("auto", "estimate", "off")),
    opt("world", "str", "", "with --sense and the bundled simulator: the world its sensors see",
        absent="the scenario's map, or --map"),
    opt("sensor_clock", "str", "", "with --sense: the clock the sensors stamp captures with: the vehicle's "
        "(a sensor on the autopilot's clock) or this computer's monotonic clock, in us (a companion driver)",
        "vehicle", choices=("vehicle", "host")),
    opt("frame", "str", "", "with --sense and no map: the frame of --start/--goal/--via", choices=("ENU", "NED"),
        absent="--world's, else ENU"),
    opt("obstacle_distance", "float", "Hz", "show PX4 what the law sees: OBSTACLE_DISTANCE (72 bins, LOCAL_NED), "
        "for PX4's Collision Prevention after a takeover, QGC and the ULog (docs/SENSING.md)",
        min=0.0, gt=True, max=50.0, const=10.0, metavar="HZ", absent="not sent; the flag alone: {const} Hz"),
    opt("sensor_listen", "int", "", "with --sense: the UDP port the sensors' streams arrive on (0: a free one)",
        0, min=0, max=65535, metavar="PORT"),
)
MISSION_DROPS = ("scenario", "goal", "via", "start")

DAEMON_ONLY = (
    dataclasses.replace(CONNECT, default=REQUIRED, absent=""),
    opt("control", "str", "", "control socket: tcp://127.0.0.1:PORT or unix:///PATH",
        absent="$OFFBOARD_CONTROL, else the daemon's default"),
    LOCKSTEP,
    LOCKSTEP_TOL,
    START,
    NO_ROUTE,
    opt("view", "int", "", "serve the live 3D view on http://127.0.0.1:PORT/ (0: a free port, given in the "
        "ready line)", min=0, max=65535, metavar="PORT", absent="no view"),
    opt("config", "path", "", "the daemon's flags as a YAML mapping (flags given here win; "
        "packaging/systemd/daemon.yaml)", metavar="FILE", absent="none"),
    opt("log_dir", "path", "", "each mission's CSV log and summary JSON go here", metavar="DIR", absent="none"),
    opt("log_dir_max_mb", "float", "MB", "--log-dir's bound: the oldest flights are deleted beyond it", 100.0,
        min=0.0, gt=True),
)

FLY = Table("fly", "`offboard fly` (and `offboard mission`, without scenario, goal, via, start): "
            "`offboard.mission.options.FlyOptions`", FLIGHT + FLY_ONLY)
DAEMON = Table("daemon", "`offboard daemon` (also its `--config FILE` keys): "
               "`offboard.mission.options.DaemonOptions`", FLIGHT + DAEMON_ONLY)

FlyOptions = FLY.dataclass("FlyOptions", __name__)
DaemonOptions = DAEMON.dataclass("DaemonOptions", __name__)

# the commands around a flight: the preflight alone, the daemon's clients, the replay page
CHECK = Table("check", "`offboard check`: `offboard.mission.options.CheckOptions`", (
    dataclasses.replace(CONNECT, default=REQUIRED, absent="", doc="autopilot URL (udpin://..., serial:///dev/X:BAUD)"),
    FLY["backend"],
    dataclasses.replace(FLY["vehicle"], default=defaults.VEHICLE, absent="",
                        doc="a bundled vehicle's name or a file, whose envelope PX4's is compared with"),
    FLY["rate"],
    FLY["connect_timeout"],
    opt("json", "path", "", "write the report as JSON", metavar="FILE", absent="none"),
))
CLIENT_COMMANDS = ("goto", "path", "hold", "status", "reload-map")
CLIENT = Table("client", "`offboard goto|path|hold|status|reload-map`: `offboard.mission.options.ClientOptions`", (
    opt("command", "str", "", "what the daemon is asked", REQUIRED, choices=CLIENT_COMMANDS, positional=True),
    opt("goal", "float[3]", "m", "goto: the goal, map frame", metavar=POINT, positional=True, absent="none"),
    opt("waypoints", "list", "m", "path: waypoints, map frame, X1 Y1 Z1 X2 Y2 Z2 ... (each leg routed)", (),
        item="float", metavar="X Y Z", positional=True),
    dataclasses.replace(DAEMON["control"], absent="$OFFBOARD_CONTROL, else the daemon's default"),
    opt("timeout", "float", "s", "seconds to wait for the daemon's reply", 5.0, min=0.0, gt=True),
))
VIEW = Table("view", "`offboard view`: `offboard.mission.options.ViewOptions`", (
    opt("log", "path", "", "flight log CSV (offboard fly --log, offboard reproduce)", REQUIRED, positional=True),
    opt("map", "str", "", "obstacle map", absent="the one the summary names"),
    opt("summary", "path", "", "summary JSON", absent="X.json or X_summary.json beside X[_log].csv"),
    opt("out", "path", "", "output HTML", absent="the log's name with .html"),
    opt("frame", "str", "", "the log's frame, for a log that does not say it", choices=("ENU", "NED"),
        absent="the log's"),
    opt("max_samples", "int", "", "rows drawn at most", min=2, max=10 ** 7, fallback=DEFAULT_MAX_SAMPLES),
))
CheckOptions = CHECK.dataclass("CheckOptions", __name__)
ClientOptions = CLIENT.dataclass("ClientOptions", __name__)
ViewOptions = VIEW.dataclass("ViewOptions", __name__)


# -- argparse --------------------------------------------------------------------------------------
def add_option(p: argparse.ArgumentParser, o: Option, required: bool = False, **over) -> None:
    kw: dict = {"help": over.pop("help", o.help_text())}
    if o.positional:
        kw.update(type=o.converter(), metavar=o.metavar, choices=o.choices,
                  nargs=3 if o.type == "float[3]" else "+" if o.type == "list" else None)
        kw.update(over)
        p.add_argument(o.flag, **{k: v for k, v in kw.items() if v is not None})
        return
    if o.type == "bool":
        kw["action"] = "store_true"
    else:
        kw["type"] = o.converter()
        if o.choices is not None:
            kw["choices"] = o.choices
        if o.metavar is not None:
            kw["metavar"] = o.metavar
        t = o.item if o.type == "list" else o.type
        if t == "float[3]":
            kw["nargs"] = 3
        if o.type == "list":
            kw["action"] = "append"
        if o.const is not None:
            kw["nargs"], kw["const"] = "?", o.const
        if o.required or required:
            kw["required"] = True
        else:
            kw["default"] = None if o.type == "list" else o.default
    kw.update(over)
    p.add_argument(o.flag, **kw)


def add_arguments(p: argparse.ArgumentParser, table: Table, skip: tuple = (), required: tuple = ()) -> None:
    for o in table.params:
        if o.name not in skip:
            add_option(p, o, required=o.name in required)


def _value(o: Option, v):
    if v is None:
        return () if o.type == "list" else None
    if o.type == "float[3]":
        return tuple(float(x) for x in v)
    if o.type == "list":
        return tuple(tuple(float(x) for x in e) if o.item == "float[3]" else e for e in v)
    return v


def from_namespace(table: Table, ns: argparse.Namespace, cls):
    """The parsed command line as the command's frozen options (options a command does not take,
    e.g. `mission`'s scenario, get their defaults)."""
    given = vars(ns)
    return cls(**{o.name: _value(o, given[o.name]) if o.name in given else o.default for o in table.params})


def fly_options(ns: argparse.Namespace) -> "FlyOptions":
    return from_namespace(FLY, ns, FlyOptions)


def daemon_options(ns: argparse.Namespace) -> "DaemonOptions":
    return from_namespace(DAEMON, ns, DaemonOptions)


def flight_options(d: "DaemonOptions") -> "FlyOptions":
    """What the daemon's flights are given, as `fly`'s options (the shared inputs read them:
    offboard/mission/inputs.py): the daemon's values of the options both have, `fly`'s defaults
    for the rest."""
    return FlyOptions(**{n: getattr(d, n) for n in FLY.names if n in DAEMON})


def fly_argv(o: "FlyOptions") -> list[str]:
    """The `offboard fly` command line `o` stands for: each option that differs from its default,
    numbers written so they parse back to the same value."""
    out: list[str] = ["fly"]
    for p in FLY.params:
        v = getattr(o, p.name)
        if v == p.default or (p.type == "list" and not v):
            continue
        if p.type == "bool":
            out += [p.flag] if v else []
        elif p.type == "list":
            for e in v:
                out += [p.flag, *(_text(x) for x in e)] if p.item == "float[3]" else [f"{p.flag}={_text(e)}"]
        elif p.type == "float[3]":
            out += [p.flag, *(_text(x) for x in v)]
        else:
            out += [p.flag, _text(v)]
    return out


def _text(x) -> str:
    return repr(float(x)) if isinstance(x, float) else str(x)


__all__ = ["FLY", "DAEMON", "CHECK", "CLIENT", "VIEW", "FlyOptions", "DaemonOptions", "CheckOptions",
           "ClientOptions", "ViewOptions", "Option", "add_arguments", "fly_options", "daemon_options",
           "flight_options", "fly_argv"]
