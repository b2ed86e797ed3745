"""The one module that touches pymavlink's internals (tested: tests/test_pymavlink_adapter.py).

pymavlink's public API (mavutil.mavlink_connection, MAVLink.<msg>_send/_encode, parse_buffer,
message objects) is used anywhere; what it does not offer is done here, against the version
range pinned in pyproject.toml (what the suite runs):
- `Connection`: a mavutil connection with this package's dialect; on UDP, datagrams are read
  here (one datagram = whole frames, parsed from a clean parser state) with a peer lock:
  once `lock_peer()` is called, datagrams from any other address are dropped unparsed and
  counted, and the connection sends only to the locked peer (mavutil's udpin answers everyone).
- `Parser`: one datagram at a time, robust, its state reset before each (a truncated or corrupt
  datagram never spoils the next one).
- signing: outgoing through pymavlink's signer; incoming checked by mavlink_px4.signing's
  Verifier (hash first) in place of pymavlink's `check_signature`.
- serial: bytes parsed as a stream by pymavlink's robust parser; what it rejects (BAD_DATA) is
  counted by kind (`line_errors`: CRC failures, bytes skipped to find the next frame, unknown ids);
  frames are written without blocking, whole or not at all (`_SerialWriter`: a frame that would
  not fit the port's output queue bound is dropped and counted, as PX4 does on its own ports).
"""
from __future__ import annotations

import errno
import fcntl
import os
import socket
import struct
import termios
import time
import types

os.environ.setdefault("MAVLINK20", "1")
from pymavlink import mavutil  # noqa: E402

from . import dialect, signing  # noqa: E402

UDP_MAX = 65535


def attach(conn) -> None:
    """Give a mavutil connection this dialect's codec (mavutil loads dialects from its own package
    only). Call right after mavutil.mavlink_connection, before signing is set up."""
    old = conn.mav
    conn.mav = dialect.MAVLink(conn, srcSystem=old.srcSystem, srcComponent=old.srcComponent)
    conn.mav.robust_parsing = old.robust_parsing


def _reset(mav) -> None:
    """The parser's initial state (pymavlink's MAVLink.__init__ values)."""
    mav.buf, mav.buf_index = bytearray(), 0
    mav.expected_length = dialect.HEADER_LEN_V1 + 2
    mav.have_prefix_error = False


def bad_data_kind(msg) -> str:
    """What a BAD_DATA from pymavlink's robust parser means: 'crc' (a frame whose checksum, header
    or length was wrong: damaged on the line), 'resync' (bytes skipped to the next start marker),
    'unknown_id' (a whole frame of a message this dialect lacks), 'other'."""
    reason = str(getattr(msg, "reason", ""))
    if reason.startswith("Bad prefix"):
        return "resync"
    if "unknown MAVLink message ID" in reason:
        return "unknown_id"
    if "CRC" in reason or "incompat_flags" in reason or "length" in reason or "unpack" in reason.lower():
        return "crc"
    return "other"


def _parse(mav, data: bytes, counts: dict | None = None) -> list:
    _reset(mav)
    try:
        msgs = mav.parse_buffer(data) or []
    except Exception:            # pymavlink raises on some malformed input even when robust
        if counts is not None:
            counts["crc"] = counts.get("crc", 0) + 1
        return []
    out = []
    for m in msgs:
        if m.get_type() == "BAD_DATA":
            if counts is not None:
                k = bad_data_kind(m)
                counts[k] = counts.get(k, 0) + 1
        else:
            out.append(m)
    return out


def robust(mav):
    """`mav` (a pymavlink MAVLink object) parsing robustly: bad bytes become BAD_DATA, no raise."""
    mav.robust_parsing = True
    return mav


class Parser:
    """Whole datagrams in, valid messages out (BAD_DATA and undecodable frames dropped)."""

    def __init__(self, mav=None):
        self.mav = robust(mav if mav is not None else dialect.MAVLink(None))

    def parse(self, data: bytes) -> list:
        return _parse(self.mav, data)


def encoder(sysid: int, compid: int):
    """A MAVLink object that packs messages as (sysid, compid) and writes nowhere."""
    return dialect.MAVLink(None, srcSystem=sysid, srcComponent=compid)


def start_signing(mav, key: bytes, link_id: int, timestamp: int | None = None) -> None:
    """Frames packed by `mav` are signed with `key` from now on (timestamp: 10 us units since
    2015, default now)."""
    s = mav.signing
    s.secret_key, s.sign_outgoing, s.link_id = bytes(key), True, int(link_id) & 0xFF
    s.timestamp = signing.now_timestamp() if timestamp is None else int(timestamp)


def check_signatures(mav, verifier: signing.Verifier, require: bool) -> None:
    """Signed frames `mav` decodes are checked by `verifier` (hash first, then replay); unsigned
    or failing frames come out as BAD_DATA when `require`, else are accepted."""
    s = mav.signing
    if s.secret_key is None:
        s.secret_key = verifier.key

    def check_signature(self, msgbuf, src_system, src_component) -> bool:
        ok = verifier.check(msgbuf, src_system, src_component, clock=self.signing.timestamp) is None
        if ok:
            lo, hi = self.mav_sign_unpacker.unpack(msgbuf[-12:-6])
            self.signing.timestamp = max(self.signing.timestamp, lo + (hi << 32))
        return ok

    s.allow_unsigned_callback = lambda _mav, _msg_id: not require
    mav.check_signature = types.MethodType(check_signature, mav)


def signing_counts(mav) -> dict:
    s = mav.signing
    return {"good": s.goodsig_count, "bad_or_replayed": s.badsig_count, "unsigned_accepted": s.unsigned_count,
            "rejected": s.reject_count}


class _PeerWriter:
    """One peer's sendto (mavudp.write's bookkeeping of many clients is not needed once locked)."""

    def __init__(self, sock, addr):
        self.sock, self.addr = sock, addr

    def write(self, buf) -> None:
        try:
            self.sock.sendto(buf, self.addr)
        except OSError:
            pass                         # as mavudp.write: a send error is not the caller's


class _SerialWriter:
    """Frames to a serial port without ever blocking the caller: a frame is written whole if the
    port's output queue (TIOCOUTQ) stays within `limit` bytes with it, else dropped and counted
    (the queue is the line's latency: at 57600 baud 4 KB is 0.7 s of setpoints)."""

    def __init__(self, fd: int, limit: int):
        self.fd, self.limit = fd, int(limit)
        self.dropped_frames = self.dropped_bytes = 0
        self._pending = b""
        os.set_blocking(fd, False)

    def queued(self) -> int:
        try:
            return struct.unpack("i", fcntl.ioctl(self.fd, termios.TIOCOUTQ, b"\0\0\0\0"))[0] + len(self._pending)
        except OSError:
            return len(self._pending)

    def write(self, buf) -> None:
        buf = bytes(buf)
        if self.queued() + len(buf) > self.limit:
            self.dropped_frames += 1
            self.dropped_bytes += len(buf)
            return
        data = self._pending + buf
        try:
            n = os.write(self.fd, data)
        except BlockingIOError:
            n = 0
        except OSError:
            self.dropped_frames += 1
            self.dropped_bytes += len(buf)
            self._pending = b""
            return
        self._pending = data[n:]        # a partial write finishes before the next frame


class Connection:
    """A mavutil connection (udpin/udpout/tcp/serial device string) speaking this dialect."""

    def __init__(self, device: str, *, baud: int = 57600, source_system: int = 255,
                 source_component: int = 0, serial_queue_s: float = 0.05):
        self.conn = mavutil.mavlink_connection(device, baud=baud, source_system=source_system,
                                               source_component=source_component, autoreconnect=False,
                                               dialect="common")
        attach(self.conn)
        self.mav = self.conn.mav            # encoder + decoder: mav.<message>_send(...)
        c = self.conn
        self._udp = isinstance(c, mavutil.mavudp)
        self._sock = c.port if self._udp else None
        self.locked = None                  # the peer address once lock_peer() was called
        self.last_addr = None
        self.dropped = 0                    # datagrams from other addresses after the lock
        self.verifier: signing.Verifier | None = None
        self.line_errors: dict[str, int] = {}   # BAD_DATA by bad_data_kind
        self.serial_writer: _SerialWriter | None = None
        if isinstance(c, mavutil.mavserial) and c.fd is not None:
            # the queue bound: serial_queue_s of line time (10 bits a byte), at least two frames
            self.serial_writer = _SerialWriter(c.fd, max(600, int(serial_queue_s * int(baud) / 10)))
            self.mav.file = self.serial_writer

    # -- socket ----------------------------------------------------------------------------------
    def fileno(self) -> int:
        return self.conn.fd

    @property
    def local_port(self) -> int:
        if self._sock is None:
            raise ValueError("not a UDP connection")
        return int(self._sock.getsockname()[1])

    def set_receive_buffer(self, nbytes: int) -> None:
        if self._sock is not None:
            self._sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, int(nbytes))

    def close(self) -> None:
        try:
            self.conn.close()
        except OSError:
            pass

    # -- receive ---------------------------------------------------------------------------------
    def recv_messages(self) -> list | None:
        """The messages of one datagram (UDP) or the next message (other links); None when nothing
        is waiting. BAD_DATA is dropped."""
        if not self._udp:
            m = self.conn.recv_msg()
            if m is None:
                return None
            if m.get_type() == "BAD_DATA":
                k = bad_data_kind(m)
                self.line_errors[k] = self.line_errors.get(k, 0) + 1
                return []
            return [m]
        try:
            data, addr = self._sock.recvfrom(UDP_MAX)
        except (BlockingIOError, InterruptedError):
            return None
        except OSError as e:
            if e.errno in (errno.EAGAIN, errno.EWOULDBLOCK, errno.ECONNREFUSED):
                return None
            raise
        if self.locked is not None and addr != self.locked:
            self.dropped += 1
            return []
        if addr != self.last_addr:
            self._new_peer(addr)
        return _parse(self.mav, data, self.line_errors)

    def _new_peer(self, addr) -> None:
        """mavutil's own bookkeeping of whom to send to (udpin: every sender; broadcast: the last)."""
        self.last_addr = addr
        c = self.conn
        if c.udp_server:
            c.clients.add(addr)
            c.clients_last_alive[addr] = time.time()
        elif c.broadcast:
            c.last_address = addr

    def lock_peer(self) -> None:
        """The address last heard from becomes the only peer (called on the autopilot's HEARTBEAT)."""
        if not self._udp or self.locked is not None or self.last_addr is None:
            return
        self.locked = self.last_addr
        c = self.conn
        if c.udp_server:
            c.clients = {self.locked}
            c.clients_last_alive = {self.locked: time.time()}
        self.mav.file = _PeerWriter(self._sock, self.locked)     # what mav.<msg>_send writes to

    # -- signing ---------------------------------------------------------------------------------
    def setup_signing(self, key: bytes, require: bool, link_id: int) -> None:
        """Sign what we send; check what we receive (mavlink_px4.signing: hash first)."""
        start_signing(self.mav, key, link_id)
        self.verifier = signing.Verifier(key)
        check_signatures(self.mav, self.verifier, require)

    def signing_counts(self) -> dict:
        return signing_counts(self.mav)

    def byte_counts(self) -> tuple[int, int]:
        """(bytes received, bytes sent) through pymavlink's codec."""
        return int(self.mav.total_bytes_received), int(self.mav.total_bytes_sent)
