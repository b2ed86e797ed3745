"""The key tables of the config files: `Param` and `Table` are declared in the neutral
`offboard.tables` (the obstacle primitives' schemas use them too); this module adds reading one
from a parsed YAML document."""
from __future__ import annotations

from typing import Any

from ..tables import REQUIRED, TYPES, VECTOR_TYPES, Param, Table
from .errors import ConfigError
from .fields import Fields


def read_table(table: Table, doc: Any, path: str, prefix: str = "") -> dict:
    """`table.read` on a parsed YAML document (a ConfigError if it is not a mapping)."""
    return table.read(Fields(doc, path, prefix))


__all__ = ["REQUIRED", "TYPES", "VECTOR_TYPES", "Param", "Table", "ConfigError", "read_table"]
