"""MAVLink 2 signing for the simulator (docs/ROBUSTNESS.md).

Outgoing: pymavlink signs (`mav.signing`). Incoming: verified here, not by pymavlink, because
pymavlink 2.4.50's `check_signature` records a stream's timestamp BEFORE it checks the hash, so a
forged frame with a huge timestamp would make every later genuine frame look replayed. Order here:
signature first, then the timestamp (must be newer than the stream's last, and a new stream at
most one minute older than our own clock), then the stream's timestamp is updated.
The key file format and permission rule are the companion's (`offboard/link/signing.py`): 32 raw
bytes, or 64 hex digits; the file must not be readable/writable by group or others.
"""
from __future__ import annotations

import hashlib
import os
import stat
import struct
import time

EPOCH_2015 = 1420070400
NEW_STREAM_WINDOW = 6000 * 1000       # 1 minute in 10 us units (as pymavlink)


class KeyFileError(ValueError):
    pass


def load_key(path: str) -> bytes:
    """32-byte key from FILE; refuse a file readable or writable by group/others."""
    try:
        st = os.stat(path)
    except OSError as exc:
        raise KeyFileError(f"{path}: cannot read the signing key: {exc.strerror}") from None
    mode = stat.S_IMODE(st.st_mode)
    if mode & 0o077:
        raise KeyFileError(f"{path}: signing key file has mode {mode:04o}: it must not be accessible "
                           f"by group or others (chmod 600 {path})")
    with open(path, "rb") as fh:
        raw = fh.read(200)
    text = raw.strip()
    if len(raw) == 32:
        return raw
    try:
        if len(text) == 64:
            return bytes.fromhex(text.decode("ascii"))
    except (UnicodeDecodeError, ValueError):
        pass
    raise KeyFileError(f"{path}: a signing key must be 32 raw bytes or 64 hex digits, got {len(raw)} bytes")


def now_timestamp() -> int:
    """MAVLink signing timestamp: 10 us units since 2015-01-01."""
    return int(max(0.0, time.time() - EPOCH_2015) * 100 * 1000)


def setup_outgoing(mav, key: bytes, link_id: int) -> None:
    mav.signing.secret_key = key
    mav.signing.sign_outgoing = True
    mav.signing.link_id = int(link_id) & 0xFF
    mav.signing.timestamp = now_timestamp()


UNSIGNED, BAD_SIGNATURE, REPLAYED = "unsigned", "bad_signature", "replayed"


class Verifier:
    def __init__(self, key: bytes):
        self.key = bytes(key)
        self.streams: dict[tuple, int] = {}
        self.counts = {UNSIGNED: 0, BAD_SIGNATURE: 0, REPLAYED: 0, "accepted": 0}

    def check(self, msg) -> str | None:
        """None if `msg` is correctly signed and new, else the reason (counted)."""
        reason = self._check(bytes(msg.get_msgbuf()), msg.get_srcSystem(), msg.get_srcComponent())
        self.counts[reason or "accepted"] += 1
        return reason

    def _check(self, buf: bytes, sysid: int, compid: int) -> str | None:
        if len(buf) < 12 + 13 or buf[0] != 0xFD or not (buf[2] & 0x01):
            return UNSIGNED
        sig = hashlib.sha256(self.key + buf[:-6]).digest()[:6]
        if sig != buf[-6:]:
            return BAD_SIGNATURE
        link_id = buf[-13]
        lo, hi = struct.unpack("<IH", buf[-12:-6])
        ts = lo + (hi << 32)
        key = (link_id, sysid, compid)
        last = self.streams.get(key)
        if last is not None:
            if ts <= last:
                return REPLAYED
        elif ts + NEW_STREAM_WINDOW < now_timestamp():
            return REPLAYED
        self.streams[key] = ts
        return None
