"""The simulator process: the composition of its parts, on one clock (docs/ARCHITECTURE.md,
"The simulator's parts"). `Simulator` builds them from a `SimConfig` and wires them; it is the one
module that sees them all, and no part imports it:

- the vehicle part (sim/flight.py `Flight`: body, estimator, world, wind, clock, counts);
- the commander and modes (sim/commander.py `Commander`, sim/navigator.py `Navigator`);
- telemetry (sim/telemetry.py `Streams`) and notices (sim/notices.py: STATUSTEXT, EVENTs);
- the setpoint input and lockstep (sim/lockstep.py `Lockstep`);
- the MAVLink handlers (sim/handlers.py, on a `HandlerParts` bundle);
- the transport (sim/transport.py `Link`, one per port pair) and its robustness (sim/robustness.py:
  faults and signing on the links, the sender `Gate`).

`step` is one physics step: the parts called in a fixed order. `run` is the loop on the links.
Real time: simulated time follows the wall clock. Lockstep (docs/CONTRACTS.md): simulated time
advances only when a SET_ATTITUDE_TARGET arrives; HEARTBEAT is sent at 1 Hz of simulated time,
and at 1 Hz of wall time while the clock stands still (so clients can discover the vehicle).
"""
from __future__ import annotations

import dataclasses
import json
import math
import os
import select
import time
from dataclasses import dataclass, field

import numpy as np

from offboard import frames
from offboard.config import ConfigError, check_point_free, load_map
from offboard.paths import resolve_config
from offboard.spin import DEFAULT_SPIN_S, Spinner
from sim import commander as cmdr
from sim.commander import Commander
from sim.estimator import Estimator, model_named
from sim.flight import Flight
from sim.handlers import HandlerParts, Handlers
from sim.lockstep import Lockstep
from sim.mission import MissionStore
from sim.navigator import Navigator, attitude_rates
from sim.notices import Notices
from sim.params import RATE_MAX_NAMES, RATE_PID_NAMES, vehicle_params
from sim.profile import AXES, load_profile
from sim.robustness import Gate, setup_links
from sim.shown import ObstacleDistanceSeen
from sim.telemetry import Streams
from sim.transport import Link, mavlink2 as mv
from sim.truthlog import TruthLog
from sim.vehicle import VehicleModel
from sim.world import World

MAV_TYPE = {"quadrotor": mv.MAV_TYPE_QUADROTOR, "satellite": mv.MAV_TYPE_GENERIC}


@dataclass
class SimConfig:
    vehicle: str = "px4_sih_quadx"
    map: str | None = None
    voxel: float | None = None                   # point-cloud maps: voxel size, m
    start: tuple = (0.0, 0.0, 0.0)
    airborne: bool = False
    lockstep: bool = False
    lockstep_spin_s: float = DEFAULT_SPIN_S      # lockstep: poll this long before blocking (offboard.spin)
    truth_log: str | None = None
    exit_with_parent: bool = False               # exit once the starting process is gone (reparented)
    host: str = "127.0.0.1"
    api_port: int = 14540
    api_listen: int = 14580
    gcs_port: int = 14550
    gcs_listen: int = 18570
    params: list = field(default_factory=list)   # [(name, value)]
    # robustness (docs/ROBUSTNESS.md)
    fault_in: object = None                      # sim.faults.FaultSpec, to the vehicle
    fault_out: object = None                     # sim.faults.FaultSpec, from the vehicle
    outages: list = field(default_factory=list)  # [sim.faults.Outage], both directions, wall s
    fault_seed: int = 0
    fault_delay_clock: str = "auto"              # auto (wall; lockstep: sim) | wall | sim
    fault_links: tuple = ("api",)                # links the faults apply to
    signing_key: bytes | None = None
    require_signing: bool = False
    accept_sysids: tuple = ()                    # empty: any sender except our own 1/1
    accept_compids: tuple = ()
    # wind (offboard/wind.py): steady NED air velocity m/s + Dryden turbulence (sigma_u m/s or a level)
    wind_ned: tuple = (0.0, 0.0, 0.0)
    turbulence: object = 0.0
    wind_seed: int = 0
    wind_altitude_m: float = 5.0
    # a vehicle fault: every motor stops at this simulated time (s since start) for thrust_loss_s
    thrust_loss_at_s: float | None = None
    thrust_loss_s: float = math.inf
    estimator: str | None = None                 # off | px4_sih; None: the vehicle's sim.estimator
    estimator_seed: int = 1
    odometry: bool = True                        # False: a link without ODOMETRY (--no-odometry)
    # sensors (sim/sensing.py): what they see is sent to the companion's sensor port
    sense: str | None = None                     # range | depth | both
    sensor_port: int = 0
    sensor_noise: float | None = None            # None: the sensor's default
    sensor_dropout: float | None = None
    sensor_latency_s: float | None = None
    sensor_fov_deg: float | None = None
    sensor_rate_hz: float | None = None
    sensor_seed: int = 0


class Simulator:
    def __init__(self, cfg: SimConfig):
        self.cfg = cfg
        self.profile = load_profile(cfg.vehicle)
        veh = self.profile.vehicle
        if cfg.map:      # a file, or a bundled map's name (offboard.paths)
            m = load_map(resolve_config("maps", cfg.map, "command line", "--map"), cfg.voxel)
            self.map = m.with_ground_default(veh.gravity_mps2)
        else:
            self.map = None
        frame = self.map.frame if self.map else "ENU"
        # the floor: the map's ground (NED z), else NED z = 0 as before
        gz = self.map.ground_z_ned if self.map is not None and self.map.ground_z_ned is not None else 0.0
        start_ned = frames.map_to_ned(np.array(cfg.start, float), frame)
        mc = self.profile.is_multicopter
        if mc and cfg.airborne and start_ned[2] >= gz:
            raise ConfigError("--start", "Z", f"with --airborne the start must be above the ground "
                              f"(NED z < {gz}), got {start_ned.tolist()} in NED")
        p0 = start_ned.copy()
        if mc and not cfg.airborne:
            p0[2] = gz
        if self.map is not None:
            check_point_free(self.map, frames.ned_to_map(p0, frame), "--start", "X Y Z", veh.radius_m)
        self.params = vehicle_params(self.profile, cfg.params)
        # what PARAM_VALUE says (float32) is the limit: the companion reads the same number
        rate_max = np.radians([float(np.float32(self.params[n])) for n in RATE_MAX_NAMES])
        vehicle = VehicleModel(self.profile, p0, ground_z_ned=gz if mc else 0.0)
        try:
            est_model = model_named(cfg.estimator or self.profile.estimator)
        except ValueError as exc:
            raise ConfigError("--estimator", cfg.estimator, str(exc)) from None
        estimator = Estimator(est_model, cfg.estimator_seed, self.profile.physics_dt_s, self.profile.gyro_cutoff_hz)
        wind = None
        if any(cfg.wind_ned) or cfg.turbulence not in (0, 0.0, "0", None):
            from offboard.wind import Wind, WindError
            try:
                wind = Wind(cfg.wind_ned, cfg.turbulence, cfg.wind_seed, cfg.wind_altitude_m)
            except WindError as exc:
                raise ConfigError("--wind/--turbulence", None, str(exc)) from None
        self.log = TruthLog(cfg.truth_log)
        home_ned = np.array([p0[0], p0[1], gz]) if mc else p0.copy()
        self.flight = Flight(self.profile, self.params, vehicle, estimator, World(self.map, veh.radius_m), self.log,
                             home_ned=home_ned, ground_z=float(gz), frame=frame, wind=wind,
                             thrust_loss_at_s=cfg.thrust_loss_at_s, thrust_loss_s=cfg.thrust_loss_s)
        self._apply_rate_gains()
        self.commander = Commander(self.params, mc)
        self.navigator = Navigator(self.params, veh.gravity_mps2, mc)
        if not mc:
            self.commander.landed_state = cmdr.IN_AIR
        if mc and cfg.airborne:
            c = self.commander
            c.armed, c.took_off, c.landed_state = True, True, cmdr.IN_AIR
            hover_u = veh.mass_kg * veh.gravity_mps2 / self.profile.true_max_thrust_n
            vehicle.act[:] = hover_u
            vehicle.act_cmd[:] = hover_u
            vehicle.grounded = False
            estimator.level = 1.0               # already flying: the estimator's errors are built up
        self.stop = False
        self.links = {"api": Link("api", cfg.host, cfg.api_listen, cfg.api_port),
                      "gcs": Link("gcs", cfg.host, cfg.gcs_listen, cfg.gcs_port)}
        self.notices = Notices(self.links, self.log)
        self.telemetry = Streams(self.links, self.flight, self.commander, MAV_TYPE[veh.mav_type],
                                 odometry=cfg.odometry)
        self.spinner = Spinner(cfg.lockstep_spin_s) if cfg.lockstep and cfg.lockstep_spin_s > 0 else None
        self._await_offboard = any(o.after for o in cfg.outages)
        self.obstacle_distance = ObstacleDistanceSeen()   # what the companion shows PX4 (OBSTACLE_DISTANCE)
        self.gate = Gate(self.log, self.notices.statustext, cfg.accept_sysids, cfg.accept_compids)
        sim_delay = setup_links(self.links, cfg, self.gate.on_signing_reject)
        self.lockstep = Lockstep(self.flight, self.commander, self.telemetry, self.links, self.log,
                                 self.notices.statustext, self.step, rate_max=rate_max,
                                 thrust_range=(veh.thrust_min, veh.thrust_max), lockstep=cfg.lockstep,
                                 sim_delay=sim_delay, fault_links=cfg.fault_links)
        self.mission = MissionStore()
        self.handlers = Handlers(HandlerParts(
            commander=self.commander, flight=self.flight, params=self.params, telemetry=self.telemetry,
            links=self.links, notices=self.notices, mission=self.mission, log=self.log,
            obstacle_distance=self.obstacle_distance, navigator=self.navigator, on_setpoint=self.lockstep.on_setpoint,
            sender_ok=self.gate.sender_ok, param_changed=self.param_changed))
        self.sensing = None
        if cfg.sense:
            from sim import sensing
            if not cfg.sensor_port:
                raise ConfigError("--sensor-port", None, "--sense needs the port to send the sensors' streams to")
            try:
                ms = sensing.models(cfg.sense, cfg.sensor_noise, cfg.sensor_dropout, cfg.sensor_latency_s,
                                    cfg.sensor_fov_deg, cfg.sensor_rate_hz)
            except ValueError as exc:
                raise ConfigError("--sense", cfg.sense, str(exc)) from None
            from offboard.config.maps import empty_map
            world = self.map if self.map is not None else dataclasses.replace(
                empty_map(), ground_z_ned=float(gz), ground_mode="file")
            self.sensing = sensing.SensorRig(ms, world, cfg.host, cfg.sensor_port, cfg.sensor_seed)

    def _apply_rate_gains(self) -> None:
        g = {term: [self.params[RATE_PID_NAMES[(a, term)]] for a in AXES] for term in ("p", "i", "d")}
        self.flight.vehicle.rates.set_gains(g["p"], g["i"], g["d"])

    def param_changed(self, name: str) -> None:
        if name.startswith("MC_") and "RATE_" in name and not name.endswith("MAX"):
            self._apply_rate_gains()

    # --- one physics step -----------------------------------------------------------------------
    def _control_input(self):
        """What the vehicle is commanded this step: the companion's setpoint in Offboard, else
        what the navigator flies on the estimate, nothing disarmed or crashed."""
        c, f = self.commander, self.flight
        if not c.armed or c.crashed or c.nav == "OFFBOARD":
            self.navigator.idle()        # the next auto mode is entered afresh (Hold: here, not at its old point)
        if not c.armed or c.crashed:
            return np.zeros(3), 0.0, False
        if c.nav == "OFFBOARD":
            sp = self.lockstep.setpoint
            if sp is None:
                return np.zeros(3), 0.0, False
            if sp.kind == "rates":
                return sp.rates_frd, sp.thrust, False
            R_sp = frames.quat_to_rot(sp.q_wxyz)
            return attitude_rates(f.estimate().R_ned_frd, R_sp, sp.rates_frd[2]), sp.thrust, False
        return self.navigator.fly(c.nav, f.t_sim, f.dt, f.estimate(), f.home_ned,
                                  c.landed_state)      # PX4 flies its auto modes on its estimate

    def step(self) -> None:
        c, f = self.commander, self.flight
        self.lockstep.apply_due()
        rates, thrust, done = self._control_input()
        f.command(np.asarray(rates, float), float(f.thrust_fault(thrust)))
        if not c.crashed:
            crash = f.physics(c.armed, c.landed_state == cmdr.ON_GROUND)
            if crash:
                c.crash(crash)
        f.estimator.step(c.armed and not c.crashed, not f.vehicle.grounded)
        f.tick(c.armed)
        if done and c.user_mode == "AUTO.TAKEOFF" and c.failsafe is None:
            c.user_mode = "AUTO.LOITER"                 # PX4 says nothing here
            self.log.event("takeoff complete, holding")
        if not c.crashed:
            crash = f.check_collision()
            if crash:
                c.crash(crash)
        if self.sensing is not None:
            self.sensing.step(f.t_sim, f.vehicle.state.p_ned, f.vehicle.state.R_ned_frd)
        was_armed, mode_before = c.armed, c.mode
        c.update(f.t_sim, f.land_detector(c.armed, c.landed_state, c.nav))
        if c.events:
            self.notices.flush(c.events, f.t_sim)
        if c.mode != mode_before or c.armed != was_armed:
            self.log.event(f"mode {c.mode} armed {int(c.armed)}")
        if self._await_offboard and c.mode == "OFFBOARD":
            self._offboard_entered()
        f.log_row(c.mode, c.armed, c.landed_state)
        f.count_nonfinite()
        self.telemetry.heartbeat_due(f.t_sim)
        ev = self.notices.events
        if f.t_sim + 1e-9 >= ev.next_current_t:
            self.notices.send_all(ev.current_sequence(f.t_sim))
        self.telemetry.send_due(f.t_sim, self.lockstep.step_end)

    def _offboard_entered(self) -> None:
        """Outages given as offboard+START (sim/faults.py) start counting now (the first time)."""
        self._await_offboard = False
        t = time.monotonic() - self.links["api"].t_start
        for o in self.cfg.outages:
            if o.after == "offboard" and o.origin_s is None:
                o.origin_s = t

    # --- main loop ------------------------------------------------------------------------------
    def ready_line(self) -> str:
        return json.dumps({"event": "ready", "host": self.cfg.host,
                           "api_listen": self.links["api"].listen_port, "api_port": self.cfg.api_port,
                           "gcs_listen": self.links["gcs"].listen_port, "gcs_port": self.cfg.gcs_port,
                           "lockstep": self.cfg.lockstep, "vehicle": self.profile.vehicle.name,
                           "physics_dt_s": self.flight.dt, "start_ned": self.flight.vehicle.state.p_ned.tolist()})

    def summary(self) -> dict:
        s, f = self.lockstep.stats, self.flight
        return {"event": "exit", "sim_time_s": round(f.t_sim, 6), "collisions": f.collisions,
                "final_p_ned": [round(float(x), 4) for x in f.vehicle.state.p_ned],
                "ground_strikes": f.ground_strikes,
                "setpoints_received": s.received, "setpoints_accepted": s.accepted,
                "setpoints_rejected": s.rejected, "rejected_nonfinite": s.rejected_nonfinite,
                "rejected_out_of_range": s.rejected_range, "rejected_type_mask": s.rejected_mask,
                "thrust_outside_vehicle_limits": s.thrust_outside_vehicle_limits,
                "max_abs_rate_radps": [round(x, 6) for x in s.max_abs_rate],
                "datagrams": sum(lk.rx_datagrams for lk in self.links.values()),
                "bad_datagrams": sum(lk.rx_bad for lk in self.links.values()),
                "send_errors": sum(lk.tx_errors for lk in self.links.values()),
                "peers": {n: [list(a) for a in lk.peers] for n, lk in self.links.items()},
                "rejected_sender": self.gate.rejected_sender,
                "signing": ({n: dict(lk.verifier.counts, required=lk.require_signing)
                             for n, lk in self.links.items()} if self.cfg.signing_key is not None else None),
                "faults": {n: {"in": lk.fault_in.stats.as_dict(), "out": lk.fault_out.stats.as_dict()}
                           for n, lk in self.links.items() if lk.fault_in is not None} or None,
                "nonfinite_state": f.nonfinite_state, "events_sent": self.notices.events.count,
                "wind": f.wind.describe() if f.wind is not None else None,
                "sensing": self.sensing.summary() if self.sensing is not None else None,
                "heading_offset_deg": round(math.degrees(getattr(f.estimator, "heading_offset_rad", 0.0)), 4),
                "obstacle_distance": self.obstacle_distance.summary()}

    def warm_up(self) -> None:
        """Compile the physics kernels (or load them from numba's cache) before the clock starts:
        a first compile takes seconds, which a real-time client would see as a frozen vehicle."""
        import copy
        f = self.flight
        copy.deepcopy(f.vehicle).step(np.zeros(3), 0.0, True, True)
        f.world.clearance(f.vehicle.state.p_ned)

    def run(self) -> None:
        self.warm_up()
        print(self.ready_line(), flush=True)
        wall0 = time.monotonic()
        f, tel = self.flight, self.telemetry
        socks = [lk.sock for lk in self.links.values()]
        faulty = [lk for lk in self.links.values() if lk.fault_in is not None]
        polled: list = []  # what the spinner's last poll found ready

        def _any_ready() -> bool:
            polled[:] = select.select(socks, [], [], 0)[0]
            return bool(polled)

        ppid0, t_ppid = os.getppid(), wall0
        while not self.stop:
            now = time.monotonic()
            if self.cfg.exit_with_parent and now - t_ppid >= 0.5:
                t_ppid = now
                if os.getppid() != ppid0:      # the companion that started it is gone: so is its vehicle
                    print(json.dumps({"event": "parent_gone", "ppid": ppid0}), flush=True)
                    break
            for lk in faulty:
                lk.flush_out(now)
            if self.cfg.lockstep:
                # no HEARTBEAT for 1 s of wall time (the clock stands still, or runs slower than
                # real time): one more, so clients can discover and keep the vehicle. While a
                # client drives the clock it is the last one again: what a HEARTBEAT shows then
                # changes on simulated time only, and a lockstep flight is the same flight on a
                # slow machine (a new mode shown early by this one moved a flight's start a tick)
                if now - tel.last_hb_wall >= 1.0:
                    tel.send_heartbeat(repeat=now - self.lockstep.last_advance_wall < 1.0)
                timeout = max(0.0, tel.last_hb_wall + 1.0 - time.monotonic())
            else:
                n = 0
                while (f.n_steps + 1) * f.dt <= now - wall0 and n < 25:
                    self.step()
                    n += 1
                timeout = max(0.0, (f.n_steps + 1) * f.dt - (time.monotonic() - wall0))
            for lk in faulty:
                t_rel = lk.next_release()
                if t_rel is not None:
                    timeout = min(timeout, max(0.0, t_rel - time.monotonic()))
            ready = []
            if self.spinner is not None:
                polled.clear()
                self.spinner.spin(_any_ready, time.monotonic() + min(timeout, 0.05))
                ready = polled
            try:
                if not ready:
                    ready, _, _ = select.select(socks, [], [], min(timeout, 0.05))
            except InterruptedError:
                continue
            for name, link in self.links.items():
                if link.sock in ready or link.fault_in is not None:
                    for msg, addr in link.receive(64):
                        self.handlers.handle(msg, name, addr)

    def close(self) -> None:
        self.log.close()
        if self.sensing is not None:
            self.sensing.close()
        for lk in self.links.values():
            lk.close()
