"""`offboard view LOG.csv [--map M] [--summary S] [--out F.html]`: write a flight's replay page.
Its options are declared with the other commands' (offboard/mission/options.py `VIEW`): `run_view`
takes any record with their names (the CLI's `ViewOptions`)."""
from __future__ import annotations

import sys
from pathlib import Path

from .errors import ViewerError


def run_view(o) -> int:
    from .flightlog import read_csv, read_summary, sibling_summary
    from .page import write_replay
    from .scene import map_from_summary
    try:
        log = read_csv(o.log)
        spath = o.summary or sibling_summary(o.log)
        summary = read_summary(spath) if spath else None
        if o.map:
            from ..config import ConfigError, load_map
            try:
                m = load_map(o.map)
            except ConfigError as exc:
                raise ViewerError(str(exc)) from None
        else:
            m = map_from_summary(summary)
            if m is None:
                print("offboard view: note: no map (pass --map FILE): obstacles not drawn", file=sys.stderr)
        out = Path(o.out) if o.out else Path(o.log).with_suffix(".html")
        info = write_replay(log, m, out, summary, frame=o.frame, max_samples=o.max_samples)
    except ViewerError as exc:
        print(f"offboard view: error: {exc}", file=sys.stderr)
        return 2
    print(f"wrote {info['path']} ({info['bytes'] / 1e6:.2f} MB, {info['samples']} of {info['rows']} rows, "
          f"{info['seconds']:.2f} s): {info['title']}")
    return 0
