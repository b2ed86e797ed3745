"""Gains files (configs/gains/*.yaml): SI units, every value commented in the file. The table below
is the one declaration of each key (docs/PARAMETERS.md is generated from it)."""
from __future__ import annotations

from pathlib import Path

from .fields import Fields, read_yaml
from .schema import Param, Table


def _g(name, unit, doc, default=..., **kw):
    kw.setdefault("min", 0.0)
    return Param(name, "float", unit, doc, **({} if default is ... else {"default": default}), **kw)


GAINS = Table("gains", "A gains file: the control law's gains (configs/gains/*.yaml).", (
    _g("kp", "N/m", "position gain", gt=True),
    _g("kv", "N/(m/s)", "damping gain", gt=True),
    _g("kz1", "1/s", "backstepping gain on z1 = g - g_d", gt=True),
    _g("kz2", "1/s", "backstepping gain on z2 (torque-level chain only)"),
    _g("kobs", "N", "obstacle gain of cylinders and spheres (times 1/(rho - r) in metres)", gt=True),
    _g("katt", "-", "heading attenuation exponent"),
    _g("kreg", "-", "sphere regularizer"),
    _g("lam", "m/s", "cylinder theta regularizer", gt=True),
    _g("delta", "m/s", "sphere speed threshold"),
    _g("eps", "m", "detection sigmoid offset"),
    _g("k_d", "1/m", "detection sigmoid steepness", gt=True),
    _g("k_e", "s/m^2", "side-sign sigmoid steepness", gt=True),
    _g("rd", "m", "detection radius from the obstacle surface", gt=True),
    _g("u_floor_frac", "-", "thrust floor in the divisions by u, fraction of m g (of max_thrust_n without gravity)",
       max=1.0),
    _g("goal_saturation_m", "m", "pseudo-Huber goal potential radius L (0: the paper's quadratic)", 0.0),
    _g("observer_bw_radps", "rad/s", "companion: force observer bandwidth (0: off)", 0.0),
    _g("force_limit_n", "N", "companion: bound on the observer's force estimate", 0.0),
    _g("map_transfer_s", "s", "companion: a sensed map's refit enters the rates over this time constant "
       "(bumpless transfer; 0: at once)", 0.0),
    _g("velocity_blend_radps", "rad/s", "companion: crossover of the velocity blend (0: PX4's velocity)", 0.0),
    _g("k_yaw", "1/s", "companion: heading hold gain (0: yaw rate 0)", 0.0),
    _g("yaw_rate_max_radps", "rad/s", "companion: the heading hold's yaw-rate cap", 0.5),
    Param("sphere_ramp", "bool", "", "smooth the sphere term's switch-on over |v| in [delta, 2 delta]",
          default=False),
    _g("kobs_surface", "N", "obstacle gain of planes, boxes, capsules, ellipsoids (0: kobs)", 0.0),
    Param("envelope", "bool", "", "companion: limit the desired thrust vector to the vehicle's tilt_max_deg "
          "and the descent floor below (docs/ENVELOPE.md)", default=True),
    _g("a_down_max_mps2", "m/s^2", "companion: fastest downward acceleration the law may ask", 4.9),
    _g("h_stop_m", "m", "companion: a descent is braked to stop this high above the ground", 0.5),
    _g("route_v_max_mps", "m/s", "companion: fastest speed the route follower lets the law settle at", 2.0,
       gt=True),
    _g("route_speed_per_m", "1/s", "companion: route speed limit v_min + this x the route's clearance ahead", 2.0),
    _g("route_v_min_mps", "m/s", "companion: route speed limit at zero clearance", 0.3),
    _g("stall_window_s", "s", "companion: a stall is less than stall_progress_m of progress in this long", 8.0,
       gt=True),
    _g("stall_progress_m", "m", "companion: the least progress toward the goal in stall_window_s", 0.5),
    _g("envelope_abort_s", "s", "companion: rates saturated this long within envelope_abort_band_m of a grown "
       "surface hand the vehicle to Hold (0: never)", 0.1),
    _g("envelope_abort_band_m", "m", "companion: the band outside the grown surfaces where envelope_abort_s "
       "applies", 0.15),
))

Gains = GAINS.dataclass("Gains", __name__)


def parse_gains(doc: dict, path: str) -> Gains:
    return Gains(**GAINS.read(Fields(doc, path)))


def load_gains(path: str | Path) -> Gains:
    return parse_gains(read_yaml(path), str(path))
