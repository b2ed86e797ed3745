"""Write docs/PARAMETERS.md from the parameter tables the loaders read (offboard.config.schema).

    python scripts/gen_parameters.py          # rewrite docs/PARAMETERS.md
    python scripts/gen_parameters.py --check  # exit 1 if it is stale (tests/config/test_parameters.py)

The companion's tables live beside its loaders (offboard/config/{vehicles,gains,scenarios,maps}.py),
the simulator's `sim:` block tables in sim/profile.py; this script is the only place that sees both.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from offboard.batch.spec import RUNNER_OPTIONS
from offboard.config.gains import GAINS
from offboard.config.maps import BOUNDS, GROUND, MAP, OBSTACLES
from offboard.config.scenarios import RUN, SCENARIO, TOLERANCE
from offboard.config.vehicles import VEHICLE
from offboard.mission.options import CHECK, CLIENT, DAEMON, DAEMON_ONLY, FLIGHT, FLY, FLY_ONLY, MISSION_DROPS, VIEW
from offboard.tables import Table
from sim.profile import PID, RATE_PID, SIM_QUAD, SIM_SATELLITE

OUT = Path(__file__).resolve().parents[1] / "docs" / "PARAMETERS.md"

HEADER = """# Configuration parameters

Generated from the tables the loaders read: `python scripts/gen_parameters.py` (do not edit by
hand; a test fails when this file is stale). Each key is declared once, beside its loader:
`offboard/config/vehicles.py`, `gains.py`, `scenarios.py`, `maps.py` for the companion's files,
`sim/profile.py` for the simulator's `sim:` block (offboard/config/schema.py is the mechanism).
An unknown key is refused with an error naming the file, the key and the closest valid key (map
format 1 excepted: it tolerates extra keys); every error names the file and the dotted field
(`obstacles[3].radius`, `sim.rate_pid.roll.p`). Ranges are inclusive unless written `> x`; a
vector's range applies to each element. Formats, frames and what the values mean:
[CONTRACTS.md](CONTRACTS.md), [OBSTACLES.md](OBSTACLES.md).

The commands' options (`offboard fly`, `mission`, `daemon`) and the batch spec's `runner_options`
are declared the same way, once, in `offboard/mission/options.py` and `offboard/batch/spec.py`:
the command-line flags, their help, defaults and range checks, the options records the commands
run on and the batch's mavlink runner's `fly` command line all come from there.
"""

SECTIONS = [
    ("Vehicle file (`configs/vehicles/*.yaml`)", [
        ("top level (`offboard.config.load_vehicle`)", VEHICLE),
        ("`sim:` with `model: quad_x` (the simulator's, `sim.profile.load_profile`)", SIM_QUAD),
        ("`sim:` with `model: satellite`", SIM_SATELLITE),
        ("`sim.rate_pid:`", RATE_PID),
        ("`sim.rate_pid.roll:`, `.pitch:`, `.yaw:`", PID)]),
    ("Gains file (`configs/gains/*.yaml`, `offboard.config.load_gains`)", [("", GAINS)]),
    ("Scenario file (`configs/scenarios/*.yaml`, `offboard.config.load_scenario`)", [
        ("top level", SCENARIO), ("`reproduce:` and `fly:`", RUN), ("`tolerance:`", TOLERANCE)]),
    ("Map file (`configs/maps/*.yaml`, formats 1 and 2, `offboard.config.load_map`)", [
        ("top level", MAP), ("`ground:` (format 2)", GROUND), ("`bounds:` (format 2)", BOUNDS)]
        + [(f"`obstacles[i]` with `type: {k}`", t) for k, t in OBSTACLES.items()]),
    ("Command options (`offboard fly`, `mission`, `daemon`, `check`, the daemon's clients, `view`; "
     "`offboard.mission.options`)", [
        ("the flight's (`fly`, `mission` and `daemon`)",
         Table("flight", "The options every flying command takes; the daemon's `--config FILE` takes them as keys.",
               FLIGHT)),
        (f"`fly`'s own (`mission` takes them too, except {', '.join('`--' + n + '`' for n in MISSION_DROPS)}; "
         "its `--connect` is required)",
         Table("fly", FLY.doc, FLY_ONLY)),
        ("`daemon`'s own", Table("daemon", DAEMON.doc, DAEMON_ONLY)),
        ("`check`", CHECK),
        ("the daemon's clients (`goto`, `path`, `hold`, `status`, `reload-map`; `command` is the subcommand)",
         CLIENT),
        ("`view`", VIEW)]),
    ("Batch spec `runner_options` (docs/BATCH.md, `offboard.batch.spec`)", [
        (f"`runner: {k}`", t) for k, t in RUNNER_OPTIONS.items()]),
]


def _cell(text: str) -> str:
    return text.replace("|", "\\|")


def table_md(t) -> list[str]:
    flags = all(hasattr(p, "flag") for p in t.params)       # a command's options: named by their flags
    out = [t.doc, "", f"| {'flag' if flags else 'key'} | type | unit | min | max | default | meaning |",
           "|---|---|---|---|---|---|---|"]
    for p in t.params:
        cells = [f"`{p.flag if flags else p.name}`", p.type_text(), p.unit, p.min_text(), p.max_text(),
                 p.default_text(), p.doc]
        out.append("| " + " | ".join(_cell(c) for c in cells) + " |")
    return out


def render() -> str:
    lines = [HEADER]
    for title, tables in SECTIONS:
        lines += [f"## {title}", ""]
        for sub, t in tables:
            if sub:
                lines += [f"### {sub}", ""]
            lines += table_md(t) + [""]
    return "\n".join(lines).rstrip("\n") + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="exit 1 if docs/PARAMETERS.md is stale")
    a = ap.parse_args(argv)
    text = render()
    if a.check:
        if not OUT.exists() or OUT.read_text(encoding="utf-8") != text:
            print(f"{OUT} is stale: run python scripts/gen_parameters.py", file=sys.stderr)
            return 1
        return 0
    OUT.write_text(text, encoding="utf-8")
    print(f"wrote {OUT}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
