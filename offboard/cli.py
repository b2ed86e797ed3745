"""The `offboard` command: fly, check, daemon, goto, hold, status, view, reproduce, bench, batch (docs/COMPANION.md)."""
from __future__ import annotations

import argparse
import json
import sys
import time

from . import defaults
from .baselines.gains import METHODS


def _log_json(event: str, **kw) -> None:
    """One structured line per event on stderr."""
    doc = {"t": round(time.time(), 3), "event": event, **kw}
    sys.stderr.write(json.dumps(doc, default=str) + "\n")


def _quiet_log(event: str, **kw) -> None:
    pass


def _finite_rate(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    lo, hi = defaults.RATE_RANGE_HZ
    if not lo <= v <= hi:
        raise argparse.ArgumentTypeError(f"{v:g} Hz is outside {lo:g}..{hi:g}")
    return v


def _float(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None


def _spin_us(text: str) -> float:
    v = _float(text)
    if not 0.0 <= v < 1e6:
        raise argparse.ArgumentTypeError(f"{text!r}: must be in [0, 1e6) us")
    return v


def _port(text: str) -> int:
    if not text.isdigit() or not 0 <= int(text) <= 65535:
        raise argparse.ArgumentTypeError(f"{text!r} is not a port number (0..65535)")
    return int(text)


def _common_flight(p: argparse.ArgumentParser) -> None:
    p.add_argument("--map", help="obstacle map: a bundled map's name, YAML (format 1 or 2), RotorPy world .json, "
                                 "point cloud .ply/.xyz/.csv")
    p.add_argument("--voxel", type=_float, help="point-cloud maps: voxel size, m (default 0.25)")
    p.add_argument("--vehicle", help="a bundled vehicle's name (configs/vehicles/NAME.yaml) or a file")
    p.add_argument("--gains", help="a bundled gains set's name (configs/gains/NAME.yaml) or a file")
    p.add_argument("--rate", type=_finite_rate, default=defaults.RATE_HZ,
                   help=f"setpoint rate, Hz (1..250, default {defaults.RATE_HZ:g})")
    p.add_argument("--method", choices=METHODS, default="gyro",
                   help="avoidance law: gyro (the paper's, default), apf, cbf, mpc (docs/BASELINES.md)")
    p.add_argument("--baseline-gain", action="append", metavar="KEY=VALUE",
                   help="a baseline's gain (offboard/baselines/gains.py), repeatable, e.g. apf_eta=0.8")
    p.add_argument("--backend", choices=("pymavlink", "mavsdk"), default="pymavlink")
    p.add_argument("--hover-thrust", type=_float, help="override the vehicle file's believed hover thrust (0..1)")
    p.add_argument("--connect-timeout", type=_float, default=10.0, help="seconds to wait for the autopilot")
    p.add_argument("--clearance-margin", type=_float,
                   help="safety margin, m: obstacles are grown by it in the law and the abort check "
                        "(default: the vehicle's radius_m + position_error_m)")
    p.add_argument("--pos-tol", type=_float, help="goal reached within this distance, m (default 0.5)")
    p.add_argument("--vel-tol", type=_float, help="... below this speed, m/s (default 0.5)")
    p.add_argument("--dwell", type=_float, help="... held this long, s (default 1.0)")
    p.add_argument("--climb-timeout", type=_float, help="give up the climb to the start after this, s (default 30)")
    p.add_argument("--quiet", action="store_true", help="no status line, no event lines")
    p.add_argument("--signing-key", metavar="FILE", help="MAVLink 2 signing key (32 bytes, mode 600; docs/ROBUSTNESS.md)")
    p.add_argument("--require-signing", action="store_true", help="drop unsigned/wrongly signed/replayed telemetry")
    p.add_argument("--lockstep-resend-ms", type=_float, default=100.0,
                   help="lockstep: re-send a setpoint after this much wall time without its step (default 100)")
    p.add_argument("--lockstep-spin-us", type=_spin_us, default=defaults.LOCKSTEP_SPIN_US,
                   help="lockstep: poll this long for the step before blocking, while a core is free; the "
                        f"bundled simulator gets the same (0: always block; default {defaults.LOCKSTEP_SPIN_US:g}; docs/BENCHMARKS.md)")


def _fly_arguments(f: argparse.ArgumentParser, mission: bool = False) -> None:
    """`fly`'s arguments; `mission` (the PX4 mission's items give the start, waypoints and goal)
    drops --scenario, --goal, --via, --start and needs --connect."""
    _common_flight(f)
    if not mission:
        f.add_argument("--scenario", help="a bundled scenario's name or a scenario file (map, vehicle, gains, start, "
                                          "goal); flags override")
        f.add_argument("--goal", nargs=3, type=_float, metavar=("X", "Y", "Z"), help="goal, map frame")
        f.add_argument("--via", nargs=3, type=_float, action="append", metavar=("X", "Y", "Z"),
                       help="a waypoint before the goal, map frame (repeat: flown in turn, each leg routed)")
        f.add_argument("--start", nargs=3, type=_float, metavar=("X", "Y", "Z"), help="start/climb point, map frame")
    if mission:
        f.add_argument("--connect", required=True, help="autopilot URL (udpin://0.0.0.0:14540 ...)")
    else:
        f.add_argument("--connect", help="autopilot URL (udpin://0.0.0.0:14540 ...); none: bundled simulator")
    f.add_argument("--lockstep", action="store_true", help="with --connect: the simulator runs lockstep")
    f.add_argument("--lockstep-tolerance-ms", type=_float,
                   help="accept a lockstep step ending this short of its stamp (default 0)")
    f.add_argument("--realtime", action="store_true", help="bundled simulator in real time (default lockstep)")
    f.add_argument("--airborne", action="store_true", help="bundled simulator starts hovering at --start")
    f.add_argument("--land", action="store_true", help="land at the goal instead of holding")
    f.add_argument("--loiter-s", type=_float, default=0.0,
                   help="hold the goal under the companion this long before handing over to PX4, s")
    f.add_argument("--t-max", type=_float, help=f"mission time limit, s (default: the scenario's, else {defaults.T_MAX_S:g})")
    f.add_argument("--log", help="per-tick CSV (map frame)")
    f.add_argument("--summary", help="summary JSON")
    f.add_argument("--plot", help="directory for PNG plots")
    f.add_argument("--sim-truth-log", help="bundled simulator: its truth log CSV")
    f.add_argument("--sim-param", action="append", metavar="NAME=VALUE", help="bundled simulator parameter")
    f.add_argument("--sim-arg", action="append", default=[], metavar="FLAG",
                   help="bundled simulator: one more flag, e.g. --sim-arg=--no-odometry")
    f.add_argument("--verbose", action="store_true", help="one JSON line per mission event on stderr")
    f.add_argument("--estimator", choices=("off", "px4_sih"),
                   help="bundled simulator: its telemetry is the truth (off: the margin is the radius alone) or "
                        "carries EKF2-like errors (px4_sih); default: the vehicle file's sim.estimator")
    f.add_argument("--no-route", action="store_true",
                   help="fly the bare law straight at the goal (no global route; docs/ROUTE.md)")
    f.add_argument("--sense", choices=("range", "depth", "both"),
                   help="fly on what the vehicle's sensors see (docs/SENSING.md): a 72-bin planar range sensor, "
                        "a forward depth camera, or both; the companion knows only --map in advance (none: nothing)")
    f.add_argument("--world", help="with --sense and the bundled simulator: the world its sensors see "
                                   "(default: the scenario's map, or --map)")
    f.add_argument("--sensor-clock", choices=("vehicle", "host"), default="vehicle",
                   help="with --sense: the clock the sensors stamp captures with: the vehicle's (the bundled "
                        "simulator; a sensor on the autopilot's clock) or this computer's monotonic clock, in us "
                        "(a camera driver on the companion; the real-PX4 sensor emulator)")
    f.add_argument("--frame", choices=("ENU", "NED"), default=None,
                   help="with --sense and no map: the frame of --start/--goal/--via (default: --world's, else ENU)")
    f.add_argument("--obstacle-distance", type=_float, nargs="?", const=10.0, default=None, metavar="HZ",
                   help="show PX4 what the law sees: OBSTACLE_DISTANCE (72 bins, LOCAL_NED) at HZ (default 10), "
                        "for PX4's Collision Prevention after a takeover, QGC and the ULog (docs/SENSING.md)")
    f.add_argument("--sensor-listen", type=int, default=0, metavar="PORT",
                   help="with --sense: the UDP port the sensors' streams arrive on (0: a free one)")


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="offboard", description="Gyroscopic obstacle-avoiding offboard companion for PX4")
    sub = ap.add_subparsers(dest="command", required=True)

    f = sub.add_parser("fly", help="fly one mission to a goal, then hold or land")
    _fly_arguments(f)
    mi = sub.add_parser("mission", help="fly the mission PX4 holds, each leg routed round the map (docs/ROUTE.md)")
    _fly_arguments(mi, mission=True)

    d = sub.add_parser("daemon", help="long-running: takes goals over a local control socket")
    _common_flight(d)
    d.add_argument("--connect", required=True, help="autopilot URL")
    d.add_argument("--control", help="control socket: tcp://127.0.0.1:PORT or unix:///PATH")
    d.add_argument("--lockstep", action="store_true", help="the simulator runs lockstep")
    d.add_argument("--lockstep-tolerance-ms", type=_float, default=0.0, help="see `fly`")
    d.add_argument("--start", nargs=3, type=_float, metavar=("X", "Y", "Z"), help="take-off point, map frame")
    d.add_argument("--no-route", action="store_true", help="fly the bare law straight at each goal (no route)")
    d.add_argument("--view", type=_port, metavar="PORT",
                   help="serve the live 3D view on http://127.0.0.1:PORT/ (0: a free port, given in the ready line)")
    d.add_argument("--config", metavar="FILE", help="the daemon's flags as a YAML mapping (flags given here win; "
                                                    "packaging/systemd/daemon.yaml)")
    d.add_argument("--log-dir", metavar="DIR", help="each mission's CSV log and summary JSON go here")
    d.add_argument("--log-dir-max-mb", type=_float, default=100.0,
                   help="--log-dir's bound: the oldest flights are deleted beyond it (default 100 MB)")

    for name, hlp in (("goto", "send a goal to the daemon"), ("path", "send waypoints to the daemon, flown in turn"),
                      ("hold", "ask the daemon to hold"),
                      ("status", "print the daemon's status"), ("reload-map", "ask the daemon to reload its map")):
        c = sub.add_parser(name, help=hlp)
        if name == "goto":
            c.add_argument("goal", nargs=3, type=_float, metavar=("X", "Y", "Z"), help="goal, map frame")
        if name == "path":
            c.add_argument("waypoints", nargs="+", type=_float, metavar="X Y Z",
                           help="waypoints, map frame: X1 Y1 Z1 X2 Y2 Z2 ... (each leg routed)")
        c.add_argument("--control", help="daemon control socket (default: $OFFBOARD_CONTROL or the daemon's default)")
        c.add_argument("--timeout", type=_float, default=5.0)

    k = sub.add_parser("check", help="the preflight check alone: PX4's parameters against what offboard flight needs")
    k.add_argument("--connect", required=True, help="autopilot URL (udpin://..., serial:///dev/X:BAUD)")
    k.add_argument("--backend", choices=("pymavlink", "mavsdk"), default="pymavlink")
    k.add_argument("--vehicle", help="vehicle file whose envelope PX4's is compared with (default px4_sih_quadx)")
    k.add_argument("--rate", type=_finite_rate, default=defaults.RATE_HZ,
                   help=f"the setpoint rate to check for, Hz (default {defaults.RATE_HZ:g})")
    k.add_argument("--connect-timeout", type=_float, default=10.0)
    k.add_argument("--json", metavar="FILE", help="write the report as JSON")

    from .viewer.command import add_parser as add_view_parser
    add_view_parser(sub)

    sub.add_parser("reproduce", help="in-process paper reproduction (offboard.reproduce)", add_help=False)
    sub.add_parser("bench", help="benchmarks (benchmarks.__main__)", add_help=False)
    sub.add_parser("batch", help="Monte Carlo flights from a spec on Dask; `batch report RESULTS` (docs/BATCH.md)",
                   add_help=False)
    return ap


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and argv[0] in ("reproduce", "bench", "batch"):
        return _delegate(argv[0], argv[1:])
    parser = build_parser()
    if argv and argv[0] == "daemon":
        from .config import ConfigError
        from .daemon.config import expand
        try:
            argv = expand(argv, parser)           # --config FILE: its flags first, the command line's win
        except ConfigError as exc:
            print(f"offboard daemon: error: {exc}", file=sys.stderr)
            return 2
    a = parser.parse_args(argv)
    try:
        if a.command == "fly":
            from .mission.fly import run_fly
            return run_fly(a, _log_json if a.verbose else _quiet_log)
        if a.command == "mission":
            from .mission.px4mission import run_mission
            for k in ("scenario", "goal", "via", "start"):
                setattr(a, k, None)
            return run_mission(a, _log_json if a.verbose else _quiet_log)
        if a.command == "view":
            from .viewer.command import run_view
            return run_view(a)
        if a.command == "check":
            from .mission.onconnect import run_check
            return run_check(a)
        if a.command == "daemon":
            from .daemon.journal import make_logger
            from .daemon.service import run_daemon
            return run_daemon(a, make_logger())
        from .daemon.client import run_client
        return run_client(a)
    except KeyboardInterrupt:
        print("offboard: interrupted", file=sys.stderr)
        return 130


def _delegate(name: str, rest: list[str]) -> int:
    if name == "bench":
        return _run_benchmarks(rest)
    try:
        if name == "reproduce":
            from .reproduce import main as sub_main
        else:
            from .batch.cli import main as sub_main
    except ImportError as exc:
        print(f"offboard {name}: not available in this installation ({exc})", file=sys.stderr)
        return 2
    return int(sub_main(rest) or 0)


def _run_benchmarks(rest: list[str]) -> int:
    """`offboard bench` is `python -m benchmarks` of the checkout this package lives in, as a
    process of its own: the benchmarks measure the product and import it, never the reverse, and
    they are not part of the wheel (docs/BENCHMARKS.md)."""
    import os
    import subprocess
    from pathlib import Path
    root = Path(__file__).resolve().parents[1]
    if not (root / "benchmarks" / "__main__.py").is_file():
        print("offboard bench: the benchmarks run from a checkout of the repository (benchmarks/ is not "
              "installed with the package)", file=sys.stderr)
        return 2
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in (str(root), os.environ.get("PYTHONPATH")) if p))
    return subprocess.call([sys.executable, "-m", "benchmarks", *rest], env=env)
