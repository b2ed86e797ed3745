"""The bundled simulator as a subprocess on free loopback ports (CONTRACTS.md, "Simulator CLI"):
the one launcher (`offboard fly`, the benchmarks, the batch runner and every test harness).

`python -m sim ...` prints one JSON line {"event": "ready", ...} when it listens and one
{"event": "exit", ...} summary when it exits. The companion never imports the simulator.
Every wait is bounded; `stop()` ends the process group (SIGINT, then SIGKILL).
"""
from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import threading
import time

FORBIDDEN_PORTS = {14540, 14550, 14580, 18570, 19410}     # PX4's defaults: never in tests


class SimError(Exception):
    pass


def free_udp_port(host: str = "127.0.0.1") -> int:
    """A free UDP port on `host` (never one of PX4's default ports)."""
    while True:
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            s.bind((host, 0))
            port = int(s.getsockname()[1])
        if port not in FORBIDDEN_PORTS:
            return port


def sim_args(*, api_port: int, map_path=None, vehicle=None, start_map=None, lockstep: bool = False,
             airborne: bool = False, truth_log=None, params=(), gcs_port: int | None = None,
             api_listen: int | None = None, gcs_listen: int | None = None, estimator: str | None = None,
             extra_args=()) -> list[str]:
    """The simulator's command-line flags (ports not given are picked free)."""
    args = ["--host", "127.0.0.1", "--api-port", str(api_port),
            "--api-listen", str(free_udp_port() if api_listen is None else api_listen),
            "--gcs-port", str(free_udp_port() if gcs_port is None else gcs_port),
            "--gcs-listen", str(free_udp_port() if gcs_listen is None else gcs_listen)]
    args += ["--map", str(map_path)] if map_path is not None else []
    args += ["--vehicle", str(vehicle)] if vehicle is not None else []
    args += ["--start", *(f"{float(x):g}" for x in start_map)] if start_map is not None else []
    args += ["--lockstep"] if lockstep else []
    args += ["--airborne"] if airborne else []
    args += ["--truth-log", str(truth_log)] if truth_log else []
    args += ["--estimator", estimator] if estimator else []
    for p in params:
        args += ["--param", str(p)]
    return args + [str(x) for x in extra_args]


def _json(line: str):
    try:
        doc = json.loads(line)
    except ValueError:
        return None
    return doc if isinstance(doc, dict) else None


class SimProcess:
    """`python -m sim` with `args` (raw flags), or with sim_args(**options)."""

    def __init__(self, args: list | None = None, **options):
        if args is None:
            args = sim_args(**options)
        # the simulator goes when this process does (a companion killed with -9 left it waiting)
        self.args = [sys.executable, "-m", "sim", *[str(a) for a in args], "--exit-with-parent"]
        self.proc: subprocess.Popen | None = None
        self.ready: dict | None = None
        self.summary: dict | None = None
        self.lines: list[str] = []          # stdout, as read
        self.stderr: list[str] = []
        self._readers: list[threading.Thread] = []
        self._news = threading.Condition()

    def _flag(self, name: str) -> str | None:
        a = self.args
        return a[a.index(name) + 1] if name in a[:-1] else None

    @property
    def api_port(self) -> int:
        return int(self._flag("--api-port"))

    @property
    def gcs_port(self) -> int:
        return int(self._flag("--gcs-port"))

    @property
    def api_listen(self) -> int:
        return int(self.ready["api_listen"]) if self.ready else int(self._flag("--api-listen"))

    @property
    def gcs_listen(self) -> int:
        return int(self.ready["gcs_listen"]) if self.ready else int(self._flag("--gcs-listen"))

    def start(self, timeout_s: float = 30.0) -> "SimProcess":
        env = dict(os.environ, PYTHONUNBUFFERED="1")
        self.proc = subprocess.Popen(self.args, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                     text=True, start_new_session=True, env=env)
        self._readers = [threading.Thread(target=self._read, args=(s, k), daemon=True)
                         for s, k in ((self.proc.stdout, self.lines), (self.proc.stderr, self.stderr))]
        for t in self._readers:
            t.start()
        try:
            self.ready = self.wait_json(lambda d: d.get("event") == "ready" or "ready" in d, timeout_s)
        except SimError as exc:
            self.stop()
            raise SimError(f"simulator did not become ready within {timeout_s:g} s: {exc}") from None
        return self

    def _read(self, stream, sink: list[str]) -> None:
        for line in stream:
            with self._news:
                sink.append(line)
                self._news.notify_all()
        with self._news:
            self._news.notify_all()

    def wait_json(self, pred, timeout_s: float) -> dict:
        """The first JSON line on stdout for which pred(doc) holds; SimError after timeout_s or
        when the process has exited and its output is read to the end without one."""
        end, seen = time.monotonic() + timeout_s, 0
        with self._news:
            while True:
                for line in self.lines[seen:]:
                    doc = _json(line)
                    if doc is not None and pred(doc):
                        return doc
                seen = len(self.lines)
                done = self.proc is None or (self.proc.poll() is not None and
                                             not any(t.is_alive() for t in self._readers))
                left = end - time.monotonic()
                if done or left <= 0:
                    break
                self._news.wait(min(left, 0.2))
        raise SimError(("exited" if done else "timed out") + "; stderr: " + "".join(self.stderr[-5:]).strip())

    def alive(self) -> bool:
        return self.proc is not None and self.proc.poll() is None

    def send_signal(self, sig) -> None:
        if self.alive():
            try:
                os.killpg(self.proc.pid, sig)
            except ProcessLookupError:
                pass

    def kill(self) -> None:
        """SIGKILL to the process group (no summary)."""
        p = self.proc
        if p is not None and p.poll() is None:
            self.send_signal(signal.SIGKILL)
            p.wait(5)

    def stop(self, timeout_s: float = 10.0, sig=signal.SIGINT) -> dict | None:
        """`sig` (SIGINT), then SIGKILL if needed; returns the exit summary if one was printed."""
        p = self.proc
        if p is None:
            return self.summary
        if p.poll() is None:
            self.send_signal(sig)
            try:
                p.wait(timeout_s)
            except subprocess.TimeoutExpired:
                self.kill()
        for t in self._readers:
            t.join(timeout=5.0)
        for line in reversed(self.lines):
            doc = _json(line)
            if doc is not None and doc.get("event") == "exit":
                self.summary = doc
                break
        return self.summary
