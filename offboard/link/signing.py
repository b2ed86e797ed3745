"""MAVLink 2 signing for the companion's pymavlink link (docs/ROBUSTNESS.md).

Key file: 32 raw bytes or 64 hex digits, not accessible by group or others (else refused, exit 2).
`--require-signing`: unsigned, wrongly signed or replayed telemetry is dropped (pymavlink returns
it as BAD_DATA, which the link ignores) and counted. MAVSDK 4 has no signing: refused.
pymavlink 2.4.50's `check_signature` records a stream's timestamp before checking the hash (a
forged frame with a huge timestamp would lock the genuine stream out): `install` replaces it on
this connection with one that checks the hash first.
"""
from __future__ import annotations

import hashlib
import os
import stat
import time
import types

EPOCH_2015 = 1420070400
COMPANION_LINK_ID = 3


class SigningError(ValueError):
    pass


def load_key(path: str) -> bytes:
    try:
        st = os.stat(path)
    except OSError as exc:
        raise SigningError(f"{path}: cannot read the signing key: {exc.strerror}") from None
    mode = stat.S_IMODE(st.st_mode)
    if mode & 0o077:
        raise SigningError(f"{path}: signing key file has mode {mode:04o}: it must not be accessible "
                           f"by group or others (chmod 600 {path})")
    with open(path, "rb") as fh:
        raw = fh.read(200)
    if len(raw) == 32:
        return raw
    text = raw.strip()
    try:
        if len(text) == 64:
            return bytes.fromhex(text.decode("ascii"))
    except (UnicodeDecodeError, ValueError):
        pass
    raise SigningError(f"{path}: a signing key must be 32 raw bytes or 64 hex digits, got {len(raw)} bytes")


def backend_error(backend: str, key_file) -> str | None:
    if key_file and backend == "mavsdk":
        return ("--backend mavsdk cannot be used on a signed link (MAVSDK 4 has no MAVLink 2 "
                "signing); use --backend pymavlink with --signing-key")
    return None


def _check_signature(self, msgbuf, srcSystem, srcComponent) -> bool:
    """pymavlink's check, with the hash verified BEFORE the stream's timestamp is recorded."""
    h = hashlib.sha256()
    h.update(self.signing.secret_key)
    h.update(msgbuf[:-6])
    if h.digest()[:6] != bytes(msgbuf[-6:]):
        return False
    lo, hi = self.mav_sign_unpacker.unpack(msgbuf[-12:-6])
    ts = lo + (hi << 32)
    key = (msgbuf[-13], srcSystem, srcComponent)
    last = self.signing.stream_timestamps.get(key)
    if last is not None and ts <= last:
        return False
    if last is None and ts + 6000 * 1000 < self.signing.timestamp:
        return False
    self.signing.stream_timestamps[key] = ts
    self.signing.timestamp = max(self.signing.timestamp, ts)
    return True


def install(conn, key: bytes, require: bool) -> None:
    """Sign outgoing frames; accept unsigned ones only when not `require`d."""
    conn.setup_signing(key, sign_outgoing=True, link_id=COMPANION_LINK_ID,
                       allow_unsigned_callback=(lambda mav, msg_id: not require),
                       initial_timestamp=int(max(0.0, time.time() - EPOCH_2015) * 100 * 1000))
    conn.mav.check_signature = types.MethodType(_check_signature, conn.mav)


def stats(conn) -> dict:
    s = conn.mav.signing
    return {"good": s.goodsig_count, "bad_or_replayed": s.badsig_count, "unsigned_accepted": s.unsigned_count,
            "rejected": s.reject_count}


def link_kwargs(a) -> dict:
    """From the parsed CLI (--signing-key, --require-signing, --backend): the link's keyword
    arguments. Raises SigningError (a bad key file, MAVSDK on a signed link)."""
    key_file = getattr(a, "signing_key", None)
    if getattr(a, "require_signing", False) and not key_file:
        raise SigningError("--require-signing needs --signing-key FILE")
    err = backend_error(getattr(a, "backend", "pymavlink"), key_file)
    if err:
        raise SigningError(err)
    if not key_file:
        return {}
    return {"signing_key": load_key(key_file), "require_signing": bool(getattr(a, "require_signing", False))}


def sim_args(a) -> list:
    """The bundled simulator's signing flags (it signs with the same key, and requires it too)."""
    key_file = getattr(a, "signing_key", None)
    if not key_file:
        return []
    return ["--signing-key", str(key_file)] + (["--require-signing"] if getattr(a, "require_signing", False) else [])
