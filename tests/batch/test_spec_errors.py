"""Bad specs are refused naming the file and the key: exit 2 (3 for an unreachable scheduler), no traceback."""
import socket
import subprocess
import sys
import textwrap

import pytest

from offboard.batch.spec import flight_key, load_spec
from offboard.config import ConfigError

GOOD = """\
version: 1
runner: inprocess
scenes:
  - generator: forest
    seeds: {from: 0, to: 2}
gains:
  grid: {kobs: [1.0, 1.5]}
disturbances:
  wind: {speed_mps: [0, 2], from_deg: 90}
"""


def _write(tmp_path, text, name="spec.yaml"):
    p = tmp_path / name
    p.write_text(textwrap.dedent(text))
    return p


def _cli(*args, timeout=120):
    return subprocess.run([sys.executable, "-m", "offboard", "batch", *map(str, args)], capture_output=True,
                          text=True, timeout=timeout)


def test_good_spec_expands_to_the_product(tmp_path):
    s = load_spec(_write(tmp_path, GOOD))
    assert len(s) == 3 * 2 * 2
    keys = [flight_key(f) for f in s.flights]
    assert len(set(keys)) == len(keys)
    assert keys == [flight_key(f) for f in load_spec(_write(tmp_path, GOOD, "again.yaml")).flights]
    assert {f["gains"]["kobs"] for f in s.flights} == {1.0, 1.5}
    assert {f["wind"]["seed"] for f in s.flights} == {0, 1, 2}        # wind seed follows the scene seed


@pytest.mark.parametrize("edit, key, words", [
    (("runner: inprocess", "runner: inprocess\nfoo: 1"), "foo", "unknown key"),
    (("grid: {kobs: [1.0, 1.5]}", "grid: {kobs: []}"), "gains.grid.kobs", "empty grid"),
    (("grid: {kobs: [1.0, 1.5]}", "grid: {kbos: [1.0]}"), "gains.grid.kbos", "unknown key"),
    (("{from: 0, to: 2}", "{from: 5, to: 2}"), "scenes[0].seeds", "reversed"),
    (("runner: inprocess", "runner: gazebo"), "runner", "unknown runner"),
    (("speed_mps: [0, 2]", "speed_mps: []"), "disturbances.wind.speed_mps", "empty grid"),
    (("from_deg: 90", "from_deg: 90, gust: 3"), "disturbances.wind.gust", "unknown key"),
])
def test_bad_spec_refused_by_the_cli(tmp_path, edit, key, words):
    p = _write(tmp_path, GOOD.replace(*edit))
    with pytest.raises(ConfigError) as ei:
        load_spec(p)
    assert ei.value.field == key
    r = _cli(p, "--out", tmp_path / "r.parquet", "--serial")
    assert r.returncode == 2, r.stderr
    assert str(p) in r.stderr and key in r.stderr and words in r.stderr
    assert "Traceback" not in r.stderr
    assert not (tmp_path / "r.parquet").exists()


def test_link_faults_refused_for_inprocess_and_estimator_flag_must_exist(tmp_path):
    p = _write(tmp_path, GOOD + "  faults: {in: 'loss=0.1'}\n")
    with pytest.raises(ConfigError, match="inprocess runner has no link"):
        load_spec(p)
    mav = GOOD.replace("runner: inprocess", "runner: mavlink") + "  estimator: {no-such-flag: 1}\n"
    with pytest.raises(ConfigError) as ei:
        load_spec(_write(tmp_path, mav, "m.yaml"))
    assert ei.value.field == "disturbances.estimator.no-such-flag" and "no flag --no-such-flag" in str(ei.value)
    bad = GOOD.replace("runner: inprocess", "runner: mavlink") + "  faults: {in: 'lose=0.1'}\n"
    with pytest.raises(ConfigError, match="disturbances.faults.in"):
        load_spec(_write(tmp_path, bad, "f.yaml"))


def test_estimator_flags_pass_through_when_the_simulator_has_them(tmp_path):
    """The estimator-error model's keys become simulator flags; any flag `python -m sim --help`
    lists is accepted (here an existing one stands in until the estimator flags land)."""
    from offboard.batch.runners import sim_flags
    mav = GOOD.replace("runner: inprocess", "runner: mavlink") + "  estimator: {wind-altitude: [3, 8]}\n"
    s = load_spec(_write(tmp_path, mav))
    assert len(s) == 3 * 2 * 2 * 2
    fl = sim_flags(s.flights[0])
    i = len(fl) - 1 - fl[::-1].index("--wind-altitude")       # the estimator's, after the wind's own
    assert i > fl.index("--wind-seed") and fl[i + 1] in ("3", "8")


def test_the_estimator_seed_can_be_the_scenes(tmp_path):
    """`estimator_seed: scene`: each scene its own estimator errors (one PX4 boot a flight)."""
    from offboard.batch.runners import sim_flags
    mav = (GOOD.replace("runner: inprocess", "runner: mavlink")
           + "  estimator: {estimator: px4_sih_boots, estimator_seed: scene}\n")
    s = load_spec(_write(tmp_path, mav))
    seeds = {(f["scene"]["seed"], sim_flags(f)[sim_flags(f).index("--estimator-seed") + 1]) for f in s.flights}
    assert seeds == {(0, "0"), (1, "1"), (2, "2")}
    assert all(sim_flags(f)[sim_flags(f).index("--estimator") + 1] == "px4_sih_boots" for f in s.flights)


def test_unreachable_scheduler(tmp_path):
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]        # closed again: nobody listens there
    p = _write(tmp_path, GOOD)
    r = _cli(p, "--out", tmp_path / "r.parquet", "--scheduler", f"tcp://127.0.0.1:{port}", "--scheduler-timeout", "2")
    assert r.returncode == 3, r.stderr
    assert f"tcp://127.0.0.1:{port}" in r.stderr and "cannot reach" in r.stderr
    assert "Traceback" not in r.stderr
    assert not (tmp_path / "r.parquet").exists()
