"""Link fault injection, per direction, seeded (docs/ROBUSTNESS.md).

A `FaultSpec` is parsed from `loss=0.1,burst=4,delay_ms=20,jitter_ms=10,dup=0.01,reorder=0.01`:
- `loss`: mean fraction of datagrams dropped. With `burst` > 1 (mean burst length, datagrams) the
  losses come in bursts from a two-state Gilbert-Elliott chain (Good: no loss, Bad: all lost;
  P(B->G) = 1/burst, P(G->B) = loss / (burst (1 - loss)), so the stationary loss rate is `loss`).
  Without `burst` (or burst <= 1) losses are independent (Bernoulli).
- `delay_ms` + `jitter_ms`: each datagram is delayed by delay + U(-jitter, +jitter) ms (>= 0).
  Real time: in wall time (datagrams held in a queue, released in release-time order, so jitter
  also reorders). Lockstep: see `Channel.sim_delay_s` (simulated-time actuation latency).
- `dup`: probability a datagram is delivered twice.
- `reorder`: probability a datagram is held back and delivered after the next one (or after
  `REORDER_HOLD_S` of wall time if no other datagram comes).
Outages (`Outage`): every datagram in both directions is dropped during [start, start + duration)
of wall seconds since the simulator started (real time: = simulated time to within a step).

One `random.Random(seed)` per channel (seed derived from `--fault-seed` and the direction/link
name), so a fault pattern is reproducible for a given sequence of datagrams.
"""
from __future__ import annotations

import heapq
import math
import random
import zlib
from dataclasses import dataclass

REORDER_HOLD_S = 0.05
MAX_QUEUE = 10000          # datagrams held at most (delay queue); beyond that they are dropped


class FaultError(ValueError):
    pass


@dataclass(frozen=True)
class FaultSpec:
    loss: float = 0.0
    burst: float = 1.0
    delay_ms: float = 0.0
    jitter_ms: float = 0.0
    dup: float = 0.0
    reorder: float = 0.0

    @property
    def active(self) -> bool:
        return any((self.loss, self.delay_ms, self.jitter_ms, self.dup, self.reorder))

    @property
    def has_delay(self) -> bool:
        return self.delay_ms > 0 or self.jitter_ms > 0


_KEYS = {"loss": (0.0, 1.0), "burst": (1.0, 1e6), "delay_ms": (0.0, 10000.0), "jitter_ms": (0.0, 10000.0),
         "dup": (0.0, 1.0), "reorder": (0.0, 1.0)}


def parse_spec(text: str, flag: str = "--fault-in") -> FaultSpec:
    """`key=value,...` -> FaultSpec; FaultError naming the flag, key and problem."""
    kw = {}
    for part in filter(None, (p.strip() for p in str(text).split(","))):
        key, sep, val = part.partition("=")
        key = key.strip()
        if not sep or key not in _KEYS:
            raise FaultError(f"{flag} {text!r}: {part!r}: expected KEY=VALUE with KEY in {', '.join(_KEYS)}")
        try:
            v = float(val)
        except ValueError:
            raise FaultError(f"{flag} {text!r}: {key}: {val!r} is not a number") from None
        lo, hi = _KEYS[key]
        if not (math.isfinite(v) and lo <= v <= hi):
            raise FaultError(f"{flag} {text!r}: {key}: {v:g} outside [{lo:g}, {hi:g}]")
        kw[key] = v
    if kw.get("loss", 0.0) >= 1.0 and kw.get("burst", 1.0) > 1.0:
        raise FaultError(f"{flag} {text!r}: loss=1 with bursts: use an outage")
    if kw.get("jitter_ms", 0.0) > 0 and kw.get("jitter_ms", 0.0) > kw.get("delay_ms", 0.0):
        pass  # allowed: negative samples are clamped to 0
    return FaultSpec(**kw)


@dataclass
class Outage:
    """[start_s, start_s + duration_s) of wall time since the simulator started, or with
    `after="offboard"` since the vehicle first entered OFFBOARD (`origin_s`, set then)."""
    start_s: float
    duration_s: float
    after: str | None = None
    origin_s: float | None = None

    def covers(self, t: float) -> bool:
        if self.after is not None:
            if self.origin_s is None:
                return False
            t -= self.origin_s
        return self.start_s <= t < self.start_s + self.duration_s


def parse_outage(text: str) -> Outage:
    a, sep, b = str(text).partition(":")
    after = None
    if a.startswith("offboard+"):
        after, a = "offboard", a[len("offboard+"):]
    try:
        start, dur = float(a), float(b)
    except ValueError:
        raise FaultError(f"--outage {text!r}: expected [offboard+]START:DURATION in seconds") from None
    if not sep or not (math.isfinite(start) and math.isfinite(dur)) or start < 0 or dur <= 0:
        raise FaultError(f"--outage {text!r}: expected START >= 0 and DURATION > 0 seconds")
    return Outage(start, dur, after)


@dataclass
class FaultStats:
    offered: int = 0
    dropped_loss: int = 0
    dropped_outage: int = 0
    duplicated: int = 0
    reordered: int = 0
    delayed: int = 0
    dropped_queue_full: int = 0

    def as_dict(self) -> dict:
        return dict(self.__dict__)


class Channel:
    """One direction of one link. `offer(item, now)` -> items to deliver now; `due(now)` -> items
    whose delay has elapsed. `wall_delay` False: no wall-time queue (lockstep), the caller asks
    `sim_delay_s()` for the simulated-time latency of a setpoint."""

    def __init__(self, spec: FaultSpec, seed: int, name: str, outages=(), wall_delay: bool = True):
        self.spec, self.name, self.outages = spec, name, tuple(outages)
        self.wall_delay = wall_delay
        self.rng = random.Random((int(seed) << 32) ^ zlib.crc32(name.encode()))
        self.delay_rng = random.Random(((int(seed) + 1) << 32) ^ zlib.crc32(name.encode()))
        self.bad = False
        self.stats = FaultStats()
        self._heap: list = []
        self._n = 0
        self._held = None          # (item, t_held) for reordering

    @property
    def active(self) -> bool:
        return self.spec.active or bool(self.outages)

    def _lost(self) -> bool:
        s = self.spec
        if s.loss <= 0.0:
            return False
        if s.burst <= 1.0:
            return self.rng.random() < s.loss
        p_gb = s.loss / (s.burst * (1.0 - s.loss))
        p_bg = 1.0 / s.burst
        self.bad = (self.rng.random() >= p_bg) if self.bad else (self.rng.random() < p_gb)
        return self.bad

    def _delay_s(self, rng) -> float:
        s = self.spec
        d = s.delay_ms + (rng.uniform(-s.jitter_ms, s.jitter_ms) if s.jitter_ms > 0 else 0.0)
        return max(0.0, d) * 1e-3

    def sim_delay_s(self) -> float:
        """A latency sample for simulated-time delay (lockstep)."""
        return self._delay_s(self.delay_rng) if self.spec.has_delay else 0.0

    def in_outage(self, t_since_start: float) -> bool:
        return any(o.covers(t_since_start) for o in self.outages)

    def offer(self, item, now: float, t_since_start: float) -> list:
        st = self.stats
        st.offered += 1
        if self.in_outage(t_since_start):
            st.dropped_outage += 1
            return []
        s = self.spec
        if self._lost():
            st.dropped_loss += 1
            return []
        copies = [item]
        if s.dup > 0 and self.rng.random() < s.dup:
            st.duplicated += 1
            copies.append(item)
        out: list = []
        if s.reorder > 0:
            held, self._held = self._held, None
            if self.rng.random() < s.reorder and held is None:
                st.reordered += 1
                self._held = (copies.pop(0), now)
            out = copies + ([held[0]] if held is not None else [])
        else:
            out = copies
        if self.wall_delay and s.has_delay:
            for it in out:
                if len(self._heap) >= MAX_QUEUE:
                    st.dropped_queue_full += 1
                    continue
                st.delayed += 1
                self._n += 1
                heapq.heappush(self._heap, (now + self._delay_s(self.delay_rng), self._n, it))
            return self.due(now)
        return out

    def due(self, now: float) -> list:
        out = []
        if self._held is not None and now - self._held[1] >= REORDER_HOLD_S:
            item, self._held = self._held[0], None
            if self.wall_delay and self.spec.has_delay:
                self._n += 1
                heapq.heappush(self._heap, (now + self._delay_s(self.delay_rng), self._n, item))
            else:
                out.append(item)
        while self._heap and self._heap[0][0] <= now:
            out.append(heapq.heappop(self._heap)[2])
        return out

    def next_release(self) -> float | None:
        """Wall time of the next datagram due (None: nothing queued)."""
        t = self._heap[0][0] if self._heap else None
        if self._held is not None:
            th = self._held[1] + REORDER_HOLD_S
            t = th if t is None else min(t, th)
        return t


def parse_thrust_loss(text: str) -> tuple[float, float]:
    """`AT_S[:DURATION_S]` -> (at, duration); FaultError naming --thrust-loss otherwise."""
    parts = text.split(":")
    try:
        vals = [float(x) for x in parts]
    except ValueError:
        vals = []
    if len(vals) not in (1, 2) or not all(math.isfinite(x) and x >= 0 for x in vals):
        raise FaultError(f"--thrust-loss {text!r}: expected AT_S or AT_S:DURATION_S, seconds >= 0")
    return vals[0], (vals[1] if len(vals) == 2 else math.inf)
