"""Flight modes, arming and failsafes as PX4 v1.16's commander shows them to a companion.

The displayed mode is the failsafe action while a failsafe is active, else the user's mode
(so after a failsafe disarm the mode reads OFFBOARD again, as recorded). Results are
MAV_RESULT values. Timers run on the simulator's clock (`t`, seconds).

What PX4 would tell the user is queued in `events` as ("event", name, args): PX4's libevents ids and
arguments (sim/events.py sends them); what only the simulator has to say (a collision) as
("statustext", severity, text).
"""
from __future__ import annotations

from dataclasses import dataclass, field

from mavlink_px4 import dialect as mv
from offboard import px4
from sim.events import HEALTH_INDEX_RC, HEALTH_INDEX_SYSTEM, MODE_GROUP_OFFBOARD, MODE_GROUPS_RC

ACCEPTED, TEMPORARILY_REJECTED, DENIED, UNSUPPORTED, FAILED = (
    mv.MAV_RESULT_ACCEPTED, mv.MAV_RESULT_TEMPORARILY_REJECTED, mv.MAV_RESULT_DENIED,
    mv.MAV_RESULT_UNSUPPORTED, mv.MAV_RESULT_FAILED)
LANDED_UNDEFINED, ON_GROUND, IN_AIR, TAKEOFF, LANDING = (
    mv.MAV_LANDED_STATE_UNDEFINED, mv.MAV_LANDED_STATE_ON_GROUND, mv.MAV_LANDED_STATE_IN_AIR,
    mv.MAV_LANDED_STATE_TAKEOFF, mv.MAV_LANDED_STATE_LANDING)
# COM_OBL_RC_ACT -> (mode shown, what the vehicle does). Without RC, 0-2 cannot run: descend.
OBL_ACTIONS = {0: ("POSCTL", "descend"), 1: ("ALTCTL", "descend"), 2: ("MANUAL", "descend"),
               3: ("AUTO.RTL", "AUTO.RTL"), 4: ("AUTO.LAND", "AUTO.LAND"),
               5: ("AUTO.LOITER", "AUTO.LOITER"), 6: ("TERMINATION", "terminate"),
               7: ("AUTO.LOITER", "disarm")}
AUTO_MODES = ("AUTO.TAKEOFF", "AUTO.LOITER", "AUTO.LAND", "AUTO.RTL")
# mode shown -> px4::failsafe_action_t (what PX4's failsafe event names; COM_OBL_RC_ACT 0 without RC
# is reported as Position mode although the vehicle descends, as captured on PX4 v1.16)
FAILSAFE_ACTION = {"POSCTL": 2, "ALTCTL": 3, "MANUAL": 4, "AUTO.LOITER": 5, "AUTO.RTL": 6,
                   "AUTO.LAND": 7, "disarm": 9, "TERMINATION": 10}
# px4::arm_disarm_reason_t
ARM_REASON = {"external command": 4, "auto disarm on land": 6, "auto disarm: no takeoff": 7, "failsafe": 14}
# px4::navigation_mode_t of the modes a request can name
NAV_MODE = {"MANUAL": 0, "ALTCTL": 1, "POSCTL": 2, "AUTO.MISSION": 3, "AUTO.LOITER": 4, "AUTO.RTL": 5,
            "ACRO": 6, "OFFBOARD": 7, "STABILIZED": 8, "AUTO.TAKEOFF": 10, "AUTO.LAND": 11}


@dataclass
class Commander:
    params: object
    is_multicopter: bool
    user_mode: str = "AUTO.LOITER"
    failsafe: str | None = None        # mode shown during a failsafe
    behaviour: str | None = None       # what the navigator flies during a failsafe
    armed: bool = False
    crashed: bool = False
    landed_state: int = ON_GROUND
    t_armed: float = 0.0
    t_landed: float = 0.0
    took_off: bool = False
    last_setpoint_t: float | None = None
    events: list = field(default_factory=list)   # ("event", name, args) | ("statustext", sev, text)

    # --- state shown ------------------------------------------------------------------------
    @property
    def mode(self) -> str:
        return self.failsafe or self.user_mode

    @property
    def nav(self) -> str:
        """What the navigator should fly."""
        return self.behaviour or self.user_mode

    def custom_mode(self) -> int:
        name = self.mode if self.mode in px4.MODES else "AUTO.LOITER"
        return px4.mode_to_custom(name)

    def system_status(self) -> int:
        if self.crashed:
            return mv.MAV_STATE_EMERGENCY
        if self.failsafe:
            return mv.MAV_STATE_CRITICAL
        return mv.MAV_STATE_ACTIVE if self.armed else mv.MAV_STATE_STANDBY

    def prearm_ok(self, t: float) -> bool:
        """SYS_STATUS's pre-arm bit: not crashed, no RC mode, and in Offboard a live setpoint stream."""
        if self.crashed or self.mode in px4.RC_MODES:
            return False
        return self.mode != "OFFBOARD" or self.stream_live(t)

    def stream_live(self, t: float) -> bool:
        return (self.last_setpoint_t is not None
                and t - self.last_setpoint_t <= float(self.params["COM_OF_LOSS_T"]))

    def event(self, name: str, *args) -> None:
        self.events.append(("event", name, args))

    def _modeswitch_refused(self, name: str) -> None:
        self.event("commander_modeswitch_not_avail", px4.mode_to_custom(name), NAV_MODE.get(name, 255))

    # --- commands -----------------------------------------------------------------------------
    def request_mode(self, name: str, t: float) -> int:
        if name not in px4.MODES:
            return DENIED
        if self.armed and name in px4.RC_MODES:
            self._modeswitch_refused(name)           # no manual control input
            return TEMPORARILY_REJECTED
        if self.armed and name == "OFFBOARD" and not self.stream_live(t):
            self._modeswitch_refused(name)           # no offboard signal
            return TEMPORARILY_REJECTED
        if not self.is_multicopter and name in ("AUTO.TAKEOFF", "AUTO.LAND", "AUTO.RTL"):
            return DENIED
        self.user_mode = name              # leaving a failsafe by a mode change: PX4 sends no event
        self.failsafe = self.behaviour = None
        if name == "AUTO.RTL":
            self.event("commander_rtl")
        elif name == "AUTO.LAND":
            self.event("commander_landing_current_pos")
        return ACCEPTED

    def arm(self, t: float, force: bool = False) -> int:
        if self.armed:
            return ACCEPTED
        if self.crashed:
            self.event("commander_arm_denied_resolve_failures")
            return TEMPORARILY_REJECTED
        if not force:
            # PX4: the failing arming check (error level), then "Arming denied: Resolve system
            # health failures first"
            if self.mode == "OFFBOARD" and not self.stream_live(t):
                self.event("check_modes_offboard_signal", MODE_GROUP_OFFBOARD, HEALTH_INDEX_SYSTEM)
                self.event("commander_arm_denied_resolve_failures")
                return TEMPORARILY_REJECTED
            if self.mode in px4.RC_MODES:
                self.event("check_modes_manual_control", MODE_GROUPS_RC, HEALTH_INDEX_RC)
                self.event("commander_arm_denied_resolve_failures")
                return TEMPORARILY_REJECTED
            if self.is_multicopter and self.mode in ("AUTO.LAND", "AUTO.RTL"):
                self.event("commander_arm_denied_resolve_failures")
                return TEMPORARILY_REJECTED
        self.armed, self.t_armed, self.took_off = True, t, not self.is_multicopter
        self.event("commander_armed_by", ARM_REASON["external command"])
        return ACCEPTED

    def disarm(self, t: float, force: bool = False, reason: str = "external command") -> int:
        if not self.armed:
            return ACCEPTED
        if (not force and self.is_multicopter and self.landed_state not in (ON_GROUND,)
                and reason == "external command"):
            self.event("commander_disarm_denied_not_landed")
            return TEMPORARILY_REJECTED
        self.armed = False
        self.failsafe = self.behaviour = None
        self.event("commander_disarmed_by", ARM_REASON.get(reason, ARM_REASON["external command"]))
        return ACCEPTED

    # --- periodic -------------------------------------------------------------------------------
    def setpoint_received(self, t: float) -> None:
        self.last_setpoint_t = t

    def update(self, t: float, landed_state: int) -> None:
        """Land detector result in; auto-disarm and offboard-loss failsafe out."""
        prev = self.landed_state
        self.landed_state = landed_state
        if self.armed and prev == ON_GROUND and landed_state != ON_GROUND:
            self.event("commander_takeoff_detected")
        if self.armed and prev != ON_GROUND and landed_state == ON_GROUND:
            self.event("commander_landing_detected")
        if landed_state in (IN_AIR, TAKEOFF, LANDING):
            self.took_off = True
        if not self.armed:
            return
        if self.is_multicopter and landed_state == ON_GROUND:
            if prev != ON_GROUND:
                self.t_landed = t
            if self.took_off:
                lim = float(self.params["COM_DISARM_LAND"])
                if lim > 0 and t - self.t_landed >= lim:
                    self.disarm(t, reason="auto disarm on land")
                    self.took_off = False
                    return
            else:
                lim = float(self.params["COM_DISARM_PRFLT"])
                if lim > 0 and t - self.t_armed >= lim:
                    self.disarm(t, reason="auto disarm: no takeoff")
                    return
        if self.user_mode == "OFFBOARD" and self.failsafe is None and not self.stream_live(t):
            act = int(self.params["COM_OBL_RC_ACT"])
            shown, what = OBL_ACTIONS.get(act, OBL_ACTIONS[0])
            if not self.is_multicopter:
                shown, what = "AUTO.LOITER", "AUTO.LOITER"
            action = FAILSAFE_ACTION["disarm" if what == "disarm" else shown]
            self.event("commander_failsafe_enter_generic", px4.mode_to_custom("OFFBOARD"), action)
            if what == "disarm" or what == "terminate":
                self.disarm(t, force=True, reason="failsafe")
                return
            self.failsafe, self.behaviour = shown, what

    def crash(self, text: str) -> None:
        self.crashed = True
        self.armed = False
        self.events.append(("statustext", 2, text))     # the simulator's own news: no PX4 event
