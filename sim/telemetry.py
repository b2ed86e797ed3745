"""The telemetry part: streams per link, scheduled on the simulator's clock, and message builders.

Rates are changed with SET_MESSAGE_INTERVAL (interval_us: -1 off, 0 default). HEARTBEAT stays at
1 Hz whatever is asked (PX4 does the same). GLOBAL_POSITION_INT / HOME_POSITION come from a fixed
geodetic origin (PX4 SIH's default, Zurich) at local NED (0, 0, 0).

What it sees: a `FlightView` (the vehicle part's clock, estimate, home, command, battery and
rangefinder; sim/flight.py's `Flight` is one), the commander (armed, mode, landed state, pre-arm),
and, for `Streams`, the links it sends on. Never the Simulator.
"""
from __future__ import annotations

import math
import time
from typing import Protocol

import numpy as np

from offboard import frames, px4
from sim.transport import mavlink2 as mv

LAT0_DEG, LON0_DEG, ALT0_M = 47.397742, 8.545594, 488.0
EARTH_R = 6371000.0
IDS = {name: getattr(mv, f"MAVLINK_MSG_ID_{name}") for name in (
    "ATTITUDE", "ATTITUDE_QUATERNION", "LOCAL_POSITION_NED", "GLOBAL_POSITION_INT", "ODOMETRY",
    "HOME_POSITION", "SYS_STATUS", "EXTENDED_SYS_STATE", "BATTERY_STATUS", "VFR_HUD", "AUTOPILOT_VERSION",
    "GPS_GLOBAL_ORIGIN", "DISTANCE_SENSOR")}
NAMES = {v: k for k, v in IDS.items()}
REQUEST_ONLY = ("AUTOPILOT_VERSION", "GPS_GLOBAL_ORIGIN")
DEFAULT_HZ = {
    "api": {"ATTITUDE": 50.0, "ATTITUDE_QUATERNION": 50.0, "LOCAL_POSITION_NED": 30.0, "ODOMETRY": 30.0,
            "GLOBAL_POSITION_INT": 10.0, "HOME_POSITION": 0.5, "SYS_STATUS": 2.0,
            "EXTENDED_SYS_STATE": 5.0, "BATTERY_STATUS": 1.0, "VFR_HUD": 4.0, "DISTANCE_SENSOR": 10.0},
    "gcs": {"ATTITUDE": 20.0, "ATTITUDE_QUATERNION": 10.0, "LOCAL_POSITION_NED": 10.0, "ODOMETRY": 0.0,
            "GLOBAL_POSITION_INT": 5.0, "HOME_POSITION": 0.5, "SYS_STATUS": 1.0,
            "EXTENDED_SYS_STATE": 1.0, "BATTERY_STATUS": 0.5, "VFR_HUD": 4.0, "DISTANCE_SENSOR": 0.0},
}
# SYS_STATUS sensor bits: gyro, accel, mag, baro, GPS, rate ctl, attitude, yaw, z, xy, motors, AHRS.
SENSORS = sum(getattr(mv, f"MAV_SYS_STATUS_{n}") for n in (
    "SENSOR_3D_GYRO", "SENSOR_3D_ACCEL", "SENSOR_3D_MAG", "SENSOR_ABSOLUTE_PRESSURE", "SENSOR_GPS",
    "SENSOR_ANGULAR_RATE_CONTROL", "SENSOR_ATTITUDE_STABILIZATION", "SENSOR_YAW_POSITION",
    "SENSOR_Z_ALTITUDE_CONTROL", "SENSOR_XY_POSITION_CONTROL", "SENSOR_MOTOR_OUTPUTS", "AHRS"))
PREARM_BIT = mv.MAV_SYS_STATUS_PREARM_CHECK
NO_COVARIANCE = [float("nan")] + [0.0] * 20      # MAVLink: first element NaN = unknown
ESTIMATOR_TYPE = mv.MAV_ESTIMATOR_TYPE_AUTOPILOT   # as PX4 v1.16 (tests/data/px4_odometry)


def ned_to_geodetic(p_ned: np.ndarray) -> tuple[int, int, int]:
    """(lat 1e7 deg, lon 1e7 deg, alt mm AMSL) of a local NED point."""
    lat = LAT0_DEG + math.degrees(p_ned[0] / EARTH_R)
    lon = LON0_DEG + math.degrees(p_ned[1] / EARTH_R) / math.cos(math.radians(LAT0_DEG))
    return int(round(lat * 1e7)), int(round(lon * 1e7)), int(round((ALT0_M - p_ned[2]) * 1000))


def geodetic_to_ned(lat_deg: float, lon_deg: float, alt_m: float) -> tuple[float, float, float]:
    """The local NED point of a latitude, longitude (deg) and altitude AMSL (m): ned_to_geodetic's
    inverse (NaN in, NaN out)."""
    n = math.radians(lat_deg - LAT0_DEG) * EARTH_R
    e = math.radians(lon_deg - LON0_DEG) * EARTH_R * math.cos(math.radians(LAT0_DEG))
    return n, e, ALT0_M - alt_m


class Schedule:
    """Stream intervals and next due times (simulated seconds) for one link."""

    def __init__(self, link_name: str):
        self.default = DEFAULT_HZ[link_name]
        self.interval = {k: (1.0 / hz if hz > 0 else None) for k, hz in self.default.items()}
        self.next_due = {k: 0.0 for k in self.interval}
        self.asked: set[str] = set()    # streams a client asked for with SET_MESSAGE_INTERVAL (> 0)
        self._next_any = 0.0        # earliest next_due of the enabled streams (due()'s fast path)

    def _update_next_any(self) -> None:
        ts = [self.next_due[k] for k, iv in self.interval.items() if iv is not None]
        self._next_any = min(ts) if ts else float("inf")

    def set_interval(self, name: str, interval_us: float, t: float) -> None:
        (self.asked.add if interval_us > 0 else self.asked.discard)(name)
        if interval_us < 0:
            self.interval[name] = None
        elif interval_us == 0:
            hz = self.default[name]
            self.interval[name] = 1.0 / hz if hz > 0 else None
        else:
            self.interval[name] = interval_us * 1e-6
        self.next_due[name] = t
        self._update_next_any()

    def disable(self, name: str) -> None:
        """A stream this vehicle does not have (e.g. --no-odometry)."""
        self.interval[name] = None
        self.default = dict(self.default, **{name: 0.0})
        self._update_next_any()

    def step_done(self) -> tuple[str, ...]:
        """The lockstep step-done message(s) of this link: ODOMETRY once a client asked for it,
        else LOCAL_POSITION_NED and ATTITUDE_QUATERNION, with ODOMETRY too while it streams
        unasked (a client that takes its state from it, but whose request was lost, still sees
        the step end). Always one datagram (docs/CONTRACTS.md, "Lockstep")."""
        odometry = self.interval.get("ODOMETRY") is not None
        if odometry and "ODOMETRY" in self.asked:
            return ("ODOMETRY",)
        if odometry:
            return ("LOCAL_POSITION_NED", "ATTITUDE_QUATERNION", "ODOMETRY")
        return ("LOCAL_POSITION_NED", "ATTITUDE_QUATERNION")

    def due(self, t: float) -> list[str]:
        if t + 1e-9 < self._next_any:
            return []
        out = []
        for name, iv in self.interval.items():
            if iv is None:
                continue
            if t + 1e-9 >= self.next_due[name]:
                out.append(name)
                nd = self.next_due[name] + iv
                self.next_due[name] = nd if nd > t else t + iv  # no bursts after a pause
        self._update_next_any()
        return out


class FlightView(Protocol):
    """What telemetry reads of the vehicle part (sim/flight.py)."""
    t_sim: float
    home_ned: np.ndarray
    thrust_cmd: float
    rangefinder_max_m: float

    def estimate(self): ...
    def rangefinder_cm(self) -> int: ...
    def battery_mv(self) -> int: ...
    def battery_pct(self) -> int: ...


def build(name: str, flight: FlightView, commander) -> object:
    """One MAVLink message describing the vehicle's current state as its estimator reports it."""
    s, t = flight.estimate(), flight.t_sim
    tb = int(round(t * 1000))
    R = s.R_ned_frd
    w = s.omega_frd
    if name == "ATTITUDE":
        r, p, y = frames.euler_frd_from_rot(R)
        return mv.MAVLink_attitude_message(tb, r, p, y, *w.tolist())
    if name == "ATTITUDE_QUATERNION":
        q = frames.rot_to_quat(R)
        return mv.MAVLink_attitude_quaternion_message(tb, *q.tolist(), *w.tolist(), [0.0, 0.0, 0.0, 0.0])
    if name == "LOCAL_POSITION_NED":
        return mv.MAVLink_local_position_ned_message(tb, *s.p_ned.tolist(), *s.v_ned.tolist())
    if name == "ODOMETRY":      # as PX4 v1.16 fills it (docs/CONTRACTS.md): LOCAL_NED pose and velocity
        fid, cid, p, q, v_frd, w = frames.ned_to_odometry(s.p_ned, s.v_ned, frames.rot_to_quat(R), w)
        return mv.MAVLink_odometry_message(int(round(t * 1e6)), fid, cid, *p.tolist(), q.tolist(), *v_frd.tolist(),
                                           *w.tolist(),
                                           NO_COVARIANCE, NO_COVARIANCE, 0, ESTIMATOR_TYPE, 100)
    if name == "GLOBAL_POSITION_INT":
        lat, lon, alt = ned_to_geodetic(s.p_ned)
        rel = int(round((flight.home_ned[2] - s.p_ned[2]) * 1000))
        yaw = frames.euler_frd_from_rot(R)[2]
        hdg = int(round(math.degrees(yaw) % 360.0 * 100)) % 36000
        v = np.clip(np.round(s.v_ned * 100), -32767, 32767).astype(int)
        return mv.MAVLink_global_position_int_message(tb, lat, lon, alt, rel, *v.tolist(), hdg)
    if name == "HOME_POSITION":
        lat, lon, alt = ned_to_geodetic(flight.home_ned)
        return mv.MAVLink_home_position_message(lat, lon, alt, *flight.home_ned, [1.0, 0.0, 0.0, 0.0],
                                                0.0, 0.0, 0.0, int(round(t * 1e6)))
    if name == "GPS_GLOBAL_ORIGIN":     # the EKF origin: local NED (0, 0, 0)
        lat, lon, alt = ned_to_geodetic(np.zeros(3))
        return mv.MAVLink_gps_global_origin_message(lat, lon, alt, int(round(t * 1e6)))
    if name == "SYS_STATUS":
        health = SENSORS | (PREARM_BIT if commander.prearm_ok(t) else 0)
        return mv.MAVLink_sys_status_message(SENSORS | PREARM_BIT, SENSORS | PREARM_BIT, health, 100,
                                             flight.battery_mv(), 500 if commander.armed else 0,
                                             flight.battery_pct(), 0, 0, 0, 0, 0, 0)
    if name == "EXTENDED_SYS_STATE":
        return mv.MAVLink_extended_sys_state_message(0, commander.landed_state)
    if name == "BATTERY_STATUS":
        cells = [flight.battery_mv() // 4] * 4 + [65535] * 6
        return mv.MAVLink_battery_status_message(0, 1, 3, 2500, cells, 500 if commander.armed else 0,
                                                 -1, -1, flight.battery_pct())
    if name == "VFR_HUD":
        yaw = frames.euler_frd_from_rot(R)[2]
        gs = float(np.linalg.norm(s.v_ned[:2]))
        thr = int(round(100 * flight.thrust_cmd)) if commander.armed else 0
        return mv.MAVLink_vfr_hud_message(gs, gs, int(math.degrees(yaw) % 360), thr,
                                          ALT0_M - s.p_ned[2], -s.v_ned[2])
    if name == "DISTANCE_SENSOR":    # SIH's downward rangefinder: the true height over the flat ground
        return mv.MAVLink_distance_sensor_message(tb, 0, int(round(flight.rangefinder_max_m * 100)),
                                                  flight.rangefinder_cm(), mv.MAV_DISTANCE_SENSOR_LASER, 0,
                                                  mv.MAV_SENSOR_ROTATION_PITCH_270, 0)
    if name == "AUTOPILOT_VERSION":
        # MISSION_FLOAT|PARAM_FLOAT|MISSION_INT|COMMAND_INT|PARAM_ENCODE_BYTEWISE|SET_ATTITUDE_TARGET|
        # SET_POSITION_TARGET_LOCAL_NED|..._GLOBAL_INT|FLIGHT_TERMINATION|MAVLINK2 (no FTP)
        caps = 1 | 2 | 4 | 8 | 16 | 64 | 128 | 256 | 2048 | 8192
        sw = (1 << 24) | (16 << 16) | (0 << 8) | 255  # v1.16.0 official
        return mv.MAVLink_autopilot_version_message(caps, sw, sw, 0, 0, [0] * 8, [0] * 8, [0] * 8,
                                                    0, 0, 1, [0] * 18)
    raise KeyError(name)


def heartbeat(mav_type: int, c) -> object:
    """HEARTBEAT of the commander's state (c: sim/commander.py's Commander)."""
    return mv.MAVLink_heartbeat_message(mav_type, 12, px4.base_mode_flags(c.armed, c.mode),
                                        c.custom_mode(), c.system_status(), 3)


class Streams:
    """What each link is sent, when: its Schedule, the 1 Hz HEARTBEAT, a stream on request. The
    streams a vehicle lacks (`odometry` False: --no-odometry; no rangefinder) are off and refused."""

    def __init__(self, links: dict, flight: FlightView, commander, mav_type: int, *, odometry: bool = True):
        self.links, self.flight, self.commander, self.mav_type = links, flight, commander, mav_type
        self.odometry = odometry
        self.sched = {k: Schedule(k) for k in links}
        if not odometry:
            for sch in self.sched.values():
                sch.disable("ODOMETRY")
        if flight.rangefinder_max_m <= 0:
            for sch in self.sched.values():
                sch.disable("DISTANCE_SENSOR")
        self.next_hb = 0.0                       # simulated time of the next 1 Hz HEARTBEAT
        self.last_hb_wall = -1e9                 # wall time of the last one (lockstep keeps 1 Hz of it)
        self._last_hb = None

    def has(self, name: str) -> bool:
        """Whether this vehicle has the stream (a request for one it lacks is UNSUPPORTED)."""
        if name == "DISTANCE_SENSOR":
            return self.flight.rangefinder_max_m > 0
        return name != "ODOMETRY" or self.odometry

    def heartbeat(self) -> object:
        return heartbeat(self.mav_type, self.commander)

    def send_heartbeat(self, repeat: bool = False) -> None:
        """The HEARTBEAT now; `repeat`: the last one again (a lockstep keep-alive that tells a
        client nothing new: what it shows changes only on simulated time)."""
        self.last_hb_wall = time.monotonic()
        hb = self._last_hb if repeat and self._last_hb is not None else self.heartbeat()
        self._last_hb = hb
        for link in self.links.values():
            link.send(hb)

    def send_stream(self, link_name: str, name: str, addr=None) -> None:
        self.links[link_name].send(build(name, self.flight, self.commander), addr)

    def heartbeat_due(self, t: float) -> None:
        if t + 1e-9 >= self.next_hb:        # 1 Hz of simulated time, as PX4 in lockstep
            self.send_heartbeat()
            self.next_hb += 1.0

    def send_due(self, t: float, step_end: tuple | None) -> None:
        """The streams due at t; during a lockstep advance ending at `step_end` (link, t), that
        link's step-done message is left for the end (it carries that instant)."""
        for name, sched in self.sched.items():
            due = sched.due(t)
            if not due:
                continue
            end = step_end
            skip = sched.step_done() if end is not None and name == end[0] and t + 1e-9 >= end[1] else ()
            for stream in due:
                if stream not in skip:
                    self.send_stream(name, stream)
