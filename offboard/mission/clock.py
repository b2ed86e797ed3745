"""Pacing the control loop: real time (PX4 on a vehicle) or lockstep (the bundled simulator).

Both expose: `wait_next()` (returns when the next control period starts, telemetry drained),
`send(setpoint)` (stamps and sends it), `now()` (mission time, s) and `dt`.
Lockstep follows docs/CONTRACTS.md: stamp each setpoint with the target simulated time, wait
for LOCAL_POSITION_NED and ATTITUDE_QUATERNION stamped at/after it, re-send on a wall timeout.
"""
from __future__ import annotations

import gc
import math
import time

import numpy as np

from ..metrics import compute_percentiles
from ..spin import DEFAULT_SPIN_S, Spinner


class LockstepStall(Exception):
    """No step-done telemetry within the stall timeout despite re-sends."""


def _clamped_dt(measured: float, nominal: float) -> float:
    """The period that actually elapsed, kept within [0.25, 4] x nominal."""
    return min(max(measured, 0.25 * nominal), 4.0 * nominal)


class RealtimeClock:
    """Ticks on telemetry's arrival, on a grid at the asked rate. Tick k owns the window
    [g_k - dt/2, g_k + dt/2] of the grid g_k = g_(k-1) + dt: it starts as soon as fresh state
    (a newer ODOMETRY, or LOCAL_POSITION_NED and ATTITUDE_QUATERNION, or one of the pair and
    `SETTLE_S` without the other) arrives inside its window, so the setpoint leaves one law step
    after the state it is computed from; with none by the window's end it runs on the newest
    state (a missing message never stalls the stream; the mission's staleness checks judge it).
    One tick per window keeps the mean rate the asked one whatever the telemetry's rate (PX4:
    attitude ~220 Hz, position ~122 Hz at 250 Hz asked). When the state comes about once a
    period or slower, the grid's phase follows its arrivals slowly (`LOCK_GAIN`, at most
    `LOCK_STEP_S` a tick) to keep them inside the windows. The wait blocks in the link's poll,
    which returns on an arrival. The cyclic GC runs (young generations) right after a send,
    where the period has slack, not at random inside the next tick."""

    lockstep = False
    SETTLE_S = 0.0003
    LOCK_GAIN, LOCK_STEP_S = 0.1, 0.0001
    GC_EVERY = 25
    KEEP = 8192

    def __init__(self, link, rate_hz: float):
        self.link, self.dt = link, 1.0 / rate_hz
        self.last_dt, self._t_prev = self.dt, None
        self._g = None                          # the grid instant of the last tick
        self._t_tick = None
        self._seen = (float("-inf"), float("-inf"))
        self._arrival, self.state_dt = float("-inf"), None   # the state's inter-arrival time (EMA)
        self._ticks = 0
        self._gc_was = None
        self.late_ticks = 0                     # windows that closed with no fresh state
        self._period = np.full(self.KEEP, np.nan)   # the last KEEP ticks: period, state's age (s)
        self._age = np.full(self.KEEP, np.nan)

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

    def _stamps(self):
        st = getattr(self.link, "state", None)
        return (getattr(st, "t_pos_wall", float("-inf")), getattr(st, "t_att_wall", float("-inf")))

    def _note(self, stamps) -> None:
        """The state's inter-arrival time, from each newer stamp seen."""
        t = max(stamps)
        if t > self._arrival:
            if math.isfinite(self._arrival) and t - self._arrival < 4.0 * self.dt:
                gap = t - self._arrival
                self.state_dt = gap if self.state_dt is None else 0.9 * self.state_dt + 0.1 * gap
            self._arrival = t

    def _wait(self) -> None:
        mono, poll = time.monotonic, self.link.poll
        now = mono()
        g = now if self._g is None else self._g + self.dt
        if g < now - self.dt:                   # fell behind by more than a period: resync
            g = now
        opens, closes = g - 0.5 * self.dt, g + 0.5 * self.dt
        self._gc_step(now, g)
        base = self._seen                       # what the last tick ran on
        trigger = None                          # the first fresh arrival inside the window
        while True:
            pos, att = stamps = self._stamps()
            self._note(stamps)
            now = mono()
            fresh_p, fresh_a = pos > base[0], att > base[1]
            if trigger is None and (fresh_p or fresh_a):
                newest = max(pos if fresh_p else float("-inf"), att if fresh_a else float("-inf"))
                if newest >= opens:
                    trigger = newest
                elif now >= opens:              # came before the window: the window waits for newer
                    base = stamps
                    fresh_p = fresh_a = False
            if trigger is not None and ((fresh_p and fresh_a) or now >= trigger + self.SETTLE_S):
                break
            if now >= closes:
                self.late_ticks += trigger is None
                break
            if now < opens:
                wake = opens
            elif trigger is None:
                wake = closes
            else:
                wake = min(trigger + self.SETTLE_S, closes)
            poll(max(0.0, wake - now))          # returns early on an arrival
        t = mono()
        self._seen = self._stamps()
        newest = max(self._seen)
        if self.state_dt is not None and self.state_dt > 0.9 * self.dt and newest > max(base):
            err = (trigger if trigger is not None else newest) - g
            g += max(-self.LOCK_STEP_S, min(self.LOCK_STEP_S, self.LOCK_GAIN * err))
        i = self._ticks % self.KEEP
        if self._t_tick is not None:
            self._period[i] = t - self._t_tick
        self._age[i] = t - newest
        self._g, self._t_tick = g, t

    def stats(self) -> dict:
        """The summary's `realtime_clock`: ticks, late ticks (no fresh state in the window), the
        state's inter-arrival time, and over the last KEEP ticks the period and the newest
        state's age at the tick's start (ms)."""
        def ms(a):
            p50, p99 = compute_percentiles(a[np.isfinite(a)])      # us
            return (None, None) if p50 is None else (round(p50 / 1e3, 3), round(p99 / 1e3, 3))
        (per50, per99), (age50, age99) = ms(self._period), ms(self._age)
        return {"ticks": self._ticks, "late_ticks": self.late_ticks,
                "state_dt_ms": None if self.state_dt is None else round(self.state_dt * 1e3, 3),
                "period_ms_p50": per50, "period_ms_p99": per99, "state_age_ms_p50": age50, "state_age_ms_p99": age99}

    def _gc_step(self, now: float, g: float) -> None:
        """Manual young-generation GC right after a send (automatic GC off while ticking)."""
        if self._gc_was is None:
            self._gc_was = gc.isenabled()
            gc.freeze()                        # start-up objects out of the collector's way
            gc.disable()
        self._ticks += 1
        if self._ticks % self.GC_EVERY == 0 and g - now > 0.5 * self.dt:
            gc.collect(1 if self._ticks % (self.GC_EVERY * 10) == 0 else 0)

    def forget(self) -> None:
        """Streaming stopped: give the automatic GC back."""
        if self._gc_was is not None:
            if self._gc_was:
                gc.enable()
            gc.unfreeze()
            self._gc_was = None

    def send(self, sp) -> None:
        self.link.send_rates_thrust(sp.omega_frd, sp.thrust, self.link.uptime_ms())


class LockstepClock:
    """`tolerance_ms`: accept a step that ends this much short of the stamp (a simulator whose
    fixed physics step does not divide the control period stops at the last whole step)."""

    lockstep = True

    def __init__(self, link, rate_hz: float, resend_s: float = 0.1, stall_s: float = 3.0,
                 tolerance_ms: float = 0.0, spin_s: float = DEFAULT_SPIN_S):
        self.link, self.dt = link, 1.0 / rate_hz
        self.spinner = Spinner(spin_s)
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
        # the stall is the simulator's silence: the companion's own work since the send (a law
        # tick, a first compile) does not count
        first = max(first, time.monotonic() - self.resend_s)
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
            wait_s = min(0.02, self.resend_s)
            if not self.spinner.spin(lambda: bool(self.link.poll(0.0)) and self._done(stamp), now + wait_s):
                self.link.poll(wait_s)
        self._pending = None

    def forget(self) -> None:
        """Stop waiting for the last setpoint (streaming stopped)."""
        self._pending = None
