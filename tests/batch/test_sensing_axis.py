"""The batch's `sensing` axis (docs/BATCH.md): its grid, its refusals, what each flight is given,
and one sensed flight through the mavlink runner with its heading figures."""
import textwrap
from pathlib import Path

import pytest

from offboard.batch.runners import run_mavlink, sensor_flags
from offboard.batch.spec import load_spec
from offboard.config import ConfigError

SPEC = """\
version: 1
runner: mavlink
scenes:
  - generator: forest
    seeds: {from: 0, to: 1}
sensing:
  sense: [map, range, depth]
  heading: [estimate, off]
  latency_ms: [null, 100]
"""


GAINS = Path(__file__).resolve().parents[2] / "configs" / "gains" / "sih_rate.yaml"   # the studies' gains


def _write(tmp_path, text):
    p = tmp_path / "spec.yaml"
    p.write_text(textwrap.dedent(text))
    return p


def test_the_sensing_grid_is_the_product_of_its_lists(tmp_path):
    s = load_spec(_write(tmp_path, SPEC))
    cases = [f["sensing"] for f in s.flights]
    # map: the map given, no sensor: one heading ("off") per latency; range and depth: 2 x 2
    assert len(s) == 2 * (2 + 4 + 4)
    assert {(c["sense"], c["heading"]) for c in cases} == {("map", "off"), ("range", "estimate"), ("range", "off"),
                                                          ("depth", "estimate"), ("depth", "off")}
    assert {c["seed"] for c in cases} == {0, 1}               # the scene's seed
    one = next(c for c in cases if c["sense"] == "depth" and c["heading"] == "off" and c["latency_ms"] == 100.0)
    sim, fly = sensor_flags(one, 4321)
    assert sim[:4] == ["--sense", "depth", "--sensor-port", "4321"] and "--sensor-latency-ms" in sim
    assert sim[sim.index("--sensor-latency-ms") + 1] == "100"
    assert fly == {"sense": "depth", "sensor_listen": 4321, "sensed_heading": "off"}
    assert sensor_flags(next(c for c in cases if c["sense"] == "map"), 1) == ([], {})


@pytest.mark.parametrize("edit, key, words", [
    (("heading: [estimate, off]", "heading: sideways"), "sensing.heading", "expected one of auto, estimate, off"),
    (("heading: [estimate, off]", "heading: []"), "sensing.heading", "empty grid"),
    (("sense: [map, range, depth]", "sense: [sonar]"), "sensing.sense[0]", "expected one of"),
    (("latency_ms: [null, 100]", "latency_ms: -5"), "sensing.latency_ms", "within 0..2000"),
    (("latency_ms: [null, 100]", "latency: 5"), "sensing.latency", "unknown key"),
    (("runner: mavlink", "runner: inprocess"), "sensing", "use runner mavlink"),
])
def test_a_bad_sensing_axis_is_refused_naming_the_key(tmp_path, edit, key, words):
    p = _write(tmp_path, SPEC.replace(*edit))
    with pytest.raises(ConfigError) as e:
        load_spec(p)
    msg = str(e.value)
    assert str(p) in msg and key in msg and words in msg, msg


def test_a_sensed_flight_row_carries_the_heading_the_returns_gave(tmp_path):
    """Forest 1 on the range sensor with EKF2's heading across boots (its boot: 20.3 deg off), as
    configs/batch/sensing_forests_boots.yaml flies it: the
    row has the simulator's offset and the estimate's heading error over the flight, and the
    correction from the returns leaves a fraction of it (flown: 22 deg rms -> 4 deg)."""
    spec = SPEC.replace("seeds: {from: 0, to: 1}", "seeds: {from: 1, to: 1}") \
        .replace("sense: [map, range, depth]", "sense: [range]").replace("heading: [estimate, off]", "heading: estimate") \
        .replace("latency_ms: [null, 100]", "latency_ms: null") \
        + "disturbances:\n  estimator: {estimator: px4_sih_boots, estimator_seed: scene}\n" \
        + "runner_options: {t_max_s: 90, rate_hz: 100, pos_tol_m: 0.5, vel_tol_mps: 0.5, airborne: true}\n" \
        + f"vehicles: [px4_sih_quadx]\ngains: {{file: {GAINS}}}\n"
    (f,) = load_spec(_write(tmp_path, spec)).flights
    row = run_mavlink(f)
    assert row["outcome"] == "reached" and row["collisions"] == 0, row
    assert abs(row["est_heading_offset_deg"] - 20.29) < 0.05
    assert row["heading_error_rms_deg"] > 15.0
    assert row["heading_residual_rms_deg"] < 0.4 * row["heading_error_rms_deg"], row
    assert abs(row["sense_heading_correction_deg"] + row["est_heading_offset_deg"]) < 8.0
