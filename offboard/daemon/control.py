"""The daemon's control interface: JSON lines over a localhost TCP or a Unix socket.

Request, one line:  {"cmd": "goto", "goal": [x, y, z]}   (map frame)
                    {"cmd": "hold"} | {"cmd": "status"} | {"cmd": "reload_map"}
Reply, one line:    {"ok": true, ...} or {"ok": false, "error": "..."}
Addresses: tcp://127.0.0.1:PORT (port 0: any free one) or unix:///path/to/socket.
"""
from __future__ import annotations

import json
import os
import queue
import socket
import threading
from pathlib import Path


class ControlError(Exception):
    pass


def default_address() -> str:
    base = os.environ.get("XDG_RUNTIME_DIR") or "/tmp"
    return os.environ.get("OFFBOARD_CONTROL") or f"unix://{base}/offboard-{os.getuid()}.sock"


def parse_address(addr: str) -> tuple[int, object]:
    """(family, sockaddr) for tcp://HOST:PORT or unix:///PATH."""
    if addr.startswith("unix://"):
        return socket.AF_UNIX, addr[len("unix://"):]
    if addr.startswith("tcp://"):
        host, sep, port = addr[len("tcp://"):].rpartition(":")
        if sep and port.isdigit():
            return socket.AF_INET, (host or "127.0.0.1", int(port))
    raise ControlError(f"control address {addr!r}: expected tcp://HOST:PORT or unix:///PATH")


class ControlServer:
    """Accepts clients on a thread; each request becomes (request, reply_queue) on `requests`."""

    def __init__(self, addr: str):
        family, sockaddr = parse_address(addr)
        self.family, self.requests = family, queue.Queue()
        self.sock = socket.socket(family, socket.SOCK_STREAM)
        if family == socket.AF_UNIX:
            p = Path(sockaddr)
            if p.exists():
                p.unlink()      # stale socket of a previous daemon
            self.path = str(p)
        else:
            self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            self.path = None
        self.sock.bind(sockaddr)
        self.sock.listen(8)
        self.sock.settimeout(0.2)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._serve, daemon=True)

    @property
    def address(self) -> str:
        if self.family == socket.AF_UNIX:
            return f"unix://{self.path}"
        host, port = self.sock.getsockname()[:2]
        return f"tcp://{host}:{port}"

    def start(self) -> "ControlServer":
        self._thread.start()
        return self

    def close(self) -> None:
        self._stop.set()
        self._thread.join(2.0)
        self.sock.close()
        if self.path:
            Path(self.path).unlink(missing_ok=True)

    def _serve(self) -> None:
        while not self._stop.is_set():
            try:
                conn, _ = self.sock.accept()
            except (socket.timeout, OSError):
                continue
            threading.Thread(target=self._client, args=(conn,), daemon=True).start()

    def _client(self, conn: socket.socket) -> None:
        conn.settimeout(10.0)
        with conn, conn.makefile("rwb") as fh:
            for line in fh:
                try:
                    req = json.loads(line)
                    if not isinstance(req, dict) or not isinstance(req.get("cmd"), str):
                        raise ValueError("a request is a JSON object with a string 'cmd'")
                except ValueError as exc:
                    reply = {"ok": False, "error": f"bad request: {exc}"}
                else:
                    q: queue.Queue = queue.Queue()
                    self.requests.put((req, q))
                    try:
                        reply = q.get(timeout=10.0)
                    except queue.Empty:
                        reply = {"ok": False, "error": "daemon busy"}
                fh.write((json.dumps(reply, default=str) + "\n").encode())
                fh.flush()


def request(addr: str, req: dict, timeout_s: float = 5.0) -> dict:
    """Send one request, return the reply; ControlError if the daemon cannot be reached."""
    family, sockaddr = parse_address(addr)
    try:
        with socket.socket(family, socket.SOCK_STREAM) as s:
            s.settimeout(timeout_s)
            s.connect(sockaddr)
            s.sendall((json.dumps(req) + "\n").encode())
            with s.makefile("rb") as fh:
                line = fh.readline()
    except OSError as exc:
        raise ControlError(f"cannot reach the daemon at {addr}: {exc.strerror or exc}") from None
    try:
        return json.loads(line)
    except ValueError:
        raise ControlError(f"the daemon at {addr} gave no valid reply") from None
