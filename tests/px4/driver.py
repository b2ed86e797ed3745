"""One flight on real PX4 SITL, run as px4_sitl/run's COMMAND (scripts/px4_sitl.sh): it lays the
scene, starts the companion (`offboard fly`, a separate process, its defaults), does the case's
action, records SIH's ground truth, the GCS view and every setpoint, and writes them to --out.
Judging is not done here (tests/px4/judge.py reads what this writes).

  python -m tests.px4.driver --case forest --seed 3 --backend pymavlink --out DIR
cases: forest (fly to the goal, PX4 Hold), takeover (the pilot selects Hold on the GCS link
mid-flight), kill (SIGKILL of the companion mid-flight), stale (PX4's state messages to the
companion stop mid-flight, heartbeats go on), hover (the companion holds its take-off point for --hover-s), px4hold (no companion:
PX4's own take-off and Hold, the reference for hover wander).
"""
from __future__ import annotations

import argparse
import json
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import yaml

from .forests import forest_around_home
from .rig import Gcs, Relay, Truth, free_udp_port, mavlink
from .scenes import headon_around_home, scene_around_home

ACTION_AFTER_FLY_S = 8.0      # takeover / kill / stale: this long after the companion enters `fly`
OBSERVE_AFTER_S = {"forest": 6.0, "hover": 3.0, "takeover": 8.0, "kill": 14.0, "stale": 10.0, "mission": 12.0,
                   "interrupt": 12.0}
INTERRUPT_NEAR_M = 1.0        # interrupt: SIGINT when the estimate is this close to the start-goal midpoint
MISSION_HEIGHT_M = {"rooms_doors": 1.8}
MISSION_VIA = {   # from the start, (east, north) m: room 1, its door, room 2, the other door, room 3
    "rooms_doors": [(3.0, 0.0), (6.0, 3.5), (11.0, 0.0), (16.0, -3.5), (19.0, -2.0)],
}


def mission_items(start, goal, origin, home, scene: str) -> tuple[list, list]:
    """A mission as QGroundControl writes it (relative altitudes): take-off to the start's
    height, five waypoints through the scene, land at the goal. Returns (items, the waypoints and
    the landing point in local NED)."""
    from offboard.frames import ned_to_geodetic
    lat0, lon0, alt0 = origin
    h = float(home[2] - start[2])                       # the start's height above home
    s = [float(v) for v in start]
    wps = [[s[0] + dn, s[1] + de, s[2]] for de, dn in MISSION_VIA[scene]]
    wps.append([float(goal[0]), float(goal[1]), s[2]])
    items = [(mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT, mavlink.MAV_CMD_NAV_TAKEOFF, 0, 0, 0, float("nan"),
              0, 0, h)]
    for k, p in enumerate(wps):
        lat, lon, _ = ned_to_geodetic(p, lat0, lon0, alt0)
        cmd = mavlink.MAV_CMD_NAV_LAND if k == len(wps) - 1 else mavlink.MAV_CMD_NAV_WAYPOINT
        items.append((mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT, cmd, 0, 0, 0, float("nan"),
                      int(round(lat * 1e7)), int(round(lon * 1e7)), 0.0 if cmd == mavlink.MAV_CMD_NAV_LAND else h))
    return items, wps


def _write_json(path: Path, doc) -> None:
    path.write_text(json.dumps(doc, indent=1, default=float) + "\n")


def write_flight_record(out: Path, meta: dict, truth, gcs) -> None:
    """meta.json, truth.json (SIH's truth rows) and gcs.json (what the GCS link saw): what
    judge.Flight.load reads, written by both drivers."""
    _write_json(out / "meta.json", meta)
    _write_json(out / "truth.json", {"columns": ["t_wall", "time_s", "lat", "lon", "alt", "vn", "ve",
                                                 "vd", "qw", "qx", "qy", "qz", "p", "q", "r"],
                                     "rows": truth.rows})
    _write_json(out / "gcs.json", {"modes": gcs.modes, "landed": gcs.landed, "origin": gcs.origin,
                                   "events": gcs.events, "acks": gcs.acks,
                                   "statustext": gcs.statustext, "estimate": gcs.estimate,
                                   "attitude": gcs.attitude})


class Companion:
    """`offboard fly` as a subprocess; its JSON event lines (stderr) are kept with receive times."""

    def __init__(self, args: list[str], out: Path, command: str = "fly"):
        self.events: list[dict] = []
        self.out = out
        self.stderr_file = open(out / "companion_stderr.log", "w")
        self.proc = subprocess.Popen([sys.executable, "-m", "offboard", command, *args],
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self) -> None:
        for line in self.proc.stderr:
            self.stderr_file.write(line)
            try:
                doc = json.loads(line)
            except ValueError:
                continue
            if isinstance(doc, dict):
                doc["t_rx"] = time.time()
                self.events.append(doc)

    def first(self, event: str, **match) -> dict | None:
        for e in list(self.events):
            if e.get("event") == event and all(e.get(k) == v for k, v in match.items()):
                return e
        return None

    def wait_for(self, event: str, timeout_s: float, **match) -> dict | None:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline and self.proc.poll() is None:
            e = self.first(event, **match)
            if e is not None:
                return e
            time.sleep(0.02)
        return self.first(event, **match)

    def finish(self, timeout_s: float) -> int:
        try:
            self.proc.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self._reader.join(timeout=2)
        (self.out / "companion_stdout.log").write_text(self.proc.stdout.read() or "")
        self.stderr_file.close()
        return self.proc.returncode


def _takeoff_and_hold(gcs: Gcs, height_m: float, hold_s: float) -> dict:
    """PX4 flying itself: arm, AUTO.TAKEOFF to height_m, then Hold for hold_s."""
    gcs.command(mavlink.MAV_CMD_DO_SET_PARAMETER, 0)      # harmless: wakes the link (ACK ignored)
    gcs.command(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1.0)
    gcs.wait(lambda g: g.armed, 10.0)
    gcs.command(mavlink.MAV_CMD_NAV_TAKEOFF, 0, 0, 0, float("nan"), float("nan"), float("nan"),
                gcs.origin[2] + height_m)
    t_takeoff = time.time()
    gcs.wait(lambda g: g.mode == "AUTO.LOITER" and time.time() - t_takeoff > 3.0, 40.0)
    t_hold = time.time()
    time.sleep(hold_s)
    return {"t_takeoff": t_takeoff, "t_hold": t_hold, "t_hold_end": time.time()}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="tests.px4.driver")
    ap.add_argument("--case", required=True,
                    choices=("forest", "takeover", "kill", "stale", "hover", "px4hold", "mission", "interrupt"))
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--scene", default="forest",
                    help="forest (seeded, forests.py), headon (a trunk on a seeded straight line) or a bundled "
                         "scenario laid around home (scenes.py)")
    ap.add_argument("--backend", default="pymavlink", choices=("pymavlink", "mavsdk"))
    ap.add_argument("--hover-s", type=float, default=40.0)
    ap.add_argument("--extra", default="", help="extra `offboard fly` arguments (space separated)")
    ap.add_argument("--sense", default=None, choices=("range", "depth", "both"),
                    help="no map for the companion: it flies on what the sensor emulator (sim/sensor_emulator.py) "
                         "sees in the scene, cast on SIH's truth")
    ap.add_argument("--out", required=True)
    a = ap.parse_args(argv)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    truth, gcs = Truth(), Gcs()
    truth.start()
    gcs.start()
    meta: dict = {"case": a.case, "seed": a.seed, "backend": a.backend, "t_start": time.time()}
    relay = companion = emulator = None
    try:
        if not gcs.wait(lambda g: g.px4_sysid is not None, 15.0):
            raise SystemExit("no PX4 heartbeat on the GCS link")
        for _ in range(20):
            gcs.request_origin()
            if gcs.wait(lambda g: g.origin is not None and g.estimate, 1.0):
                break
        if gcs.origin is None or not gcs.estimate:
            raise SystemExit("PX4 sent no GPS_GLOBAL_ORIGIN / LOCAL_POSITION_NED")
        home = [float(v) for v in gcs.estimate[-1][1:4]]
        meta.update(origin=gcs.origin, home_ned=home)
        if a.case == "px4hold":
            meta.update(_takeoff_and_hold(gcs, 2.5, a.hover_s))
            return 0
        if a.scene == "forest":
            doc, start, goal = forest_around_home(a.seed, home_ned=(home[0], home[1], 0.0))
        elif a.scene == "headon":
            doc, start, goal = headon_around_home(a.seed, home_ned=(home[0], home[1], 0.0))
        else:     # a mission through rooms: 1.8 m, above the rooms' mid-height (EKF2's height error on
            # SIH reached 0.75 m: at the scenario's 1.5 m the truth came to 0.35 m above the floor)
            doc, start, goal = scene_around_home(a.scene, home_ned=(home[0], home[1], 0.0),
                                                 height_m=MISSION_HEIGHT_M.get(a.scene) if a.case == "mission" else None)
        meta["scene"] = a.scene
        if a.case == "hover":
            goal = start
        map_path = out / "map.yaml"
        map_path.write_text(yaml.safe_dump(doc, sort_keys=False))
        meta.update(start_ned=start, goal_ned=goal)
        if a.case == "mission":         # a GCS uploads a mission through the scene; the companion flies it
            items, wps = mission_items(start, goal, gcs.origin, home, a.scene)
            meta.update(mission_waypoints_ned=wps, mission_ack=gcs.upload_mission(items))
            meta["goal_ned"] = wps[-1]
        known = ["--map", str(map_path)]
        if a.sense:                     # the emulator sees the scene; the companion only its streams
            sensor_port, emu_truth = free_udp_port(), free_udp_port()
            emulator = subprocess.Popen(
                [sys.executable, "-m", "sim.sensor_emulator", "--world", str(map_path), "--origin", *map(str, gcs.origin),
                 "--truth-port", str(emu_truth), "--sense", a.sense, "--sensor-port", str(sensor_port),
                 "--summary", str(out / "emulator.json")],
                stdout=open(out / "emulator.log", "w"), stderr=subprocess.STDOUT)
            t_ready = time.monotonic() + 60.0          # bound, and its casts compiled (a cold cache: ~10 s)
            while '"ready"' not in (out / "emulator.log").read_text() and time.monotonic() < t_ready:
                if emulator.poll() is not None:
                    raise SystemExit(f"sensor emulator exited: {(out / 'emulator.log').read_text()[-500:]}")
                time.sleep(0.1)
            truth.forward_to = emu_truth
            known = ["--sense", a.sense, "--sensor-listen", str(sensor_port), "--frame", "NED", "--sensor-clock", "host"]
            meta["sense"] = a.sense
        port = free_udp_port()
        relay = Relay(port)
        relay.start()
        args = ["--connect", f"udpin://127.0.0.1:{port}", "--backend", a.backend, *known,
                "--verbose", "--quiet",
                "--summary", str(out / "companion_summary.json"), "--log", str(out / "companion_log.csv")]
        if a.case != "mission":
            args += ["--start", *map(str, start), "--goal", *map(str, goal)]
        if a.case == "hover":
            args += ["--loiter-s", str(a.hover_s)]
        args += a.extra.split()
        meta["companion_args"] = args
        companion = Companion(args, out, "mission" if a.case == "mission" else "fly")
        fly = companion.wait_for("phase", 60.0, phase="fly")
        meta["t_fly"] = fly["t_rx"] if fly else None
        if a.case in ("takeover", "kill", "stale") and fly is not None:
            time.sleep(max(0.0, fly["t_rx"] + ACTION_AFTER_FLY_S - time.time()))
            meta["t_action"] = time.time()
            if a.case == "takeover":
                gcs.set_mode_hold()
            elif a.case == "kill":
                companion.proc.send_signal(signal.SIGKILL)
            else:
                relay.freeze_state = True
        if a.case == "interrupt" and fly is not None:      # an operator's stop where the scene is tight
            mid = 0.5 * (np.array(start[:2], float) + np.array(goal[:2], float))
            t_end = time.monotonic() + 60.0
            while time.monotonic() < t_end and companion.proc.poll() is None:
                if gcs.estimate and np.hypot(*(np.array(gcs.estimate[-1][1:3]) - mid)) < INTERRUPT_NEAR_M:
                    meta["t_action"] = time.time()
                    companion.proc.send_signal(signal.SIGINT)
                    break
                time.sleep(0.02)
        rc = companion.finish(timeout_s=150.0)
        meta["t_companion_exit"] = time.time()
        meta["companion_rc"] = rc
        time.sleep(OBSERVE_AFTER_S[a.case])
        return 0
    finally:
        meta["t_end"] = time.time()
        if emulator is not None:
            emulator.terminate()
            try:
                emulator.wait(timeout=5.0)
            except subprocess.TimeoutExpired:
                emulator.kill()
        for part in (relay, truth, gcs):
            if part is not None:
                part.stop()
        write_flight_record(out, meta, truth, gcs)
        if relay is not None:
            _write_json(out / "relay.json", {"setpoints": relay.setpoints, "to_companion": relay.to_companion,
                                             "dropped_while_frozen": relay.dropped_while_frozen})
        if companion is not None:
            _write_json(out / "companion_events.json", companion.events)


if __name__ == "__main__":
    sys.exit(main())
