"""ConfigError: a bad configuration file, naming the file, the field and what is wrong."""
from __future__ import annotations


class ConfigError(ValueError):
    """A configuration file is unreadable or invalid.

    `file` is its path, `field` a dotted path to the offending key (e.g. `obstacles[3].radius`).
    """

    def __init__(self, file: str, field: str | None, problem: str):
        self.file = str(file)
        self.field = field
        self.problem = problem
        where = f"{self.file}: {field}" if field else self.file
        super().__init__(f"{where}: {problem}")
