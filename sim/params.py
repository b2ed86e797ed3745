"""PX4 parameters the simulator honours, with PX4's bytewise PARAM_VALUE encoding, and a vehicle's
(`vehicle_params`: its profile's hover thrust, rate PIDs and limits, tilt, then --param).

INT32 values travel as their 4 bytes reinterpreted as the float `param_value`
(MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_BYTEWISE), REAL32 values as plain floats.
"""
from __future__ import annotations

import math
import struct
from dataclasses import dataclass

import numpy as np

from mavlink_px4.dialect import (
    MAV_PARAM_TYPE_INT32 as PARAM_TYPE_INT32,  # noqa: E402
    MAV_PARAM_TYPE_REAL32 as PARAM_TYPE_REAL32,  # noqa: E402
)
from sim.profile import AXES


@dataclass
class ParamSpec:
    name: str
    ptype: int
    default: float
    lo: float
    hi: float


def _f(name, default, lo, hi):
    return ParamSpec(name, PARAM_TYPE_REAL32, float(default), float(lo), float(hi))


def _i(name, default, lo, hi):
    return ParamSpec(name, PARAM_TYPE_INT32, int(default), int(lo), int(hi))


# PX4 v1.16 defaults (SIH quadrotor airframe 10040 where it differs).
SPECS = [
    _f("COM_OF_LOSS_T", 1.0, 0.0, 60.0),
    _i("COM_OBL_RC_ACT", 0, 0, 7),       # 0 Position, 1 Altitude, 2 Manual, 3 Return, 4 Land, 5 Hold
    _f("COM_DISARM_LAND", 2.0, -1.0, 20.0),
    _f("COM_DISARM_PRFLT", 10.0, -1.0, 60.0),
    _i("COM_RC_IN_MODE", 1, 0, 4),
    _f("COM_FAIL_ACT_T", 5.0, 0.0, 25.0),
    _i("NAV_DLL_ACT", 0, 0, 6),
    _i("NAV_RCL_ACT", 2, 0, 6),
    _f("MPC_THR_HOVER", 0.5, 0.1, 0.8),
    _f("MPC_LAND_SPEED", 0.7, 0.3, 5.0),
    _f("MPC_TKO_SPEED", 1.5, 0.5, 5.0),
    _f("MPC_Z_VEL_MAX_UP", 3.0, 0.5, 8.0),
    _f("MPC_Z_VEL_MAX_DN", 1.5, 0.5, 4.0),       # ground strike: touchdown faster than this
    _f("LNDMC_XY_VEL_MAX", 1.5, 0.0, 20.0),      # ground strike: touchdown faster than this
    _f("LNDMC_Z_VEL_MAX", 0.25, 0.0, 5.0),
    _f("MPC_XY_VEL_MAX", 12.0, 0.0, 20.0),
    _f("MPC_XY_CRUISE", 5.0, 0.0, 20.0),
    _f("MIS_TAKEOFF_ALT", 2.5, 0.0, 1000.0),
    _f("RTL_RETURN_ALT", 60.0, 0.0, 1000.0),
    _f("RTL_DESCEND_ALT", 30.0, 0.0, 1000.0),
    _f("MC_ROLLRATE_MAX", 220.0, 0.0, 1800.0),   # deg/s
    _f("MC_PITCHRATE_MAX", 220.0, 0.0, 1800.0),
    _f("MC_YAWRATE_MAX", 200.0, 0.0, 1800.0),
    _f("MPC_TILTMAX_AIR", 45.0, 20.0, 89.0),     # deg
    _f("MC_ROLLRATE_P", 0.15, 0.0, 10.0),
    _f("MC_ROLLRATE_I", 0.2, 0.0, 10.0),
    _f("MC_ROLLRATE_D", 0.003, 0.0, 1.0),
    _f("MC_PITCHRATE_P", 0.15, 0.0, 10.0),
    _f("MC_PITCHRATE_I", 0.2, 0.0, 10.0),
    _f("MC_PITCHRATE_D", 0.003, 0.0, 1.0),
    _f("MC_YAWRATE_P", 0.2, 0.0, 10.0),
    _f("MC_YAWRATE_I", 0.1, 0.0, 10.0),
    _f("MC_YAWRATE_D", 0.0, 0.0, 1.0),
    _i("MAV_SYS_ID", 1, 1, 250),
    _i("SYS_AUTOSTART", 10040, 0, 9999999),
]
# The rate limits (and MPC_TILTMAX_AIR) are the vehicle file's at start, as PX4's are its airframe's;
# --param may lower them, and the simulator then refuses setpoints beyond them.
RATE_MAX_NAMES = ("MC_ROLLRATE_MAX", "MC_PITCHRATE_MAX", "MC_YAWRATE_MAX")
# Rate-PID parameters are written from the vehicle file's sim block at start.
RATE_PID_NAMES = {(axis, term): f"MC_{axis.upper()}RATE_{term.upper()}"
                  for axis in ("roll", "pitch", "yaw") for term in ("p", "i", "d")}


class ParamError(ValueError):
    pass


class Params:
    """Name -> value store, ordered by name (PARAM_VALUE.param_index)."""

    def __init__(self):
        self._specs = {s.name: s for s in sorted(SPECS, key=lambda s: s.name)}
        self._values = {n: s.default for n, s in self._specs.items()}
        self.names = list(self._specs)

    def __contains__(self, name):
        return name in self._specs

    def __getitem__(self, name):
        return self._values[name]

    def spec(self, name) -> ParamSpec:
        return self._specs[name]

    def set(self, name: str, value: float) -> float:
        """Set a value (range-checked); returns the stored value. Raises ParamError."""
        if name not in self._specs:
            raise ParamError(f"unknown parameter {name!r}")
        s = self._specs[name]
        v = float(value)
        if not math.isfinite(v):
            raise ParamError(f"{name}: value must be finite, got {value!r}")
        if s.ptype == PARAM_TYPE_INT32:
            if v != int(v):
                raise ParamError(f"{name}: integer parameter, got {value!r}")
            v = int(v)
        if not (s.lo <= v <= s.hi):
            raise ParamError(f"{name}: {v} outside [{s.lo:g}, {s.hi:g}]")
        self._values[name] = v
        return v

    def index(self, name: str) -> int:
        return self.names.index(name)

    def wire_value(self, name: str) -> float:
        """The float carried by PARAM_VALUE.param_value (bytewise for INT32)."""
        s, v = self._specs[name], self._values[name]
        if s.ptype == PARAM_TYPE_INT32:
            return struct.unpack("<f", struct.pack("<i", int(v)))[0]
        return float(v)

    def from_wire(self, name: str, wire: float, ptype: int) -> float:
        """The value a PARAM_SET carries, decoded by the type the sender declares
        (integer types bytewise, REAL32 as a float)."""
        fmt = _INT_FORMATS.get(int(ptype))
        if fmt is None:
            return float(wire)
        raw = struct.pack("<f", float(wire))
        return float(struct.unpack(fmt, raw[:struct.calcsize(fmt)])[0])


_INT_FORMATS = {1: "<B", 2: "<b", 3: "<H", 4: "<h", 5: "<I", 6: "<i"}


def encode_int32(value: int) -> float:
    """The float with the same 4 bytes as int32 `value` (PX4 bytewise encoding)."""
    return struct.unpack("<f", struct.pack("<i", int(value)))[0]


def decode_int32(wire: float) -> int:
    return struct.unpack("<i", struct.pack("<f", float(wire)))[0]


def parse_cli_param(text: str) -> tuple[str, float]:
    """'NAME=VALUE' from the command line."""
    if "=" not in text:
        raise ParamError(f"--param {text!r}: expected NAME=VALUE")
    name, val = text.split("=", 1)
    try:
        return name.strip(), float(val)
    except ValueError:
        raise ParamError(f"--param {text!r}: value {val!r} is not a number") from None


def vehicle_params(profile, overrides=()) -> Params:
    """PX4's parameters for a vehicle (sim/profile.py's SimProfile): the vehicle file's hover thrust,
    rate PIDs and limits and tilt, then the (name, value) overrides (--param)."""
    veh = profile.vehicle
    params = Params()
    if veh.hover_thrust > 0:
        params.set("MPC_THR_HOVER", float(np.clip(veh.hover_thrust, 0.1, 0.8)))
    for axis, pid in zip(AXES, profile.pid):
        for term in ("p", "i", "d"):
            params.set(RATE_PID_NAMES[(axis, term)], getattr(pid, term))
    for name, r in zip(RATE_MAX_NAMES, veh.rate_max_radps):
        params.set(name, float(np.float32(np.degrees(float(r)))))
    params.set("MPC_TILTMAX_AIR", float(np.clip(getattr(veh, "tilt_max_deg", 45.0), 20.0, 89.0)))
    for name, value in overrides:
        params.set(name, value)
    return params
