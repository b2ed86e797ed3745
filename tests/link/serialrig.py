"""Serial lines for tests: PTY pairs made by Debian's socat, and a relay that carries bytes between
a PTY and the vehicle at the line's real speed.

    companion --serial:///.../companion--> [PTY pair: socat] --> SerialLine --> vehicle
                                                                   |
                                  another PTY pair (PX4 opening a serial port) or UDP (the bundled
                                  simulator, PX4's UDP links): whole MAVLink frames per datagram

`SerialLine` paces each direction at baud/10 bytes/s (8N1), through a bounded transmit buffer
(`buffer_bytes`, a UART driver's): a PTY writer that outruns the line is held back (the PTY fills,
as a UART's does), a datagram that does not fit is dropped whole and counted. `error_rate` flips
one random bit in that fraction of the bytes, each direction, counted. Everything it starts is
stopped by `close()`; every wait is bounded.
"""
from __future__ import annotations

import errno
import os
import select
import shutil
import socket
import subprocess
import tempfile
import threading
import time
import tty
from pathlib import Path

import numpy as np


def socat_missing() -> str | None:
    """Why PTY pairs cannot be made here, or None."""
    if shutil.which("socat") is None:
        return "socat not installed (Debian package socat; .ci/run installs it)"
    return None


class PtyPair:
    """Two PTYs joined by socat: bytes written to one come out of the other. `a` and `b` are
    symlinks to the /dev/pts devices."""

    def __init__(self, where: Path | None = None, name: str = "tty"):
        self._tmp = None
        if where is None:
            self._tmp = tempfile.mkdtemp(prefix="offboard-pty-")
            where = Path(self._tmp)
        self.a, self.b = Path(where) / f"{name}-a", Path(where) / f"{name}-b"
        self.proc = subprocess.Popen(["socat", "-b", "4096", f"PTY,raw,echo=0,link={self.a}",
                                      f"PTY,raw,echo=0,link={self.b}"],
                                     stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        deadline = time.monotonic() + 10.0
        while not (self.a.exists() and self.b.exists()):
            if self.proc.poll() is not None or time.monotonic() > deadline:
                err = self.proc.stderr.read().decode(errors="replace") if self.proc.poll() is not None else ""
                self.close()
                raise RuntimeError(f"socat made no PTY pair: {err.strip()}")
            time.sleep(0.01)

    def close(self) -> None:
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(5)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(5)
        if self._tmp:
            shutil.rmtree(self._tmp, ignore_errors=True)


def open_raw(path: Path) -> int:
    fd = os.open(str(path), os.O_RDWR | os.O_NOCTTY | os.O_NONBLOCK)
    tty.setraw(fd)
    return fd


class _Framer:
    """MAVLink frames out of a byte stream (v1 and v2, signed or not), for the UDP side: one frame
    per datagram. Bytes before a start marker are skipped and counted."""

    def __init__(self):
        self.buf = bytearray()
        self.skipped = 0

    def feed(self, data: bytes) -> list[bytes]:
        self.buf += data
        out = []
        while self.buf:
            i = next((k for k, c in enumerate(self.buf) if c in (0xFD, 0xFE)), None)
            if i is None:
                self.skipped += len(self.buf)
                self.buf.clear()
                break
            if i:
                self.skipped += i
                del self.buf[:i]
            if len(self.buf) < 3:
                break
            n = (12 + self.buf[1] + (13 if self.buf[2] & 1 else 0)) if self.buf[0] == 0xFD else 8 + self.buf[1]
            if len(self.buf) < n:
                break
            out.append(bytes(self.buf[:n]))
            del self.buf[:n]
        return out


class _Direction:
    """One direction of the line: a bounded FIFO drained at the line's byte rate."""

    def __init__(self, rate_Bps: float, buffer_bytes: int, error_rate: float, rng):
        self.rate, self.cap, self.p, self.rng = rate_Bps, buffer_bytes, error_rate, rng
        self.fifo = bytearray()
        self.credit, self.t = 0.0, time.monotonic()
        self.bytes_in = self.bytes_out = self.dropped_datagrams = self.dropped_bytes = 0
        self.errors_injected = 0

    def room(self) -> int:
        return self.cap - len(self.fifo)

    def push(self, data: bytes, whole: bool) -> bool:
        if whole and len(data) > self.room():
            self.dropped_datagrams += 1
            self.dropped_bytes += len(data)
            return False
        self.fifo += data
        self.bytes_in += len(data)
        return True

    def due(self, now: float) -> bytes:
        """The bytes the line has carried since the last call (bit errors applied)."""
        self.credit = min(self.credit + (now - self.t) * self.rate, max(64.0, 0.002 * self.rate))
        self.t = now
        n = min(int(self.credit), len(self.fifo))
        if n <= 0:
            return b""
        self.credit -= n
        chunk = bytearray(self.fifo[:n])
        del self.fifo[:n]
        if self.p > 0:
            k = int(self.rng.binomial(n, self.p))
            for pos in self.rng.integers(0, n, size=k):
                chunk[pos] ^= 1 << int(self.rng.integers(0, 8))
            self.errors_injected += k
        self.bytes_out += n
        return bytes(chunk)

    def stats(self) -> dict:
        return {"bytes_in": self.bytes_in, "bytes_out": self.bytes_out, "dropped_datagrams": self.dropped_datagrams,
                "dropped_bytes": self.dropped_bytes, "errors_injected": self.errors_injected,
                "fifo_bytes": len(self.fifo)}


class SerialLine(threading.Thread):
    """companion PTY <-> vehicle (a PTY path, or UDP (host, listen_port, vehicle_addr)) at `baud`.

    down: vehicle -> companion, up: companion -> vehicle. For a UDP vehicle, `vehicle_udp` is
    (bind_port, peer_address or None); with None the peer is whoever sent last (PX4 sends first)."""

    def __init__(self, companion_pty: Path, baud: int, *, vehicle_pty: Path | None = None,
                 vehicle_udp: tuple[int, tuple | None] | None = None, error_rate: float = 0.0,
                 buffer_bytes: int = 4096, seed: int = 1, record_setpoints: bool = False):
        super().__init__(daemon=True)
        assert (vehicle_pty is None) != (vehicle_udp is None)
        rng = np.random.default_rng(seed)
        rate = baud / 10.0
        self.baud = baud
        self.down = _Direction(rate, buffer_bytes, error_rate, rng)
        self.up = _Direction(rate, buffer_bytes, error_rate, rng)
        self.comp_fd = open_raw(companion_pty)
        self.veh_fd = open_raw(vehicle_pty) if vehicle_pty is not None else None
        self.sock = None
        self.framer = _Framer()
        if vehicle_udp is not None:
            self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
            self.sock.bind(("127.0.0.1", int(vehicle_udp[0])))
            self.sock.setblocking(False)
            self.peer = vehicle_udp[1]
            self._learn_peer = self.peer is None
        self.frozen = False               # drop everything the vehicle sends (a cut wire)
        self.setpoints: list[tuple] = []  # SET_ATTITUDE_TARGET going up, as the relay of tests/px4/rig.py
        self._up_parser = None
        if record_setpoints:
            os.environ.setdefault("MAVLINK20", "1")
            from mavlink_px4 import adapter, dialect
            self._up_parser = adapter.robust(dialect.MAVLink(None))
        self._halt = threading.Event()
        self.t_start = time.monotonic()

    @property
    def udp_port(self) -> int:
        return int(self.sock.getsockname()[1])

    def close(self) -> None:
        self._halt.set()
        if self.is_alive():
            self.join(timeout=3.0)
        for fd in (self.comp_fd, self.veh_fd):
            if fd is not None:
                try:
                    os.close(fd)
                except OSError:
                    pass
        if self.sock is not None:
            self.sock.close()

    def stats(self) -> dict:
        return {"baud": self.baud, "seconds": round(time.monotonic() - self.t_start, 2),
                "down": self.down.stats(), "up": self.up.stats(), "framer_skipped_bytes": self.framer.skipped}

    def _record(self, data: bytes, t_wall: float) -> None:
        try:
            msgs = self._up_parser.parse_buffer(data) or []
        except Exception:
            return
        for m in msgs:
            if m.get_type() == "SET_ATTITUDE_TARGET":
                self.setpoints.append((t_wall, int(m.type_mask), m.body_roll_rate, m.body_pitch_rate,
                                       m.body_yaw_rate, m.thrust))

    @staticmethod
    def _write(fd: int, data: bytes) -> bytes:
        """Write what the PTY takes; return the rest."""
        try:
            n = os.write(fd, data)
        except OSError as e:
            if e.errno in (errno.EAGAIN, errno.EIO):
                return data
            raise
        return data[n:]

    def run(self) -> None:
        pend_comp = pend_veh = b""        # bytes the line carried that a PTY could not take yet
        while not self._halt.is_set():
            rd = [self.comp_fd] if self.up.room() >= 512 else []
            if self.veh_fd is not None and self.down.room() >= 512:
                rd.append(self.veh_fd)
            if self.sock is not None:
                rd.append(self.sock)
            try:
                ready, _, _ = select.select(rd, [], [], 0.0005)
            except (OSError, ValueError):
                return
            for f in ready:
                if f is self.sock:
                    for _ in range(64):
                        try:
                            data, addr = self.sock.recvfrom(65535)
                        except (BlockingIOError, OSError):
                            break
                        if self._learn_peer:
                            self.peer = addr
                        if not self.frozen:
                            self.down.push(data, whole=True)
                    continue
                try:
                    data = os.read(f, min(4096, (self.up if f == self.comp_fd else self.down).room()))
                except OSError as e:
                    if e.errno in (errno.EAGAIN, errno.EIO):
                        continue
                    raise
                if f == self.comp_fd:
                    self.up.push(data, whole=False)
                elif not self.frozen:
                    self.down.push(data, whole=False)
            now = time.monotonic()
            pend_comp = self._write(self.comp_fd, pend_comp + self.down.due(now)) if (pend_comp or self.down.fifo) \
                else pend_comp
            up = self.up.due(now)
            if up and self._up_parser is not None:
                self._record(up, time.time())
            if self.veh_fd is not None:
                if pend_veh or up:
                    pend_veh = self._write(self.veh_fd, pend_veh + up)
            elif up:
                for frame in self.framer.feed(up):
                    if self.peer is not None:
                        try:
                            self.sock.sendto(frame, self.peer)
                        except OSError:
                            pass
