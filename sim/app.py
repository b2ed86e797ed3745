"""The simulator process: physics + commander + navigator + MAVLink links, on one clock.

Real time: simulated time follows the wall clock. Lockstep (docs/CONTRACTS.md): simulated time
advances only when a SET_ATTITUDE_TARGET arrives; HEARTBEAT is sent at 1 Hz of simulated time,
and at 1 Hz of wall time while the clock stands still (so clients can discover the vehicle).
"""
from __future__ import annotations

import dataclasses
import heapq
import json
import math
import select
import time
from dataclasses import dataclass, field

import numpy as np

from offboard import frames, px4
from offboard.config import ConfigError, check_point_free, load_map
from offboard.paths import resolve_config
from offboard.spin import DEFAULT_SPIN_S, Spinner
from sim import commander as cmdr, telemetry
from sim.commander import Commander
from sim.estimator import Estimator, model_named
from sim.events import EventSender
from sim.navigator import Navigator, attitude_rates
from sim.params import RATE_MAX_NAMES, RATE_PID_NAMES, Params
from sim.profile import AXES, load_profile
from sim.setpoints import SetpointStats, decode
from sim.shown import ObstacleDistanceSeen
from sim.transport import Link, mavlink2 as mv
from sim.truthlog import TruthLog
from sim.vehicle import VehicleModel
from sim.world import World

MAV_TYPE = {"quadrotor": mv.MAV_TYPE_QUADROTOR, "satellite": mv.MAV_TYPE_GENERIC}
MAX_LOCKSTEP_ADVANCE_S = 0.1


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
        self.frame = frame
        # the floor: the map's ground (NED z), else NED z = 0 as before
        gz = self.map.ground_z_ned if self.map is not None and self.map.ground_z_ned is not None else 0.0
        self.ground_z = float(gz)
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
        self.params = Params()
        if veh.hover_thrust > 0:
            self.params.set("MPC_THR_HOVER", float(np.clip(veh.hover_thrust, 0.1, 0.8)))
        for axis, pid in zip(AXES, self.profile.pid):
            for term in ("p", "i", "d"):
                self.params.set(RATE_PID_NAMES[(axis, term)], getattr(pid, term))
        for name, r in zip(RATE_MAX_NAMES, veh.rate_max_radps):
            self.params.set(name, float(np.float32(np.degrees(float(r)))))
        self.params.set("MPC_TILTMAX_AIR", float(np.clip(getattr(veh, "tilt_max_deg", 45.0), 20.0, 89.0)))
        for name, value in cfg.params:
            self.params.set(name, value)
        self.mav_type = MAV_TYPE[veh.mav_type]
        # what PARAM_VALUE says (float32) is the limit: the companion reads the same number
        self.rate_max = np.radians([float(np.float32(self.params[n])) for n in RATE_MAX_NAMES])
        self.vehicle = VehicleModel(self.profile, p0, ground_z_ned=gz if mc else 0.0)
        try:
            est_model = model_named(cfg.estimator or self.profile.estimator)
        except ValueError as exc:
            raise ConfigError("--estimator", cfg.estimator, str(exc)) from None
        self.estimator = Estimator(est_model, cfg.estimator_seed, self.profile.physics_dt_s,
                                   self.profile.gyro_cutoff_hz)
        self._apply_rate_gains()
        self.commander = Commander(self.params, mc)
        self.navigator = Navigator(self.params, veh.gravity_mps2, mc)
        self.home_ned = np.array([p0[0], p0[1], gz]) if mc else p0.copy()
        if not mc:
            self.commander.landed_state = cmdr.IN_AIR
        if mc and cfg.airborne:
            c = self.commander
            c.armed, c.took_off, c.landed_state = True, True, cmdr.IN_AIR
            hover_u = veh.mass_kg * veh.gravity_mps2 / self.profile.true_max_thrust_n
            self.vehicle.act[:] = hover_u
            self.vehicle.act_cmd[:] = hover_u
            self.vehicle.grounded = False
            self.estimator.level = 1.0               # already flying: the estimator's errors are built up
        self.world = World(self.map, veh.radius_m)
        self.dt = self.profile.physics_dt_s
        self.n_steps = 0
        self.t_sim = 0.0
        self.setpoint = None
        self.thrust_cmd = 0.0
        self.rates_cmd = np.zeros(3)
        self.stats = SetpointStats()
        self.nonfinite_state = 0                 # physics steps with a non-finite state or command
        self.collisions = 0
        self._thrust_lost = False
        self.ground_strikes = 0
        self.clearance = float("inf")
        self.collision_idx = -1
        self.contact_s = 0.0
        self.flight_s = 0.0
        self.stop = False
        self.last_reject_note = -1e9
        self.log = TruthLog(cfg.truth_log)
        self.links = {"api": Link("api", cfg.host, cfg.api_listen, cfg.api_port),
                      "gcs": Link("gcs", cfg.host, cfg.gcs_listen, cfg.gcs_port)}
        self.sched = {k: telemetry.Schedule(k) for k in self.links}
        if not cfg.odometry:
            for sch in self.sched.values():
                sch.disable("ODOMETRY")
        if self.profile.rangefinder_max_m <= 0:
            for sch in self.sched.values():
                sch.disable("DISTANCE_SENSOR")
        self._step_end = None                    # lockstep: (link, t) of the advance under way
        self.spinner = Spinner(cfg.lockstep_spin_s) if cfg.lockstep and cfg.lockstep_spin_s > 0 else None
        self._await_offboard = any(o.after for o in cfg.outages)
        self.event_sender = EventSender(self._send_all)
        self.next_hb = 0.0
        self.last_hb_wall = -1e9
        self.pending_sp: list = []               # lockstep fault delay: (t_active, n, setpoint)
        self.sim_delay = False
        self.rejected_sender = 0
        self.obstacle_distance = ObstacleDistanceSeen()   # what the companion shows PX4 (OBSTACLE_DISTANCE)
        self.signing_notes = 0
        self._last_sign_note = -1e9
        self._setup_robustness(cfg)
        self.wind = None
        if any(cfg.wind_ned) or cfg.turbulence not in (0, 0.0, "0", None):
            from offboard.wind import Wind, WindError
            try:
                self.wind = Wind(cfg.wind_ned, cfg.turbulence, cfg.wind_seed, cfg.wind_altitude_m)
            except WindError as exc:
                raise ConfigError("--wind/--turbulence", None, str(exc)) from None
        from sim.handlers import Handlers
        self.handlers = Handlers(self)
        from sim.mission import MissionStore
        self.mission = MissionStore()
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
                empty_map(), ground_z_ned=self.ground_z, ground_mode="file")
            self.sensing = sensing.SensorRig(ms, world, cfg.host, cfg.sensor_port, cfg.sensor_seed)

    def _setup_robustness(self, cfg: SimConfig) -> None:
        from mavlink_px4 import adapter, signing
        from sim import faults
        clock = cfg.fault_delay_clock
        if clock == "sim" and not cfg.lockstep:
            raise ConfigError("--fault-delay-clock", "sim", "simulated-time delays need --lockstep")
        self.sim_delay = cfg.lockstep and clock in ("auto", "sim")
        spec_in, spec_out = cfg.fault_in or faults.FaultSpec(), cfg.fault_out or faults.FaultSpec()
        for name, link in self.links.items():
            if name in cfg.fault_links and (spec_in.active or spec_out.active or cfg.outages):
                link.fault_in = faults.Channel(spec_in, cfg.fault_seed, f"{name}/in", cfg.outages,
                                               wall_delay=not self.sim_delay)
                link.fault_out = faults.Channel(spec_out, cfg.fault_seed, f"{name}/out", cfg.outages,
                                                wall_delay=not self.sim_delay)
            if cfg.signing_key is not None:
                adapter.start_signing(link.mav, cfg.signing_key, link_id=1 if name == "api" else 2)
                link.verifier = signing.Verifier(cfg.signing_key)
                link.require_signing = cfg.require_signing
                link.on_reject = self._on_signing_reject

    def _on_signing_reject(self, reason: str, msg, addr) -> None:
        """Refused frame (--require-signing): counted by the link's Verifier; logged (the first
        50 in the truth log, then a STATUSTEXT to the signed peers at most every 5 s)."""
        self.signing_notes += 1
        if self.signing_notes <= 50:
            self.log.event(f"signing rejected: {reason} {msg.get_type()} from "
                           f"{msg.get_srcSystem()}/{msg.get_srcComponent()} {addr[0]}:{addr[1]}")
        now = time.monotonic()
        if now - self._last_sign_note >= 5.0:
            self._last_sign_note = now
            self.statustext(4, f"Signing: {self.signing_notes} frames rejected")

    def sender_ok(self, msg) -> bool:
        """Commands, setpoints and parameter changes only from the expected senders
        (never from our own 1/1)."""
        src = (msg.get_srcSystem(), msg.get_srcComponent())
        c = self.cfg
        ok = src != (1, 1) and (not c.accept_sysids or src[0] in c.accept_sysids) and \
            (not c.accept_compids or src[1] in c.accept_compids)
        if not ok:
            self.rejected_sender += 1
            if self.rejected_sender <= 50:
                self.log.event(f"sender rejected: {msg.get_type()} from {src[0]}/{src[1]}")
        return ok

    # --- helpers ------------------------------------------------------------------------------
    def _apply_rate_gains(self) -> None:
        g = {term: [self.params[RATE_PID_NAMES[(a, term)]] for a in AXES] for term in ("p", "i", "d")}
        self.vehicle.rates.set_gains(g["p"], g["i"], g["d"])

    def param_changed(self, name: str) -> None:
        if name.startswith("MC_") and "RATE_" in name and not name.endswith("MAX"):
            self._apply_rate_gains()

    def prearm_ok(self) -> bool:
        c = self.commander
        if c.crashed or c.mode in px4.RC_MODES:
            return False
        return c.mode != "OFFBOARD" or c.stream_live(self.t_sim)

    def battery_pct(self) -> int:
        return int(max(5, 100 - self.flight_s / 18.0))

    def battery_mv(self) -> int:
        return int(16800 - (100 - self.battery_pct()) * 24)

    def _send_all(self, msg) -> None:
        for link in self.links.values():
            link.send(msg)

    def flush_events(self) -> None:
        """Send what the commander queued: PX4's EVENTs (sim/events.py), or a STATUSTEXT for news
        only the simulator has (a collision)."""
        c = self.commander
        for kind, a, b in c.events:
            if kind == "event":
                text = self.event_sender.emit(self.t_sim, a, *b)
                self.log.event(f"event px4::{a}: {text}")
            else:
                self.statustext(a, b)
        c.events.clear()

    def statustext(self, severity: int, text: str) -> None:
        self.log.event(f"statustext {text}")
        msg = mv.MAVLink_statustext_message(severity, text[:50].encode(), 0, 0)
        for link in self.links.values():
            link.send(msg)

    def rangefinder_cm(self) -> int:
        """The downward rangefinder as SIH's (v1.16) reads it: the true height above the flat ground
        along the body's z axis, exact, clipped to [0, max] (cm). It sees no obstacle."""
        st = self.vehicle.state
        cos_tilt = float(st.R_ned_frd[2, 2])
        h = self.ground_z - float(st.p_ned[2])
        d = h / cos_tilt if cos_tilt > 0.05 else self.profile.rangefinder_max_m
        return int(round(min(max(d, 0.0), self.profile.rangefinder_max_m) * 100))

    def estimate(self):
        """The state as telemetry reports it (sim/estimator.py): truth + errors, or the truth."""
        return self.estimator.estimate(self.vehicle.state)

    def send_heartbeat(self) -> None:
        self.last_hb_wall = time.monotonic()
        hb = telemetry.heartbeat(self)
        for link in self.links.values():
            link.send(hb)

    def send_stream(self, link_name: str, name: str, addr=None) -> None:
        self.links[link_name].send(telemetry.build(name, self), addr)

    # --- one physics step -----------------------------------------------------------------------
    def _control_input(self):
        c = self.commander
        if not c.armed or c.crashed or c.nav == "OFFBOARD":
            self.navigator.idle()        # the next auto mode is entered afresh (Hold: here, not at its old point)
        if not c.armed or c.crashed:
            return np.zeros(3), 0.0, False
        if c.nav == "OFFBOARD":
            sp = self.setpoint
            if sp is None:
                return np.zeros(3), 0.0, False
            if sp.kind == "rates":
                return sp.rates_frd, sp.thrust, False
            R_sp = frames.quat_to_rot(sp.q_wxyz)
            return attitude_rates(self.estimate().R_ned_frd, R_sp, sp.rates_frd[2]), sp.thrust, False
        return self.navigator.fly(c.nav, self.t_sim, self.dt, self.estimate(), self.home_ned,
                                  c.landed_state)      # PX4 flies its auto modes on its estimate

    def _land_detector(self) -> int:
        c, v = self.commander, self.vehicle
        if not self.profile.is_multicopter:
            return cmdr.IN_AIR
        if v.grounded:
            if c.landed_state == cmdr.ON_GROUND:
                hover = v.mass * v.g / self.profile.true_max_thrust_n
                lifting = c.armed and self.thrust_cmd >= hover
                return cmdr.IN_AIR if lifting else cmdr.ON_GROUND
            self.contact_s += self.dt
            if self.contact_s >= self.profile.land_detect_s or not c.armed:
                return cmdr.ON_GROUND
            return cmdr.LANDING if c.nav in ("AUTO.LAND", "descend", "AUTO.RTL") else cmdr.IN_AIR
        self.contact_s = 0.0
        if c.nav == "AUTO.TAKEOFF" and c.armed:
            return cmdr.TAKEOFF
        if c.nav in ("AUTO.LAND", "descend") and c.armed:
            return cmdr.LANDING
        return cmdr.IN_AIR

    def step(self) -> None:
        c = self.commander
        while self.pending_sp and self.pending_sp[0][0] <= self.t_sim + 1e-9:
            self.setpoint = heapq.heappop(self.pending_sp)[2]
        rates, thrust, done = self._control_input()
        t_loss = self.cfg.thrust_loss_at_s
        if t_loss is not None and t_loss <= self.t_sim < t_loss + self.cfg.thrust_loss_s:
            if not self._thrust_lost:
                self._thrust_lost = True
                self.log.event(f"fault: thrust lost at {self.t_sim:.3f} s")
            thrust = 0.0              # every motor stops (a fault only the simulator knows of)
        self.rates_cmd, self.thrust_cmd = np.asarray(rates, float), float(thrust)
        if self.wind is not None:
            self.vehicle.wind_ned = self.wind.at(self.t_sim)
        if not c.crashed:
            was_grounded, v_before = self.vehicle.grounded, self.vehicle.state.v_ned.copy()
            self.vehicle.step(self.rates_cmd, self.thrust_cmd, c.armed, c.landed_state == cmdr.ON_GROUND,
                              self.estimator.rate_loop_noise())
            if self.vehicle.grounded and not was_grounded:
                self._check_touchdown(v_before)
        self.estimator.step(c.armed and not c.crashed, not self.vehicle.grounded)
        self.n_steps += 1
        self.t_sim = self.n_steps * self.dt
        if c.armed:
            self.flight_s += self.dt
        if done and c.user_mode == "AUTO.TAKEOFF" and c.failsafe is None:
            c.user_mode = "AUTO.LOITER"                 # PX4 says nothing here
            self.log.event("takeoff complete, holding")
        self._check_collision()
        if self.sensing is not None:
            self.sensing.step(self.t_sim, self.vehicle.state.p_ned, self.vehicle.state.R_ned_frd)
        was_armed, mode_before = c.armed, c.mode
        c.update(self.t_sim, self._land_detector())
        if c.events:
            self.flush_events()
        if c.mode != mode_before or c.armed != was_armed:
            self.log.event(f"mode {c.mode} armed {int(c.armed)}")
        if self._await_offboard and c.mode == "OFFBOARD":
            self._offboard_entered()
        if self.log.w is not None:
            q = frames.rot_to_quat(self.vehicle.state.R_ned_frd)
            self.log.row(self.t_sim, self.vehicle.state, q, self.vehicle.thrust_n,
                         [self.thrust_cmd, *self.rates_cmd], c.mode, c.armed, c.landed_state,
                         self.clearance, self.collision_idx, self.vehicle.wind_ned)
        self.collision_idx = -1
        st = self.vehicle.state
        # one finiteness test of the sum (inf - inf and nan propagate), exact per element only when it fails
        if not math.isfinite(sum(st.p_ned.tolist()) + sum(st.v_ned.tolist()) + sum(self.rates_cmd.tolist())
                             + self.thrust_cmd):
            if not (np.all(np.isfinite(st.p_ned)) and np.all(np.isfinite(st.v_ned)) and
                    np.all(np.isfinite(self.rates_cmd)) and math.isfinite(self.thrust_cmd)):
                self.nonfinite_state += 1
        if self.t_sim + 1e-9 >= self.next_hb:        # 1 Hz of simulated time, as PX4 in lockstep
            self.send_heartbeat()
            self.next_hb += 1.0
        if self.t_sim + 1e-9 >= self.event_sender.next_current_t:
            self._send_all(self.event_sender.current_sequence(self.t_sim))
        end = self._step_end
        for name, sched in self.sched.items():
            due = sched.due(self.t_sim)
            if not due:
                continue
            skip = sched.step_done() if end is not None and name == end[0] and self.t_sim + 1e-9 >= end[1] else ()
            for stream in due:
                if stream not in skip:            # the step-done message carries this instant
                    self.send_stream(name, stream)

    def _offboard_entered(self) -> None:
        """Outages given as offboard+START (sim/faults.py) start counting now (the first time)."""
        self._await_offboard = False
        t = time.monotonic() - self.links["api"].t_start
        for o in self.cfg.outages:
            if o.after == "offboard" and o.origin_s is None:
                o.origin_s = t

    def _check_touchdown(self, v_ned: np.ndarray) -> None:
        """A touchdown faster than a landing is a crash (docs/SIMULATOR.md, "Ground strikes"):
        descending faster than MPC_Z_VEL_MAX_DN (the fastest descent PX4 commands in any mode; a
        landing comes down at MPC_LAND_SPEED 0.7 m/s) or moving faster than LNDMC_XY_VEL_MAX
        horizontally (PX4's land detector never calls a vehicle that fast landed)."""
        vz, vxy = float(v_ned[2]), float(np.linalg.norm(v_ned[:2]))
        z_max, xy_max = float(self.params["MPC_Z_VEL_MAX_DN"]), float(self.params["LNDMC_XY_VEL_MAX"])
        if vz <= z_max and vxy <= xy_max:
            return
        self.collisions += 1
        self.ground_strikes += 1
        self.collision_idx = -1
        self.clearance = min(self.clearance, 0.0)
        p_map = frames.ned_to_map(self.vehicle.state.p_ned, self.frame)
        self.log.event(f"ground strike at {', '.join(f'{x:.2f}' for x in p_map)} ({self.frame}): descending "
                       f"{vz:.2f} m/s (max {z_max:g}), horizontal {vxy:.2f} m/s (max {xy_max:g}): crashed")
        self.commander.crash(f"Crash: ground strike, {vz:.1f} m/s down {vxy:.1f} m/s across")   # STATUSTEXT: 50 chars
        self.vehicle.disable()

    def _check_collision(self) -> None:
        if self.commander.crashed:
            return
        clr, idx, kind = self.world.clearance(self.vehicle.state.p_ned)
        self.clearance = clr
        if clr < 0.0:
            self.collisions += 1
            self.collision_idx = idx
            p_map = frames.ned_to_map(self.vehicle.state.p_ned, self.frame)
            self.log.event(f"collision with {kind} at {', '.join(f'{x:.2f}' for x in p_map)} ({self.frame}): crashed")
            self.commander.crash(f"Crash: collision with {kind}"[:50])
            self.vehicle.disable()

    # --- setpoints ------------------------------------------------------------------------------
    def on_setpoint(self, msg, link_name: str) -> None:
        last = self.setpoint.thrust if self.setpoint else 0.0
        sp, reason = decode(msg, last, self.rate_max, self.stats)
        if sp is None:
            self.log.event(f"setpoint rejected: {reason}")
            if self.t_sim - self.last_reject_note >= 1.0 or self.cfg.lockstep:
                self.last_reject_note = self.t_sim
                self.statustext(4, f"Offboard setpoint rejected: {reason}")
        else:
            v = self.profile.vehicle
            if not (v.thrust_min - 1e-9 <= sp.thrust <= v.thrust_max + 1e-9):
                self.stats.thrust_outside_vehicle_limits += 1
            if self.sim_delay and link_name in self.cfg.fault_links and self.links[link_name].fault_in:
                lk = self.links[link_name]
                d = lk.fault_in.sim_delay_s() + lk.fault_out.sim_delay_s()
                if d > 0:
                    heapq.heappush(self.pending_sp, (self.t_sim + d, self.stats.received, sp))
                else:
                    self.setpoint = sp
            else:
                self.setpoint = sp
            self.commander.setpoint_received(self.t_sim)
        if self.cfg.lockstep:
            self._advance(msg.time_boot_ms / 1000.0, link_name)

    def _advance(self, stamp_s: float, link_name: str) -> None:
        """Lockstep (docs/CONTRACTS.md): step to the stamp, then the step-done message; what every
        link has to send meanwhile goes out in one datagram per peer."""
        target = min(max(self.t_sim, stamp_s), self.t_sim + MAX_LOCKSTEP_ADVANCE_S)
        end = math.ceil(target / self.dt - 1e-9) * self.dt      # the first step >= target
        self._step_end = (link_name, end)
        for lk in self.links.values():
            lk.hold()
        try:
            while self.n_steps * self.dt < target - 1e-9:
                self.step()
            for name in self.sched[link_name].step_done():
                self.send_stream(link_name, name)
        finally:
            self._step_end = None
            for lk in self.links.values():
                lk.release()

    # --- main loop ------------------------------------------------------------------------------
    def ready_line(self) -> str:
        return json.dumps({"event": "ready", "host": self.cfg.host,
                           "api_listen": self.links["api"].listen_port, "api_port": self.cfg.api_port,
                           "gcs_listen": self.links["gcs"].listen_port, "gcs_port": self.cfg.gcs_port,
                           "lockstep": self.cfg.lockstep, "vehicle": self.profile.vehicle.name,
                           "physics_dt_s": self.dt, "start_ned": self.vehicle.state.p_ned.tolist()})

    def summary(self) -> dict:
        s = self.stats
        return {"event": "exit", "sim_time_s": round(self.t_sim, 6), "collisions": self.collisions,
                "final_p_ned": [round(float(x), 4) for x in self.vehicle.state.p_ned],
                "ground_strikes": self.ground_strikes,
                "setpoints_received": s.received, "setpoints_accepted": s.accepted,
                "setpoints_rejected": s.rejected, "rejected_nonfinite": s.rejected_nonfinite,
                "rejected_out_of_range": s.rejected_range, "rejected_type_mask": s.rejected_mask,
                "thrust_outside_vehicle_limits": s.thrust_outside_vehicle_limits,
                "max_abs_rate_radps": [round(x, 6) for x in s.max_abs_rate],
                "datagrams": sum(lk.rx_datagrams for lk in self.links.values()),
                "bad_datagrams": sum(lk.rx_bad for lk in self.links.values()),
                "send_errors": sum(lk.tx_errors for lk in self.links.values()),
                "peers": {n: [list(a) for a in lk.peers] for n, lk in self.links.items()},
                "rejected_sender": self.rejected_sender,
                "signing": ({n: dict(lk.verifier.counts, required=lk.require_signing)
                             for n, lk in self.links.items()} if self.cfg.signing_key is not None else None),
                "faults": {n: {"in": lk.fault_in.stats.as_dict(), "out": lk.fault_out.stats.as_dict()}
                           for n, lk in self.links.items() if lk.fault_in is not None} or None,
                "nonfinite_state": self.nonfinite_state, "events_sent": self.event_sender.count,
                "wind": self.wind.describe() if self.wind is not None else None,
                "sensing": self.sensing.summary() if self.sensing is not None else None,
                "obstacle_distance": self.obstacle_distance.summary()}

    def warm_up(self) -> None:
        """Compile the physics kernels (or load them from numba's cache) before the clock starts:
        a first compile takes seconds, which a real-time client would see as a frozen vehicle."""
        import copy
        copy.deepcopy(self.vehicle).step(np.zeros(3), 0.0, True, True)
        self.world.clearance(self.vehicle.state.p_ned)

    def run(self) -> None:
        self.warm_up()
        print(self.ready_line(), flush=True)
        wall0 = time.monotonic()
        socks = [lk.sock for lk in self.links.values()]
        faulty = [lk for lk in self.links.values() if lk.fault_in is not None]
        polled: list = []  # what the spinner's last poll found ready

        def _any_ready() -> bool:
            polled[:] = select.select(socks, [], [], 0)[0]
            return bool(polled)

        while not self.stop:
            now = time.monotonic()
            for lk in faulty:
                lk.flush_out(now)
            if self.cfg.lockstep:
                # no HEARTBEAT for 1 s of wall time (the clock stands still, or runs slower than
                # real time): one more, so clients can discover and keep the vehicle
                if now - self.last_hb_wall >= 1.0:
                    self.send_heartbeat()
                timeout = max(0.0, self.last_hb_wall + 1.0 - time.monotonic())
            else:
                n = 0
                while (self.n_steps + 1) * self.dt <= now - wall0 and n < 25:
                    self.step()
                    n += 1
                timeout = max(0.0, (self.n_steps + 1) * self.dt - (time.monotonic() - wall0))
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
