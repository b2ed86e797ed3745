"""The obstacle primitives, in registration order (one line each): a primitive is one module of
this package declaring a `PRIMITIVE` (offboard/primitives/spec.py lists its parts); its kind code
is declared there, once. docs/ARCHITECTURE.md, "How to add a primitive", has the steps.

The order is the order of the compiled dispatch's tests and of the numpy reference's sums: keep
it, the law's numbers depend on it (tests/control/test_primitives_golden.py).
"""
from __future__ import annotations

from ..registry import Registry
from . import box, ellipsoid, plane
from .spec import Primitive

PRIMITIVES: Registry[Primitive] = Registry("obstacle primitive", unique=("kind",))
PRIMITIVES.register(plane.PRIMITIVE)
PRIMITIVES.register(box.PRIMITIVE)
PRIMITIVES.register(ellipsoid.PRIMITIVE)


def register(p: Primitive) -> Primitive:
    """Add a primitive. The compiled dispatch (dispatch.py) is built from the registry when it is
    first imported: register before anything imports offboard.geometry or the law."""
    return PRIMITIVES.register(p)


def by_kind(kind: int) -> Primitive:
    for p in PRIMITIVES.values():
        if p.kind == kind:
            return p
    raise KeyError(f"no obstacle primitive has kind code {kind} (known: {kinds()})")


def kinds() -> dict[str, int]:
    return {p.name: p.kind for p in PRIMITIVES.values()}


def by_type(type_name: str) -> tuple:
    """The (Table, parse) of a map file's `type:` name, or None."""
    for p in PRIMITIVES.values():
        for table, parse in p.schemas:
            if table.name.split()[-1] == type_name:
                return table, parse
    return None
