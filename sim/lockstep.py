"""The setpoint input and the lockstep part: SET_ATTITUDE_TARGET decoded and checked
(sim/setpoints.py), held back by a simulated-time fault delay, and, in lockstep, the advance it
drives (docs/CONTRACTS.md, "Lockstep protocol"): physics stepped to the stamp, capped at
MAX_LOCKSTEP_ADVANCE_S, the links held meanwhile (one datagram per peer), then the step-done
message(s) of the setpoint's link.

What it sees: the vehicle part's clock and thrust limits (`flight`: `t_sim`, `n_steps`, `dt`), the
commander's setpoint timer, the telemetry part (step-done streams), the links (hold/release, their
fault channels), the truth log, a STATUSTEXT function, and `step`, one physics step of the whole.
"""
from __future__ import annotations

import heapq
import math
import time
from typing import Callable

from sim.setpoints import SetpointStats, decode

MAX_LOCKSTEP_ADVANCE_S = 0.1


class Lockstep:
    def __init__(self, flight, commander, telemetry, links: dict, log, statustext: Callable[[int, str], None],
                 step: Callable[[], None], *, rate_max, thrust_range: tuple[float, float], lockstep: bool,
                 sim_delay: bool = False, fault_links: tuple = ()):
        self.flight, self.commander, self.telemetry, self.links = flight, commander, telemetry, links
        self.log, self.statustext, self.step = log, statustext, step
        self.rate_max, self.thrust_range = rate_max, thrust_range
        self.lockstep, self.sim_delay, self.fault_links = lockstep, sim_delay, fault_links
        self.setpoint = None                     # sim/setpoints.py's Setpoint in force
        self.stats = SetpointStats()
        self.pending: list = []                  # lockstep fault delay: (t_active, n, setpoint)
        self.last_reject_note = -1e9
        self.step_end = None                     # (link, t) of the advance under way
        self.last_advance_wall = -1e9            # wall time the last advance ended

    def apply_due(self) -> None:
        """Setpoints whose simulated-time delay has run out take effect (before a step)."""
        t = self.flight.t_sim
        while self.pending and self.pending[0][0] <= t + 1e-9:
            self.setpoint = heapq.heappop(self.pending)[2]

    def on_setpoint(self, msg, link_name: str) -> None:
        t = self.flight.t_sim
        last = self.setpoint.thrust if self.setpoint else 0.0
        sp, reason = decode(msg, last, self.rate_max, self.stats)
        if sp is None:
            self.log.event(f"setpoint rejected: {reason}")
            if t - self.last_reject_note >= 1.0 or self.lockstep:
                self.last_reject_note = t
                self.statustext(4, f"Offboard setpoint rejected: {reason}")
        else:
            lo, hi = self.thrust_range
            if not (lo - 1e-9 <= sp.thrust <= hi + 1e-9):
                self.stats.thrust_outside_vehicle_limits += 1
            if self.sim_delay and link_name in self.fault_links and self.links[link_name].fault_in:
                lk = self.links[link_name]
                d = lk.fault_in.sim_delay_s() + lk.fault_out.sim_delay_s()
                if d > 0:
                    heapq.heappush(self.pending, (t + d, self.stats.received, sp))
                else:
                    self.setpoint = sp
            else:
                self.setpoint = sp
            self.commander.setpoint_received(t)
        if self.lockstep:
            self.advance(msg.time_boot_ms / 1000.0, link_name)

    def advance(self, stamp_s: float, link_name: str) -> None:
        """Step to the stamp, then the step-done message; what every link has to send meanwhile
        goes out in one datagram per peer."""
        f = self.flight
        target = min(max(f.t_sim, stamp_s), f.t_sim + MAX_LOCKSTEP_ADVANCE_S)
        end = math.ceil(target / f.dt - 1e-9) * f.dt      # the first step >= target
        self.step_end = (link_name, end)
        for lk in self.links.values():
            lk.hold()
        try:
            while f.n_steps * f.dt < target - 1e-9:
                self.step()
            for name in self.telemetry.sched[link_name].step_done():
                self.telemetry.send_stream(link_name, name)
        finally:
            self.step_end = None
            self.last_advance_wall = time.monotonic()
            for lk in self.links.values():
                lk.release()
