"""`offboard daemon --view 0` flying the bundled simulator: the page served on 127.0.0.1 only, the
port in the ready line, and in Chromium the marker moves as the vehicle flies."""
from __future__ import annotations

import http.client
import json
from pathlib import Path

import numpy as np

from tests.companion.harness import CONFIGS, Sim, companion, free_udp_port

VEHICLE = CONFIGS / "vehicles" / "paper_quadrotor.yaml"
FOREST = CONFIGS / "maps" / "forest.yaml"


def _listening_addresses(port: int) -> set[str]:
    """Local addresses of TCP sockets listening on `port` (Linux /proc/net/tcp, tcp6)."""
    found = set()
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        p = Path(table)
        if not p.exists():
            continue
        for line in p.read_text().splitlines()[1:]:
            f = line.split()
            addr, lport = f[1].rsplit(":", 1)
            if int(lport, 16) == port and f[3] == "0A":     # 0A: LISTEN
                found.add(addr)
    return found


def _get(port: int, path: str, host: str | None = None) -> tuple[int, bytes]:
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=10)
    try:
        c.putrequest("GET", path, skip_host=host is not None)
        if host is not None:
            c.putheader("Host", host)
        c.endheaders()
        r = c.getresponse()
        return r.status, r.read()
    finally:
        c.close()


def _goto(control: str, *goal) -> dict:
    c = companion("goto", *goal, "--control", control)
    try:
        c.wait(15)
    finally:
        c.kill()
    return json.loads(c.out[-1])


def test_live_view_marker_moves(tmp_path, chromium_page):
    sim = Sim(tmp_path, FOREST, VEHICLE, [-20, -20, 1], lockstep=True)
    d = None
    try:
        d = companion("daemon", "--connect", sim.connect, "--map", FOREST, "--vehicle", VEHICLE,
                      "--start", -20, -20, 1, "--control", "tcp://127.0.0.1:0", "--lockstep", "--view", "0")
        ready = d.wait_line(lambda x: x.get("event") == "ready", 60)
        port = ready["view_port"]
        assert ready["view"] == f"http://127.0.0.1:{port}/" and port > 0
        assert _listening_addresses(port) == {"0100007F"}, "the view must listen on 127.0.0.1 only"
        status, body = _get(port, "/", host="attacker.example:80")
        assert status == 403                         # a rebound name is not served
        status, body = _get(port, "/samples.json")
        assert status == 200 and json.loads(body) == []

        page = chromium_page
        page.goto(ready["view"])
        page.wait_for_selector("body[data-ready='1']", timeout=90_000)
        assert "live" in page.inner_text("#title")
        assert page.evaluate("window.replay.marker()") is None          # nothing flown yet
        assert _goto(ready["control"], -14, -20, 3)["ok"]
        page.wait_for_function("() => window.replay.marker() !== null", timeout=60_000)
        first = np.array(page.evaluate("window.replay.marker()"))
        page.wait_for_function("(p) => { const m = window.replay.marker();"
                               " return m && Math.hypot(m[0]-p[0], m[1]-p[1], m[2]-p[2]) > 1.0; }",
                               arg=first.tolist(), timeout=90_000)
        moved = np.array(page.evaluate("window.replay.marker()"))
        # the marker is where the daemon's own samples put the vehicle (same stream, served separately)
        status, body = _get(port, "/samples.json")
        rows = json.loads(body)
        xyz = np.array([[r["x"], r["y"], r["z"]] for r in rows])
        assert np.min(np.linalg.norm(xyz - moved, axis=1)) < 1e-6
        assert rows[-1]["goal"] == [-14.0, -20.0, 3.0] and rows[-1]["mode"] == "OFFBOARD"
        assert all(b["t"] > a["t"] for a, b in zip(rows, rows[1:]))
        assert page.errors == []
    finally:
        if d is not None:
            d.stop()
            d.kill()
        sim.stop()
        sim.proc.kill()
    assert d.p.returncode == 0, "".join(d.err[-10:])
    assert "Traceback" not in "".join(d.err)


def test_view_port_in_use_is_refused(tmp_path):
    """A taken port: one clear line, exit 2, before any link is opened."""
    import socket
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen(1)
        taken = s.getsockname()[1]
        d = companion("daemon", "--connect", f"udpin://127.0.0.1:{free_udp_port()}", "--map", FOREST,
                      "--control", "tcp://127.0.0.1:0", "--view", taken)
        try:
            rc = d.wait(30)
        finally:
            d.kill()
    err = "".join(d.err)
    assert rc == 2 and f"--view {taken}" in err and "Traceback" not in err, err
    assert not any('"ready"' in line for line in d.err)


def test_view_port_not_a_number():
    d = companion("daemon", "--connect", f"udpin://127.0.0.1:{free_udp_port()}", "--map", FOREST, "--view", "http")
    try:
        rc = d.wait(30)
    finally:
        d.kill()
    assert rc == 2 and "--view" in "".join(d.err) and "Traceback" not in "".join(d.err)
