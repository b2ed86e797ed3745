"""Runtime defaults are written once (offboard/defaults.py, issue 19): every entry point that has
one (the CLI's fly/daemon/check, the mission runner, the batch spec, the bundled simulator's
command line) gives the same value, read from there."""
import numpy as np

from offboard import defaults
from offboard.batch import spec
from offboard.cli import build_parser
from offboard.mission.runner import MissionConfig
from offboard.paths import resolve_config
from offboard.spin import DEFAULT_SPIN_S
from sim.__main__ import build_parser as sim_parser


def _sub(name: str, *argv: str):
    return build_parser().parse_args([name, *argv])


def test_the_cli_takes_its_defaults_from_one_place():
    for cmd in ("fly", "daemon"):
        a = _sub(cmd, *(["--connect", "udpin://127.0.0.1:0"] if cmd == "daemon" else []))
        assert a.rate == defaults.RATE_HZ and a.lockstep_spin_us == defaults.LOCKSTEP_SPIN_US, cmd
    assert _sub("check", "--connect", "udpin://127.0.0.1:0").rate == defaults.RATE_HZ


def test_the_runner_the_batch_and_the_simulator_agree():
    cfg = MissionConfig(goal_ned=np.zeros(3))
    assert (cfg.rate_hz, cfg.t_max_s, cfg.lockstep_spin_s) == (defaults.RATE_HZ, defaults.T_MAX_S, DEFAULT_SPIN_S)
    mav = spec.RUNNER_OPTIONS["mavlink"]
    assert mav["t_max_s"].default == defaults.T_MAX_S
    assert (mav["rate_hz"].default, mav["rate_hz"].min, mav["rate_hz"].max) == (defaults.RATE_HZ, *defaults.RATE_RANGE_HZ)
    assert sim_parser().parse_args([]).lockstep_spin_us == DEFAULT_SPIN_S * 1e6 == defaults.LOCKSTEP_SPIN_US


def test_the_rate_range_is_enforced_where_it_is_parsed():
    import pytest
    lo, hi = defaults.RATE_RANGE_HZ
    assert _sub("fly", "--rate", f"{hi:g}").rate == hi
    with pytest.raises(SystemExit):
        _sub("fly", "--rate", f"{hi + 1:g}")
    with pytest.raises(SystemExit):
        _sub("fly", "--rate", f"{lo / 2:g}")


def test_every_default_gains_file_exists():
    for table in (defaults.RATE_GAINS, defaults.TORQUE_GAINS):
        for vehicle, gains in table.items():
            assert resolve_config("vehicles", vehicle).is_file(), vehicle
            assert resolve_config("gains", gains).is_file(), (vehicle, gains)
    assert resolve_config("gains", defaults.FALLBACK_RATE_GAINS).is_file()
    assert spec.DEFAULT_GAINS == {"inprocess": defaults.TORQUE_GAINS, "mavlink": defaults.RATE_GAINS}
