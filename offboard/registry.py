"""One registry per extension point (docs/ARCHITECTURE.md, "Extension points"): obstacle primitives
(offboard/primitives/registry.py), control methods (offboard/mission/methods.py), sensors
(offboard/sense/registry.py) and route planners (offboard/route/registry.py).

A `Registry` maps a name to one entry, in registration order; it refuses a second entry under a
name (or under a value of a `unique` attribute, e.g. a primitive's kind code) and names the known
entries when asked for an unknown one. The standard library only: every layer may use it.
"""
from __future__ import annotations

from typing import Callable, Generic, Iterator, TypeVar

T = TypeVar("T")


class Registry(Generic[T]):
    """Name -> entry. `register(entry)` (or `register(name, entry)`, or `@register(name)` on a
    class or function) adds one; `unique` names entry attributes no two entries may share."""

    def __init__(self, what: str, unique: tuple[str, ...] = ()):
        self.what = what
        self.unique = unique
        self._items: dict[str, T] = {}

    def register(self, name_or_entry, entry=None):
        if entry is None and isinstance(name_or_entry, str):
            def deco(obj):
                self.register(name_or_entry, obj)
                return obj
            return deco
        name, entry = (name_or_entry, entry) if entry is not None else (name_or_entry.name, name_or_entry)
        if name in self._items:
            raise ValueError(f"{self.what} {name!r} is registered already")
        for attr in self.unique:
            v = getattr(entry, attr)
            for other_name, other in self._items.items():
                if getattr(other, attr) == v:
                    raise ValueError(f"{self.what} {name!r}: {attr} {v!r} is {other_name!r}'s already")
        self._items[name] = entry
        return entry

    def unregister(self, name: str) -> T:
        """Remove an entry (tests that register one for a while)."""
        return self._items.pop(name)

    def __getitem__(self, name: str) -> T:
        try:
            return self._items[name]
        except KeyError:
            raise KeyError(f"unknown {self.what} {name!r} (known: {', '.join(self._items) or 'none'})") from None

    def get(self, name: str, default=None):
        return self._items.get(name, default)

    def names(self) -> tuple[str, ...]:
        return tuple(self._items)

    def items(self):
        return self._items.items()

    def values(self):
        return self._items.values()

    def find(self, pred: Callable[[T], bool]) -> list[T]:
        return [e for e in self._items.values() if pred(e)]

    def __contains__(self, name) -> bool:
        return name in self._items

    def __iter__(self) -> Iterator[str]:
        return iter(self._items)

    def __len__(self) -> int:
        return len(self._items)

    def __repr__(self) -> str:
        return f"Registry({self.what!r}: {', '.join(self._items)})"
