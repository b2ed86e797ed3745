"""The `offboard` command: fly, check, daemon, goto, hold, status, view, reproduce, bench, batch (docs/COMPANION.md)."""
from __future__ import annotations

import argparse
import json
import sys
import time

from .mission import options


def _log_json(event: str, **kw) -> None:
    """One structured line per event on stderr."""
    doc = {"t": round(time.time(), 3), "event": event, **kw}
    sys.stderr.write(json.dumps(doc, default=str) + "\n")


def _quiet_log(event: str, **kw) -> None:
    pass


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="offboard", description="Gyroscopic obstacle-avoiding offboard companion for PX4")
    sub = ap.add_subparsers(dest="command", required=True)

    # fly, mission and daemon: their flags from the one declaration (offboard/mission/options.py)
    f = sub.add_parser("fly", help="fly one mission to a goal, then hold or land")
    options.add_arguments(f, options.FLY)
    mi = sub.add_parser("mission", help="fly the mission PX4 holds, each leg routed round the map (docs/ROUTE.md)")
    options.add_arguments(mi, options.FLY, skip=options.MISSION_DROPS, required=("connect",))
    d = sub.add_parser("daemon", help="long-running: takes goals over a local control socket")
    options.add_arguments(d, options.DAEMON)

    # the daemon's clients, check and view: their own declarations, in the same place
    for name, hlp in (("goto", "send a goal to the daemon"), ("path", "send waypoints to the daemon, flown in turn"),
                      ("hold", "ask the daemon to hold"),
                      ("status", "print the daemon's status"), ("reload-map", "ask the daemon to reload its map")):
        c = sub.add_parser(name, help=hlp)
        options.add_arguments(c, options.CLIENT, skip=("command",) + (() if name == "goto" else ("goal",))
                              + (() if name == "path" else ("waypoints",)))

    k = sub.add_parser("check", help="the preflight check alone: PX4's parameters against what offboard flight needs")
    options.add_arguments(k, options.CHECK)
    v = sub.add_parser("view", help="write an interactive 3D replay (one offline HTML file) of a flight log")
    options.add_arguments(v, options.VIEW)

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
            argv = expand(argv)           # --config FILE: its flags first, the command line's win
        except ConfigError as exc:
            print(f"offboard daemon: error: {exc}", file=sys.stderr)
            return 2
    a = parser.parse_args(argv)
    try:
        if a.command in ("fly", "mission"):       # the Namespace becomes the typed options here, once
            o = options.fly_options(a)
            log = _log_json if o.verbose else _quiet_log
            if a.command == "fly":
                from .mission.fly import run_fly
                return run_fly(o, log)
            from .mission.px4mission import run_mission
            return run_mission(o, log)
        if a.command == "view":
            from .viewer.command import run_view
            return run_view(options.from_namespace(options.VIEW, a, options.ViewOptions))
        if a.command == "check":
            from .mission.onconnect import run_check
            return run_check(options.from_namespace(options.CHECK, a, options.CheckOptions))
        if a.command == "daemon":
            from .daemon.journal import make_logger
            from .daemon.service import run_daemon
            return run_daemon(options.daemon_options(a), make_logger())
        from .daemon.client import run_client
        return run_client(options.from_namespace(options.CLIENT, a, options.ClientOptions))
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
