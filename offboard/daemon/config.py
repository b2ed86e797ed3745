"""The daemon's configuration file (`offboard daemon --config FILE`, e.g. /etc/offboard/daemon.yaml):
a YAML mapping whose keys are the daemon's flags without the dashes (`connect`, `map`, `log_dir`,
`start: [x, y, z]`, `lockstep: true`, ...). Flags on the command line override the file. Each value
is checked as its flag is (the declaration, offboard/mission/options.py); an unknown key, a wrong value or a file that is not a mapping
is one error line naming the file and the key (and the closest valid key)."""
from __future__ import annotations

import argparse
import difflib
from pathlib import Path

import yaml

from ..config import ConfigError
from ..mission.options import DAEMON


def _options() -> dict:
    return {o.name: o for o in DAEMON.params if o.name != "config"}


def _checked(path: Path, key: str, o, v) -> str:
    """One value of option `o` as its command-line text, checked as the flag would check it."""
    if v is None:
        raise ConfigError(str(path), key, "no value")
    if isinstance(v, (dict, list)):
        raise ConfigError(str(path), key, f"expected one value, got {v!r}")
    conv = o.converter()
    if conv is not None:
        try:
            conv(str(v))
        except argparse.ArgumentTypeError as exc:
            raise ConfigError(str(path), key, str(exc)) from None
    if o.choices is not None and str(v) not in o.choices:
        raise ConfigError(str(path), key, f"{v!r} is not one of {', '.join(o.choices)}")
    return str(v)


def config_tokens(path: str) -> list[str]:
    """The command-line tokens a config file stands for (checked, in the file's key order): each
    key an option of the daemon's declaration (offboard/mission/options.py DAEMON)."""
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
    options = _options()
    out: list[str] = []
    for key, value in doc.items():
        key = str(key)
        o = options.get(key.replace("-", "_"))
        if o is None:
            near = difflib.get_close_matches(key.replace("-", "_"), list(options), n=1)
            raise ConfigError(str(p), key, "not a daemon option" + (f" (did you mean {near[0]!r}?)" if near else ""))
        if o.type == "bool":
            if not isinstance(value, bool):
                raise ConfigError(str(p), key, f"expected true or false, got {value!r}")
            out += [o.flag] if value else []
            continue
        item = o.item if o.type == "list" else o.type
        each = value if o.type == "list" and isinstance(value, list) else [value]   # a list: the flag repeated
        for v in each:
            if item == "float[3]":
                if not isinstance(v, list) or len(v) != 3:
                    raise ConfigError(str(p), key, f"expected 3 values, got {v!r}")
                out += [o.flag, *(_checked(p, key, o, x) for x in v)]
            else:
                out += [o.flag, _checked(p, key, o, v)]
    return out


def expand(argv: list[str]) -> list[str]:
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
    tokens = [t for f in files for t in config_tokens(f)]
    return ["daemon", *tokens, *rest]
