"""Pacing the control loop: real time (PX4 on a vehicle) or lockstep (the bundled simulator).

Both expose: `wait_next()` (returns when the next control period starts, telemetry drained),
`send(setpoint)` (stamps and sends it), `now()` (mission time, s) and `dt`.
Lockstep follows docs/CONTRACTS.md: stamp each setpoint with the target simulated time, wait
for LOCAL_POSITION_NED and ATTITUDE_QUATERNION stamped at/after it, re-send on a wall timeout.
"""
from __future__ import annotations

import math
import time


class LockstepStall(Exception):
    """No step-done telemetry within the stall timeout despite re-sends."""


def _clamped_dt(measured: float, nominal: float) -> float:
    """The period that actually elapsed, kept within [0.25, 4] x nominal."""
    return min(max(measured, 0.25 * nominal), 4.0 * nominal)


class RealtimeClock:
    lockstep = False

    def __init__(self, link, rate_hz: float):
        self.link, self.dt = link, 1.0 / rate_hz
        self._next = time.monotonic()
        self.last_dt, self._t_prev = self.dt, None

    def now(self) -> float:
        return time.monotonic()

    def _measure(self) -> None:
        t = self.now()
        if self._t_prev is not None:
            self.last_dt = _clamped_dt(t - self._t_prev, self.dt)
        self._t_prev = t

    def wait_next(self) -> None:
        self._wait()
        self._measure()

    def _wait(self) -> None:
        self._next += self.dt
        now = time.monotonic()
        if self._next < now - self.dt:         # fell behind by more than a period: resync
            self._next = now
        while True:
            self.link.poll(max(0.0, self._next - time.monotonic()))
            if time.monotonic() >= self._next:
                return

    def send(self, sp) -> None:
        self.link.send_rates_thrust(sp.omega_frd, sp.thrust, self.link.uptime_ms())


class LockstepClock:
    """`tolerance_ms`: accept a step that ends this much short of the stamp (a simulator whose
    fixed physics step does not divide the control period stops at the last whole step)."""

    lockstep = True

    def __init__(self, link, rate_hz: float, resend_s: float = 0.1, stall_s: float = 3.0,
                 tolerance_ms: float = 0.0):
        self.link, self.dt = link, 1.0 / rate_hz
        self.resend_s, self.stall_s, self.tol_ms = resend_s, stall_s, float(tolerance_ms)
        self._pending = None        # (setpoint, stamp_ms, first_send_wall, last_send_wall)
        self.last_dt, self._t_prev = self.dt, None

    _measure = RealtimeClock._measure

    def now(self) -> float:
        t = self.link.state.t_vehicle()
        return t if t > float("-inf") else 0.0

    def _target_ms(self) -> int:
        """The next instant on the control grid k/rate after now (a simulator that ends on the
        first physics step at/after the stamp may overshoot it: the grid keeps the mean rate)."""
        k = math.floor(self.now() / self.dt + 1e-6) + 1
        return int(round(k * self.dt * 1000.0))

    def send(self, sp) -> None:
        stamp = self._target_ms()
        self.link.send_rates_thrust(sp.omega_frd, sp.thrust, stamp)
        t = time.monotonic()
        self._pending = (sp, stamp, t, t)

    def _done(self, stamp_ms: int) -> bool:
        s = self.link.state
        return min(s.t_pos_vehicle, s.t_att_vehicle) * 1000.0 >= stamp_ms - 0.5 - self.tol_ms

    def wait_next(self) -> None:
        """Block until the simulator has stepped to the last setpoint's stamp."""
        self._wait()
        self._measure()

    def _wait(self) -> None:
        if self._pending is None:
            self.link.poll(0.0)
            return
        sp, stamp, first, last = self._pending
        while not self._done(stamp):
            now = time.monotonic()
            if now - first > self.stall_s:
                self._pending = None
                raise LockstepStall(f"no step to t={stamp / 1000:.3f} s within {self.stall_s:g} s")
            if now - last > self.resend_s:      # lost either way: re-send, idempotent
                self.link.send_rates_thrust(sp.omega_frd, sp.thrust, stamp)
                last = now
                self._pending = (sp, stamp, first, last)
            self.link.send_heartbeat_if_due()
            self.link.poll(min(0.02, self.resend_s))
        self._pending = None

    def forget(self) -> None:
        """Stop waiting for the last setpoint (streaming stopped)."""
        self._pending = None
