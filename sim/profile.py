"""The simulator's view of a vehicle file: the common keys plus the validated `sim:` block.

The simulator owns the `sim:` block: the tables below declare every key once, with the
companion's mechanism (offboard.config.schema: unknown keys refused, ranges, defaults, the
generated docs/PARAMETERS.md). Multicopter (`model: quad_x`, PX4 SIH's layout and torque formula)
and satellite (`model: satellite`, reaction wheels) have their own keys besides the common ones;
`rate_pid: {roll|pitch|yaw: {p, i, d, ff, int_lim}}` acts on normalized torque. `estimator`
(sim/estimator.py, docs/SIMULATOR.md): px4_sih adds seeded errors shaped like PX4 EKF2's on SIH,
off reports the truth; the simulator's --estimator flag overrides it.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from offboard.config import ConfigError, Vehicle, load_vehicle
from offboard.config.fields import Fields
from offboard.config.schema import REQUIRED, Param, Table
from offboard.paths import resolve_config
from sim.estimator import MODELS as MODELS_ESTIMATOR

MODELS = ("quad_x", "satellite")
ESTIMATORS = MODELS_ESTIMATOR
AXES = ("roll", "pitch", "yaw")


def _f(name, unit, doc, default=REQUIRED, **kw):
    kw.setdefault("min", 0.0)
    return Param(name, "float", unit, doc, default, **kw)


PID = Table("sim rate_pid axis", "One axis of the rate PID (PX4's MC_*RATE_*), on normalized torque.", (
    _f("p", "1/(rad/s)", "proportional gain"),
    _f("i", "1/rad", "integral gain"),
    _f("d", "s/rad", "derivative gain", 0.0),
    _f("ff", "1/(rad/s)", "feed-forward gain", 0.0),
    _f("int_lim", "-", "integrator limit", 0.3),
))
RATE_PID = Table("sim rate_pid", "`rate_pid:`: one table per axis.",
                 tuple(Param(a, "table", "", f"{a} axis", table=PID) for a in AXES))
SIM_COMMON = (
    Param("model", "str", "", "the simulator's vehicle model", choices=MODELS),
    _f("physics_dt_s", "s", "physics and rate-loop step", 0.004, min=1e-4, max=0.02),
    _f("motor_tau_s", "s", "motor (or wheel and valve) time constant"),
    Param("rate_pid", "table", "", "the rate PID (table below)", table=RATE_PID),
    Param("estimator", "str", "", "what telemetry reports as the estimate (--estimator overrides)", "off",
          choices=ESTIMATORS),
)
SIM_QUAD = Table("sim (quad_x)", "A multicopter's `sim:` block (PX4 SIH's model).", SIM_COMMON + (
    _f("rotor_thrust_max_n", "N", "one rotor's thrust at full command (SIH_T_MAX)", gt=True),
    _f("rotor_torque_max_nm", "N m", "one rotor's drag torque at full command (SIH_Q_MAX)", gt=True),
    _f("arm_length_m", "m", "rotor arm (SIH_L_ROLL)", gt=True),
    _f("drag_linear_nspm", "N/(m/s)", "true linear drag on the air-relative velocity (SIH_KDV)"),
    _f("drag_angular_nmsprad", "N m/(rad/s)", "angular drag (SIH_KDW)"),
    _f("mix_roll_pitch", "-", "control allocation: roll/pitch torque 1 -> this per motor", gt=True, max=1.0),
    _f("mix_yaw", "-", "control allocation: yaw torque 1 -> this per motor", gt=True, max=1.0),
    _f("gyro_cutoff_hz", "Hz", "gyro low-pass cutoff (IMU_GYRO_CUTOFF; 0: off)", 0.0),
    _f("dgyro_cutoff_hz", "Hz", "D-term low-pass cutoff (IMU_DGYRO_CUTOFF; 0: off)", 0.0),
    _f("land_detect_s", "s", "touchdown to LANDED", 3.0, max=30.0),
    _f("rangefinder_max_m", "m", "a downward rangefinder like SIH's (exact, the flat ground only): "
       "DISTANCE_SENSOR at 10 Hz up to this range (SIH_DISTSNSR_MAX); 0: none", 0.0, max=655.0),
))
SIM_SATELLITE = Table("sim (satellite)", "A satellite's `sim:` block (reaction wheels, one thruster).",
                      SIM_COMMON + (Param("torque_max_nm", "float[3]", "N m",
                                          "reaction-wheel torque limit per body axis", min=0.0, gt=True),))
SIM_TABLES = {"quad_x": SIM_QUAD, "satellite": SIM_SATELLITE}


AxisPid = PID.dataclass("AxisPid", __name__)


@dataclass(frozen=True)
class SimProfile:
    """A vehicle file's `sim:` block, read (the keys of its model's table; the other model's are n/a)."""

    vehicle: Vehicle
    model: str
    physics_dt_s: float
    motor_tau_s: float
    pid: tuple[AxisPid, AxisPid, AxisPid]
    gyro_cutoff_hz: float = 0.0
    dgyro_cutoff_hz: float = 0.0
    rotor_thrust_max_n: float = 0.0
    rotor_torque_max_nm: float = 0.0
    arm_length_m: float = 0.0
    drag_linear_nspm: float = 0.0
    drag_angular_nmsprad: float = 0.0
    mix_roll_pitch: float = 0.0
    mix_yaw: float = 0.0
    torque_max_nm: np.ndarray = field(default_factory=lambda: np.zeros(3))   # the other model's: n/a
    land_detect_s: float = SIM_QUAD["land_detect_s"].default
    estimator: str = SIM_QUAD["estimator"].default
    rangefinder_max_m: float = 0.0

    @property
    def is_multicopter(self) -> bool:
        return self.model == "quad_x"

    @property
    def true_max_thrust_n(self) -> float:
        return 4 * self.rotor_thrust_max_n if self.is_multicopter else self.vehicle.max_thrust_n


def parse_profile(v: Vehicle) -> SimProfile:
    if not v.sim:
        raise ConfigError(v.path, "sim", "missing the simulator block `sim:`")
    f = Fields(v.sim, v.path, "sim")
    model = SIM_QUAD.get(f, "model")
    if model == "quad_x" and v.mav_type != "quadrotor":
        f.fail("model", f"quad_x needs mav_type quadrotor, file has {v.mav_type!r}")
    if model == "satellite" and v.mav_type != "satellite":
        f.fail("model", f"satellite needs mav_type satellite, file has {v.mav_type!r}")
    d = SIM_TABLES[model].read(f)
    rate_pid = d.pop("rate_pid")
    pid = tuple(AxisPid(**rate_pid[a]) for a in AXES)
    return SimProfile(vehicle=v, pid=pid, **d)


def load_profile(name_or_path: str) -> SimProfile:
    """A vehicle file, or a bundled vehicle's name (offboard.paths.resolve_config)."""
    return parse_profile(load_vehicle(resolve_config("vehicles", name_or_path, "command line", "--vehicle")))
