"""The data a replay page draws: decimated series, obstacle meshes, panels, title (docs/VIEWER.md).

Decimation: at most `max_samples` rows, evenly spaced in time, plus the goal-reached row and the
row of least clearance, so neither is lost. Phase and mode are kept exactly, as runs.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .. import frames
from .errors import ViewerError
from .flightlog import FlightLog
from .meshes import finite_bounds, obstacle_meshes
from .scene import Scene

DEFAULT_MAX_SAMPLES = 1200
G_DEFAULT = 9.81
MAX_MESH_INSTANCES = 4000


def pick_indices(t: np.ndarray, n_max: int, keep=()) -> np.ndarray:
    n = len(t)
    if n <= n_max:
        return np.arange(n)
    k = np.array(sorted({int(i) for i in keep if i is not None and 0 <= i < n}), dtype=int)
    grid = np.linspace(t[0], t[-1], max(2, n_max - len(k)))
    idx = np.searchsorted(t, grid).clip(0, n - 1)
    return np.unique(np.concatenate([idx, k, [0, n - 1]]))


def _sig(a, sig: int = 4) -> list:
    return [float(f"{x:.{sig}g}") if math.isfinite(x) else None for x in np.asarray(a, float).tolist()]


def _dec(a, digits: int = 3) -> list:
    return [round(x, digits) if math.isfinite(x) else None for x in np.asarray(a, float).tolist()]


def _delta(a, quantum: float) -> dict:
    """Integers at `quantum`, first value then differences (replay.js decodes): about half the
    size of plain decimals for smooth series. Non-finite values become 0 (callers pass finite data)."""
    q = np.round(np.nan_to_num(np.asarray(a, float)) / quantum).astype(np.int64)
    return {"q": quantum, "d": np.diff(q, prepend=0).tolist()}


def runs(values: list[str], t: np.ndarray) -> tuple[list[str], list[list]]:
    """Run-length form [[t_start, code], ...] of a per-row label, and the code -> name list."""
    names, out, prev = [], [], None
    for v, ti in zip(values, t.tolist()):
        if v != prev:
            if v not in names:
                names.append(v)
            out.append([round(ti, 3), names.index(v)])
            prev = v
    return names, out


def velocity(log: FlightLog) -> np.ndarray:
    if log.has("vx", "vy", "vz"):
        return np.column_stack([log.num["vx"], log.num["vy"], log.num["vz"]])
    t, p = log.num["t"], log.p_map
    if len(t) < 2 or t[-1] <= t[0]:
        return np.zeros_like(p)
    return np.gradient(p, t, axis=0)


def _smooth(a: np.ndarray, k: int) -> np.ndarray:
    if k <= 1 or len(a) < k:
        return a
    w = np.ones(k) / k
    pad = np.pad(a, ((k // 2, k - 1 - k // 2), (0, 0)), mode="edge")
    return np.column_stack([np.convolve(pad[:, j], w, mode="valid") for j in range(a.shape[1])])


def thrust_arrow(log: FlightLog, scene: Scene, v_map: np.ndarray) -> tuple[np.ndarray, str]:
    """Per row: thrust direction (map frame) times thrust / max thrust, and how it was obtained."""
    frame = scene.frame or "ENU"
    veh = scene.vehicle
    if log.has("qw", "qx", "qy", "qz"):
        axis = np.asarray(getattr(veh, "thrust_axis_frd", [0.0, 0.0, -1.0]), float)
        q = np.column_stack([log.num[k] for k in ("qw", "qx", "qy", "qz")])
        d_ned = np.array([frames.quat_to_rot(qi) @ axis if np.all(np.isfinite(qi)) and np.linalg.norm(qi) > 0.5
                          else np.full(3, np.nan) for qi in q])
        how = "attitude (qw..qz columns)"
        d = frames.ned_to_map(d_ned, frame)
    else:
        t = log.num["t"]
        dt = float(np.median(np.diff(t))) if len(t) > 1 else 1.0
        a = np.gradient(v_map, t, axis=0) if len(t) > 1 and t[-1] > t[0] else np.zeros_like(v_map)
        a = _smooth(a, max(1, int(round(0.1 / max(dt, 1e-6)))))
        g = float(veh.gravity_mps2) if veh is not None else G_DEFAULT
        d = a - frames.ned_to_map(np.array([0.0, 0.0, g]), frame)
        how = "specific force a - g from the logged velocity (no attitude in the log)"
        if veh is None:
            how += f", gravity assumed {G_DEFAULT} m/s^2 (vehicle unknown)"
    n = np.linalg.norm(d, axis=1, keepdims=True)
    unit = np.divide(d, n, out=np.zeros_like(d), where=n > 1e-9)
    if log.has("u") and np.nanmax(np.abs(log.num["u"])) > 0:
        mag = np.clip(log.num["u"] / np.nanmax(np.abs(log.num["u"])), 0.0, 1.0)
    else:
        mag = n[:, 0] / max(float(np.nanmax(n)), 1e-9)
    return unit * mag[:, None], how


def clearance_series(log: FlightLog, m, idx: np.ndarray) -> tuple[np.ndarray | None, str]:
    """Clearance at the kept rows: from the map's own geometry if there is one, else the log's column."""
    if m is not None and m.n_obstacles:
        p_ned = m.from_map_frame(log.p_map[idx])
        return np.array([m.clearance_ned(p) for p in p_ned]), "map geometry"
    if log.has("clearance"):
        c = log.num["clearance"][idx].copy()
        c[~np.isfinite(c)] = np.nan
        return c, "logged"
    return None, ""


def view_box(p_map: np.ndarray, scene: Scene, m) -> tuple[np.ndarray, np.ndarray]:
    pts = [p_map, scene.start[None, :]] + ([scene.goal[None, :]] if scene.goal is not None else [])
    allp = np.vstack(pts)
    lo, hi = allp.min(0), allp.max(0)
    pad = np.maximum(2.0, 0.1 * (hi - lo).max())
    lo, hi = lo - pad, hi + pad
    fb = finite_bounds(m)
    if fb is not None:
        c = m.to_map_frame(m.sph_center_ned)
        r = m.sph_radius[:, None]
        near = np.all((c + r >= lo) & (c - r <= hi), axis=1)
        if near.any():
            lo = np.minimum(lo, (c - r)[near].min(0))
            hi = np.maximum(hi, (c + r)[near].max(0))
    if scene.frame != "NED" and p_map[:, 2].min() >= 0.0:
        lo[2] = max(lo[2], 0.0)          # ENU: nothing to show below the ground the flight started on
    if scene.frame == "NED" and p_map[:, 2].max() <= 0.0:
        hi[2] = min(hi[2], 0.0)
    return lo, hi


def _mesh_payload(m, lo, hi) -> tuple[list[dict], list[str]]:
    out, notes = [], []
    for g in obstacle_meshes(m, lo, hi):
        verts = g.vertices
        inst = g.instances
        if inst > MAX_MESH_INSTANCES:
            verts = verts[: MAX_MESH_INSTANCES * g.stride]
            notes.append(f"{g.label}: first {MAX_MESH_INSTANCES} of {inst} drawn")
        out.append({"label": g.label, "color": g.color, "opacity": g.opacity, "stride": g.stride,
                    "faces": g.faces.reshape(-1).tolist(), "x": _dec(verts[:, 0], 2),
                    "y": _dec(verts[:, 1], 2), "z": _dec(verts[:, 2], 2)})
    return out, notes


def _axis_labels(frame: str | None) -> list[str]:
    names = {"ENU": ("x east", "y north", "z up"), "NED": ("x north", "y east", "z down")}
    if frame in names:
        return [f"{n} ({frame}), m" for n in names[frame]]
    return ["x, m", "y, m", "z, m (frame not stated)"]


def panels_for(keys: set[str], scene: Scene, clearance_how: str, v_names: list[str],
               v_log: bool, bands: bool, thrust_key: str | None, torque: bool) -> list[dict]:
    p = []
    if "dist" in keys:
        p.append({"title": "distance to goal", "unit": "m", "traces": [{"key": "dist", "name": "|p - goal|"}]})
    if "clearance" in keys:
        radius = getattr(scene.vehicle, "radius_m", None)
        p.append({"title": f"clearance ({clearance_how})", "unit": "m",
                  "traces": [{"key": "clearance", "name": "clearance"}],
                  "hline": float(radius) if radius else None, "hline_name": "vehicle radius"})
    if v_names:
        p.append({"title": "Lyapunov function", "unit": "", "log": v_log,
                  "traces": [{"key": k, "name": k} for k in v_names]})
    if {"wx_sp", "wy_sp", "wz_sp"} <= keys:
        p.append({"title": "rate setpoints sent (FRD)", "unit": "rad/s",
                  "traces": [{"key": k, "name": k} for k in ("wx_sp", "wy_sp", "wz_sp")]})
    if thrust_key == "thrust_sp":
        p.append({"title": "thrust setpoint sent", "unit": "0..1", "traces": [{"key": "thrust_sp", "name": "thrust_sp"}]})
    elif thrust_key == "u":
        p.append({"title": "thrust u", "unit": "N", "traces": [{"key": "u", "name": "u"}]})
    if torque:
        p.append({"title": "torque (FRD)", "unit": "N m",
                  "traces": [{"key": k, "name": k} for k in ("tau_x", "tau_y", "tau_z")]})
    if bands:
        p.append({"title": "phase / mode", "kind": "bands"})
    return p


SENSED_UPDATES_MAX = 150        # sensed-map updates drawn at most (evenly picked)
SENSED_VOXELS_MAX = 1500        # voxels drawn per update at most (evenly picked)
BOX_EDGES = ((0, 1), (1, 3), (3, 2), (2, 0), (4, 5), (5, 7), (7, 6), (6, 4), (0, 4), (1, 5), (2, 6), (3, 7))


def sensed_payload(record_path, frame: str | None) -> dict | None:
    """What the sensors built, update by update (fly --sense --log: LOG.sensed.npz), in the map
    frame: {"t": [...], "voxels": [[x, y, z per voxel, flat], ...], "boxes": [[x|None ...], ...]}
    with the boxes as wire edges (None between them). None when there is no record."""
    from pathlib import Path

    from ..frames import ned_to_map
    path = Path(record_path)
    if not path.is_file():
        return None
    try:
        d = np.load(path)
        t = d["t_mission"]
    except (OSError, ValueError, KeyError) as exc:
        raise ViewerError(f"{path}: not a sensed-map record ({exc})") from None
    fr = frame or "NED"
    pick = np.unique(np.linspace(0, len(t) - 1, min(len(t), SENSED_UPDATES_MAX)).round().astype(int)) if len(t) else []
    out = {"t": [], "voxels": [], "boxes": []}
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], float)
    for u in pick:
        v = d["voxels"][d["voxel_update"] == u]
        if len(v) > SENSED_VOXELS_MAX:
            v = v[np.linspace(0, len(v) - 1, SENSED_VOXELS_MAX).round().astype(int)]
        v = ned_to_map(np.asarray(v, float), fr) if len(v) else np.zeros((0, 3))
        sel = d["box_update"] == u
        xs, ys, zs = [], [], []
        radius = d["box_radius"][sel] if "box_radius" in d else np.zeros(int(sel.sum()))
        for c, A, h, r in zip(d["box_center"][sel], d["box_axes"][sel], d["box_half"][sel], radius):
            for line in _box_wire(c, A, h, float(r), signs):
                for q in ned_to_map(line, fr):
                    xs.append(round(float(q[0]), 2))
                    ys.append(round(float(q[1]), 2))
                    zs.append(round(float(q[2]), 2))
                xs.append(None)
                ys.append(None)
                zs.append(None)
        out["t"].append(round(float(t[u]), 3))
        out["voxels"].append([_dec(v[:, 0], 2), _dec(v[:, 1], 2), _dec(v[:, 2], 2)])
        out["boxes"].append([xs, ys, zs])
    return out


def _box_wire(c, A, h, r: float, signs) -> list:
    """Polylines (NED) drawing a sensed box: its 12 edges; a rounded one (an upright capsule, half
    0 across) as its rim circles at the ends of its segment and four uprights."""
    if r <= 0.0:
        corners = c + (signs * h) @ A.T
        return [corners[[a, b]] for a, b in BOX_EDGES]
    ang = np.linspace(0.0, 2.0 * np.pi, 17)
    ring = np.column_stack([r * np.cos(ang), r * np.sin(ang), np.zeros_like(ang)])
    top, bot = c - A[:, 2] * h[2], c + A[:, 2] * h[2]
    lines = [top + ring @ A.T, bot + ring @ A.T]
    for k in (0, 4, 8, 12):
        lines.append(np.array([top, bot]) + ring[k] @ A.T)
    return lines


def build_payload(log: FlightLog, m, scene: Scene, max_samples: int = DEFAULT_MAX_SAMPLES) -> dict:
    t = log.num["t"]
    p_full = log.p_map
    v_full = velocity(log)
    arrow_full, arrow_how = thrust_arrow(log, scene, v_full)
    i_reached = int(np.searchsorted(t, scene.t_reached)) if scene.t_reached is not None else None
    i_minc = None
    if log.has("clearance") and np.isfinite(log.num["clearance"]).any():
        c = np.where(np.isfinite(log.num["clearance"]), log.num["clearance"], np.inf)
        i_minc = int(np.argmin(c))
    idx = pick_indices(t, max_samples, keep=(i_reached, i_minc))
    p = p_full[idx]
    s = {"t": _delta(t[idx], 0.001), "x": _delta(p[:, 0], 0.001), "y": _delta(p[:, 1], 0.001),
         "z": _delta(p[:, 2], 0.001),
         "speed": _sig(np.linalg.norm(v_full[idx], axis=1), 3)}
    clr, clr_how = clearance_series(log, m, idx)
    min_clearance = float(np.nanmin(clr)) if clr is not None and np.isfinite(clr).any() else None
    if clr is not None:
        s["clearance"] = _sig(clr, 3)
    if scene.goal is not None:
        s["dist"] = _sig(np.linalg.norm(p - scene.goal, axis=1), 3)
    v_names = []
    if log.has("V1"):
        v_names.append("V1")
    if log.has("V2") and not (log.has("V1") and np.allclose(log.num["V1"], log.num["V2"], equal_nan=True)):
        v_names.append("V2")
    v_log = True
    for k in v_names:
        s[k] = _sig(log.num[k][idx])
        fin = log.num[k][np.isfinite(log.num[k])]
        v_log &= bool(len(fin)) and float(fin.min()) > 0
    for k in ("wx_sp", "wy_sp", "wz_sp"):
        if log.has(k):
            s[k] = _sig(log.num[k][idx], 3)
    thrust_key = "thrust_sp" if log.has("thrust_sp") else ("u" if log.has("u") else None)
    if thrust_key:
        s[thrust_key] = _sig(log.num[thrust_key][idx])
    torque = log.has("tau_x", "tau_y", "tau_z") and any(
        np.nanmax(np.abs(log.num[k])) > 0 for k in ("tau_x", "tau_y", "tau_z"))
    if torque:
        for k in ("tau_x", "tau_y", "tau_z"):
            s[k] = _sig(log.num[k][idx], 3)
    a = arrow_full[idx]
    s.update({"fx": _delta(a[:, 0], 0.001), "fy": _delta(a[:, 1], 0.001), "fz": _delta(a[:, 2], 0.001)})
    if log.has("gx", "gy", "gz") and np.isfinite(log.num["gx"][idx]).any():   # the law's goal (a route's subgoal)
        for k in ("gx", "gy", "gz"):
            s[k] = _sig(np.where(np.isfinite(log.num[k][idx]), log.num[k][idx], np.nan), 5)
    cats, band_runs = {}, {}
    for k in ("phase", "mode"):
        if k in log.text:
            cats[k], band_runs[k] = runs(log.text[k], t)
    lo, hi = view_box(p_full, scene, m)
    meshes, mesh_notes = _mesh_payload(m, lo, hi)
    title = scene.title(min_clearance)
    sub = [f"{len(t)} log rows, {len(idx)} drawn", f"frame {scene.frame or 'not stated'}",
           f"thrust arrow: {arrow_how}"]
    if m is None:
        sub.append("no map: obstacles not drawn")
    return {
        "meta": {
            "title": title, "subtitle": " · ".join(sub), "live": False, "samples": len(idx),
            "source": log.source, "summary": scene.summary_path,
            "map": getattr(m, "path", None), "frame": scene.frame, "axes": _axis_labels(scene.frame),
            "start": _dec(scene.start), "goal": _dec(scene.goal) if scene.goal is not None else None,
            "t_reached": scene.t_reached, "min_clearance": min_clearance,
            "box": [_dec(lo, 2), _dec(hi, 2)],
            "arrow_len": round(float(max(0.5, 0.06 * np.linalg.norm(hi - lo))), 2),
            "notes": scene.notes + mesh_notes,
            "routes": [{"name": name, "points": [_dec(q) for q in pts]} for name, pts in scene.routes],
            "stalls": [_dec(q) for q in scene.stalls],
        },
        "obstacles": meshes,
        "series": s,
        "cats": cats,
        "runs": band_runs,
        "panels": panels_for(set(s), scene, clr_how, v_names, v_log, bool(cats), thrust_key, torque),
        "sensed": _sensed_for(log, scene),
    }


def _sensed_for(log: FlightLog, scene: Scene):
    """The sensed-map record beside a log file (LOG.sensed.npz), if any."""
    from pathlib import Path
    src = Path(str(log.source))
    if src.suffix != ".csv":
        return None
    return sensed_payload(str(src.with_suffix("")) + ".sensed.npz", scene.frame)


LIVE_KEYS = ("t", "x", "y", "z", "speed", "clearance", "dist", "V1", "wx_sp", "wy_sp", "wz_sp",
             "thrust_sp", "fx", "fy", "fz")


def map_box(m, points) -> tuple[np.ndarray, np.ndarray]:
    """A view box around the map's obstacles (sphere extents, cylinder axis points) and `points`."""
    pts = [np.atleast_2d(p) for p in points if p is not None]
    fb = finite_bounds(m)
    if fb is not None:
        pts += [fb[0][None, :], fb[1][None, :]]
    if m is not None and len(m.cyl_radius):
        pts.append(m.to_map_frame(m.cyl_point_ned))
    allp = np.vstack(pts) if pts else np.zeros((1, 3))
    lo, hi = allp.min(0) - 1.0, allp.max(0) + 1.0
    short = (hi - lo) < 4.0
    lo[short] -= 2.0
    hi[short] += 2.0
    return lo, hi


def live_payload(m, vehicle, start_map) -> dict:
    """The daemon's live page: the map's obstacles, empty series that /events fills."""
    lo, hi = map_box(m, [start_map])
    meshes, notes = _mesh_payload(m, lo, hi)
    scene = Scene(Path(m.path).stem, m.frame, vehicle, getattr(vehicle, "name", None), None,
                  np.asarray(start_map if start_map is not None else (lo + hi) / 2, float),
                  None, None, None, "live", None)
    keys = set(LIVE_KEYS)
    if not m.n_obstacles:
        keys.discard("clearance")
    return {
        "meta": {"title": f"{scene.name} · {scene.vehicle_name or 'vehicle'} · live (offboard daemon)",
                 "subtitle": f"frame {m.frame} · map {m.path} · samples at 20 Hz of mission time · "
                             "thrust arrow: attitude from telemetry",
                 "live": True, "samples": 0, "source": "daemon", "summary": None, "map": m.path,
                 "frame": m.frame, "axes": _axis_labels(m.frame),
                 "start": _dec(scene.start), "goal": None, "t_reached": None, "min_clearance": None,
                 "box": [_dec(lo, 2), _dec(hi, 2)],
                 "arrow_len": round(float(max(0.5, 0.06 * np.linalg.norm(hi - lo))), 2), "notes": notes},
        "obstacles": meshes,
        "series": {k: [] for k in LIVE_KEYS if k in keys},
        "cats": {"phase": [], "mode": []},
        "runs": {"phase": [], "mode": []},
        "panels": panels_for(keys | {"dist"}, scene, "map geometry", ["V1"], True, True, "thrust_sp", False),
    }
