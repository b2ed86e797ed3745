"""The daemon's event log as systemd's journal reads it, and its readiness/watchdog notices.

One JSON object per line on stderr, flushed at once (journald makes each line an entry). When
stderr is the journal's stream (systemd sets JOURNAL_STREAM to its device:inode), each line starts
with the sd-daemon priority prefix `<N>` (SyslogLevelPrefix), which journald strips and turns into
the entry's priority: 3 errors, 4 warnings (a link lost, a failsafe, a mission that ended badly),
6 the rest. `notify()` speaks systemd's notify protocol (READY=1, WATCHDOG=1, STOPPING=1) on
$NOTIFY_SOCKET when there is one, and is a no-op otherwise.
"""
from __future__ import annotations

import json
import os
import socket
import sys
import time

WARN_EVENTS = {"link_down", "link_waiting", "map_reload_failed", "preflight_refused", "log_dir_error"}
GOOD_OUTCOMES = {"reached", "landed", "held", None}


def _on_journal(stream) -> bool:
    js = os.environ.get("JOURNAL_STREAM", "")
    if ":" not in js:
        return False
    try:
        st = os.fstat(stream.fileno())
    except (OSError, ValueError):
        return False
    dev, _, ino = js.partition(":")
    return f"{st.st_dev}" == dev and f"{st.st_ino}" == ino


def priority(event: str, kw: dict) -> int:
    if event == "error":
        return 3
    if event in WARN_EVENTS or (event == "mission_end" and kw.get("outcome") not in GOOD_OUTCOMES):
        return 4
    return 6


def make_logger(stream=None):
    """log(event, **fields): one JSON line (with `t`, wall time, and `event`)."""
    stream = stream or sys.stderr
    prefixed = _on_journal(stream)

    def log(event: str, **kw) -> None:
        line = json.dumps({"t": round(time.time(), 3), "event": event, **kw}, default=str)
        stream.write((f"<{priority(event, kw)}>" if prefixed else "") + line + "\n")
        stream.flush()
    return log


class Notifier:
    """systemd's notify socket, if any (Type=notify, WatchdogSec=)."""

    def __init__(self):
        addr = os.environ.get("NOTIFY_SOCKET")
        self.sock = None
        if addr:
            if addr.startswith("@"):
                addr = "\0" + addr[1:]
            try:
                self.sock = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
                self.sock.connect(addr)
                self.sock.setblocking(False)     # a notice is never worth a stalled control loop
            except OSError:
                self.sock = None
        usec = os.environ.get("WATCHDOG_USEC", "")
        self.watchdog_s = int(usec) / 2e6 if usec.isdigit() and int(usec) > 0 else None
        self._next = 0.0

    def notify(self, text: str) -> None:
        if self.sock is not None:
            try:
                self.sock.send(text.encode())
            except OSError:
                pass

    def alive(self) -> None:
        """WATCHDOG=1 at half the watchdog interval (call it from the main loop)."""
        if self.watchdog_s is None:
            return
        now = time.monotonic()
        if now >= self._next:
            self._next = now + self.watchdog_s
            self.notify("WATCHDOG=1")
