"""The daemon's configuration file (`offboard daemon --config FILE`, e.g. /etc/offboard/daemon.yaml):
a YAML mapping whose keys are the daemon's flags without the dashes (`connect`, `map`, `log_dir`,
`start: [x, y, z]`, `lockstep: true`, ...). Flags on the command line override the file. Each value
is checked by the flag's own parser; an unknown key, a wrong value or a file that is not a mapping
is one error line naming the file and the key (and the closest valid key)."""
from __future__ import annotations

import argparse
import difflib
from pathlib import Path

import yaml

from ..config import ConfigError


def _daemon_actions(parser: argparse.ArgumentParser) -> dict:
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))   # noqa: SLF001
    d = sub.choices["daemon"]
    return {a.dest: a for a in d._actions if a.option_strings and a.dest not in ("help", "config")}


def config_tokens(path: str, parser: argparse.ArgumentParser) -> list[str]:
    """The command-line tokens a config file stands for (checked, in the file's key order)."""
    p = Path(path)
    try:
        doc = yaml.safe_load(p.read_text())
    except OSError as exc:
        raise ConfigError(str(p), "--config", f"cannot read: {exc.strerror or exc}") from None
    except yaml.YAMLError as exc:
        raise ConfigError(str(p), "--config", f"not YAML: {str(exc).splitlines()[0]}") from None
    if doc is None:
        return []
    if not isinstance(doc, dict):
        raise ConfigError(str(p), "--config", "expected a mapping of the daemon's flags (connect: URL, map: FILE, ...)")
    actions = _daemon_actions(parser)
    out: list[str] = []
    for key, value in doc.items():
        name = str(key).replace("-", "_")
        act = actions.get(name)
        if act is None:
            near = difflib.get_close_matches(name, list(actions), n=1)
            raise ConfigError(str(p), str(key), "not a daemon option" + (f" (did you mean {near[0]!r}?)" if near else ""))
        flag = act.option_strings[-1]
        if isinstance(act, argparse._StoreTrueAction):                              # noqa: SLF001
            if not isinstance(value, bool):
                raise ConfigError(str(p), str(key), f"expected true or false, got {value!r}")
            out += [flag] if value else []
            continue
        values = value if isinstance(value, list) else [value]
        want = act.nargs if isinstance(act.nargs, int) else 1
        if len(values) != want or any(isinstance(v, (dict, list)) for v in values):
            raise ConfigError(str(p), str(key), f"expected {want} value{'s' if want > 1 else ''}, got {value!r}")
        for v in values:
            if v is None:
                raise ConfigError(str(p), str(key), "no value")
            if act.type is not None:
                try:
                    act.type(str(v))
                except (argparse.ArgumentTypeError, ValueError, TypeError) as exc:
                    raise ConfigError(str(p), str(key), str(exc)) from None
            if act.choices is not None and str(v) not in act.choices:
                raise ConfigError(str(p), str(key), f"{v!r} is not one of {', '.join(act.choices)}")
        out += [flag, *map(str, values)]
    return out


def expand(argv: list[str], parser: argparse.ArgumentParser) -> list[str]:
    """`daemon ... --config FILE ...` -> `daemon <the file's flags> ...` (later flags win)."""
    if not argv or argv[0] != "daemon":
        return argv
    rest, files = [], []
    it = iter(range(1, len(argv)))
    for i in it:
        tok = argv[i]
        if tok == "--config" and i + 1 < len(argv):
            files.append(argv[i + 1])
            next(it, None)
        elif tok.startswith("--config="):
            files.append(tok.split("=", 1)[1])
        else:
            rest.append(tok)
    tokens = [t for f in files for t in config_tokens(f, parser)]
    return ["daemon", *tokens, *rest]
