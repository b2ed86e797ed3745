"""The commands' options are declared once (offboard/mission/options.py, issue 19): the meta-tests.

- every FlyOptions / DaemonOptions field is a flag of its command and a row of docs/PARAMETERS.md,
  and every flag of `fly`, `mission` and `daemon` is a declared option (no flag beside the declaration);
- the parsers' defaults are the declaration's, the records' defaults too, and the code that falls
  back on an option's number (MissionConfig, the batch's mavlink runner) reads it from there;
- a value outside an option's range is refused where it is parsed, naming the flag, exit 2;
- `fly_argv` (the batch's mavlink runner's command line) parses back to the options it was made from;
- no code reads an option around the record (getattr on the options) and no flag of a declared
  option is added anywhere else: the checker is shown a planted violation of each kind.
"""
import argparse
import ast
import dataclasses
import re
from pathlib import Path

import pytest

from offboard.batch import spec
from offboard.cli import build_parser
from offboard.mission import options as O
from offboard.mission.options import (
    CHECK,
    CLIENT,
    DAEMON,
    FLY,
    VIEW,
    CheckOptions,
    ClientOptions,
    DaemonOptions,
    FlyOptions,
    ViewOptions,
)
from offboard.mission.runner import MissionConfig
from offboard.tables import REQUIRED

from .conftest import REPO

COMMANDS = {"fly": (FLY, ()), "mission": (FLY, O.MISSION_DROPS), "daemon": (DAEMON, ()), "check": (CHECK, ()),
            "view": (VIEW, ()), "goto": (CLIENT, ("command", "waypoints")), "path": (CLIENT, ("command", "goal")),
            **{c: (CLIENT, ("command", "goal", "waypoints")) for c in ("hold", "status", "reload-map")}}
RECORDS = ((FLY, FlyOptions, {}), (DAEMON, DaemonOptions, {"connect": "x"}), (CHECK, CheckOptions, {"connect": "x"}),
           (CLIENT, ClientOptions, {"command": "status"}), (VIEW, ViewOptions, {"log": "x.csv"}))


def _subparser(name: str) -> argparse.ArgumentParser:
    ap = build_parser()
    sub = next(a for a in ap._actions if isinstance(a, argparse._SubParsersAction))   # noqa: SLF001
    return sub.choices[name]


def _flags(p: argparse.ArgumentParser) -> dict:
    return {a.dest: a for a in p._actions if a.option_strings and a.dest != "help"}   # noqa: SLF001


@pytest.mark.parametrize("cmd", list(COMMANDS))
def test_every_option_is_a_flag_and_every_flag_an_option(cmd):
    table, drops = COMMANDS[cmd]
    p = _subparser(cmd)
    acts = _flags(p)
    assert set(acts) == {o.name for o in table.params if not o.positional} - set(drops), cmd
    args = {a.dest: a for a in p._actions if not a.option_strings}       # noqa: SLF001
    assert set(args) == {o.name for o in table.params if o.positional} - set(drops), cmd
    for o in table.params:
        if o.name in drops:
            continue
        if o.positional:
            assert o.doc in args[o.name].help and args[o.name].nargs == (3 if o.type == "float[3]" else "+"
                                                                          if o.type == "list" else None), o.name
            continue
        a = acts[o.name]
        assert a.option_strings == [o.flag], o.name
        if o.type == "bool":
            assert isinstance(a, argparse._StoreTrueAction), o.name        # noqa: SLF001
        elif o.required or (cmd == "mission" and o.name == "connect"):
            assert a.required, o.name
        else:
            assert a.default == (None if o.type == "list" else o.default), o.name
        assert o.doc in a.help, o.name
        if o.choices is not None:
            assert tuple(a.choices) == tuple(o.choices), o.name


def test_the_records_are_generated_from_the_declaration():
    for table, cls, required in RECORDS:
        fields = {f.name: f for f in dataclasses.fields(cls)}
        assert set(fields) == set(table.names)
        for o in table.params:
            if o.default is not REQUIRED:
                assert fields[o.name].default == o.default, o.name
        assert set(required) == {o.name for o in table.params if o.required}, cls
        with pytest.raises(dataclasses.FrozenInstanceError):
            setattr(cls(**required), table.params[-1].name, 1.0)


def test_every_option_has_a_parameters_row():
    text = (REPO / "docs" / "PARAMETERS.md").read_text()
    rows = set(re.findall(r"^\| `(--[a-z0-9-]+)` \|", text, re.M))
    missing = [o.flag for t in (FLY, DAEMON, CHECK, CLIENT, VIEW) for o in t.params
               if (f"| `{o.flag}` |" not in text if o.positional else o.flag not in rows)]
    assert not missing, missing
    for t in spec.RUNNER_OPTIONS.values():
        for p in t.params:
            assert f"| `{p.name}` |" in text, (t.name, p.name)


def test_the_fallbacks_and_batch_ranges_are_read_from_the_declaration():
    cfg = MissionConfig(goal_ned=None)
    assert (cfg.pos_tol_m, cfg.vel_tol_mps, cfg.dwell_s, cfg.climb_timeout_s) == tuple(
        FLY[n].fallback for n in ("pos_tol", "vel_tol", "dwell", "climb_timeout"))
    assert cfg.lockstep_resend_s * 1000.0 == FLY["lockstep_resend_ms"].default
    assert (cfg.lockstep_tolerance_ms, cfg.loiter_s, cfg.t_max_s) == (
        FLY["lockstep_tolerance_ms"].default, FLY["loiter_s"].default, FLY["t_max"].fallback)
    mav = spec.RUNNER_OPTIONS["mavlink"]
    for key, flag in (("t_max_s", "t_max"), ("rate_hz", "rate"), ("pos_tol_m", "pos_tol"), ("vel_tol_mps", "vel_tol")):
        p, o = mav[key], FLY[flag]
        assert (p.type, p.unit, p.min, p.max, p.gt) == (o.type, o.unit, o.min, o.max, o.gt), key
    assert mav["t_max_s"].default == FLY["t_max"].fallback and mav["rate_hz"].default == FLY["rate"].default


def _numeric_with_range():
    for o in FLY.params + DAEMON.params:
        t = o.item if o.type == "list" else o.type
        if t in ("float", "int", "float[3]") and (o.min is not None or o.max is not None):
            yield o


@pytest.mark.parametrize("o", list({o.name: o for o in _numeric_with_range()}.values()), ids=lambda o: o.name)
def test_a_value_out_of_range_is_refused_naming_the_flag(o, capsys):
    cmd = "daemon" if o.name not in FLY else "fly"
    bad = (o.max + 1) if o.max is not None else (o.min - 1)
    n = 3 if o.type == "float[3]" else 1
    argv = [cmd, *(["--connect", "udpin://127.0.0.1:0"] if cmd == "daemon" else []),
            o.flag, *[str(bad)] * n]
    with pytest.raises(SystemExit) as ei:
        build_parser().parse_args(argv)
    err = capsys.readouterr().err
    assert ei.value.code == 2 and f"argument {o.flag}:" in err and f"{O._g(bad)} " in err, err
    good = o.default if isinstance(o.default, (int, float)) and not isinstance(o.default, bool) else (
        o.max if o.max is not None else o.min + 1)
    a = build_parser().parse_args([*argv[:-1], str(good)])
    assert getattr(a, o.name) == good


def test_the_other_commands_refuse_a_value_out_of_range_naming_the_flag(capsys):
    """check, the daemon's clients and view parse through the same declaration: a bad number is
    refused where it is parsed, naming the flag, exit 2 (view's --max-samples was an unchecked int)."""
    for argv, flag in ((["view", "log.csv", "--max-samples", "1"], "--max-samples"),
                       (["check", "--connect", "udpin://127.0.0.1:0", "--rate", "0"], "--rate"),
                       (["goto", "1", "2", "x"], "'x' is not a number"), (["status", "--timeout", "0"], "--timeout")):
        with pytest.raises(SystemExit) as ei:
            build_parser().parse_args(argv)
        assert ei.value.code == 2, argv
        assert flag in capsys.readouterr().err, argv
    o = O.from_namespace(CLIENT, build_parser().parse_args(["goto", "1", "-2", "3.5"]), ClientOptions)
    assert (o.command, o.goal, o.waypoints, o.timeout) == ("goto", (1.0, -2.0, 3.5), (), 5.0)
    o = O.from_namespace(CHECK, build_parser().parse_args(["check", "--connect", "udpin://127.0.0.1:0"]), CheckOptions)
    assert o.vehicle == O.defaults.VEHICLE and o.rate == FLY["rate"].default


def test_the_batch_spec_refuses_an_option_out_of_fly_range(tmp_path):
    from offboard.config import ConfigError
    p = tmp_path / "s.yaml"
    p.write_text("version: 1\nrunner: mavlink\nscenes: [{generator: forest, seeds: 0}]\n"
                 f"runner_options: {{rate_hz: {FLY['rate'].max + 1:g}}}\n")
    with pytest.raises(ConfigError) as ei:
        spec.load_spec(p)
    assert ei.value.file == str(p) and ei.value.field == "runner_options.rate_hz", ei.value
    assert f"<= {FLY['rate'].max}" in str(ei.value), ei.value


def test_fly_argv_parses_back_to_the_same_options():
    o = FlyOptions(connect="udpin://127.0.0.1:5", lockstep=True, map="forest", vehicle="v.yaml", gains="g.yaml",
                   start=(-20.0, -20.0, 1.0), goal=(0.1 + 0.2, 0.0, 5.0), via=((1.0, 2.0, 3.0), (4.0, 5.0, 6.0)),
                   t_max=40.0, rate=123.456789, pos_tol=0.2, vel_tol=0.2, summary="s.json", log="l.csv", quiet=True,
                   connect_timeout=30.0, method="apf", baseline_gain=("apf_eta=0.8",), no_route=True,
                   sense="depth", sensor_listen=4567, sim_arg=("--no-odometry",), obstacle_distance=10.0)
    argv = O.fly_argv(o)
    assert argv[0] == "fly"
    assert O.fly_options(build_parser().parse_args(argv)) == o
    assert O.fly_argv(FlyOptions()) == ["fly"]          # only what differs from the defaults


def test_the_daemon_flies_with_its_own_values():
    d = O.daemon_options(build_parser().parse_args(
        ["daemon", "--connect", "udpin://127.0.0.1:0", "--rate", "80", "--start", "1", "2", "3", "--no-route"]))
    f = O.flight_options(d)
    assert isinstance(f, FlyOptions) and (f.connect, f.rate, f.start, f.no_route) == (d.connect, 80.0, (1.0, 2.0, 3.0), True)
    assert f.scenario is None and f.via == () and f.t_max is None


# -- the checker: no option read around its record, no flag added beside the declaration -------
DECLARED = set(FLY.names) | set(DAEMON.names)
FLAGS = {o.flag for o in FLY.params + DAEMON.params}
CHECKED = ["offboard/cli.py", "offboard/mission", "offboard/daemon", "offboard/batch"]


def stray(path: Path) -> list[str]:
    """getattr(x, "<a declared option>") and add_argument("--<a declared option's flag>") in `path`."""
    out = []
    for n in ast.walk(ast.parse(path.read_text())):
        if not isinstance(n, ast.Call) or not n.args:
            continue
        fn = n.func.id if isinstance(n.func, ast.Name) else n.func.attr if isinstance(n.func, ast.Attribute) else ""
        if fn == "getattr" and len(n.args) >= 2 and isinstance(n.args[1], ast.Constant) and n.args[1].value in DECLARED:
            out.append(f"{path.name}:{n.lineno}: getattr(..., {n.args[1].value!r}) reads an option around its record")
        if fn == "add_argument" and isinstance(n.args[0], ast.Constant) and n.args[0].value in FLAGS:
            out.append(f"{path.name}:{n.lineno}: {n.args[0].value} added beside the declaration")
    return out


def _checked_files():
    for c in CHECKED:
        p = REPO / c
        yield from (sorted(p.rglob("*.py")) if p.is_dir() else [p])


def test_no_option_is_read_or_declared_beside_the_declaration():
    bad = [s for p in _checked_files() if p.name != "options.py" for s in stray(p)]
    assert not bad, bad


def test_the_checker_sees_a_planted_second_declaration(tmp_path):
    p = tmp_path / "planted.py"
    p.write_text("def f(ap, a):\n    ap.add_argument('--pos-tol', type=float, default=0.5)\n"
                 "    return getattr(a, 'pos_tol', None)\n")
    got = stray(p)
    assert len(got) == 2 and "--pos-tol added" in got[0] and "'pos_tol'" in got[1], got


def test_the_runners_read_their_options_as_records():
    for runner, t in spec.RUNNER_OPTIONS.items():
        f = {"runner": runner, "options": t.read(spec.Fields({}, "s.yaml", "runner_options"))}
        o = spec.runner_options(f)
        assert dataclasses.asdict(o) == f["options"] and type(o).__name__ == f"{runner.capitalize()}Options"
        with pytest.raises(dataclasses.FrozenInstanceError):
            setattr(o, "t_max_s", 1.0)


def stated_defaults(text: str) -> list[tuple[str, str]]:
    """(`--flag`, number) wherever a text says "`--flag ...` (default N)"."""
    return re.findall(r"`(--[a-z0-9-]+)[^`]*`[^`|(]{0,40}\(default ([-0-9.e+]+)\)", text)


def test_the_docs_state_the_declared_defaults():
    """A default the docs repeat for an option is the declaration's (the rows themselves are generated)."""
    by_flag = {o.flag: o for o in FLY.params + DAEMON.params}
    bad = []
    for p in sorted((REPO / "docs").glob("*.md")) + [REPO / "README.md"]:
        for flag, n in stated_defaults(p.read_text()):
            o = by_flag.get(flag)
            if o is not None:
                d = o.fallback if o.default is None else o.default
                if not isinstance(d, (int, float)) or float(n) != float(d):
                    bad.append(f"{p.name}: {flag} (default {n}), declared {o.default_text()}")
    assert not bad, bad
    assert stated_defaults("`--rate HZ` (default 7)") == [("--rate", "7")]     # the scan sees a planted one
