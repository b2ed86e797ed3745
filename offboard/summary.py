"""The flight summary (`offboard fly --summary FILE`, the daemon's per-mission JSON): one typed
record, its JSON form read and written here only (docs/CONTRACTS.md, "The flight summary").

A summary holds the keys its producer wrote and no others: a refused flight's has a handful, a
flown one's them all. Fields the document lacks read as None; `to_json_dict()` writes back exactly
the keys it holds, plus `summary_version`. Nested sections (link, preflight, route, certificate,
sim...) stay JSON objects (dicts), documented in docs/CONTRACTS.md.
"""
from __future__ import annotations

import json
import types
import typing
from dataclasses import dataclass, field, fields
from pathlib import Path

from .atomic import write_json_atomic
from .outcome import Outcome, exit_code

SUMMARY_VERSION = 3          # written as `summary_version`; files without it are version 0 (1's keys);
#                              2 added hold_point, 3 realtime_clock
VERSION_KEY = "summary_version"


@dataclass(frozen=True)
class FlightSummary:
    # the outcome
    outcome: Outcome | None = None         # None only in a daemon summary of a mission that never ended
    reason: str | None = None
    exit_code: int | None = None
    reached: bool | None = None
    time_to_goal: float | None = None      # s, from the fly phase
    min_clearance: float | None = None     # m, the estimate's nearest surface over the flight
    final_error_m: float | None = None
    final_error_truth_m: float | None = None   # bundled simulator: its truth's distance to the goal
    collisions: int | None = None          # bundled simulator's count; None without it
    crash: dict | None = None
    nearest_obstacle: dict | None = None
    stalls: list | None = None             # [{t, at_map, ...}] the progress monitor's
    replans: int | None = None
    hold_confirmed: bool | None = None
    hold_point: dict | None = None         # an abort's Hold point back along the path: {at_map, from_m}
    # what was flown, and how
    goal_map: list | None = None           # [x, y, z] in `frame`
    map: str | None = None
    vehicle: str | None = None
    gains: str | None = None
    frame: str | None = None               # ENU | NED: the map's, of every coordinate here
    scene: str | None = None
    method: str | None = None
    backend: str | None = None
    lockstep: bool | None = None
    rate_hz: float | None = None
    safety_margin_m: float | None = None
    safety_margin_from: str | None = None
    hover_thrust_believed: float | None = None
    # the stream
    setpoints_sent: int | None = None
    setpoint_rate_hz: float | None = None
    wall_s: float | None = None
    log_t0_s: float | None = None          # CLOCK_MONOTONIC of the log's t = 0 (real time), else None
    V1_start: float | None = None
    thrust_sent: list | None = None        # [min, max] normalized
    max_rate_sent_radps: float | None = None
    rate_saturated_ticks: int | None = None
    envelope_ticks: int | None = None
    max_tilt_deg: float | None = None
    lowest_height_m: float | None = None
    # sections: JSON objects / arrays as their producers write them
    events: list | None = None
    link: dict | None = None
    preflight: dict | None = None
    streams_settled: dict | None = None
    certificate: dict | None = None
    method_stats: dict | None = None
    range_height: dict | None = None
    sensing: dict | None = None
    obstacle_distance: dict | None = None
    route: dict | None = None
    route_flown: dict | None = None
    lockstep_spin: dict | None = None
    realtime_clock: dict | None = None
    sim: dict | None = None
    # the keys the document holds (not a JSON key)
    keys: frozenset = field(default=frozenset(), repr=False, compare=True)

    @classmethod
    def of(cls, **values) -> FlightSummary:
        """A summary holding exactly these keys (each checked: ValueError naming the field)."""
        return cls._build(values)

    def with_(self, **values) -> FlightSummary:
        """A copy with these keys set (added if absent)."""
        return self._build({**self.to_fields(), **values})

    def to_fields(self) -> dict:
        """The keys it holds, in the fields' order, values as held (outcome an Outcome)."""
        return {k: getattr(self, k) for k in _hints() if k in self.keys}

    def get(self, key: str, default=None):
        """A key's value, `default` when the document lacks it (as dict.get)."""
        return getattr(self, key) if key in self.keys else default

    def to_json_dict(self) -> dict:
        out = self.to_fields()
        if self.outcome is not None and "outcome" in out:
            out["outcome"] = self.outcome.value
        out[VERSION_KEY] = SUMMARY_VERSION
        return out

    @classmethod
    def from_json_dict(cls, d) -> FlightSummary:
        """Refuses (ValueError naming the field) a newer `summary_version`, an unknown outcome or
        field, a value of the wrong type; a document without `summary_version` is version 0."""
        if not isinstance(d, dict):
            raise ValueError(f"a flight summary is a JSON object, got {type(d).__name__}")
        d = dict(d)
        version = d.pop(VERSION_KEY, 0)
        if isinstance(version, bool) or not isinstance(version, int) or version < 0:
            raise ValueError(f"field '{VERSION_KEY}': {version!r} is not a version number")
        if version > SUMMARY_VERSION:
            raise ValueError(f"field '{VERSION_KEY}': {version} is newer than this program reads "
                             f"({SUMMARY_VERSION}); upgrade offboard")
        return cls._build(d)

    def write(self, path: str | Path) -> None:
        write_json_atomic(path, self.to_json_dict(), sort_keys=True)

    @classmethod
    def read(cls, path: str | Path) -> FlightSummary:
        """ValueError names the file and the field; OSError as open() raises it."""
        text = Path(path).read_text(encoding="utf-8")
        try:
            return cls.from_json_dict(json.loads(text))
        except ValueError as exc:
            raise ValueError(f"{path}: {exc}") from None

    @classmethod
    def _build(cls, values: dict) -> FlightSummary:
        hints = _hints()
        for k, v in values.items():
            if k not in hints:
                raise ValueError(f"field '{k}': not a flight summary field (docs/CONTRACTS.md)")
            if k == "outcome":
                continue
            if not _is(v, hints[k]):
                raise ValueError(f"field '{k}': {type(v).__name__} {v!r:.60} is not {hints[k]}")
        if values.get("outcome") is not None:
            values = dict(values, outcome=_outcome(values["outcome"]))
        return cls(**values, keys=frozenset(values))


def _outcome(v) -> Outcome:
    try:
        return Outcome(v)
    except ValueError:
        raise ValueError(f"field 'outcome': unknown outcome {v!r} "
                         f"(known: {', '.join(o.value for o in Outcome)})") from None


_HINTS: dict = {}


def _hints() -> dict:
    if not _HINTS:
        th = typing.get_type_hints(FlightSummary)
        _HINTS.update({f.name: th[f.name] for f in fields(FlightSummary) if f.name != "keys"})
    return _HINTS


def _is(v, hint) -> bool:
    """JSON's view of a type: an int is a float; a bool is neither."""
    if isinstance(hint, types.UnionType) or typing.get_origin(hint) is typing.Union:
        return any(_is(v, h) for h in typing.get_args(hint))
    if hint is type(None):
        return v is None
    if hint is float:
        return isinstance(v, (int, float)) and not isinstance(v, bool)
    if hint is int:
        return isinstance(v, int) and not isinstance(v, bool)
    return isinstance(v, typing.get_origin(hint) or hint)


FIELDS = tuple(f.name for f in fields(FlightSummary) if f.name != "keys")   # the JSON keys, less the version


# the summaries of a flight that never streamed, as fly writes them
def no_route(reason: str) -> FlightSummary:
    return FlightSummary.of(outcome=Outcome.NO_ROUTE, reason=reason, reached=False, setpoints_sent=0,
                            exit_code=exit_code(Outcome.NO_ROUTE))


def preflight_refused(reason: str, preflight: dict) -> FlightSummary:
    return FlightSummary.of(**_not_flown(Outcome.PREFLIGHT_REFUSED, reason), preflight=preflight,
                            exit_code=exit_code(Outcome.PREFLIGHT_REFUSED))


def start_failed(outcome: Outcome, reason: str) -> FlightSummary:
    """The simulator (SIM_FAILED) or the link (CONNECT_FAILED) did not come up: no exit_code key."""
    return FlightSummary.of(**_not_flown(outcome, reason))


def _not_flown(outcome: Outcome, reason: str) -> dict:
    return {"outcome": outcome, "reason": reason, "reached": False, "time_to_goal": None, "min_clearance": None,
            "collisions": None, "setpoints_sent": 0}
