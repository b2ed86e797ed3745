"""Bundled scenes laid around PX4's home for real-PX4 flights (the forests: forests.py).

A scene is a bundled scenario (configs/scenarios/NAME.yaml: a map in ENU with a start and a goal).
It is moved, unrotated, so that its start stands `height_m` above home and its ground (the map's
ground, or the bounds' floor) is PX4's ground, and written as a format-2 map in PX4's local NED
frame. `headon_around_home` lays a trunk exactly on a seeded straight line instead.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import yaml

REPO = Path(__file__).resolve().parents[2]
CONFIGS = REPO / "configs"


def _enu_to_ned(v) -> list:
    x, y, z = (float(c) for c in v)
    return [round(y, 4), round(x, 4), round(-z, 4)]


def _shift(doc: dict, d_enu: np.ndarray, ground_ned: float) -> dict:
    """The map document (format 2, ENU) moved by d_enu, written in NED, its ground at ground_ned."""
    out = {"version": 2, "frame": "NED", "ground": {"z": float(ground_ned)}, "obstacles": []}
    for o in doc.get("obstacles") or []:
        o = dict(o)
        for key in ("point", "center", "a", "b", "min", "max"):
            if key in o:
                o[key] = _enu_to_ned(np.asarray(o[key], float) + d_enu)
        if "axis" in o:
            o["axis"] = _enu_to_ned(o["axis"])
        if "normal" in o:
            o["normal"] = _enu_to_ned(o["normal"])
        if "size" in o and o.get("type") == "box":
            sx, sy, sz = o["size"]
            o["size"] = [sy, sx, sz]
        if o.get("type") == "box" and "min" in o:             # NED swaps axes: min/max per axis again
            lo, hi = np.minimum(o["min"], o["max"]), np.maximum(o["min"], o["max"])
            o["min"], o["max"] = lo.tolist(), hi.tolist()
        if o.get("type") == "ellipsoid" and "radii" in o:
            rx, ry, rz = o["radii"]
            o["radii"] = [ry, rx, rz]
        out["obstacles"].append(o)
    if doc.get("bounds"):
        e = doc["bounds"]["extents"] if isinstance(doc["bounds"], dict) else doc["bounds"]
        lo = _enu_to_ned(np.array([e[0], e[2], e[4]], float) + d_enu)
        hi = _enu_to_ned(np.array([e[1], e[3], e[5]], float) + d_enu)
        lo, hi = np.minimum(lo, hi), np.maximum(lo, hi)
        out["bounds"] = {"extents": [float(x) for x in (lo[0], hi[0], lo[1], hi[1], lo[2], hi[2])]}
    return out


def _world_doc(path: Path) -> tuple[dict, float]:
    """A RotorPy world .json or a format-2 map as a format-2 ENU document, and its ground height."""
    if path.suffix == ".json":
        w = json.loads(path.read_text())
        obstacles = [{"type": "box", "min": b["extents"][0::2], "max": b["extents"][1::2]} for b in w["blocks"]]
        return {"obstacles": obstacles, "bounds": w["bounds"]}, float(w["bounds"]["extents"][4])
    doc = yaml.safe_load(path.read_text())
    g = doc.get("ground") or {}
    ground = float(g.get("z", 0.0)) if isinstance(g, dict) else 0.0
    if doc.get("bounds") and not doc.get("ground"):
        ground = float(doc["bounds"]["extents"][4])
    return doc, ground


def scene_around_home(name: str, home_ned=(0.0, 0.0, 0.0), height_m: float | None = None):
    """(map document in NED, start_ned, goal_ned) of bundled scenario `name` laid around home."""
    sc = yaml.safe_load((CONFIGS / "scenarios" / f"{name}.yaml").read_text())
    doc, ground = _world_doc((CONFIGS / "scenarios" / sc["map"]).resolve())
    start, goal = np.asarray(sc["start"], float), np.asarray(sc["goal"], float)
    h = float(start[2] - ground) if height_m is None else float(height_m)
    home_enu = np.array([home_ned[1], home_ned[0], -home_ned[2]], float)
    d = np.array([home_enu[0] - start[0], home_enu[1] - start[1], home_enu[2] - ground])
    start_enu = np.array([home_enu[0], home_enu[1], home_enu[2] + h])
    return _shift(doc, d, float(home_ned[2])), _enu_to_ned(start_enu), _enu_to_ned(goal + d + (start_enu - start - d))


def headon_around_home(seed: int, home_ned=(0.0, 0.0, 0.0), height_m: float = 2.5, distance_m: float = 25.0):
    """A trunk (r 0.2-0.4 m) exactly on the straight line from the start (height_m above home) to
    a goal distance_m away in a seeded direction, 8-17 m along it: the degenerate case of the
    paper's steering, at cruise speed."""
    rng = np.random.default_rng(5000 + seed)
    heading = rng.uniform(0.0, 2.0 * np.pi)
    along = np.array([np.cos(heading), np.sin(heading), 0.0])
    start = np.array([home_ned[0], home_ned[1], home_ned[2] - height_m])
    goal = start + distance_m * along
    trunk = start + rng.uniform(8.0, 17.0) * along
    r = float(rng.uniform(0.2, 0.4))
    doc = {"version": 2, "frame": "NED", "ground": {"z": float(home_ned[2])},
           "obstacles": [{"type": "cylinder", "point": [round(float(trunk[0]), 4), round(float(trunk[1]), 4), 0.0],
                          "axis": [0, 0, 1], "radius": round(r, 3)}]}
    return doc, [round(float(v), 4) for v in start], [round(float(v), 4) for v in goal]
