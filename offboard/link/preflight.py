"""Preflight check from PX4's parameters (docs/COMPANION.md, "Preflight check").

On connect the companion reads the parameters that decide whether offboard flight is safe and
what the vehicle can do (PARAM_REQUEST_READ / PARAM_VALUE, with retries: the link's
`read_params`), and checks them against what the mission needs:

| parameter | refused when | warned when |
|---|---|---|
| COM_OF_LOSS_T (s) | > 2 s (PX4 keeps flying the last body-rate setpoint that long), or < 5 control periods (the stream "lost" between setpoints) | > 1 s, or not reported |
| COM_OBL_RC_ACT | not one of PX4's actions 0..7; 6 Terminate or 7 Disarm (the vehicle falls); 1 Altitude or 2 Stabilized (pilot modes) with no RC | 0 Position without RC (PX4 descends keeping its horizontal velocity), 3 Return (straight home over the obstacles) |
| COM_RC_IN_MODE | | not 0..4 |
| MC_ROLLRATE_MAX, MC_PITCHRATE_MAX, MC_YAWRATE_MAX (deg/s) | <= 0 | < 30 deg/s, or differs from the vehicle file |
| MPC_TILTMAX_AIR (deg) | outside 5..89 | differs from the vehicle file |
| MAV_1_CONFIG, SER_TEL2_BAUD, MAV_1_MODE, MAV_1_RATE (serial links only) | | instance 1 off or on another port, TELEM2's baud not the link's, a mode that is not an onboard one, Onboard's full streams on a line of 115200 baud or less |

"No RC": COM_RC_IN_MODE 4 (stick input disabled), or SYS_STATUS does not show a healthy RC
receiver. The envelope (vehicle `rate_max_radps` [roll, pitch, yaw] rad/s, `tilt_max_deg`) is
PX4's where PX4 reported it, the vehicle file's otherwise, and `envelope_source` says which.
This module is pure apart from `run` (which talks through the link).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

RATE_PARAMS = ("MC_ROLLRATE_MAX", "MC_PITCHRATE_MAX", "MC_YAWRATE_MAX")
SAFETY_PARAMS = ("COM_OF_LOSS_T", "COM_OBL_RC_ACT", "COM_RC_IN_MODE")
ENVELOPE_PARAMS = (*RATE_PARAMS, "MPC_TILTMAX_AIR")
SERIAL_PARAMS = ("MAV_1_CONFIG", "SER_TEL2_BAUD", "MAV_1_MODE", "MAV_1_RATE")
INT_PARAMS = frozenset({"COM_OBL_RC_ACT", "COM_RC_IN_MODE", *SERIAL_PARAMS})

OBL_ACTIONS = {0: "Position mode", 1: "Altitude mode", 2: "Stabilized", 3: "Return mode", 4: "Land mode",
               5: "Hold mode", 6: "Terminate", 7: "Disarm"}
RC_IN_MODES = {0: "RC Transmitter only", 1: "Joystick only", 2: "RC and Joystick with fallback",
               3: "RC or Joystick keep first", 4: "Stick input disabled"}
MAV_MODES = {0: "Normal", 1: "Custom", 2: "Onboard", 3: "OSD", 4: "Magic", 5: "Config", 7: "Minimal",
             8: "External Vision", 10: "Gimbal", 11: "Onboard Low Bandwidth", 12: "uAvionix", 13: "Low Bandwidth"}
ONBOARD_MODES = {2, 11, 8}
SERIAL_PORTS = {101: "TELEM 1", 102: "TELEM 2", 103: "TELEM 3", 104: "TELEM/SERIAL 4"}
OF_LOSS_REFUSE_S, OF_LOSS_WARN_S = 2.0, 1.0
RATE_WARN_DEGS = 30.0


@dataclass(frozen=True)
class Finding:
    level: str              # "ok" | "info" | "warn" | "refuse"
    param: str
    value: object
    text: str

    def line(self) -> str:
        shown = "not reported" if self.value is None else f"{self.value:g}" if isinstance(self.value, float) \
            else str(self.value)
        return f"{self.level.upper():6} {self.param} = {shown}: {self.text}"


@dataclass
class Report:
    values: dict                         # name -> value PX4 reported (missing: not reported)
    findings: list = field(default_factory=list)
    rate_max_radps: list | None = None   # the envelope to fly with
    tilt_max_deg: float | None = None
    envelope_source: dict = field(default_factory=dict)   # field -> "PX4 NAME" | "vehicle file"
    rc_present: bool | None = None
    seconds: float | None = None

    @property
    def refusals(self) -> list:
        return [f for f in self.findings if f.level == "refuse"]

    @property
    def warnings(self) -> list:
        return [f for f in self.findings if f.level == "warn"]

    @property
    def refused(self) -> bool:
        return bool(self.refusals)

    def envelope_line(self) -> str:
        r = self.rate_max_radps
        rates = "/".join(f"{x:.3g}" for x in r) if r else "?"
        return (f"envelope: rate max roll/pitch/yaw {rates} rad/s ({self.envelope_source.get('rate_max_radps')}), "
                f"tilt max {self.tilt_max_deg:g} deg ({self.envelope_source.get('tilt_max_deg')})")

    def as_dict(self) -> dict:
        return {"values": {k: v for k, v in sorted(self.values.items())},
                "findings": [{"level": f.level, "param": f.param, "value": f.value, "text": f.text}
                             for f in self.findings],
                "refused": self.refused, "rate_max_radps": self.rate_max_radps, "tilt_max_deg": self.tilt_max_deg,
                "envelope_source": dict(self.envelope_source), "rc_present": self.rc_present,
                "seconds": self.seconds}


def wanted(serial: bool) -> list[str]:
    """The parameters to read (the link's only on a serial link: PX4 SITL's UDP links have none)."""
    return [*SAFETY_PARAMS, *ENVELOPE_PARAMS, *(SERIAL_PARAMS if serial else ())]


def _finite(v) -> bool:
    return isinstance(v, (int, float)) and math.isfinite(float(v))


def evaluate(values: dict, *, file_rate_max_radps, file_tilt_max_deg: float, rate_hz: float,
             baud: int | None = None, rc_healthy: bool | None = None) -> Report:
    """The findings and the envelope for the parameters PX4 reported (`values`; a missing name was
    not reported). Pure: tested without a vehicle."""
    rep = Report(dict(values))
    add = lambda level, name, text: rep.findings.append(Finding(level, name, values.get(name), text))  # noqa: E731

    # -- RC ------------------------------------------------------------------------------------
    rc_mode = values.get("COM_RC_IN_MODE")
    if rc_mode is None:
        add("warn", "COM_RC_IN_MODE", "not reported; whether a pilot's sticks can take over is unknown")
    elif rc_mode not in RC_IN_MODES:
        add("warn", "COM_RC_IN_MODE", "not one of PX4's input modes (0..4)")
    else:
        add("ok", "COM_RC_IN_MODE", RC_IN_MODES[rc_mode])
    rep.rc_present = False if rc_mode == 4 else rc_healthy
    no_rc = rep.rc_present is not True
    why_no_rc = ("COM_RC_IN_MODE 4: stick input disabled" if rc_mode == 4 else
                 "no healthy RC receiver in SYS_STATUS" if rc_healthy is False else "no RC seen")

    # -- offboard-loss failsafe ------------------------------------------------------------------
    t = values.get("COM_OF_LOSS_T")
    floor = max(0.1, 5.0 / float(rate_hz))
    if t is None:
        add("warn", "COM_OF_LOSS_T", "not reported; PX4's offboard-loss timeout is unknown (its default is 1 s)")
    elif not _finite(t) or t > OF_LOSS_REFUSE_S:
        add("refuse", "COM_OF_LOSS_T", f"PX4 keeps flying the companion's last body-rate setpoint for {t:g} s after the "
            f"stream stops (more than {OF_LOSS_REFUSE_S:g} s); set COM_OF_LOSS_T 1 (PX4's default)")
    elif t < floor:
        add("refuse", "COM_OF_LOSS_T", f"shorter than 5 setpoint periods at {rate_hz:g} Hz ({floor:g} s): PX4 would "
            f"declare the stream lost between setpoints; set COM_OF_LOSS_T 1 (PX4's default)")
    elif t > OF_LOSS_WARN_S:
        add("warn", "COM_OF_LOSS_T", f"PX4 flies the last setpoint for {t:g} s after the stream stops; 1 s is the default")
    else:
        add("ok", "COM_OF_LOSS_T", f"offboard loss declared {t:g} s after the last setpoint")

    act = values.get("COM_OBL_RC_ACT")
    if act is None:
        add("warn", "COM_OBL_RC_ACT", "not reported; what PX4 does when the companion stops is unknown")
    elif act not in OBL_ACTIONS:
        add("refuse", "COM_OBL_RC_ACT", "not one of PX4's offboard-loss actions (0..7): nothing defined happens when "
            "the companion stops; set COM_OBL_RC_ACT 5 (Hold mode)")
    elif act in (6, 7):
        add("refuse", "COM_OBL_RC_ACT", f"{OBL_ACTIONS[act]}: the motors stop in flight when the stream drops and the "
            "vehicle falls; set COM_OBL_RC_ACT 5 (Hold mode)")
    elif act in (1, 2) and no_rc:
        add("refuse", "COM_OBL_RC_ACT", f"{OBL_ACTIONS[act]} needs a pilot on the sticks and there is none "
            f"({why_no_rc}); set COM_OBL_RC_ACT 5 (Hold mode)")
    elif act == 0 and no_rc:
        add("warn", "COM_OBL_RC_ACT", f"Position mode without RC ({why_no_rc}): on offboard loss PX4 descends, "
            "keeping its horizontal velocity, and lands; COM_OBL_RC_ACT 5 (Hold mode) stops where it is")
    elif act == 3:
        add("warn", "COM_OBL_RC_ACT", "Return mode: on offboard loss PX4 climbs and flies home in a straight line, "
            "over whatever the companion was avoiding")
    else:
        add("ok", "COM_OBL_RC_ACT", OBL_ACTIONS[act])

    # -- envelope --------------------------------------------------------------------------------
    file_rates = [float(x) for x in file_rate_max_radps]
    rates, src = [], []
    for k, name in enumerate(RATE_PARAMS):
        v = values.get(name)
        if v is None:
            add("info", name, f"not reported; the vehicle file's {math.degrees(file_rates[k]):.0f} deg/s is used")
            rates.append(file_rates[k])
            src.append(False)
        elif not _finite(v) or v <= 0:
            add("refuse", name, "no rate is allowed on this axis: the law could not steer; set it to the vehicle's "
                "rate limit (PX4's default 220 deg/s roll/pitch, 200 yaw)")
            rates.append(file_rates[k])
            src.append(False)
        else:
            rad = math.radians(float(v))
            rates.append(rad)
            src.append(True)
            if v < RATE_WARN_DEGS:
                add("warn", name, f"{v:g} deg/s is slow for avoidance; the companion keeps to it")
            elif abs(rad - file_rates[k]) > 0.01 * file_rates[k]:
                add("warn", name, f"the vehicle file says {math.degrees(file_rates[k]):.0f} deg/s; PX4's is used")
            else:
                add("ok", name, f"{rad:.3f} rad/s")
    rep.rate_max_radps = rates
    rep.envelope_source["rate_max_radps"] = ("PX4 MC_*RATE_MAX" if all(src) else "vehicle file" if not any(src)
                                             else "PX4 MC_*RATE_MAX where reported, else the vehicle file")
    tilt = values.get("MPC_TILTMAX_AIR")
    if tilt is None:
        add("info", "MPC_TILTMAX_AIR", f"not reported; the vehicle file's {file_tilt_max_deg:g} deg is used")
        rep.tilt_max_deg, rep.envelope_source["tilt_max_deg"] = float(file_tilt_max_deg), "vehicle file"
    elif not _finite(tilt) or not 5.0 <= tilt <= 89.0:
        add("refuse", "MPC_TILTMAX_AIR", "outside 5..89 deg: no usable tilt limit (PX4's default is 45)")
        rep.tilt_max_deg, rep.envelope_source["tilt_max_deg"] = float(file_tilt_max_deg), "vehicle file"
    else:
        rep.tilt_max_deg, rep.envelope_source["tilt_max_deg"] = float(tilt), "PX4 MPC_TILTMAX_AIR"
        if abs(tilt - file_tilt_max_deg) > 0.5:
            add("warn", "MPC_TILTMAX_AIR", f"the vehicle file says {file_tilt_max_deg:g} deg; PX4's is used")
        else:
            add("ok", "MPC_TILTMAX_AIR", f"{tilt:g} deg")

    # -- the link itself (serial only) -------------------------------------------------------------
    if baud:
        _link_findings(values, baud, add)
    return rep


def _link_findings(values: dict, baud: int, add) -> None:
    cfg, tel2 = values.get("MAV_1_CONFIG"), values.get("SER_TEL2_BAUD")
    mode, rate = values.get("MAV_1_MODE"), values.get("MAV_1_RATE")
    if cfg is None:
        add("info", "MAV_1_CONFIG", "not on this vehicle (PX4 SITL has no serial ports); the link is what it is")
    elif cfg == 0:
        add("warn", "MAV_1_CONFIG", "MAVLink instance 1 is off: the companion reaches PX4 through another port")
    elif cfg != 102:
        add("info", "MAV_1_CONFIG", f"instance 1 on {SERIAL_PORTS.get(cfg, f'port {cfg}')}, not TELEM 2")
    else:
        add("ok", "MAV_1_CONFIG", "TELEM 2")
    if tel2 is not None and cfg == 102 and tel2 != baud:
        add("warn", "SER_TEL2_BAUD", f"TELEM 2 runs at {tel2} baud, the link at {baud}: this is not that port, "
            "or one side is misconfigured")
    elif tel2 is not None and cfg == 102:
        add("ok", "SER_TEL2_BAUD", f"{tel2} baud, as the link")
    if mode is not None and cfg not in (None, 0):
        if mode not in ONBOARD_MODES:
            add("warn", "MAV_1_MODE", f"{MAV_MODES.get(mode, mode)}: not an onboard mode (2 Onboard, "
                "11 Onboard Low Bandwidth); PX4 may not stream what the companion needs")
        elif mode == 2 and baud <= 115200:
            add("warn", "MAV_1_MODE", f"Onboard's full streams exceed a {baud}-baud line and PX4 scales every "
                "stream down, the state too: MAV_1_MODE 11 (Onboard Low Bandwidth), or a faster SER_TEL2_BAUD")
        else:
            add("ok", "MAV_1_MODE", MAV_MODES[mode])
    if rate is not None and cfg not in (None, 0) and rate > 0 and rate > baud / 10.0:
        add("warn", "MAV_1_RATE", f"{rate} B/s is more than the {baud}-baud line carries ({baud // 10} B/s)")


def apply(vehicle, rep: Report):
    """The vehicle with the envelope the preflight chose (dataclasses.replace: a new object)."""
    return replace(vehicle, rate_max_radps=[float(x) for x in rep.rate_max_radps], tilt_max_deg=float(rep.tilt_max_deg))


def run(link, vehicle, rate_hz: float, timeout_s: float = 4.0) -> Report:
    """Read the parameters through `link` (either backend) and evaluate them."""
    import time
    t0 = time.monotonic()
    serial = getattr(link.url, "scheme", "") == "serial"
    values = link.read_params(wanted(serial), timeout_s=timeout_s)
    rep = evaluate(values, file_rate_max_radps=vehicle.rate_max_radps, file_tilt_max_deg=vehicle.tilt_max_deg,
                   rate_hz=rate_hz, baud=link.url.baud if serial else None,
                   rc_healthy=getattr(link, "rc_healthy", None))
    rep.seconds = round(time.monotonic() - t0, 3)
    if serial and hasattr(link, "set_budget"):
        r = values.get("MAV_1_RATE")
        if values.get("MAV_1_CONFIG") not in (None, 0) and r:
            link.set_budget(float(r))
    return rep
