"""Files written whole or not at all: a temporary file beside the target, then one rename.

The one atomic writer of the project (run histories, flight logs, summaries, replay pages, batch
results). A reader never sees a half-written file; on any error the temporary file is removed and
the target is left as it was. Written files get mode 0644 (mkstemp's 0600 is not meant for them).
"""
from __future__ import annotations

import json
import os
import tempfile
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path


@contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yields a temporary path in the target's folder (created if needed) to write to; when the
    block ends normally it replaces `path`, otherwise it is deleted."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=str(p.parent), prefix=f".{p.name}.", suffix=".tmp")
    os.close(fd)
    try:
        yield Path(tmp)
        os.chmod(tmp, 0o644)
        os.replace(tmp, p)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_atomic(path: str | Path, write: Callable, newline: str | None = None) -> None:
    """`write(fh)` to a text file (UTF-8) that replaces `path` only once complete."""
    with atomic_path(path) as tmp, open(tmp, "w", encoding="utf-8", newline=newline) as fh:
        write(fh)


def write_binary_atomic(path: str | Path, write: Callable) -> None:
    """`write(fh)` to a binary file that replaces `path` only once complete (e.g. numpy's .npz)."""
    with atomic_path(path) as tmp, open(tmp, "wb") as fh:
        write(fh)


def write_text_atomic(path: str | Path, text: str) -> int:
    """Returns the size written, bytes."""
    write_atomic(path, lambda fh: fh.write(text))
    return Path(path).stat().st_size


def write_json_atomic(path: str | Path, doc, **dump_kw) -> None:
    """JSON (indent 2, a final newline); `dump_kw` go to json.dump (sort_keys, allow_nan...)."""
    write_atomic(path, lambda fh: (json.dump(doc, fh, indent=2, **dump_kw), fh.write("\n")))
