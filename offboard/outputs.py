"""Writing run histories: CSV and JSON written atomically (temp file, then rename)."""
from __future__ import annotations

import csv
import json
import os
import tempfile
from pathlib import Path

import numpy as np

HISTORY_COLUMNS = ["t", "px", "py", "pz", "vx", "vy", "vz", "u", "tau_x", "tau_y", "tau_z",
                   "V2", "Vdot2", "clearance"]


def _atomic(path: Path, write) -> None:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="") as fh:
            write(fh)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_csv(path, columns: list[str], rows: np.ndarray) -> None:
    """Rows of numbers; every value must be finite (a non-finite value is a bug upstream)."""
    rows = np.asarray(rows, dtype=float)
    if not np.all(np.isfinite(rows)):
        raise ValueError(f"{path}: refusing to write non-finite values")

    def w(fh):
        out = csv.writer(fh)
        out.writerow(columns)
        for r in rows:
            out.writerow([f"{x:.9g}" for x in r])
    _atomic(path, w)


def write_json(path, obj: dict) -> None:
    _atomic(path, lambda fh: (json.dump(obj, fh, indent=2, allow_nan=False), fh.write("\n")))
