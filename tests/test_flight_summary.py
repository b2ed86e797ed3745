"""The flight summary's one module (offboard/summary.py, docs/CONTRACTS.md "The flight summary"):
its keys are today's, it round-trips, and it refuses what it cannot read. Nothing is flown here:
the summaries come from the builders fly and the daemon use (flown summaries are read through the
module by the suites that fly: tests/companion, tests/envelope, tests/route...)."""
import json
from types import SimpleNamespace

import pytest

from offboard.mission.fly import _summary, _with_simulator
from offboard.mission.options import FlyOptions
from offboard.mission.runner import Report
from offboard.outcome import EXIT_CODES, Outcome
from offboard.summary import FIELDS, SUMMARY_VERSION, FlightSummary, no_route, preflight_refused, start_failed

# every key `offboard fly --summary` and the daemon's --log-dir write, as of summary_version 3
# (2 = 1 + hold_point, 3 = 2 + realtime_clock)
TODAY_KEYS = [
    "V1_start", "backend", "certificate", "collisions", "crash", "envelope_ticks", "events", "exit_code",
    "final_error_m", "final_error_truth_m", "frame", "gains", "goal_map", "hold_confirmed",
    "hold_point", "hover_thrust_believed", "link", "lockstep", "lockstep_spin", "log_t0_s", "lowest_height_m", "map",
    "max_rate_sent_radps", "max_tilt_deg", "method", "method_stats", "min_clearance", "nearest_obstacle",
    "obstacle_distance", "outcome", "preflight", "range_height", "rate_hz", "rate_saturated_ticks", "reached", "realtime_clock",
    "reason", "replans", "route", "route_flown", "safety_margin_from", "safety_margin_m", "scene", "sensing",
    "setpoint_rate_hz", "setpoints_sent", "sim", "stalls", "streams_settled", "thrust_sent", "time_to_goal",
    "vehicle", "wall_s",
]
# what run_fly adds to _summary's fields after the flight (sensing, obstacle_distance, route,
# route_flown, lockstep_spin and realtime_clock only when they apply), then the bundled simulator's three
RUN_FLY_SECTIONS = {"preflight", "streams_settled", "log_t0_s", "certificate", "method", "method_stats",
                    "range_height", "sensing", "obstacle_distance", "route", "route_flown", "stalls", "replans",
                    "lockstep_spin", "realtime_clock"}
SIMULATOR_KEYS = {"sim", "collisions", "final_error_truth_m"}
NOT_FLOWN = {"outcome", "reason", "reached", "time_to_goal", "min_clearance", "collisions", "setpoints_sent"}


def _flown_fields(crash=None) -> dict:
    r = Report(outcome=Outcome.REACHED, reason="goal reached", reached=True, time_to_goal=12.5, min_clearance=0.81,
               final_error_m=0.04, setpoints_sent=640, thrust_min_sent=0.3, thrust_max_sent=0.7, max_rate_sent=1.2,
               V1_start=40.0, hold_confirmed=True, crash=crash, lowest_height_m=0.9)
    inp = SimpleNamespace(goal_map=[1.0, 2.0, 3.0], map_path="configs/maps/forest.yaml",
                          vehicle_path="configs/vehicles/quad.yaml", gains_path="configs/gains/rate.yaml",
                          scene="forest", obstacle_map=SimpleNamespace(frame="ENU"),
                          vehicle=SimpleNamespace(hover_thrust=0.5, radius_m=0.25, position_error_m=0.1))
    a = FlyOptions(rate=50.0, backend="pymavlink", hover_thrust=None, clearance_margin=None,
                   connect="udpin://127.0.0.1:0")
    link = SimpleNamespace(events=[], robustness_stats=lambda: {"scheme": "udpin", "crc_errors": 0})
    return _summary(r, inp, a, True, 2.0, link)


def _flown(**more) -> FlightSummary:
    sections = {"preflight": {"refused": False}, "streams_settled": None, "log_t0_s": None,
                "certificate": {"cert_ticks": 3, "cert_clean": True}, "method": "gyro", "method_stats": {},
                "range_height": {"used": 0}, "stalls": [], "replans": 0,
                "lockstep_spin": {"spin_us": 2000.0, "waits_spun": 1, "waits_blocked": 2, "waits_contended": 0},
                "route": {"waypoints": [[0, 0, 1], [1, 2, 3]], "length_m": 3.7, "legs": 1}}
    return FlightSummary.of(**{**_flown_fields(), **sections, **more})


def test_the_fields_are_todays_keys():
    assert sorted(FIELDS) == TODAY_KEYS
    assert set(_flown_fields()) | RUN_FLY_SECTIONS | SIMULATOR_KEYS == set(TODAY_KEYS)


def test_every_producers_summary_validates_and_keeps_its_keys():
    s = _with_simulator(_flown(), {"event": "exit", "collisions": 0, "final_p_ned": [2.0, 1.0, -3.0]},
                        [2.0, 1.0, -3.0])
    assert s.collisions == 0 and s.final_error_truth_m == 0.0 and s.sim["event"] == "exit"
    crashed = _with_simulator(FlightSummary.of(**_flown_fields(crash={"t": 3.0})), {"collisions": 2}, [0, 0, 0])
    assert crashed.crash == {"t": 3.0, "simulator": {"collisions": 2, "ground_strikes": None}}
    shapes = {
        "flown": (s, set(_flown_fields()) | set(_flown().keys) | SIMULATOR_KEYS),
        "no route": (no_route("no route: blocked"), {"outcome", "reason", "reached", "setpoints_sent", "exit_code"}),
        "preflight refused": (preflight_refused("preflight: COM_RC_IN_MODE", {"refused": True}),
                              NOT_FLOWN | {"preflight", "exit_code"}),
        "simulator failed": (start_failed(Outcome.SIM_FAILED, "no ready line"), NOT_FLOWN),
        "connect failed": (start_failed(Outcome.CONNECT_FAILED, "no heartbeat"), NOT_FLOWN),
    }
    for name, (summary, keys) in shapes.items():
        doc = summary.to_json_dict()
        assert set(doc) == keys | {"summary_version"}, name
        assert FlightSummary.from_json_dict(json.loads(json.dumps(doc))) == summary, name
    assert shapes["no route"][0].to_json_dict()["exit_code"] == EXIT_CODES[Outcome.NO_ROUTE]
    assert shapes["preflight refused"][0].outcome is Outcome.PREFLIGHT_REFUSED


def test_round_trip_through_a_file(tmp_path):
    s = _flown()
    s.write(tmp_path / "s.json")
    doc = json.loads((tmp_path / "s.json").read_text())
    assert doc["summary_version"] == SUMMARY_VERSION and doc["outcome"] == Outcome.REACHED.value
    back = FlightSummary.read(tmp_path / "s.json")
    assert back == s and back.to_json_dict() == s.to_json_dict() == doc
    assert back.outcome is Outcome.REACHED and back.get("sensing", "absent") == "absent"


def test_an_old_file_without_a_version_is_read():
    doc = {k: v for k, v in _flown().to_json_dict().items() if k != "summary_version"}
    s = FlightSummary.from_json_dict(doc)
    assert s == _flown() and s.to_json_dict()["summary_version"] == SUMMARY_VERSION


def test_an_unknown_outcome_is_refused():
    with pytest.raises(ValueError, match="field 'outcome': unknown outcome 'landed_softly'"):
        FlightSummary.from_json_dict({"outcome": "landed_softly", "reached": False})


def test_a_newer_version_is_refused(tmp_path):
    p = tmp_path / "new.json"
    p.write_text(json.dumps({"summary_version": SUMMARY_VERSION + 1, "outcome": Outcome.REACHED.value}))
    with pytest.raises(ValueError, match=rf"new.json: field 'summary_version': {SUMMARY_VERSION + 1} is newer"):
        FlightSummary.read(p)
    with pytest.raises(ValueError, match="field 'summary_version'"):
        FlightSummary.from_json_dict({"summary_version": "1"})


def test_an_unknown_field_or_a_wrong_type_is_refused():
    with pytest.raises(ValueError, match="field 'time_to_goal_s': not a flight summary field"):
        FlightSummary.from_json_dict({"outcome": Outcome.REACHED.value, "time_to_goal_s": 3.0})
    with pytest.raises(ValueError, match="field 'reached'"):
        FlightSummary.from_json_dict({"reached": "yes"})
    with pytest.raises(ValueError, match="field 'setpoints_sent'"):
        FlightSummary.of(setpoints_sent=1.5)
    with pytest.raises(ValueError, match="a flight summary is a JSON object"):
        FlightSummary.from_json_dict([1, 2])
    assert FlightSummary.of(time_to_goal=3).time_to_goal == 3        # JSON: an int is a number


def test_the_daemons_shape_validates():
    """The daemon writes outcome None for a mission that never ended (offboard/daemon/service.py)."""
    s = FlightSummary.of(outcome=None, reason="", reached=False, time_to_goal=None, setpoints_sent=0,
                         min_clearance=None, final_error_m=None, hold_confirmed=None, goal_map=[1.0, 2.0, 3.0],
                         map="m.yaml", frame="NED", link=None, preflight=None)
    assert FlightSummary.from_json_dict(s.to_json_dict()) == s and s.to_json_dict()["outcome"] is None
