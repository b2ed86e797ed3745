"""What `fly`, `check` and the daemon do between the autopilot's first HEARTBEAT and the first
stream request: the line's room for setpoints (serial links) and the preflight check from PX4's
parameters (offboard/link/preflight.py; docs/COMPANION.md, "Preflight check")."""
from __future__ import annotations

import sys

from ..config import ConfigError
from ..link import budget, parse_url, preflight


class PreflightRefused(Exception):
    """PX4's parameters make offboard flight unsafe; `report` says which."""

    def __init__(self, report):
        self.report = report
        super().__init__("; ".join(f"{f.param} = {f.value}: {f.text}" for f in report.refusals))


def check_uplink(url_text: str | None, rate_hz: float, prog: str) -> None:
    """A setpoint rate the serial line cannot carry is bad input (ConfigError); one it carries
    with little room left is a warning line."""
    if not url_text:
        return
    url = parse_url(url_text)
    problem = budget.uplink_problem(url.baud or None, rate_hz) if url.scheme == "serial" else None
    if problem and problem[0] == "refuse":
        raise ConfigError("command line", "--rate", problem[1])
    if problem:
        print(f"{prog}: warning: {problem[1]}", file=sys.stderr)


def preflight_on_connect(link, vehicle, rate_hz: float, prog: str, log=None, quiet: bool = False):
    """Run the preflight through `link`; print its refusals (always), warnings and the envelope
    (unless quiet); raise PreflightRefused if refused. Returns the report."""
    rep = preflight.run(link, vehicle, rate_hz)
    if log is not None:
        log("preflight", refused=rep.refused, warnings=len(rep.warnings), envelope=rep.envelope_source,
            rate_max_radps=[round(x, 4) for x in rep.rate_max_radps], tilt_max_deg=rep.tilt_max_deg)
    for f in rep.refusals:
        print(f"{prog}: preflight refused: {f.param} = {f.value}: {f.text}", file=sys.stderr)
    if not quiet:
        for f in rep.warnings:
            print(f"{prog}: preflight warning: {f.param} = {'not reported' if f.value is None else f.value}: "
                  f"{f.text}", file=sys.stderr)
        print(f"{prog}: {rep.envelope_line()}", file=sys.stderr)
    if rep.refused:
        raise PreflightRefused(rep)
    return rep


def serial_streams(link, lockstep: bool) -> None:
    """Before the stream request: in lockstep the telemetry's rates follow the steps, not the line,
    so the link does not adapt them (budget.py's trimming)."""
    if lockstep and hasattr(link, "adapt_streams"):
        link.adapt_streams = False


def settle_serial_streams(link, prog: str, log=None, quiet: bool = False) -> dict | None:
    """On a serial line, the mission starts once the state streams arrive at the rate asked (PX4
    scales its streams to the line: the companion's come up as the ones it switched off go; a
    mission started before would see its state stale). None on other links and backends, and in
    lockstep (nothing streams before the first step)."""
    if getattr(link.url, "scheme", "") != "serial" or not getattr(link, "adapt_streams", False):
        return None
    r = link.wait_streams()
    if log is not None:
        log("streams", **r)
    if not r["settled"] and not quiet:
        print(f"{prog}: warning: the state streams arrive at {r['hz']} Hz, below the asked "
              f"{link.streams_asked} after {r['seconds']:g} s", file=sys.stderr)
    return r


def run_check(o) -> int:
    """`offboard check --connect URL`: the preflight alone. Prints one line per parameter, then the
    envelope; --json FILE writes the report. Exit 0 flyable, 14 refused, 3 no vehicle, 2 bad input."""
    import time

    from ..atomic import write_json_atomic
    from ..config import load_vehicle
    from ..link import LinkError, open_link
    from ..outcome import Outcome, exit_code
    from ..paths import resolve_config
    prog = "offboard check"
    try:
        vehicle = load_vehicle(str(resolve_config("vehicles", o.vehicle, "command line",
                                                  "--vehicle")))
        check_uplink(o.connect, o.rate, prog)
        link = open_link(o.connect, o.backend)
    except (ConfigError, LinkError) as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return exit_code(Outcome.CONFIG_ERROR) if isinstance(exc, ConfigError) else exit_code(Outcome.CONNECT_FAILED)
    try:
        link.wait_heartbeat(o.connect_timeout)
        t_end = time.monotonic() + 1.5        # SYS_STATUS (RC health) comes at ~1 Hz
        while getattr(link, "rc_healthy", True) is None and time.monotonic() < t_end:
            link.send_heartbeat_if_due()
            link.poll(0.05)
        rep = preflight.run(link, vehicle, o.rate)
    except LinkError as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return exit_code(Outcome.CONNECT_FAILED)
    finally:
        link.close()
    for f in rep.findings:
        print(f.line())
    print(rep.envelope_line())
    verdict = "REFUSED" if rep.refused else "flyable" + (f" ({len(rep.warnings)} warnings)" if rep.warnings else "")
    print(f"preflight: {verdict}")
    if o.json:
        write_json_atomic(o.json, {"url": o.connect, "vehicle": vehicle.name, **rep.as_dict()}, sort_keys=True)
    return exit_code(Outcome.PREFLIGHT_REFUSED) if rep.refused else 0
