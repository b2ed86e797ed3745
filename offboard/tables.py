"""One declaration per parameter: the tables every config loader, its errors and docs/PARAMETERS.md
are derived from (a neutral module: the config loaders in offboard/config and the obstacle
primitives' map schemas in offboard/primitives both declare their keys with it; the config
package re-exports it as `offboard.config.schema`).

A `Table` lists the keys one mapping of a file may hold (`Param`: name, type, unit, range,
default, one-line doc). `Table.read` refuses unknown keys (naming the closest valid one), reads
every declared key with its type and range (errors name the file and the dotted field) and fills
the defaults; `Table.get` reads one key the same way where a loader needs code around it (the
map's either/or keys). `Table.dataclass` makes the frozen record a loader returns, so names and
defaults are declared once, here. `scripts/gen_parameters.py` writes docs/PARAMETERS.md from the
tables (the companion's, in offboard/config, the primitives' in offboard/primitives, and the simulator's `sim:` block in sim/profile.py);
a test keeps it up to date.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np


class _Required:
    def __repr__(self) -> str:
        return "REQUIRED"


REQUIRED = _Required()
VECTOR_TYPES = {"float[3]": 3, "float[4]": 4, "float[6]": 6}
TYPES = ("float", "int", "bool", "str", "path", "mapping", "list", "table", "any", *VECTOR_TYPES)
PY_TYPES = {"float": float, "int": int, "bool": bool, "str": str, "path": str, "mapping": dict,
            "list": list, "any": object, **{t: np.ndarray for t in VECTOR_TYPES}}


@dataclass(frozen=True)
class Param:
    """One key. `min`/`max` bound a number (each element of a vector), inclusive; `gt` makes `min`
    exclusive (only 0 is used: "> 0"). `table` is the sub-table of a `table`-typed key. `note`:
    free text for people, accepted and not read."""

    name: str
    type: str
    unit: str
    doc: str
    default: Any = REQUIRED
    min: float | None = None
    max: float | None = None
    gt: bool = False
    choices: tuple | None = None
    nonzero: bool = False
    table: "Table | None" = None
    note: bool = False

    def __post_init__(self):
        if self.type not in TYPES:
            raise ValueError(f"{self.name}: unknown type {self.type!r}")
        if self.gt and self.min != 0:
            raise ValueError(f"{self.name}: gt is for '> 0' only")
        if (self.type == "table") != (self.table is not None):
            raise ValueError(f"{self.name}: a table-typed key needs its table (and only it)")

    @property
    def required(self) -> bool:
        return self.default is REQUIRED

    def read(self, f, required: bool | None = None) -> Any:
        """The value of this key in `f` (validated), or its default when absent."""
        req = self.required if required is None else required
        if not f.has(self.name):
            if req:
                f.fail(self.name, "missing required field")
            return _copy(self.default)
        t = self.type
        if t == "float":
            return f.number(self.name, positive=self.gt, min=None if self.gt else self.min, max=self.max)
        if t == "int":
            v = f.raw(self.name)
            if isinstance(v, bool) or not isinstance(v, int):
                f.fail(self.name, f"must be an integer, got {type(v).__name__} {v!r}")
            if self.choices is not None and v not in self.choices:
                f.fail(self.name, f"must be one of {', '.join(map(str, self.choices))}; got {v!r}")
            return v
        if t == "bool":
            v = f.raw(self.name)
            if not isinstance(v, bool):
                f.fail(self.name, f"must be true or false, got {v!r}")
            return v
        if t in ("str", "path"):
            return f.string(self.name, choices=self.choices)
        if t in VECTOR_TYPES:
            v = f.vector(self.name, VECTOR_TYPES[t], nonzero=self.nonzero, positive=self.gt)
            for i, x in enumerate(v):
                if not self.gt and self.min is not None and x < self.min:
                    f.fail(self.name, f"element {i} must be >= {self.min}, got {x}")
                if self.max is not None and x > self.max:
                    f.fail(self.name, f"element {i} must be <= {self.max}, got {x}")
            return v
        if t == "table":
            return self.table.read(f.mapping(self.name))
        v = f.raw(self.name)
        if t == "mapping" and not isinstance(v, dict):
            f.fail(self.name, f"must be a mapping, got {type(v).__name__}")
        if t == "list" and not isinstance(v, list):
            f.fail(self.name, f"must be a list, got {type(v).__name__}")
        return v

    # -- for the docs ------------------------------------------------------------------------
    def type_text(self) -> str:
        if self.choices is not None:
            return f"{self.type}: " + " or ".join(f"`{c}`" for c in self.choices)
        return self.type

    def min_text(self) -> str:
        if self.min is None:
            return ""
        return f"> {_num(self.min)}" if self.gt else _num(self.min)

    def max_text(self) -> str:
        return "" if self.max is None else _num(self.max)

    def default_text(self) -> str:
        if self.required:
            return "required"
        d = self.default
        if d is None:
            return "absent"
        if isinstance(d, bool):
            return "true" if d else "false"
        if isinstance(d, float):
            return _num(d)
        if isinstance(d, dict):
            return "{" + ", ".join(f"{k}: {_num(v) if isinstance(v, float) else v}" for k, v in d.items()) + "}"
        if isinstance(d, (list, tuple)):
            return "[]" if not d else str(list(d))
        return f"`{d}`" if isinstance(d, str) else str(d)


def _num(x: float) -> str:
    return f"{x:g}" if math.isfinite(x) else str(x)


def _copy(v):
    return v.copy() if isinstance(v, (dict, list, np.ndarray)) else v


@dataclass(frozen=True)
class Table:
    """The keys of one mapping. `strict`: unknown keys refused (else tolerated: map format 1)."""

    name: str
    doc: str
    params: tuple
    strict: bool = True
    _by_name: dict = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        by = {p.name: p for p in self.params}
        if len(by) != len(self.params):
            raise ValueError(f"{self.name}: a key is declared twice")
        object.__setattr__(self, "_by_name", by)

    @property
    def names(self) -> tuple:
        return tuple(p.name for p in self.params)

    def __getitem__(self, name: str) -> Param:
        return self._by_name[name]

    def __contains__(self, name: str) -> bool:
        return name in self._by_name

    def check_keys(self, f) -> None:
        """Refuse a key this table does not declare, naming the closest valid one."""
        f.only(self.names)

    def get(self, f, name: str, required: bool | None = None) -> Any:
        return self[name].read(f, required)

    def read(self, f, check_keys: bool | None = None) -> dict:
        """Every declared key of `f` (defaults filled; notes skipped), after the key check."""
        if self.strict if check_keys is None else check_keys:
            self.check_keys(f)
        return {p.name: p.read(f) for p in self.params if not p.note}

    def dataclass(self, cls_name: str, module: str, first: tuple = (), last: tuple = (), bases: tuple = ()):
        """A frozen dataclass with `first` fields ((name, type) or (name, type, field)), one
        field per declared key (required ones first, defaults from the table), then `last`."""
        def spec(p: Param):
            t = PY_TYPES.get(p.type, dict)
            if p.required:
                return (p.name, t)
            d = p.default
            return (p.name, t, dataclasses.field(default_factory=lambda d=d: _copy(d))
                    if isinstance(d, (dict, list, np.ndarray)) else dataclasses.field(default=d))
        ps = [p for p in self.params if not p.note]
        cols = list(first) + [spec(p) for p in ps if p.required] + [spec(p) for p in ps if not p.required] + list(last)
        return dataclasses.make_dataclass(cls_name, cols, bases=bases, frozen=True,
                                          namespace={"__module__": module, "__doc__": self.doc})


__all__ = ["REQUIRED", "Param", "Table"]
