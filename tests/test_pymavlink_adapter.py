"""pymavlink's internals are touched in one module only (mavlink_px4/adapter.py), and the
adapter's pieces do what the link and the simulator rely on: peer lock, clean-state datagram
parsing, hash-first signature checks (real sockets, pymavlink's codec)."""
from __future__ import annotations

import ast
import os
import random
import socket
import time
from pathlib import Path

import pytest

from mavlink_px4 import adapter, dialect, signing

ROOT = Path(__file__).resolve().parents[1]
ADAPTER = ROOT / "mavlink_px4" / "adapter.py"
GENERATED = {ROOT / "mavlink_px4" / "dialect.py"}
SCANNED = ("offboard", "sim", "mavlink_px4", "benchmarks", "tests", "scripts")

# Attributes of pymavlink objects that are not its API: mavudp's socket and peer bookkeeping,
# the parser's buffer state, the signing state and its check, the encoder's ids.
PRIVATE = {"clients", "clients_last_alive", "udp_server", "last_address", "check_signature",
           "mav_sign_unpacker", "stream_timestamps", "buf_index", "expected_length",
           "have_prefix_error", "robust_parsing", "secret_key", "sign_outgoing",
           "allow_unsigned_callback", "goodsig_count", "badsig_count", "unsigned_count",
           "reject_count", "srcSystem", "srcComponent", "fd", "signing"}
# Methods pymavlink objects get replaced by (monkey-patching) and mavudp's socket attribute.
REPLACED = {"recv", "recv_msg", "write", "mav", "check_signature"}


def _hits(path: Path) -> list[str]:
    tree = ast.parse(path.read_text(), str(path))
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute):
            if node.attr in PRIVATE:
                out.append(f"{path.relative_to(ROOT)}:{node.lineno}: .{node.attr}")
            elif isinstance(node.value, ast.Attribute) and node.value.attr == "port" \
                    and node.attr in ("recvfrom", "getsockname", "setsockopt", "sendto"):
                out.append(f"{path.relative_to(ROOT)}:{node.lineno}: .port.{node.attr} (mavudp's socket)")
        if isinstance(node, (ast.Assign, ast.AugAssign)):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            for t in targets:
                if isinstance(t, ast.Attribute) and t.attr in REPLACED and not (
                        isinstance(t.value, ast.Name) and t.value.id == "self"):
                    out.append(f"{path.relative_to(ROOT)}:{node.lineno}: assigns .{t.attr}")
    return out


def test_only_the_adapter_touches_pymavlink_internals():
    files = [p for d in SCANNED for p in sorted((ROOT / d).rglob("*.py"))
             if p != ADAPTER and p not in GENERATED and ".venv" not in p.parts]
    assert len(files) > 100
    hits = [h for p in files for h in _hits(p)]
    assert not hits, "pymavlink internals outside mavlink_px4/adapter.py:\n" + "\n".join(hits)


def test_the_scan_sees_what_it_looks_for(tmp_path):
    """The scanner finds each kind of use (so the test above cannot pass by seeing nothing)."""
    bad = tmp_path / "bad.py"
    bad.write_text("conn.recv = f\nconn.clients = {a}\nconn.port.recvfrom(9)\np.buf_index = 0\n"
                   "mav.signing.secret_key = k\nx = m.mav.srcSystem\n")
    global ROOT
    root, ROOT = ROOT, tmp_path
    try:
        hits = _hits(bad)
    finally:
        ROOT = root
    assert len(hits) >= 7, hits


def test_pymavlink_version_is_in_the_pinned_range():
    import tomllib
    from importlib.metadata import version
    deps = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["dependencies"]
    (spec,) = [d for d in deps if d.startswith("pymavlink")]
    assert "<" in spec and ">=" in spec, spec          # a range, not an open floor
    lo = spec.split(">=")[1].split(",")[0].strip()
    hi = spec.split("<")[1].strip()
    v = tuple(int(x) for x in version("pymavlink").split(".")[:3])
    assert tuple(int(x) for x in lo.split(".")) <= v < tuple(int(x) for x in hi.split(".")), (spec, v)


def _udp():
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    return s


def _wait_msgs(conn, n=1, timeout_s=3.0):
    out, end = [], time.monotonic() + timeout_s
    while len(out) < n and time.monotonic() < end:
        got = conn.recv_messages()
        if got is None:
            time.sleep(0.001)
            continue
        out += got
    return out


def test_peer_lock_drops_other_senders_and_answers_only_the_peer():
    conn = adapter.Connection("udpin:127.0.0.1:0", source_system=1, source_component=191)
    a, b = _udp(), _udp()
    enc = adapter.encoder(1, 1)
    try:
        dst = ("127.0.0.1", conn.local_port)
        hb = dialect.MAVLink_heartbeat_message(2, 12, 0, 0, 3, 3).pack(enc)
        a.sendto(hb, dst)
        assert [m.get_type() for m in _wait_msgs(conn)] == ["HEARTBEAT"]
        conn.lock_peer()
        b.sendto(hb, dst)
        a.sendto(hb, dst)
        assert [m.get_type() for m in _wait_msgs(conn)] == ["HEARTBEAT"]
        assert conn.dropped == 1
        conn.mav.heartbeat_send(18, 8, 0, 0, 4)       # goes to the locked peer only
        a.settimeout(2.0)
        assert dialect.MAVLink(None).parse_buffer(a.recv(65535))[0].get_type() == "HEARTBEAT"
        b.setblocking(False)
        with pytest.raises(BlockingIOError):
            b.recv(65535)
    finally:
        conn.close()
        a.close()
        b.close()


def test_parser_state_is_clean_for_each_datagram():
    enc, p = adapter.encoder(1, 1), adapter.Parser()
    good = dialect.MAVLink_heartbeat_message(2, 12, 0, 0, 3, 3).pack(enc)
    assert p.parse(good[:7]) == []                    # truncated: nothing, and nothing kept
    assert [m.get_type() for m in p.parse(good)] == ["HEARTBEAT"]
    junk = random.Random(7).randbytes(40) + b"\xfd" + random.Random(8).randbytes(30)   # a false start
    assert p.parse(junk) == []                        # garbage never raises, never decodes
    assert [m.get_type() for m in p.parse(good + good)] == ["HEARTBEAT", "HEARTBEAT"]


def test_incoming_signatures_are_checked_hash_first():
    """A forged frame with a huge timestamp must not lock the genuine stream out (pymavlink
    2.4.50 records the timestamp before checking the hash)."""
    key = os.urandom(32)
    rx = adapter.encoder(1, 191)
    v = signing.Verifier(key)
    adapter.start_signing(rx, key, 3)
    adapter.check_signatures(rx, v, require=True)
    genuine, forger = adapter.encoder(1, 1), adapter.encoder(1, 1)
    adapter.start_signing(genuine, key, 1)
    adapter.start_signing(forger, os.urandom(32), 1, timestamp=signing.now_timestamp() + 10**12)
    msg = dialect.MAVLink_heartbeat_message(2, 12, 0, 0, 3, 3)
    p = adapter.Parser(rx)
    assert p.parse(msg.pack(forger)) == []
    assert [m.get_type() for m in p.parse(msg.pack(genuine))] == ["HEARTBEAT"]
    replay = msg.pack(genuine)
    assert len(p.parse(replay)) == 1 and p.parse(replay) == []          # the same frame twice
    plain = msg.pack(adapter.encoder(1, 1))
    assert p.parse(plain) == []                                          # required: unsigned dropped
    assert v.counts == {"unsigned": 0, "bad_signature": 1, "replayed": 1, "accepted": 2}
    assert adapter.signing_counts(rx)["rejected"] >= 2
