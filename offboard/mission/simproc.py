"""The bundled simulator as a subprocess on free loopback ports (CONTRACTS.md, "Simulator CLI").

`python -m sim ...` prints one JSON line {"ready": ...} when it listens and one JSON summary line
when it exits. The companion never imports the simulator.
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


class SimError(Exception):
    pass


def free_udp_port(host: str = "127.0.0.1") -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind((host, 0))
        return int(s.getsockname()[1])


class SimProcess:
    def __init__(self, *, api_port: int, map_path: str, vehicle: str, start_map, lockstep: bool,
                 airborne: bool = False, truth_log: str | None = None, params: list[str] = (),
                 gcs_port: int | None = None, extra_args: list[str] = ()):
        self.api_port = api_port
        self.api_listen = free_udp_port()
        self.gcs_port = gcs_port or free_udp_port()
        self.gcs_listen = free_udp_port()
        args = [sys.executable, "-m", "sim", "--host", "127.0.0.1",
                "--api-port", str(api_port), "--api-listen", str(self.api_listen),
                "--gcs-port", str(self.gcs_port), "--gcs-listen", str(self.gcs_listen),
                "--map", str(map_path), "--vehicle", str(vehicle),
                "--start", *(f"{float(x):g}" for x in start_map)]
        args += ["--lockstep"] if lockstep else []
        args += ["--airborne"] if airborne else []
        args += ["--truth-log", str(truth_log)] if truth_log else []
        for p in params:
            args += ["--param", p]
        args += [str(x) for x in extra_args]
        self.args = args
        self.proc: subprocess.Popen | None = None
        self.ready: dict | None = None
        self.summary: dict | None = None
        self._lines: list[str] = []
        self._stderr: list[str] = []

    def start(self, timeout_s: float = 20.0) -> "SimProcess":
        self.proc = subprocess.Popen(self.args, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                     text=True, start_new_session=True)
        threading.Thread(target=self._read, args=(self.proc.stdout, self._lines), daemon=True).start()
        threading.Thread(target=self._read, args=(self.proc.stderr, self._stderr), daemon=True).start()
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            for line in list(self._lines):
                doc = _json(line)
                if doc is not None and _is_ready(doc):
                    self.ready = doc
                    return self
            if self.proc.poll() is not None:
                break
            time.sleep(0.02)
        err = "".join(self._stderr[-5:]).strip()
        self.stop()
        raise SimError(f"simulator did not become ready within {timeout_s:g} s" + (f": {err}" if err else ""))

    @staticmethod
    def _read(stream, sink: list[str]) -> None:
        for line in stream:
            sink.append(line)

    def stop(self, timeout_s: float = 10.0) -> dict | None:
        """SIGINT, then SIGKILL if needed; returns the summary line if the simulator printed one."""
        p = self.proc
        if p is None:
            return self.summary
        if p.poll() is None:
            try:
                os.killpg(p.pid, signal.SIGINT)
                p.wait(timeout_s)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait(5)
            except ProcessLookupError:
                pass
        time.sleep(0.05)
        for line in reversed(self._lines):
            doc = _json(line)
            if doc is not None and not _is_ready(doc):
                self.summary = doc
                break
        self.proc = None
        return self.summary


def _is_ready(doc: dict) -> bool:
    return doc.get("event") == "ready" or "ready" in doc


def _json(line: str):
    try:
        doc = json.loads(line)
    except ValueError:
        return None
    return doc if isinstance(doc, dict) else None
