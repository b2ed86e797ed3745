"""MAVSDK 4 backend (`--backend mavsdk`): the same interface as MavlinkLink, through MAVSDK's
asyncio API (first_autopilot, TelemetryAsync, OffboardAsync, ActionAsync) on a private event loop.

MAVSDK differences the companion must respect:
- rates are deg/s (`RateThrustSetpoint.mavsdk_deg_s`); thrust 0..1 as with pymavlink;
- MAVSDK stamps SET_ATTITUDE_TARGET with its own clock and re-sends the last setpoint at 20 Hz
  once offboard is started, so this backend cannot drive the simulator's lockstep, and stopping
  the stream (stale telemetry) means destroying the offboard plugin, not just not sending;
- OFFBOARD is entered with `offboard.start()`, Hold with `offboard.stop()` (MAVSDK's Hold);
- libevents EVENTs come through MAVSDK's Events plugin (`EventsAsync.subscribe_events`), already
  worded by MAVSDK from the metadata it downloads from the vehicle (component metadata over MAVLink
  FTP): name, text and level, but no event id, sequence, arguments or vehicle time. The id is looked
  up here from the name in PX4's metadata. A vehicle that serves no metadata (the bundled
  simulator) gets no events through MAVSDK; the pymavlink backend decodes them itself.
"""
from __future__ import annotations

import asyncio
import threading
import time

import numpy as np

from mavlink_px4.dialect import (  # noqa: E402
    MAV_CMD_COMPONENT_ARM_DISARM,
    MAV_CMD_DO_SET_MODE,
    MAV_RESULT_ACCEPTED,
    MAV_RESULT_TEMPORARILY_REJECTED,
)

from .events import HIDDEN_LEVELS, LinkEvent
from .mavlink_link import Ack
from .state import VehicleState
from .url import LinkError, parse_url

# MAVSDK FlightMode enum names -> PX4 mode names as offboard.px4 spells them.
FLIGHT_MODES = {"READY": "AUTO.READY", "TAKEOFF": "AUTO.TAKEOFF", "HOLD": "AUTO.LOITER",
                "MISSION": "AUTO.MISSION", "RETURN_TO_LAUNCH": "AUTO.RTL", "LAND": "AUTO.LAND",
                "OFFBOARD": "OFFBOARD", "FOLLOW_ME": "AUTO.FOLLOW_TARGET", "MANUAL": "MANUAL",
                "ALTCTL": "ALTCTL", "POSCTL": "POSCTL", "ACRO": "ACRO", "STABILIZED": "STABILIZED"}


class MavsdkLink:
    backend = "mavsdk"

    def __init__(self, url: str, **_ignored):
        self.url = parse_url(url)
        self.state = VehicleState()
        self.acks: list[Ack] = []
        self.events: list[LinkEvent] = []
        self.setpoints_sent = 0
        self.target_sysid = self.target_compid = None
        self._t0 = time.monotonic()
        self._loop = asyncio.new_event_loop()
        self._thread = threading.Thread(target=self._loop.run_forever, daemon=True)
        self._mavsdk = self._system = self._offboard = self._action = self._telemetry = None
        self._events = None
        self._tasks: list = []
        self._latest_sp = None
        self._sp_event = None
        self._state_arrived = threading.Event()     # set on each position or attitude: poll's wake
        self._offboard_started = False
        self._counts: dict[str, int] = {}
        self.rc_healthy = None

    # -- plumbing ----------------------------------------------------------------------------
    def _run(self, coro, timeout_s: float = 10.0):
        return asyncio.run_coroutine_threadsafe(coro, self._loop).result(timeout_s)

    def _spawn(self, coro):
        return asyncio.run_coroutine_threadsafe(coro, self._loop)

    def open(self) -> "MavsdkLink":
        from mavsdk.asyncio import ComponentType, Configuration, Mavsdk
        self._thread.start()

        async def _open():
            cfg = Configuration.create_with_component_type(ComponentType.COMPANION_COMPUTER)
            self._mavsdk = Mavsdk(cfg)
            await self._mavsdk.add_any_connection(self.url.mavsdk_url())
        try:
            self._run(_open())
        except Exception as exc:  # MavsdkConnectionError and friends
            self.close()
            raise LinkError(f"cannot open {self.url.text!r} with MAVSDK: {exc}") from None
        return self

    def close(self) -> None:
        async def _close():
            for t in self._tasks:
                t.cancel()
            if self._mavsdk is not None:
                await self._mavsdk.destroy()
        if self._thread.is_alive():
            try:
                self._run(_close(), 5.0)
            except Exception:
                pass
            self._loop.call_soon_threadsafe(self._loop.stop)
            self._thread.join(2.0)

    def _note(self, text: str) -> None:
        now = time.monotonic()
        self.events.append(LinkEvent(now, text, "note", t_link_s=now - self._t0))

    def uptime_ms(self) -> int:
        return int((time.monotonic() - self._t0) * 1000.0) & 0xFFFFFFFF

    # -- discovery and telemetry -----------------------------------------------------------------
    def wait_heartbeat(self, timeout_s: float) -> tuple[int, int]:
        from mavsdk.asyncio.plugins.action import ActionAsync
        from mavsdk.asyncio.plugins.events import EventsAsync
        from mavsdk.asyncio.plugins.offboard import OffboardAsync
        from mavsdk.asyncio.plugins.telemetry import TelemetryAsync

        async def _discover():
            system = await self._mavsdk.first_autopilot(timeout_s=timeout_s)
            if system is None:
                return None
            self._system = system
            self._telemetry = TelemetryAsync(system)
            self._offboard = OffboardAsync(system)
            self._action = ActionAsync(system)
            self._events = EventsAsync(system)
            self._sp_event = asyncio.Event()
            self._start_tasks()
            return await system.get_system_id()
        sysid = self._run(_discover(), timeout_s + 5.0)
        if sysid is None:
            raise LinkError(f"no autopilot heartbeat on {self.url.text!r} within {timeout_s:g} s")
        self.target_sysid, self.target_compid = sysid, 1
        self.state = self.state.updated(t_heartbeat_wall=time.monotonic())
        return sysid, 1

    def _start_tasks(self) -> None:
        tel = self._telemetry
        subs = [(tel.subscribe_position_velocity_ned, self._on_posvel),
                (tel.subscribe_attitude_quaternion, self._on_quat),
                (tel.subscribe_attitude_angular_velocity_body, self._on_rates),
                (tel.subscribe_flight_mode, self._on_mode), (tel.subscribe_armed, self._on_armed),
                (tel.subscribe_landed_state, self._on_landed), (tel.subscribe_distance_sensor, self._on_range)]
        for sub, cb in subs:
            self._tasks.append(asyncio.ensure_future(self._pump(sub, cb)))
        self._tasks.append(asyncio.ensure_future(self._pump(self._events.subscribe_events, self._on_event)))
        self._tasks.append(asyncio.ensure_future(self._connection_watch()))
        self._tasks.append(asyncio.ensure_future(self._sender()))

    async def _pump(self, subscribe, callback) -> None:
        name = getattr(callback, "__name__", "?").lstrip("_").replace("on_", "")
        async for item in subscribe():
            self._counts[name] = self._counts.get(name, 0) + 1
            callback(item, time.monotonic())

    async def _connection_watch(self) -> None:
        while True:
            if await self._system.is_connected():
                self.state = self.state.updated(t_heartbeat_wall=time.monotonic())
            await asyncio.sleep(0.25)

    def _on_posvel(self, pv, now):
        p, v = pv.position, pv.velocity
        self.state = self.state.updated(
            p_ned=np.array([p.north_m, p.east_m, p.down_m], float),
            v_ned=np.array([v.north_m_s, v.east_m_s, v.down_m_s], float), t_pos_wall=now, t_pos_vehicle=now)
        self._state_arrived.set()

    def _on_quat(self, q, now):
        self.state = self.state.updated(q_wxyz=np.array([q.w, q.x, q.y, q.z], float),
                                        t_att_wall=now, t_att_vehicle=now)
        self._state_arrived.set()

    def _on_rates(self, w, now):
        self.state = self.state.updated(omega_frd=np.array([w.roll_rad_s, w.pitch_rad_s, w.yaw_rad_s], float))

    def _on_mode(self, mode, now):
        name = FLIGHT_MODES.get(getattr(mode, "name", str(mode)), "UNKNOWN")
        self.state = self.state.updated(mode=name, t_heartbeat_wall=now)

    def _on_armed(self, armed, now):
        self.state = self.state.updated(armed=bool(armed), t_heartbeat_wall=now)

    def _on_event(self, ev, now):
        level = getattr(ev.log_level, "name", str(ev.log_level)).lower()
        if level in HIDDEN_LEVELS:
            return
        name = f"{ev.event_namespace}::{ev.event_name}" if ev.event_name else None
        try:
            from mavlink_px4.events import event_id
            eid = event_id(name) if name else None
        except KeyError:
            eid = None
        self.events.append(LinkEvent(now, ev.message, "event", eid, name, level, t_link_s=now - self._t0))

    def _on_landed(self, landed, now):
        self.state = self.state.updated(landed_state=int(landed))

    def _on_range(self, d, now):
        """DISTANCE_SENSOR as MAVSDK gives it: facing down is pitch 270 deg (MAV_SENSOR_ROTATION_PITCH_270)."""
        if round(float(d.orientation.pitch_deg)) % 360 != 270:
            return
        self.state = self.state.updated(range_down_m=float(d.current_distance_m), range_min_m=float(d.minimum_distance_m),
                                        range_max_m=float(d.maximum_distance_m), t_range_wall=now, t_range_vehicle=now)

    def poll(self, timeout_s: float = 0.0) -> int:
        """Telemetry arrives on MAVSDK's threads; this waits up to timeout_s for a position or an
        attitude to arrive (1) or not (0), so the real-time clock ticks on arrival."""
        got = self._state_arrived.wait(timeout_s) if timeout_s > 0 else self._state_arrived.is_set()
        self._state_arrived.clear()
        return int(got)

    def send_heartbeat_if_due(self) -> None:
        """MAVSDK sends the companion's HEARTBEAT itself."""

    def request_streams(self, rates_hz=None) -> None:
        """Position/velocity and attitude at the state rate the line has room for (budget.py; MAVSDK
        asks LOCAL_POSITION_NED and ATTITUDE_QUATERNION)."""
        from . import budget
        hz = budget.STATE_HZ
        if self.url.scheme == "serial":          # MAVSDK always reads the pair: size it as the pair
            hz = min(hz, budget.STATE_SHARE * self.url.baud / 20.0 / budget.PAIR_B)
        self.streams_asked = {"LOCAL_POSITION_NED": round(hz, 2), "ATTITUDE_QUATERNION": round(hz, 2)}

        async def _rates():
            for setter in (self._telemetry.set_rate_position_velocity_ned,
                           self._telemetry.set_rate_attitude_quaternion):
                try:
                    await setter(hz)
                except Exception as exc:
                    self._note(f"rate request refused: {exc}")
        self._spawn(_rates())

    def read_params(self, names, timeout_s: float = 4.0, retries: int = 3) -> dict:
        """The parameters through MAVSDK's Param plugin (it re-asks by itself); {name: value} of
        those PX4 answered."""
        from mavsdk.asyncio.plugins.param import ParamAsync

        from .preflight import INT_PARAMS

        async def _read():
            p = ParamAsync(self._system)
            out = {}

            async def one(name):
                get = p.get_param_int if name in INT_PARAMS else p.get_param_float
                try:
                    out[name] = await asyncio.wait_for(get(name), timeout_s)
                except Exception:        # ParamError (does not exist, wrong type) or the timeout
                    pass
            await asyncio.gather(*(one(n) for n in names))
            return out
        try:
            return self._run(_read(), timeout_s + 2.0)
        except Exception:
            return {}

    def link_stats(self) -> dict:
        """What MAVSDK shows of the link: the telemetry callbacks' rates (no byte counts)."""
        secs = max(1e-6, time.monotonic() - self._t0)
        return {"scheme": self.url.scheme, "seconds": round(secs, 2), "baud": self.url.baud or None,
                "streams_asked_hz": dict(getattr(self, "streams_asked", {})),
                "callbacks_hz": {k: round(v / secs, 2) for k, v in sorted(self._counts.items())}}

    def robustness_stats(self) -> dict:
        return self.link_stats()

    # -- commands ----------------------------------------------------------------------------
    def _ack_when_done(self, command: int, coro) -> None:
        async def _wrap():
            try:
                await coro
                result = MAV_RESULT_ACCEPTED
            except Exception as exc:
                self._note(f"{type(exc).__name__}: {exc}")
                result = MAV_RESULT_TEMPORARILY_REJECTED
            self.acks.append(Ack(time.monotonic(), command, result))
        self._spawn(_wrap())

    def set_mode(self, name: str) -> None:
        if name == "OFFBOARD":
            self._offboard_started = True
            self._ack_when_done(MAV_CMD_DO_SET_MODE, self._offboard.start())
        elif name == "AUTO.LOITER":
            # MAVSDK's Hold: stops its own re-sending and switches to Hold.
            coro = self._offboard.stop() if self._offboard_started else self._action.hold()
            self._offboard_started = False
            self._ack_when_done(MAV_CMD_DO_SET_MODE, coro)
        elif name == "AUTO.LAND":
            self._ack_when_done(MAV_CMD_DO_SET_MODE, self._action.land())
        else:
            raise LinkError(f"mode {name!r} is not available through MAVSDK's action API")

    origin = None       # no GPS_GLOBAL_ORIGIN through MAVSDK's API here: a hand-over is a plain Hold

    def request_origin(self) -> None:
        """Nothing to ask: `reposition` is not offered through this backend."""

    def reposition(self, p_ned, speed_mps: float) -> bool:
        """Not offered (MAVSDK's goto_location wants an altitude AMSL the companion does not keep):
        False, and the runner asks for a plain Hold."""
        return False

    def arm(self, arm: bool = True) -> None:
        self._ack_when_done(MAV_CMD_COMPONENT_ARM_DISARM, self._action.arm() if arm else self._action.disarm())

    # -- setpoints -----------------------------------------------------------------------------
    def send_rates_thrust(self, omega_frd, thrust: float, time_boot_ms: int) -> None:
        """Queue the latest setpoint; one task hands them to MAVSDK in order (MAVSDK stamps them)."""
        self._latest_sp = (float(omega_frd[0]), float(omega_frd[1]), float(omega_frd[2]), float(thrust))
        self._loop.call_soon_threadsafe(self._sp_event.set)
        self.setpoints_sent += 1

    async def _sender(self) -> None:
        from mavsdk.asyncio.plugins.offboard import AttitudeRate

        from ..setpoint import RAD_TO_DEG
        while True:
            await self._sp_event.wait()
            self._sp_event.clear()
            sp, self._latest_sp = self._latest_sp, None
            if sp is None or self._offboard is None:
                continue
            ar = AttitudeRate(sp[0] * RAD_TO_DEG, sp[1] * RAD_TO_DEG, sp[2] * RAD_TO_DEG, sp[3])
            try:
                await self._offboard.set_attitude_rate(ar)
            except Exception as exc:
                self._note(f"set_attitude_rate: {exc}")

    def stop_streaming(self) -> None:
        """Stop MAVSDK's 20 Hz re-sending without a mode change: drop the offboard plugin."""
        from mavsdk.asyncio.plugins.offboard import OffboardAsync

        async def _stop():
            self._latest_sp = None
            if self._offboard is not None:
                self._offboard.destroy()
                self._offboard = OffboardAsync(self._system)
            self._offboard_started = False
        if self._offboard is not None and self._thread.is_alive():
            self._run(_stop(), 5.0)
