"""Flight modes, arming and failsafes as PX4 v1.16's commander shows them to a companion.

The displayed mode is the failsafe action while a failsafe is active, else the user's mode
(so after a failsafe disarm the mode reads OFFBOARD again, as recorded). Results are
MAV_RESULT values. Timers run on the simulator's clock (`t`, seconds).
"""
from __future__ import annotations

from dataclasses import dataclass, field

from offboard import px4

ACCEPTED, TEMPORARILY_REJECTED, DENIED, UNSUPPORTED, FAILED = 0, 1, 2, 3, 4
LANDED_UNDEFINED, ON_GROUND, IN_AIR, TAKEOFF, LANDING = 0, 1, 2, 3, 4
# COM_OBL_RC_ACT -> (mode shown, what the vehicle does). Without RC, 0-2 cannot run: descend.
OBL_ACTIONS = {0: ("POSCTL", "descend"), 1: ("ALTCTL", "descend"), 2: ("MANUAL", "descend"),
               3: ("AUTO.RTL", "AUTO.RTL"), 4: ("AUTO.LAND", "AUTO.LAND"),
               5: ("AUTO.LOITER", "AUTO.LOITER"), 6: ("TERMINATION", "terminate"),
               7: ("AUTO.LOITER", "disarm")}
AUTO_MODES = ("AUTO.TAKEOFF", "AUTO.LOITER", "AUTO.LAND", "AUTO.RTL")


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
    events: list = field(default_factory=list)   # (severity, text) to report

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
            return 6  # MAV_STATE_EMERGENCY
        if self.failsafe:
            return 5  # MAV_STATE_CRITICAL
        return 4 if self.armed else 3  # ACTIVE / STANDBY

    def stream_live(self, t: float) -> bool:
        return (self.last_setpoint_t is not None
                and t - self.last_setpoint_t <= float(self.params["COM_OF_LOSS_T"]))

    def _note(self, severity: int, text: str) -> None:
        self.events.append((severity, text))

    # --- commands -----------------------------------------------------------------------------
    def request_mode(self, name: str, t: float) -> int:
        if name not in px4.MODES:
            return DENIED
        if self.armed and name in px4.RC_MODES:
            self._note(4, f"Switching to {name} is currently not possible: no manual control input")
            return TEMPORARILY_REJECTED
        if self.armed and name == "OFFBOARD" and not self.stream_live(t):
            self._note(4, "Switching to Offboard is currently not possible: no offboard signal")
            return TEMPORARILY_REJECTED
        if not self.is_multicopter and name in ("AUTO.TAKEOFF", "AUTO.LAND", "AUTO.RTL"):
            return DENIED
        self.user_mode = name
        if self.failsafe:
            self._note(6, "Failsafe cleared by mode change")
        self.failsafe = self.behaviour = None
        return ACCEPTED

    def arm(self, t: float, force: bool = False) -> int:
        if self.armed:
            return ACCEPTED
        if self.crashed:
            self._note(3, "Arming denied: vehicle crashed")
            return TEMPORARILY_REJECTED
        if not force:
            if self.mode == "OFFBOARD" and not self.stream_live(t):
                self._note(4, "Arming denied: no offboard signal")
                return TEMPORARILY_REJECTED
            if self.mode in px4.RC_MODES:
                self._note(4, "Arming denied: no manual control input")
                return TEMPORARILY_REJECTED
            if self.is_multicopter and self.mode in ("AUTO.LAND", "AUTO.RTL"):
                self._note(4, f"Arming denied: not possible in {self.mode}")
                return TEMPORARILY_REJECTED
        self.armed, self.t_armed, self.took_off = True, t, not self.is_multicopter
        self._note(6, "Armed by external command")
        return ACCEPTED

    def disarm(self, t: float, force: bool = False, reason: str = "external command") -> int:
        if not self.armed:
            return ACCEPTED
        if (not force and self.is_multicopter and self.landed_state not in (ON_GROUND,)
                and reason == "external command"):
            self._note(4, "Disarming denied: not landed")
            return TEMPORARILY_REJECTED
        self.armed = False
        self.failsafe = self.behaviour = None
        self._note(6, f"Disarmed by {reason}")
        return ACCEPTED

    # --- periodic -------------------------------------------------------------------------------
    def setpoint_received(self, t: float) -> None:
        self.last_setpoint_t = t

    def update(self, t: float, landed_state: int) -> None:
        """Land detector result in; auto-disarm and offboard-loss failsafe out."""
        prev = self.landed_state
        self.landed_state = landed_state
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
            self._note(2, f"Failsafe: no offboard signal, action {shown}"
                          + (" (no RC: emergency descend)" if what == "descend" else ""))
            if not self.is_multicopter:
                shown, what = "AUTO.LOITER", "AUTO.LOITER"
            if what == "disarm" or what == "terminate":
                self.disarm(t, force=True, reason="failsafe")
                return
            self.failsafe, self.behaviour = shown, what

    def crash(self, text: str) -> None:
        self.crashed = True
        self.armed = False
        self._note(2, text)
