"""The links' robustness (docs/ROBUSTNESS.md): fault channels, outages and MAVLink 2 signing set up
on the links (`setup_links`), and the `Gate`: commands, setpoints and parameter changes only from
the expected senders, refused frames counted and noted. It sees the links, the config's robustness
fields, the truth log and a STATUSTEXT function.
"""
from __future__ import annotations

import time
from typing import Callable

from offboard.config import ConfigError


class Gate:
    def __init__(self, log, statustext: Callable[[int, str], None], accept_sysids: tuple = (),
                 accept_compids: tuple = ()):
        self.log, self.statustext = log, statustext
        self.accept_sysids, self.accept_compids = accept_sysids, accept_compids
        self.rejected_sender = 0
        self.signing_notes = 0
        self._last_sign_note = -1e9

    def sender_ok(self, msg) -> bool:
        """Commands, setpoints and parameter changes only from the expected senders
        (never from our own 1/1)."""
        src = (msg.get_srcSystem(), msg.get_srcComponent())
        ok = src != (1, 1) and (not self.accept_sysids or src[0] in self.accept_sysids) and \
            (not self.accept_compids or src[1] in self.accept_compids)
        if not ok:
            self.rejected_sender += 1
            if self.rejected_sender <= 50:
                self.log.event(f"sender rejected: {msg.get_type()} from {src[0]}/{src[1]}")
        return ok

    def on_signing_reject(self, reason: str, msg, addr) -> None:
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


def setup_links(links: dict, cfg, on_reject) -> bool:
    """Faults, outages and signing on the links (cfg: sim/app.py's SimConfig, its robustness
    fields); True if fault delays run on simulated time."""
    from mavlink_px4 import adapter, signing
    from sim import faults
    clock = cfg.fault_delay_clock
    if clock == "sim" and not cfg.lockstep:
        raise ConfigError("--fault-delay-clock", "sim", "simulated-time delays need --lockstep")
    sim_delay = cfg.lockstep and clock in ("auto", "sim")
    spec_in, spec_out = cfg.fault_in or faults.FaultSpec(), cfg.fault_out or faults.FaultSpec()
    for name, link in links.items():
        if name in cfg.fault_links and (spec_in.active or spec_out.active or cfg.outages):
            link.fault_in = faults.Channel(spec_in, cfg.fault_seed, f"{name}/in", cfg.outages,
                                           wall_delay=not sim_delay)
            link.fault_out = faults.Channel(spec_out, cfg.fault_seed, f"{name}/out", cfg.outages,
                                            wall_delay=not sim_delay)
        if cfg.signing_key is not None:
            adapter.start_signing(link.mav, cfg.signing_key, link_id=1 if name == "api" else 2)
            link.verifier = signing.Verifier(cfg.signing_key)
            link.require_signing = cfg.require_signing
            link.on_reject = on_reject
    return sim_delay
