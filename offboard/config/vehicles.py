"""Vehicle files (configs/vehicles/*.yaml). The table below declares every top-level key once
(docs/PARAMETERS.md is generated from it); the `sim:` block belongs to the simulator, which
declares and validates its keys (sim/profile.py), and is passed through here."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .fields import Fields, read_yaml
from .schema import Param, Table

MAV_TYPES = ("quadrotor", "satellite")

VEHICLE = Table("vehicle", "A vehicle file's top level: the companion's model of the vehicle.", (
    Param("name", "str", "", "the vehicle's name (bundled vehicles: the file's stem)"),
    Param("mav_type", "str", "", "what flies: a multicopter or a single-thruster satellite", choices=MAV_TYPES),
    Param("mass_kg", "float", "kg", "mass", min=0.0, gt=True),
    Param("inertia_kgm2", "float[3]", "kg m^2", "diagonal inertia [Ixx, Iyy, Izz], body FRD", min=0.0, gt=True),
    Param("thrust_axis_frd", "float[3]", "-", "direction the thrust pushes, body FRD (normalized at load)",
          nonzero=True),
    Param("gravity_mps2", "float", "m/s^2", "gravity (0: free flight, no ground by default)", min=0.0),
    Param("max_thrust_n", "float", "N", "total force at normalized thrust 1", min=0.0, gt=True),
    Param("hover_thrust", "float", "-", "normalized thrust the companion believes holds hover (> 0 under gravity)",
          min=0.0, max=1.0),
    Param("thrust_min", "float", "-", "lowest normalized thrust setpoint", min=0.0, max=1.0),
    Param("thrust_max", "float", "-", "highest normalized thrust setpoint (> thrust_min)", min=0.0, max=1.0),
    Param("linear_drag_nspm", "float", "N/(m/s)", "the companion's model of linear drag (0: unknown)",
          default=0.0, min=0.0),
    Param("rate_max_radps", "float[3]", "rad/s", "[roll, pitch, yaw] rate setpoint limits", min=0.0, gt=True),
    Param("tilt_max_deg", "float", "deg", "largest tilt the companion may command (PX4's MPC_TILTMAX_AIR)",
          default=45.0, min=0.0, max=90.0, gt=True),
    Param("radius_m", "float", "m", "collision radius (clearance margins)", min=0.0),
    Param("position_error_m", "float", "m", "bound on the autopilot's position-estimate error (safety margin)",
          default=0.0, min=0.0),
    Param("sim", "mapping", "", "the simulator's block: its own table (sim/profile.py, below)", default={}),
))


class _VehicleModel:
    """Derived quantities of a loaded vehicle."""

    @property
    def safety_margin_m(self) -> float:
        """How much the companion grows every obstacle: body radius + position-error bound."""
        return self.radius_m + self.position_error_m

    @property
    def weight_n(self) -> float:
        return self.mass_kg * self.gravity_mps2

    def thrust_n_to_normalized(self, u_n: float) -> float:
        """Newtons to PX4's normalized thrust, scaled so `hover_thrust` gives m*g (linear model).
        With no gravity (satellite), the scale is max_thrust_n."""
        if self.gravity_mps2 > 0:
            return float(u_n) * self.hover_thrust / self.weight_n
        return float(u_n) / self.max_thrust_n

    def normalized_to_thrust_n(self, thr: float) -> float:
        if self.gravity_mps2 > 0:
            return float(thr) * self.weight_n / self.hover_thrust
        return float(thr) * self.max_thrust_n


Vehicle = VEHICLE.dataclass("Vehicle", __name__, first=(("path", str),), bases=(_VehicleModel,))


def parse_vehicle(doc: dict, path: str) -> Vehicle:
    f = Fields(doc, path)
    v = VEHICLE.read(f)
    if v["thrust_max"] <= v["thrust_min"]:
        f.fail("thrust_max", f"must be > thrust_min ({v['thrust_min']}), got {v['thrust_max']}")
    if v["gravity_mps2"] > 0 and v["hover_thrust"] <= 0:
        f.fail("hover_thrust", "must be > 0 for a vehicle under gravity")
    v["thrust_axis_frd"] = v["thrust_axis_frd"] / np.linalg.norm(v["thrust_axis_frd"])
    return Vehicle(path=str(path), **v)


def load_vehicle(path: str | Path) -> Vehicle:
    return parse_vehicle(read_yaml(path), str(path))
