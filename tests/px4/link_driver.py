"""Flights on real PX4 SITL over the links a vehicle has (issue 20), run as px4_sitl/run's COMMAND
like driver.py, and writing what driver.py writes (judge.Flight reads both):

  serial  PX4's own MAVLink module on a serial port (a socat PTY pair, `mavlink start -d PTY -b BAUD
          -m MODE`, as TELEM2 with MAV_1_CONFIG on a vehicle), paced to the baud rate by
          tests/link/serialrig.SerialLine (optionally with bit errors), the companion on
          serial://PTY:BAUD. PX4 sends at its data rate there (baud/20), as on a vehicle.
  router  MAVProxy between PX4's offboard link and two outputs: the companion's and a GCS's own
          port; the GCS selects Hold mid-flight (a pilot taking over through the router).
  restart `offboard daemon` started from the shipped systemd unit's command line (its config file),
          SIGKILLed mid-flight, started again as systemd's Restart=on-failure would: PX4's failsafe
          and the daemon's first status are recorded.

  python -m tests.px4.link_driver --case serial --baud 921600 --seed 3 --out DIR
"""
from __future__ import annotations

import argparse
import json
import os
import shlex
import signal
import subprocess
import sys
import time
from pathlib import Path

import yaml

from tests.link.serialrig import PtyPair, SerialLine

from .driver import OBSERVE_AFTER_S, Companion, _write_json, write_flight_record
from .forests import forest_around_home
from .rig import PX4_API_PORT, Gcs, Truth, _Listener, free_udp_port

REPO = Path(__file__).resolve().parents[2]
UNIT = REPO / "packaging" / "systemd" / "offboard-daemon.service"


class RouterGcs(Gcs):
    """A ground station on a port of its own (MAVProxy's output), not PX4's GCS link."""

    def __init__(self, port: int):
        _Listener.__init__(self, port, sysid=255, compid=190)
        self.modes, self.landed, self.origin, self.estimate, self.attitude = [], [], None, [], []
        self.events, self.acks, self.statustext = [], [], []
        self.px4_sysid = self.px4_compid = None
        self._next_hb = 0.0
        self.heartbeats: list[float] = []

    def handle(self, msg, t_wall: float) -> None:
        if msg.get_type() == "HEARTBEAT" and msg.autopilot == 12:
            self.heartbeats.append(t_wall)
        super().handle(msg, t_wall)


def px4_shell(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([os.environ["PX4_SITL_BIN"] + "/" + args[0], *args[1:]], cwd=os.environ["PX4_SITL_ROOTFS"],
                          capture_output=True, text=True, timeout=20)


def _scene(a, gcs: Gcs, out: Path, meta: dict):
    home = [float(v) for v in gcs.estimate[-1][1:4]]
    meta.update(origin=gcs.origin, home_ned=home)
    doc, start, goal = forest_around_home(a.seed, home_ned=(home[0], home[1], 0.0))
    map_path = out / "map.yaml"
    map_path.write_text(yaml.safe_dump(doc, sort_keys=False))
    meta.update(start_ned=start, goal_ned=goal)
    return map_path, start, goal


def _wait_px4(gcs: Gcs) -> None:
    if not gcs.wait(lambda g: g.px4_sysid is not None, 15.0):
        raise SystemExit("no PX4 heartbeat on the GCS link")
    for _ in range(20):
        gcs.request_origin()
        if gcs.wait(lambda g: g.origin is not None and g.estimate, 1.0):
            return
    raise SystemExit("PX4 sent no GPS_GLOBAL_ORIGIN / LOCAL_POSITION_NED")


def unit_command(config: Path) -> list[str]:
    """ExecStart of the shipped unit, with this interpreter and `config` for its paths."""
    exec_start = next(line.split("=", 1)[1] for line in UNIT.read_text().splitlines() if line.startswith("ExecStart="))
    argv = shlex.split(exec_start)
    assert argv[0].endswith("/offboard") and argv[1] == "daemon", argv
    argv = [sys.executable, "-m", "offboard", *argv[1:]]
    return [str(config) if x.startswith("/etc/offboard/") else x for x in argv]


class Daemon:
    """The daemon as systemd runs it: stderr (journald's) kept line by line with receive times."""

    def __init__(self, argv: list[str], out: Path, n: int):
        self.events: list[dict] = []
        self.log = open(out / f"daemon_{n}.log", "w")
        self.proc = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, cwd=REPO)
        import threading
        self._t = threading.Thread(target=self._read, daemon=True)
        self._t.start()

    def _read(self):
        for line in self.proc.stderr:
            self.log.write(line)
            self.log.flush()
            try:
                doc = json.loads(line)
            except ValueError:
                continue
            doc["t_rx"] = time.time()
            self.events.append(doc)

    def wait_for(self, event: str, timeout_s: float, **match):
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            for e in list(self.events):
                if e.get("event") == event and all(e.get(k) == v for k, v in match.items()):
                    return e
            if self.proc.poll() is not None:
                break
            time.sleep(0.02)
        return None

    def stop(self):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(15)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(5)
        self._t.join(2)
        self.log.close()


def _control(addr: str, req: dict, timeout_s: float = 10.0) -> dict:
    from offboard.daemon.control import request
    return request(addr, req, timeout_s)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="tests.px4.link_driver")
    ap.add_argument("--case", required=True, choices=("serial", "router", "restart"))
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--baud", type=int, default=921600)
    ap.add_argument("--px4-mode", default="onboard", help="serial: PX4's MAVLink mode on the port")
    ap.add_argument("--error-rate", type=float, default=0.0)
    ap.add_argument("--extra", default="", help="extra `offboard fly` arguments (space separated)")
    ap.add_argument("--out", required=True)
    a = ap.parse_args(argv)
    out = Path(a.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    truth, gcs = Truth(), Gcs()
    truth.start()
    gcs.start()
    meta: dict = {"case": a.case, "seed": a.seed, "backend": "pymavlink", "t_start": time.time(), "baud": a.baud}
    parts, companion, line, rgcs, router = [], None, None, None, None
    daemons: list[Daemon] = []
    try:
        _wait_px4(gcs)
        map_path, start, goal = _scene(a, gcs, out, meta)
        fly_args = ["--map", str(map_path), "--start", *map(str, start), "--goal", *map(str, goal), "--verbose",
                    "--quiet", "--summary", str(out / "companion_summary.json"), "--log", str(out / "companion_log.csv")]
        if a.case == "serial":
            veh, comp = PtyPair(out, "px4"), PtyPair(out, "companion")
            parts += [veh, comp]
            line = SerialLine(comp.b, a.baud, vehicle_pty=veh.a, error_rate=a.error_rate, record_setpoints=True)
            line.start()
            r = px4_shell("px4-mavlink", "start", "-d", os.path.realpath(veh.b), "-b", str(a.baud), "-m", a.px4_mode)
            meta["px4_mavlink_start"] = [r.returncode, r.stdout[-300:], r.stderr[-300:]]
            args = ["--connect", f"serial://{comp.a}:{a.baud}", *fly_args, *a.extra.split()]
            companion = Companion(args, out)
            fly = companion.wait_for("phase", 90.0, phase="fly")
            meta["t_fly"] = fly["t_rx"] if fly else None
            meta["companion_rc"] = companion.finish(timeout_s=150.0)
            meta["t_companion_exit"] = time.time()
            time.sleep(OBSERVE_AFTER_S["forest"])
        elif a.case == "router":
            comp_port, gcs_port = free_udp_port(), free_udp_port()
            rgcs = RouterGcs(gcs_port)
            rgcs.start()
            router = subprocess.Popen(
                [sys.executable, "-m", "MAVProxy.mavproxy", f"--master=udpin:127.0.0.1:{PX4_API_PORT}",
                 f"--out=udpout:127.0.0.1:{comp_port}", f"--out=udpout:127.0.0.1:{gcs_port}", "--daemon",
                 "--non-interactive", "--streamrate=-1", "--default-modules=", f"--state-basedir={out}"],
                stdin=subprocess.DEVNULL, stdout=open(out / "mavproxy.log", "w"), stderr=subprocess.STDOUT, cwd=out)
            if not rgcs.wait(lambda g: g.px4_sysid is not None, 30.0):
                raise SystemExit("no PX4 heartbeat through MAVProxy on the GCS's port")
            args = ["--connect", f"udpin://127.0.0.1:{comp_port}", *fly_args, *a.extra.split()]
            companion = Companion(args, out)
            fly = companion.wait_for("phase", 60.0, phase="fly")
            meta["t_fly"] = fly["t_rx"] if fly else None
            if fly is not None:
                time.sleep(max(0.0, fly["t_rx"] + 8.0 - time.time()))
                meta["t_action"] = time.time()
                rgcs.set_mode_hold()
            meta["companion_rc"] = companion.finish(timeout_s=150.0)
            meta["t_companion_exit"] = time.time()
            time.sleep(OBSERVE_AFTER_S["takeover"])
        else:
            comp_port = free_udp_port()
            logdir = out / "daemon_logs"
            cfg = out / "daemon.yaml"
            cfg.write_text(yaml.safe_dump({
                "connect": f"udpin://127.0.0.1:{comp_port}", "map": str(map_path), "vehicle": "px4_sih_quadx",
                "start": start, "control": f"unix://{out}/daemon.sock", "log_dir": str(logdir),
                "log_dir_max_mb": 5}, sort_keys=False))
            from .rig import Relay
            relay = Relay(comp_port)
            relay.start()
            parts.append(relay)
            argv = unit_command(cfg)
            meta["unit_argv"] = argv
            restart_s = next(float(x.split("=", 1)[1].rstrip("s")) for x in UNIT.read_text().splitlines()
                             if x.startswith("RestartSec="))
            d = Daemon(argv, out, 1)
            daemons.append(d)
            if d.wait_for("link_up", 30.0) is None:
                raise SystemExit("the daemon never saw PX4")
            addr = f"unix://{out}/daemon.sock"
            meta["goto"] = _control(addr, {"cmd": "goto", "goal": goal})
            fly = d.wait_for("phase", 60.0, phase="fly")
            meta["t_fly"] = fly["t_rx"] if fly else None
            time.sleep(max(0.0, (fly["t_rx"] if fly else time.time()) + 6.0 - time.time()))
            meta["t_action"] = time.time()
            d.proc.send_signal(signal.SIGKILL)           # a crash: systemd's Restart=on-failure applies
            d.proc.wait(5)
            meta["killed_rc"] = d.proc.returncode
            time.sleep(restart_s)
            d2 = Daemon(argv, out, 2)
            daemons.append(d2)
            meta["t_restart"] = time.time()
            ready = d2.wait_for("ready", 20.0)
            meta["t_ready"] = ready["t_rx"] if ready else None
            st = None
            end = time.monotonic() + 20
            while st is None and time.monotonic() < end:
                try:
                    st = _control(addr, {"cmd": "status"})
                except Exception:
                    time.sleep(0.1)
            meta["first_status"] = st
            meta["t_first_status"] = time.time()
            time.sleep(12.0)                              # PX4's failsafe plays out; the daemon must stay idle
            meta["status_after"] = _control(addr, {"cmd": "status"})
            meta["t_companion_exit"] = time.time()
            meta["setpoints_after_restart"] = sum(1 for s in relay.setpoints if s[0] >= meta["t_restart"])
            _write_json(out / "relay.json", {"setpoints": relay.setpoints, "to_companion": relay.to_companion,
                                             "dropped_while_frozen": relay.dropped_while_frozen})
        return 0
    finally:
        meta["t_end"] = time.time()
        for d in daemons:
            d.stop()
            meta.setdefault("daemon_events", []).append(d.events)
        if router is not None:
            router.terminate()
            try:
                router.wait(10)
            except subprocess.TimeoutExpired:
                router.kill()
        if line is not None:
            line.close()
            meta["line"] = line.stats()
            _write_json(out / "relay.json", {"setpoints": line.setpoints, "to_companion": line.down.bytes_out,
                                             "dropped_while_frozen": 0})
        for p in parts:
            p.stop() if hasattr(p, "stop") else p.close()
        for part in (truth, gcs, rgcs):
            if part is not None:
                part.stop()
        if rgcs is not None:
            meta["router_gcs"] = {"heartbeats": rgcs.heartbeats, "modes": rgcs.modes, "acks": rgcs.acks}
        write_flight_record(out, meta, truth, gcs)
        if companion is not None:
            _write_json(out / "companion_events.json", companion.events)


if __name__ == "__main__":
    sys.exit(main())
