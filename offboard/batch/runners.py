"""One flight per call: `run_flight(flight) -> row` (the Dask task). Pure function of its input
apart from temporary files, so a flight gives the same row serially or on any worker.

inprocess  the paper's torque-level law on the paper's plant (offboard/inprocess.py), wind through
           the drag term, the runtime certificate on every step.
mavlink    `offboard fly --connect ... --lockstep` against the bundled simulator started here
           (wind, link faults and estimator-error flags), truth from the simulator's truth log,
           the certificate from fly's per-tick log.
Row columns: docs/BATCH.md, "Results".
"""
from __future__ import annotations

import csv
import json
import math
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import yaml

from ..atomic import write_atomic, write_text_atomic
from ..config import load_map, load_vehicle
from ..config.gains import parse_gains
from ..config.maps import parse_map
from ..mission.certificate import Certificate
from ..mission.options import FLY, FlyOptions, fly_argv
from ..outcome import Outcome
from ..scenes import GENERATORS
from ..summary import FlightSummary
from .spec import GAIN_KEYS, SENSING_AXES, flight_key, runner_options

# differ between runs of the same flight (mavlink's sim_time_s is the simulator's clock at exit,
# after fly's hand-over to Hold, which waits on wall-clock timeouts)
NON_PARAMETER_COLUMNS = ("wall_s", "worker", "sim_time_s")


# -- parameters -> columns -------------------------------------------------------------------
def wind_ned(w: dict | None) -> list:
    """Spec wind (speed, meteorological from-direction, updraft) -> air velocity NED, m/s."""
    if not w:
        return [0.0, 0.0, 0.0]
    th = math.radians(w["from_deg"])
    s = w["speed_mps"]
    return [round(-s * math.cos(th), 12) + 0.0, round(-s * math.sin(th), 12) + 0.0, -w["vertical_mps"] + 0.0]


def parameter_columns(f: dict) -> dict:
    sc, w, fl, o = f["scene"], f["wind"] or {}, f["faults"] or {}, f["options"]
    row = {"key": flight_key(f), "runner": f["runner"], "scene": sc["kind"] if sc["kind"] != "map" else sc["name"],
           "seed": sc["seed"], "map": sc["map"] or "", "vehicle": f["vehicle"],
           "gains_file": Path(f["gains_file"]).name,
           "gains_override": json.dumps(f["gains_override"], sort_keys=True)}
    for k in GAIN_KEYS:
        if k in f["gains"]:
            row[f"gain_{k}"] = float(f["gains"][k])
    row.update({"wind_speed_mps": float(w.get("speed_mps", 0.0)), "wind_from_deg": float(w.get("from_deg", 0.0)),
                "wind_vertical_mps": float(w.get("vertical_mps", 0.0)),
                "turbulence": str(w.get("turbulence", 0.0)),
                "turbulence_intensity": float(w["turbulence_intensity"]) if w.get("turbulence_intensity") is not None else None,
                "wind_seed": int(w.get("seed", 0)),
                "faults_in": fl.get("in", ""), "faults_out": fl.get("out", ""), "fault_seed": int(fl.get("seed", 0)),
                "estimator": json.dumps(f["estimator"] or {}, sort_keys=True)})
    for k, v in o.items():
        row[f"opt_{k}"] = v if not isinstance(v, bool) else str(v).lower()
    if f.get("method"):
        mt = f["method"]
        row.update({"method": mt["name"], "method_route": str(mt["route"]).lower(), "method_rate_hz": mt["rate_hz"],
                    "baseline_gains": json.dumps(mt["baseline_gains"], sort_keys=True)})
    if f.get("sensing"):
        se = f["sensing"]
        row.update({"sense": se["sense"], "sense_prior_map": str(se["prior_map"]).lower(),
                    "sensor_seed": int(se["seed"]), "sense_heading": se.get("heading", "off"),
                    **{f"sensor_{k}": (float(se[k]) if se[k] is not None else None) for k in SENSING_AXES}})
    return row


def sensor_flags(se: dict | None, port: int) -> tuple[list, dict]:
    """(simulator flags, fly's options) for a flight's sensing (none for `map`)."""
    if not se or se["sense"] == "map":
        return [], {}
    sim = ["--sense", se["sense"], "--sensor-port", str(port), "--sensor-seed", str(int(se["seed"]))]
    for k, (flag, _, _) in SENSING_AXES.items():
        if se[k] is not None:
            sim += [flag, f"{se[k]:.12g}"]
    return sim, {"sense": se["sense"], "sensor_listen": port, "sensed_heading": se.get("heading", "auto")}


def scene_map(scene: dict, path_for_generated: str | None = None):
    """The ObstacleMap of a scene (a generated one is written to `path_for_generated` if given)."""
    if scene["kind"] == "map":
        return load_map(scene["map"])
    doc = GENERATORS[scene["kind"]](scene["seed"])
    if path_for_generated:
        write_atomic(path_for_generated, lambda fh: yaml.safe_dump(doc, fh, default_flow_style=None, sort_keys=False))
    return parse_map(doc, f"<{scene['kind']} seed {scene['seed']}>")


def _certificate(vehicle, gains, obstacles, tol_rel: float) -> Certificate:
    thr = (vehicle.normalized_to_thrust_n(vehicle.thrust_min), vehicle.normalized_to_thrust_n(vehicle.thrust_max))
    return Certificate(mass=vehicle.mass_kg, kobs=gains.kobs, katt=gains.katt, rd=gains.rd,
                       rate_max_radps=vehicle.rate_max_radps, thrust_range_n=thr,
                       margin_m=float(vehicle.safety_margin_m), obstacles=obstacles, tol_rel=tol_rel)


# -- inprocess ---------------------------------------------------------------------------------
def _wind_kwargs(f: dict):
    w = f["wind"]
    if not w:
        return None
    mean = wind_ned(w)
    turb = w["turbulence"]
    if not any(mean) and (turb in (0, 0.0)):
        return None
    return {"mean_ned": mean, "turbulence": turb, "seed": int(w["seed"]), "altitude_m": float(w["altitude_m"])}


def run_inprocess(f: dict, keep_trace: bool = False):
    if f.get("method"):                      # a spec with methods: the rate-level loop (method_runner.py)
        from .method_runner import run_inprocess_method
        return run_inprocess_method(f, scene_map, keep_trace)
    from ..control import LawParams, ObstacleSet
    from ..inprocess import run  # the in-process loop (the paper's plant)
    m = scene_map(f["scene"])
    veh = load_vehicle(f["vehicle_file"])
    gains = parse_gains(dict(f["gains"]), f["gains_file"])
    o = runner_options(f)
    params = LawParams.from_config(veh, gains)
    plant_drag = None
    if o.drag_nspm is not None:
        params = replace(params, c_drag=float(o.drag_nspm))
        plant_drag = float(o.drag_nspm)
    obs = ObstacleSet.from_map(m)
    cert = _certificate(veh, gains, obs, 1e-6)
    radius = float(veh.radius_m)
    contact = {"n": 0, "in": False, "min": math.inf}

    def observer(k, t, p, v, R, w, u, cmd):
        cert.update(t, cmd.V2, p, v, w, u)
        c = cert.clearance
        if c < contact["min"]:
            contact["min"] = c
        if c < radius:
            if not contact["in"]:
                contact["n"] += 1
            contact["in"] = True
        else:
            contact["in"] = False

    start, goal = m.from_map_frame(np.array(f["scene"]["start"])), m.from_map_frame(np.array(f["scene"]["goal"]))
    tr = run(start, goal, params, obs, o.dt_s, o.t_max_s, o.pos_tol_m, o.vel_tol_mps,
             wind=_wind_kwargs(f), plant_drag=plant_drag,
             law_knows_mean_wind=(o.wind_compensation == "steady"), observer=observer)
    if tr.failure and tr.failure.startswith("collision"):
        contact["n"] = max(contact["n"], 1)
        outcome = Outcome.COLLISION
    elif contact["n"]:
        outcome = Outcome.COLLISION
    elif tr.reached:
        outcome = Outcome.REACHED
    elif tr.failure:
        outcome = Outcome.LAW_FAULT
    else:
        outcome = Outcome.TIMEOUT
    res = {"outcome": outcome.value, "reason": tr.failure or "", "reached": bool(tr.reached and not contact["n"]),
           "time_to_goal_s": tr.time_to_goal, "min_clearance_m": _fin(contact["min"]),
           "collisions": int(contact["n"]),
           "final_error_m": float(np.linalg.norm(tr.p_ned[-1] - goal)) if len(tr.t) else None,
           "sim_time_s": float(tr.t[-1]) if len(tr.t) else 0.0, **cert.summary()}
    if keep_trace:
        return res, tr, m
    return res


# -- mavlink -----------------------------------------------------------------------------------
def _free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def sim_flags(f: dict) -> list[str]:
    """Simulator flags for the flight's disturbances (python -m sim --help)."""
    out = []
    w = f["wind"]
    if w:
        out += ["--wind", *(f"{x:.12g}" for x in wind_ned(w)), "--turbulence", str(w["turbulence"]),
                "--wind-seed", str(int(w["seed"])), "--wind-altitude", f"{w['altitude_m']:g}"]
    fl = f["faults"]
    if fl:
        if fl["in"]:
            out += ["--fault-in", fl["in"]]
        if fl["out"]:
            out += ["--fault-out", fl["out"]]
        out += ["--fault-seed", str(int(fl["seed"])), "--fault-links", fl["links"]]
    for flag, val in (f["estimator"] or {}).items():
        out += [flag, str(val)]
    return out


def run_mavlink(f: dict, keep_log_dir: str | None = None) -> dict:
    from ..mission.simproc import SimError, SimProcess
    o = runner_options(f)
    tmp = Path(tempfile.mkdtemp(prefix="offboard-batch-"))
    sim = None
    try:
        map_path = f["scene"]["map"] or str(tmp / "scene.yaml")
        m = scene_map(f["scene"], None if f["scene"]["map"] else map_path)
        gains_path = tmp / "gains.yaml"
        write_text_atomic(gains_path, yaml.safe_dump(dict(f["gains"]), sort_keys=True))
        veh = load_vehicle(f["vehicle_file"])
        gains = parse_gains(dict(f["gains"]), str(gains_path))
        port = _free_udp_port()
        truth = tmp / "truth.csv"
        start, goal = f["scene"]["start"], f["scene"]["goal"]
        se = f.get("sensing")
        sim_sense, fly_sense = sensor_flags(se, _free_udp_port())
        sim = SimProcess(api_port=port, map_path=map_path, vehicle=f["vehicle_file"], start_map=start,
                         lockstep=True, airborne=bool(o.airborne), truth_log=str(truth),
                         extra_args=sim_flags(f) + sim_sense)
        # sensing only: no map (the sensors are the simulator's; fly is told the coordinates' frame)
        known = {"frame": m.frame} if fly_sense and not se["prior_map"] else {"map": map_path}
        try:
            sim.start(timeout_s=60.0)
        except SimError as exc:
            return {"outcome": Outcome.SIM_FAILED.value, "reason": str(exc), "reached": False, "collisions": None}
        summary_path, log_path = tmp / "summary.json", tmp / "log.csv"
        mt = f.get("method") or {}
        fly = FlyOptions(   # fly's options, from its declaration (offboard/mission/options.py); the rest its defaults
            connect=f"udpin://127.0.0.1:{port}", lockstep=True, vehicle=f["vehicle_file"], gains=str(gains_path),
            start=tuple(float(x) for x in start), goal=tuple(float(x) for x in goal), t_max=o.t_max_s,
            rate=o.rate_hz, pos_tol=o.pos_tol_m, vel_tol=o.vel_tol_mps, summary=str(summary_path),
            log=str(log_path), quiet=True, connect_timeout=30.0,
            method=mt.get("name", FLY["method"].default),
            baseline_gain=tuple(f"{k}={v!r}" for k, v in sorted(mt.get("baseline_gains", {}).items())),
            no_route=bool(mt) and not mt["route"], **known, **fly_sense)
        cmd = [sys.executable, "-m", "offboard", *fly_argv(fly)]
        try:
            proc = subprocess.run(cmd, capture_output=True, text=True, timeout=o.wall_timeout_s)
            err = proc.stderr.strip().splitlines()[-1:] if proc.stderr else []
        except subprocess.TimeoutExpired:
            return {"outcome": Outcome.WALL_TIMEOUT.value, "reason": f"fly ran over {o.wall_timeout_s:g} s of wall time",
                    "reached": False, "collisions": None}
        simsum = sim.stop() or {}
        sim = None
        fly = FlightSummary.read(summary_path) if summary_path.exists() else None
        if fly is None:
            return {"outcome": Outcome.FLY_FAILED.value, "reason": (err[0] if err else f"exit {proc.returncode}"),
                    "reached": False, "collisions": simsum.get("collisions")}
        truth_min = _truth_min_clearance(truth, float(veh.radius_m))
        if fly.certificate is not None:                   # fly's own, updated every tick
            cert_summary = fly.certificate
        else:                                             # fly never streamed (refused, no route...): no ticks
            from ..control import ObstacleSet
            cert_summary = _certificate(veh, gains, ObstacleSet.from_map(m), 1e-6).summary()
        coll = int(simsum.get("collisions") or 0)
        outcome = Outcome.COLLISION.value if coll else Outcome(fly.outcome).value
        if keep_log_dir:
            Path(keep_log_dir).mkdir(parents=True, exist_ok=True)
            for p in (log_path, summary_path, truth, log_path.with_suffix(".sensed.npz")):
                if p.exists():
                    shutil.copy(p, Path(keep_log_dir) / p.name)
        sensed = {}
        if fly.sensing:                                   # what the on-board map did (docs/SENSING.md)
            sg, st = fly.sensing, fly.sensing.get("stream", {})
            sensed = {"sense_replans": int(sg.get("replans", 0)), "sense_max_boxes": int(sg.get("max_boxes", 0)),
                      "sense_update_ms_p50": sg.get("update_ms_p50"), "sense_update_ms_p99": sg.get("update_ms_p99"),
                      "sense_dropped": int(st.get("bad", 0) + st.get("wrong_frame", 0) + st.get("out_of_order", 0)
                                           + sg.get("no_pose", 0) + sg.get("rejected_points", 0)),
                      "sense_heading_correction_deg": (sg.get("heading") or {}).get("heading_correction_deg"),
                      "est_heading_offset_deg": simsum.get("heading_offset_deg"),
                      **_heading_residual(log_path, truth, log_path.with_suffix(".sensed.npz"))}
        return {**sensed, "outcome": outcome, "reason": fly.get("reason", ""), "reached": bool(fly.reached) and not coll,
                "time_to_goal_s": fly.time_to_goal, "min_clearance_m": truth_min, "collisions": coll,
                "final_error_m": fly.final_error_m, "sim_time_s": simsum.get("sim_time_s"),
                "setpoints_rejected": simsum.get("setpoints_rejected"), **cert_summary}
    finally:
        if sim is not None:
            sim.stop()
        shutil.rmtree(tmp, ignore_errors=True)


def _yaw(q: np.ndarray) -> np.ndarray:
    w, x, y, z = q.T
    return np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def _heading_residual(log_path: Path, truth_path: Path, sensed_path: Path) -> dict:
    """The estimate's heading error against the simulator's truth over the flight's ticks, rms
    (`heading_error_rms_deg`), and what is left of it with the on-board map's correction
    (`heading_residual_rms_deg`: correction + error, over the ticks after its first estimate;
    None before one). Diagnostics of docs/SENSING.md "Heading"; {} when a file is missing."""
    try:
        with open(log_path, newline="") as fh:
            lg = np.array([[float(r["t"]), float(r["qw"]), float(r["qx"]), float(r["qy"]), float(r["qz"])]
                           for r in csv.DictReader(fh) if r.get("qw") not in (None, "", "nan")])
        with open(truth_path, newline="") as fh:
            tr = np.array([[float(r["t_s"]), float(r["qw"]), float(r["qx"]), float(r["qy"]), float(r["qz"])]
                           for r in csv.DictReader(fh)])
        rec = np.load(sensed_path)
        t_u, d_u = np.asarray(rec["t_mission"], float), np.asarray(rec["heading_correction_rad"], float)
    except (OSError, KeyError, ValueError):
        return {}
    if not len(lg) or not len(tr):
        return {}
    err = np.angle(np.exp(1j * (_yaw(lg[:, 1:]) - np.interp(lg[:, 0], tr[:, 0], np.unwrap(_yaw(tr[:, 1:]))))))
    out = {"heading_error_rms_deg": round(float(np.degrees(np.sqrt(np.mean(err ** 2)))), 3),
           "heading_residual_rms_deg": None}
    on = np.flatnonzero(d_u != 0.0)
    if len(on):
        i = np.searchsorted(t_u, lg[:, 0], side="right") - 1          # the update in force at each tick
        ok = i >= on[0]
        if ok.any():
            res = err[ok] + d_u[i[ok]]
            out["heading_residual_rms_deg"] = round(float(np.degrees(np.sqrt(np.mean(res ** 2)))), 3)
    return out


def _truth_min_clearance(path: Path, radius: float):
    """Simulator truth: nearest surface to the body centre (its clearance_m plus the radius)."""
    best = math.inf
    try:
        with open(path, newline="") as fh:
            for r in csv.DictReader(fh):
                c = r.get("clearance_m")
                if c and c != "inf":
                    best = min(best, float(c))
    except OSError:
        return None
    return _fin(best + radius)


def _fin(x):
    return None if x is None or not math.isfinite(x) else float(x)


# -- the task ----------------------------------------------------------------------------------
RUNNERS = {"inprocess": run_inprocess, "mavlink": run_mavlink}
RESULT_DEFAULTS = {"outcome": None, "reason": "", "reached": False, "time_to_goal_s": None,
                   "min_clearance_m": None, "collisions": None, "final_error_m": None, "sim_time_s": None}


def _interrupted(exc: BaseException) -> bool:
    """A Ctrl-C raised inside compiled code comes back as a SystemError ("returned a result with
    an exception set") whose cause is the KeyboardInterrupt: that flight was stopped, not broken."""
    seen = set()
    while exc is not None and id(exc) not in seen:
        if isinstance(exc, KeyboardInterrupt):
            return True
        seen.add(id(exc))
        exc = exc.__cause__ or exc.__context__
    return False


def run_flight(f: dict) -> dict:
    """The Dask task: one whole flight -> one row (parameters, outcome, certificate, wall time).
    A flight that raises is a row with outcome 'error' (the batch goes on)."""
    t0 = time.perf_counter()
    row = parameter_columns(f)
    try:
        res = RUNNERS[f["runner"]](f)
    except Exception as exc:      # noqa: BLE001 - one broken flight must not stop the batch
        if _interrupted(exc):
            raise KeyboardInterrupt from exc
        res = {"outcome": Outcome.ERROR.value, "reason": f"{type(exc).__name__}: {exc}"}
    row.update(RESULT_DEFAULTS)
    row.update(res)
    row["wall_s"] = round(time.perf_counter() - t0, 4)
    row["worker"] = f"{socket.gethostname()}:{os.getpid()}"
    return row
