"""What the vehicle tells every peer of its own accord: PX4's EVENTs (sim/events.py) and STATUSTEXT,
each noted in the truth log. It sees the links (a send to all) and the log; the commander's queue
(`Commander.events`) is handed in when flushed.
"""
from __future__ import annotations

from sim.events import EventSender
from sim.transport import mavlink2 as mv


class Notices:
    def __init__(self, links: dict, log):
        self.links, self.log = links, log
        self.events = EventSender(self.send_all)

    def send_all(self, msg) -> None:
        for link in self.links.values():
            link.send(msg)

    def statustext(self, severity: int, text: str) -> None:
        self.log.event(f"statustext {text}")
        msg = mv.MAVLink_statustext_message(severity, text[:50].encode(), 0, 0)
        for link in self.links.values():
            link.send(msg)

    def flush(self, queued: list, t_sim: float) -> None:
        """Send what the commander queued (and empty it): PX4's EVENTs, or a STATUSTEXT for news
        only the simulator has (a collision)."""
        for kind, a, b in queued:
            if kind == "event":
                text = self.events.emit(t_sim, a, *b)
                self.log.event(f"event px4::{a}: {text}")
            else:
                self.statustext(a, b)
        queued.clear()
