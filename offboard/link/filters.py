"""Receive-side filters and the command retry for the pymavlink link (docs/ROBUSTNESS.md).

`PeerFilter`: on a UDP link, once the autopilot's first HEARTBEAT has chosen the target, only
datagrams from that autopilot's address are read (others are dropped unparsed and counted), and
the companion sends only to it (pymavlink's udpin would otherwise answer every sender). The
sysid/compid filter of `MavlinkLink` stays: a second system behind the same address is ignored.
`CommandRetry`: the MAVLink command protocol's re-send: a COMMAND_LONG without a COMMAND_ACK
within `timeout_s` (wall) is re-sent with `confirmation` + 1, at most `retries` times.
"""
from __future__ import annotations

import errno
import socket
import time

UDP_MAX = 65535


class PeerFilter:
    def __init__(self, conn):
        self.conn = conn
        self.locked = None
        self.last_addr = None
        self.dropped = 0
        self.active = hasattr(conn, "port") and hasattr(conn, "udp_server") and hasattr(conn, "clients")
        if self.active:
            conn.recv = self._recv

    def _recv(self, n=None):
        c = self.conn
        try:
            data, addr = c.port.recvfrom(UDP_MAX)
        except socket.error as e:
            if e.errno in (errno.EAGAIN, errno.EWOULDBLOCK, errno.ECONNREFUSED):
                return ""
            raise
        if self.locked is not None and addr != self.locked:
            self.dropped += 1
            return ""
        self.last_addr = addr
        if c.udp_server:
            c.clients.add(addr)
            c.clients_last_alive[addr] = time.time()
        elif c.broadcast:
            c.last_address = addr
        return data

    def lock(self) -> None:
        """Called on the target autopilot's HEARTBEAT: its address becomes the only peer."""
        if not self.active or self.locked is not None or self.last_addr is None:
            return
        self.locked = self.last_addr
        c = self.conn
        if c.udp_server:
            c.clients = {self.locked}
            c.clients_last_alive = {self.locked: time.time()}


class CommandRetry:
    def __init__(self, send, timeout_s: float = 0.5, retries: int = 3):
        self.send, self.timeout_s, self.retries = send, timeout_s, retries
        self.pending: dict[int, list] = {}     # command -> [params, t_sent, confirmation]
        self.resent = 0

    def sent(self, command: int, params) -> None:
        self.pending[int(command)] = [list(params), time.monotonic(), 0]

    def acked(self, command: int) -> None:
        self.pending.pop(int(command), None)

    def poll(self) -> None:
        now = time.monotonic()
        for cmd, entry in list(self.pending.items()):
            params, t, conf = entry
            if now - t < self.timeout_s:
                continue
            if conf >= self.retries:
                del self.pending[cmd]
                continue
            entry[1], entry[2] = now, conf + 1
            self.resent += 1
            self.send(cmd, conf + 1, params)


MAX_POSITION_M, MAX_SPEED_MPS, MAX_RATE_RADPS = 1e5, 200.0, 100.0


def plausible(msg) -> bool:
    """Telemetry the law may use: finite, physically possible values (a fuzzed or corrupt frame
    that passed the CRC is dropped here, counted by the link)."""
    import math
    kind = msg.get_type()
    if kind == "LOCAL_POSITION_NED":
        p, v = (msg.x, msg.y, msg.z), (msg.vx, msg.vy, msg.vz)
        return all(math.isfinite(x) and abs(x) < MAX_POSITION_M for x in p) and \
            all(math.isfinite(x) and abs(x) < MAX_SPEED_MPS for x in v)
    if kind == "ATTITUDE_QUATERNION":
        q = (msg.q1, msg.q2, msg.q3, msg.q4)
        w = (msg.rollspeed, msg.pitchspeed, msg.yawspeed)
        if not all(math.isfinite(x) for x in q + w):
            return False
        return abs(math.sqrt(sum(x * x for x in q)) - 1.0) < 0.05 and all(abs(x) < MAX_RATE_RADPS for x in w)
    return True
