"""Where the bundled configuration lives: $OFFBOARD_CONFIGS, else the repository's configs/."""
from __future__ import annotations

import os
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[1]


def config_dir() -> Path:
    env = os.environ.get("OFFBOARD_CONFIGS")
    return Path(env) if env else REPO_ROOT / "configs"


def resolve_config(kind: str, name_or_path: str) -> Path:
    """A config given as a path, or as a bare name looked up in configs/<kind>/<name>.yaml."""
    p = Path(name_or_path)
    if p.suffix in (".yaml", ".yml") or p.exists() or os.sep in name_or_path:
        return p
    return config_dir() / kind / f"{name_or_path}.yaml"
