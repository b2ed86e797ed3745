"""Two MAVLink 2 UDP links like PX4 SITL's (offboard API + GCS), with pymavlink's codec.

Each link binds `host:listen_port`, sends to `host:send_port` (0: none) and also answers any
peer that sends to it first. Datagrams are parsed one at a time with a fresh parser state, so a
truncated or corrupt datagram never spoils the next one.
"""
from __future__ import annotations

import os
import socket
import time

os.environ.setdefault("MAVLINK20", "1")
from pymavlink.dialects.v20 import common as mavlink2  # noqa: E402

SYSID, COMPID = 1, 1
PEER_TIMEOUT_S = 30.0
MAX_PEERS = 16


class Link:
    def __init__(self, name: str, host: str, listen_port: int, send_port: int):
        self.name = name
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 20)
        self.sock.bind((host, listen_port))
        self.sock.setblocking(False)
        self.host, self.listen_port = host, self.sock.getsockname()[1]
        self.default_peer = (host, send_port) if send_port else None
        self.peers: dict[tuple, float] = {}      # addr -> last heard (monotonic)
        self.mav = mavlink2.MAVLink(None, srcSystem=SYSID, srcComponent=COMPID)
        self.parser = mavlink2.MAVLink(None)
        self.parser.robust_parsing = True
        self.rx_datagrams = 0
        self.rx_bad = 0
        self.tx_errors = 0

    def fileno(self) -> int:
        return self.sock.fileno()

    def destinations(self) -> list:
        now = time.monotonic()
        for a in [a for a, t in self.peers.items() if now - t > PEER_TIMEOUT_S]:
            del self.peers[a]
        out = list(self.peers)
        if self.default_peer and self.default_peer not in self.peers:
            out.append(self.default_peer)
        return out

    def send(self, msg, addr=None) -> None:
        """Encode once (one sequence number) and send to `addr`, or to every destination."""
        buf = msg.pack(self.mav)
        for a in ([addr] if addr else self.destinations()):
            try:
                self.sock.sendto(buf, a)
            except OSError:
                self.tx_errors += 1

    def receive(self, max_datagrams: int = 256):
        """Yield (message, addr) for the valid messages of up to max_datagrams pending datagrams."""
        for _ in range(max_datagrams):
            try:
                data, addr = self.sock.recvfrom(65535)
            except (BlockingIOError, InterruptedError):
                return
            except OSError:  # e.g. ICMP port unreachable reported on the socket
                continue
            self.rx_datagrams += 1
            msgs = self._parse(data)
            if not msgs:
                self.rx_bad += 1
                continue
            if addr not in self.peers and len(self.peers) >= MAX_PEERS:
                oldest = min(self.peers, key=self.peers.get)
                del self.peers[oldest]
            self.peers[addr] = time.monotonic()
            for m in msgs:
                yield m, addr

    def _parse(self, data: bytes) -> list:
        p = self.parser
        p.buf, p.buf_index = bytearray(), 0
        p.expected_length = mavlink2.HEADER_LEN_V1 + 2  # the parser's initial value
        p.have_prefix_error = False
        try:
            msgs = p.parse_buffer(data) or []
        except Exception:  # pymavlink raises on some malformed input even when robust
            return []
        return [m for m in msgs if m.get_type() != "BAD_DATA"]

    def close(self) -> None:
        self.sock.close()
