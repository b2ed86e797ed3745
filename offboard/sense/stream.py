"""The companion's sensor port: the sensors' datagrams in (offboard/sense/wire.py), decoded scans
and frames out, every bad or late one dropped and counted, never raised. Non-blocking. `lost`:
the gaps in each stream's sequence numbers between datagrams received (lost on the way or in a
full socket buffer; not what was sent before the port was first read or after it closed)."""
from __future__ import annotations

import math
import socket
from dataclasses import dataclass

import numpy as np

from mavlink_px4 import adapter, mavlink, obstacle_distance as od

from . import wire

FRAMES = {mavlink.MAV_FRAME_BODY_FRD: "body_frd", mavlink.MAV_FRAME_LOCAL_NED: "local_ned"}


@dataclass(frozen=True)
class PlanarScan:
    t_s: float                 # capture time, vehicle clock (s)
    frame: str                 # body_frd: bearings from the nose; local_ned: from north
    bearings_rad: np.ndarray   # clockwise seen from above
    ranges_m: np.ndarray       # inf free, nan unknown
    min_m: float
    max_m: float


class SensorStream:
    def __init__(self, host: str = "127.0.0.1", port: int = 0):
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 22)
        self.sock.bind((host, port))
        self.sock.setblocking(False)
        self.port = int(self.sock.getsockname()[1])
        self.parser = adapter.Parser()
        self.counts = {"planar": 0, "depth": 0, "bad": 0, "wrong_frame": 0, "out_of_order": 0, "lost": 0}
        self._last_t = {"planar": -math.inf, "depth": -math.inf}
        self._last_seq = {"planar": None, "depth": None}     # gaps between those received: lost on the way

    def poll(self, max_datagrams: int = 64) -> list:
        """[(kind, PlanarScan | DepthFrame)] of what arrived, oldest first."""
        out = []
        for _ in range(max_datagrams):
            try:
                data = self.sock.recv(wire.MAX_DATAGRAM + 1)
            except (BlockingIOError, InterruptedError):
                break
            except OSError:
                self.counts["bad"] += 1
                break
            item = self._decode(data)
            if item is None:
                continue
            kind, x, seq = item
            item = (kind, x)
            last, mod = self._last_seq[kind], (256 if kind == "planar" else 1 << 32)
            if last is not None and 0 < (seq - last) % mod < mod // 2:
                self.counts["lost"] += (seq - last) % mod - 1
            self._last_seq[kind] = seq
            if not x.t_s > self._last_t[kind]:
                self.counts["out_of_order"] += 1
                continue
            self._last_t[kind] = x.t_s
            self.counts[kind] += 1
            out.append(item)
        return out

    def _decode(self, data: bytes):
        if data[:4] == wire.DEPTH_MAGIC:
            try:
                f = wire.decode_depth(data)
                return "depth", f, f.seq
            except wire.WireError:
                self.counts["bad"] += 1
                return None
        msgs = [m for m in self.parser.parse(data) if m.get_type() == "OBSTACLE_DISTANCE"]
        if not msgs:
            self.counts["bad"] += 1
            return None
        m = msgs[-1]
        if m.frame not in FRAMES:
            self.counts["wrong_frame"] += 1
            return None
        try:
            b, r = od.decode(m)
        except ValueError:
            self.counts["bad"] += 1
            return None
        return "planar", PlanarScan(m.time_usec * 1e-6, FRAMES[m.frame], b, r, m.min_distance / 100.0,
                                    m.max_distance / 100.0), m.get_seq()

    def close(self) -> None:
        self.sock.close()
