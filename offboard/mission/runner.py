"""The mission state machine: stream, OFFBOARD, arm, climb, fly, hold or land, report.

One loop, one tick per control period. Each tick: wait for the period (lockstep: for the step),
check the abort conditions, advance the phase, then compute and send one setpoint if the phase
streams. PX4 conventions (../shared/px4_reference/README.md): a mode counts only when the
HEARTBEAT shows it (DO_SET_MODE is ACKed twice); refusals come as COMMAND_ACK results.
"""
from __future__ import annotations

import math
import threading
import time
from dataclasses import dataclass, field

import numpy as np

from mavlink_px4 import dialect as mv

from .. import defaults, frames
from ..control import ControlLawError, InsideObstacleError, clearance
from ..frames import tilt_deg
from ..link.rangefinder import RangeHeight
from ..outcome import Outcome
from ..spin import DEFAULT_SPIN_S
from .clock import LockstepClock, LockstepStall, RealtimeClock
from .controller import MARGIN_SLACK_M, Controller
from .options import FLY as FLY_OPTIONS
from .progress import ProgressMonitor

MAV_CMD_DO_SET_MODE, MAV_CMD_COMPONENT_ARM_DISARM = mv.MAV_CMD_DO_SET_MODE, mv.MAV_CMD_COMPONENT_ARM_DISARM
ACK_ACCEPTED, ACK_IN_PROGRESS = mv.MAV_RESULT_ACCEPTED, mv.MAV_RESULT_IN_PROGRESS
LANDED_ON_GROUND = mv.MAV_LANDED_STATE_ON_GROUND

# Phases; STREAMING_PHASES send a setpoint every tick.
WAIT_POSITION, PRESTREAM, REQUEST_OFFBOARD, ARMING, CLIMB, FLY, AT_GOAL, EXIT_HOLD, LANDING, \
    IDLE, DONE = ("wait_position", "prestream", "request_offboard", "arming", "climb", "fly",
                  "at_goal", "exit_hold", "landing", "idle", "done")
LAW_PHASES = {PRESTREAM, REQUEST_OFFBOARD, ARMING, CLIMB, FLY, AT_GOAL}


def _dist(a, b) -> float:
    """|a - b| (|a| when b is None) of 3-vectors, on Python floats (per tick; np.linalg.norm of a
    3-vector costs a few microseconds)."""
    x, y, z = np.asarray(a, float).reshape(3).tolist()
    if b is not None:
        bx, by, bz = np.asarray(b, float).reshape(3).tolist()
        x, y, z = x - bx, y - by, z - bz
    return math.sqrt(x * x + y * y + z * z)


LOW_START_M = 0.5          # a flight that starts lower than this above the ground climbs first
FACE_VELOCITY_MPS = 0.5    # sensing with a camera: above this speed the nose follows the velocity,
FACE_UNSEEN_MPS = 0.15     # ... and above this one too when it goes into space the map has not seen
#                            (a sensed forest: the law slid sideways at 0.3-0.5 m/s, the nose on the
#                            subgoal, into a trunk 60-90 deg off it that was never seen)
VIEW_CRAWL_MPS = 0.5       # sensing with a camera: the route's speed while moving outside its view
VIEW_SLACK_RAD = math.radians(30.0)   # ... well outside it: past each half-angle by this (at the edge
#                               the law steers round what it sees; held there, 9 of 83 forests failed)
VIEW_AHEAD_S = 1.0         # ... into space unknown to the map: the tube swept in this long at the speed
VIEW_NEAR_M = 0.3          # ... from this far out (the camera's 0.2 m minimum range: never looked at)
VIEW_UNKNOWN_FRAC = 0.1    # ... more than this share of it unknown
CAMERA_YAW_RATE_RADPS = 1.0   # sensing with a camera: the nose turns this fast (the gains' 0.5 left a
#                               trunk 54 deg off the nose while the vehicle flew at it)


def _replan(replan, p_ned, avoid, obstacle_map=None):
    """A new follower, or None when there is no route on what is known now."""
    try:
        return replan(p_ned, avoid, obstacle_map)
    except ValueError:                  # NoRouteError
        return None


@dataclass
class MissionConfig:
    goal_ned: np.ndarray
    start_ned: np.ndarray | None = None     # climb target when the vehicle starts on the ground
    rate_hz: float = defaults.RATE_HZ
    lockstep: bool = False
    lockstep_tolerance_ms: float = FLY_OPTIONS["lockstep_tolerance_ms"].default    # see LockstepClock
    lockstep_resend_s: float = FLY_OPTIONS["lockstep_resend_ms"].default / 1000.0  # LockstepClock's re-send timeout (wall)
    lockstep_spin_s: float = DEFAULT_SPIN_S           # LockstepClock: poll this long before blocking (offboard.spin)
    t_max_s: float = defaults.T_MAX_S                   # mission time from the first OFFBOARD request
    land: bool = False
    hold_at_goal: bool = False               # daemon: stay in OFFBOARD at the goal
    loiter_s: float = FLY_OPTIONS["loiter_s"].default   # fly: hold the goal under the law this long first
    # Reached: within pos_tol_m and below vel_tol_mps for dwell_s on end (PX4's estimate is noisy:
    # docs/COMPANION.md "Goal and climb criteria" gives the measured noise behind the defaults; they
    # are the command options' fallbacks, declared once in offboard/mission/options.py).
    pos_tol_m: float = FLY_OPTIONS["pos_tol"].fallback
    vel_tol_mps: float = FLY_OPTIONS["vel_tol"].fallback
    dwell_s: float = FLY_OPTIONS["dwell"].fallback
    climb_tol_m: float = 0.5
    climb_vel_tol_mps: float = 0.5
    climb_dwell_s: float = 0.5
    climb_timeout_s: float = FLY_OPTIONS["climb_timeout"].fallback
    stale_s: float = 0.5
    prestream_s: float = 1.0
    mode_timeout_s: float = 3.0              # heartbeats come at 1 Hz
    land_timeout_s: float = 60.0
    takeoff_alt_m: float = 2.0               # climb height when no start point is given
    ground_touch_m: float = 0.1              # in flight, an estimate this near the ground is a ground contact
    sinking_guard_m: float = 0.25            # ... this near, sinking under its aim: a hand-over (_sinking)
    route_update_s: float = 0.1              # the route follower's subgoal is re-chosen at most this often


@dataclass
class Report:
    outcome: Outcome | None = None
    reason: str = ""
    reached: bool = False
    time_to_goal: float | None = None
    min_clearance: float = float("inf")
    final_error_m: float | None = None
    setpoints_sent: int = 0
    resends: int = 0
    rate_saturated_ticks: int = 0
    thrust_min_sent: float = float("inf")
    thrust_max_sent: float = float("-inf")
    max_rate_sent: float = 0.0
    envelope_ticks: int = 0              # ticks where the envelope changed the law's g_d (envelope.py)
    max_tilt_deg: float = 0.0            # largest tilt of the attitude estimate, climb onwards
    lowest_height_m: float | None = None  # lowest estimated height above the ground once the climb was done
    crash: dict | None = None            # what the vehicle and the companion saw of a crash
    nearest_obstacle: dict | None = None  # a margin abort's obstacle (ObstacleMap.nearest)
    stalls: list = field(default_factory=list)   # where and when the progress monitor saw a stall
    replans: int = 0
    V1_start: float | None = None
    hold_confirmed: bool | None = None
    hold_point: dict | None = None       # an abort's Hold point back along the path (_safe_hold_point)
    events: list = field(default_factory=list)


class Mission:
    def __init__(self, link, controller: Controller, cfg: MissionConfig, obstacle_map,
                 recorder=None, log=None):
        self.link, self.ctl, self.cfg, self.map = link, controller, cfg, obstacle_map
        self.recorder, self.log = recorder, (log or (lambda event, **kw: None))
        self.certificate = None        # optional mission.certificate.Certificate, updated every law tick
        self.clock = (LockstepClock(link, cfg.rate_hz, resend_s=cfg.lockstep_resend_s,
                                    tolerance_ms=cfg.lockstep_tolerance_ms, spin_s=cfg.lockstep_spin_s)
                      if cfg.lockstep else RealtimeClock(link, cfg.rate_hz))
        self.margin = controller.margin_m       # obstacles are grown by this (Controller)
        self.report = Report()
        self.phase = WAIT_POSITION
        self.goal_ned = np.asarray(cfg.goal_ned, float)
        self.target_ned = self.goal_ned
        self._phase_t = 0.0
        self._phase_wall = time.monotonic()
        self._t_fly = None
        self._t_first_offboard = None
        self._offboard_confirmed = False
        self._hold_requested = False
        self._pending_outcome: tuple[Outcome, str] | None = None
        self._last_tick = None
        self._neutral = False
        self._sat_near_since: float | None = None   # rates saturated near a surface since (mission s)
        self._needs_climb = False
        self._interrupt: str | None = None
        self._held_since: float | None = None   # dwell timer of the climb / goal criteria
        self.follower = None           # optional route.RouteFollower: the law's goal is its subgoal
        self.replan = None             # optional callable(p_ned, avoid, map or None) -> RouteFollower (raises NoRouteError)
        self.progress = ProgressMonitor()
        self._avoid: list = []         # (centre NED, radius) regions marked after stalls
        self.view_ticks = {"outside": 0, "capped": 0}   # camera: ticks moving well outside its view, and capped
        self._legs: list = []          # the daemon's `path`: the waypoints after the current one
        self._t0 = None                # clock time of the first tick: mission time starts there
        self._cert_target = None       # the goal the certificate's V window is about
        self._t_route = -1e9
        self.height = RangeHeight(obstacle_map)   # the rangefinder's correction of PX4's height
        self.onboard = None            # optional sense.onboard.OnboardMap: the map the sensors build
        self._t_sensed_replan = -1e9
        self._replan_job = None        # real time: the replan running on its thread
        self.face_travel = False       # turn the nose toward the subgoal (a forward-looking sensor)
        self.shown = None              # optional sense.px4out.ObstacleDistanceOut: what PX4 is shown
        self._flown: list = []         # the path flown, every FLOWN_EVERY_S (a Hold point on an abort)
        self._t_flown = -1e9
        self._reposition_wall: float | None = None   # when a Hold point was asked (DO_REPOSITION), wall
        self._g_sensed = float(self.margin)   # the sensed objects' growth (_sensed_growth)
        self._t_g_sensed = 0.0

    def state(self):
        """The vehicle's state as the mission uses it: the link's, with the height corrected by
        the downward rangefinder where there is one (link/rangefinder.py)."""
        self.height.obstacle_map = self.map
        return self.height.correct(self.link.state)

    # -- helpers -----------------------------------------------------------------------------
    def _enter(self, phase: str) -> None:
        self.log("phase", phase=phase, frm=self.phase, t_mission=round(self.mission_t(), 3))
        self.phase, self._phase_t, self._phase_wall = phase, self.clock.now(), time.monotonic()

    def mission_t(self) -> float:
        """Seconds since the mission's first tick, on the mission clock (the vehicle's in lockstep)."""
        if self._t0 is None:
            return 0.0
        return self.clock.now() - self._t0

    def _in_phase_s(self) -> float:
        return self.clock.now() - self._phase_t

    def _phase_wall_s(self) -> float:
        return time.monotonic() - self._phase_wall

    def _timed_out(self, limit_s: float) -> bool:
        """Past `limit_s` on both clocks (in lockstep a simulator may send HEARTBEAT on either),
        or past 3 x limit_s of wall time whatever the mission clock says."""
        wall = self._phase_wall_s()
        return (self._in_phase_s() > limit_s and wall > limit_s) or wall > 3 * limit_s

    def _acks_since(self, command: int, t_wall: float):
        return [a for a in self.link.acks if a.command == command and a.t_wall >= t_wall]

    def _refusal(self, command: int) -> int | None:
        for a in self._acks_since(command, self._phase_wall):
            if a.result not in (ACK_ACCEPTED, ACK_IN_PROGRESS):
                return a.result
        return None

    def _finish(self, outcome: Outcome, reason: str) -> None:
        self.report.outcome, self.report.reason = outcome, reason
        self.link.stop_streaming()
        if hasattr(self.clock, "forget"):
            self.clock.forget()
        self.log("outcome", outcome=outcome.value, reason=reason, t_mission=round(self.mission_t(), 3))
        self.phase = DONE

    def _abort_with_hold(self, outcome: Outcome, reason: str, neutral: bool = True) -> None:
        """Ask PX4 for Hold while still streaming, then finish once the HEARTBEAT shows it. In the
        air near a surface, Hold at a point back along the path flown (`_safe_hold_point`)."""
        self.log("abort", outcome=outcome.value, reason=reason)
        self._pending_outcome = (outcome, reason)
        self._neutral = neutral
        self._request_hold(safe=outcome not in (Outcome.REFUSED, Outcome.CRASHED))

    # Hold near a surface: PX4's Hold wanders (0.3-0.5 m in its estimate, with EKF2's drift 0.7-0.8 m
    # in truth: docs/COMPANION.md); a hand-over 0.86 m from a trunk's surface met it in truth
    # 3.5 s later on real PX4. So an abort in the air holds where the law's grown surfaces are
    # HOLD_CLEAR_M away, if the path flown has such a point within HOLD_BACK_M, reached in a
    # straight line that goes no deeper into them than the vehicle is now.
    HOLD_CLEAR_M = 1.0        # beyond the grown surfaces (the margin already holds the estimate's error)
    HOLD_BACK_M = 6.0         # how far back along the path flown
    HOLD_SPEED_MPS = 1.0      # PX4's speed to it (DO_REPOSITION param1)
    FLOWN_EVERY_S = 0.2
    REPOSITION_WAIT_S = 1.0   # refused, or no answer by then (both clocks): plain Hold

    def _request_hold(self, safe: bool = False) -> None:
        self._hold_requested = True
        s = self.state()
        target = self._safe_hold_point(s) if safe and self.phase in (CLIMB, FLY, AT_GOAL) else None
        if target is not None and self.link.reposition(target, self.HOLD_SPEED_MPS):
            p = self.map.to_map_frame(target)
            self.report.hold_point = {"at_map": [round(float(x), 3) for x in p],
                                      "from_m": round(_dist(target, s.p_ned), 3)}
            self.log("hold_point", at_map=self.report.hold_point["at_map"], from_m=self.report.hold_point["from_m"])
            self._reposition_wall = time.monotonic()
        else:
            self.link.set_mode("AUTO.LOITER")
        self._enter(EXIT_HOLD)

    def _note_flown(self, s) -> None:
        t = self.mission_t()
        if s.has_position and self.phase in (CLIMB, FLY, AT_GOAL) and t - self._t_flown >= self.FLOWN_EVERY_S:
            self._t_flown = t
            self._flown.append(np.array(s.p_ned, float))
            if len(self._flown) > 600:
                del self._flown[:100]

    def _safe_hold_point(self, s):
        """The newest point of the path flown, within HOLD_BACK_M of path, HOLD_CLEAR_M clear of the
        law's grown surfaces and reached in a straight line no deeper into them than here; else the
        clearest such point if clearer than here by 0.3 m; None when here is clear enough already
        (or nothing qualifies: then Hold here). Heights are kept (PX4 keeps its altitude)."""
        if not s.has_position or not self._flown:
            return None
        obs, reach = self.ctl.obstacles, 2.0 * self.HOLD_CLEAR_M + 1.0
        here = np.array(s.p_ned, float)
        c_here = clearance.at(obs, here, reach)
        if c_here >= self.HOLD_CLEAR_M:
            return None
        best, best_c, back, prev = None, c_here + 0.3, 0.0, here
        for p in reversed(self._flown):
            back += _dist(p, prev)
            prev = p
            if back > self.HOLD_BACK_M:
                break
            q = np.array([p[0], p[1], here[2]])
            c = clearance.at(obs, q, reach)
            if c < best_c or clearance.segment_clearance(obs, here, q, 0.05, reach) < min(c_here, 0.0) - 0.02:
                continue
            if c >= self.HOLD_CLEAR_M:
                return q
            best, best_c = q, c
        return best

    @property
    def done(self) -> bool:
        return self.phase == DONE

    def set_path(self, legs) -> None:
        """Waypoints (daemon `path`): [(goal_ned, follower or None), ...]; each is flown in turn
        (an intermediate one counts once within the goal tolerance, at any speed), the last as a goal."""
        legs = list(legs)
        self.queue_legs(legs[1:])
        self.set_goal(legs[0][0], legs[0][1])

    def queue_legs(self, legs) -> None:
        """The waypoints after the current goal, flown in turn: [(goal_ned, follower or None), ...]."""
        self._legs = list(legs)

    def set_goal(self, goal_ned, follower=None) -> None:
        """New goal (daemon). In flight it replaces the current one at the next tick; `follower`:
        its route (none: the bare law, or the route planned when the flight starts)."""
        self.goal_ned = np.asarray(goal_ned, float)
        self.follower = follower
        self.progress.reset()
        self._t_route = -1e9
        s = self.state()
        self._fit_margin([s.p_ned if s.has_position else None, self.goal_ned,
                          self.target_ned if self.phase == CLIMB else None])
        if self.phase in (FLY, AT_GOAL):
            self.target_ned = self.goal_ned
            self._t_fly, self.report.reached = self.clock.now(), False
            self._enter(FLY)
        self.log("goal", goal_ned=[round(float(x), 3) for x in self.goal_ned])

    def hold(self, reason: str = "hold requested") -> None:
        """Operator's Hold (daemon): PX4 Hold while still streaming, then stop."""
        if self.done or self.phase == EXIT_HOLD:
            return
        if self._offboard_confirmed:
            self._abort_with_hold(Outcome.HELD, reason, neutral=False)
        else:
            self._finish(Outcome.HELD, reason + " (was not commanding)")

    def status(self) -> dict:
        s, r = self.state(), self.report
        pos = self.map.to_map_frame(s.p_ned) if s.has_position else None
        return {"phase": self.phase, "mode": s.mode, "armed": s.armed,
                "position": None if pos is None else [round(float(x), 3) for x in pos],
                "goal": [round(float(x), 3) for x in self.map.to_map_frame(self.goal_ned)],
                "distance_m": None if pos is None else round(float(np.linalg.norm(s.p_ned - self.goal_ned)), 3),
                "clearance_m": None if pos is None else round(float(self.map.clearance_ned(s.p_ned)), 3),
                "reached": r.reached, "time_to_goal": r.time_to_goal, "setpoints_sent": r.setpoints_sent,
                "outcome": r.outcome.value if r.outcome else None, "reason": r.reason}

    def interrupt(self, reason: str = "signal") -> None:
        """SIGINT/SIGTERM (safe from a signal handler): handled at the next tick."""
        self._interrupt = reason

    def _handle_interrupt(self) -> None:
        """Hold if we are commanding, then finish as INTERRUPTED."""
        reason, self._interrupt = self._interrupt, None
        if self.done:
            return
        if self._offboard_confirmed and self.phase != EXIT_HOLD:
            self._abort_with_hold(Outcome.INTERRUPTED, reason, neutral=False)
        elif self.phase != EXIT_HOLD:
            self._finish(Outcome.INTERRUPTED, reason)

    # -- the loop ----------------------------------------------------------------------------
    def run(self, wall_limit_s: float | None = None, on_tick=None) -> Report:
        limit = wall_limit_s if wall_limit_s is not None else self.cfg.t_max_s * 20 + 60
        t_end = time.monotonic() + limit
        while not self.done:
            self.tick()
            if on_tick is not None:
                on_tick(self)
            if time.monotonic() > t_end and not self.done:
                self._finish(Outcome.TIMEOUT, f"wall-clock limit {limit:g} s")
        return self.report

    def tick(self) -> None:
        try:
            self.clock.wait_next()
        except LockstepStall as exc:
            self._stop_and_classify(str(exc))
            return
        if self._t0 is None:
            self._t0 = self.clock.now()
        self.link.send_heartbeat_if_due()
        if self._interrupt is not None:
            self._handle_interrupt()
            if self.done:
                return
        s, now_wall = self.state(), time.monotonic()
        if self.onboard is not None:
            self._sense(s)
        if self.shown is not None and s.has_position:
            msg = self.shown.message(self.clock.now(), self.map, s.p_ned)
            if msg is not None:
                self.link.send_obstacle_distance(msg)
        self._note_flown(s)
        if self._check_aborts(s, now_wall):
            return
        self._advance(s)
        if self.done:
            return
        self._stream(s)

    def _sense(self, s) -> None:
        """The sensed map: the law, the margin checks and the follower fly on it from this tick."""
        self.onboard.t_mission = self.mission_t()
        m = self.onboard.tick(s)
        if m is not None:
            self.map = m
            before = clearance.at(self.ctl.obstacles, s.p_ned, 1.0) if s.has_position else math.inf
            self.ctl.set_map(m, self._sensed_growth(s, m), transfer=True)
            self._give_way(s, m, before)
            if self.follower is not None:
                self.follower.obs = self.ctl.obstacles
                self._replan_if_blocked(s)
        if self.face_travel and s.has_position and self.phase in (CLIMB, FLY):
            # the camera looks where the vehicle goes: along its horizontal velocity once it moves
            # (the law's way round an obstacle is not the line to the subgoal: a trunk at the edge
            # of the view was seen 0.5 m away) or, slower, moves into unseen space; else toward
            # the subgoal (climbing: the goal)
            d, along = self._camera_aim(s)
            if float(np.hypot(*d)) > (1e-6 if along else 1.0):
                self.ctl.yaw_ref_rad = math.atan2(float(d[1]), float(d[0]))
            self.ctl.yaw_rate_max_radps = CAMERA_YAW_RATE_RADPS
            if self.follower is not None:
                self.follower.v_cap = self._view_cap(s)

    def _camera_aim(self, s) -> tuple[np.ndarray, bool]:
        """(north, east) the nose turns to, and whether that is the horizontal velocity: above
        FACE_VELOCITY_MPS, or above FACE_UNSEEN_MPS into space the map has not seen; else the
        subgoal (climbing: the goal)."""
        v = np.asarray(s.v_ned, float)[:2] if s.v_ned is not None else np.zeros(2)
        speed = float(np.hypot(*v)) if np.all(np.isfinite(v)) else 0.0
        if speed > FACE_VELOCITY_MPS or (
                speed > FACE_UNSEEN_MPS and self._unseen_ahead(s, np.array([v[0], v[1], 0.0]))):
            return v, True
        aim = self.goal_ned if self.phase == CLIMB else self.target_ned
        return np.asarray(aim, float)[:2] - np.asarray(s.p_ned, float)[:2], False

    def _view_cap(self, s) -> float:
        """The route's speed while the vehicle moves well outside the camera's view (past a
        half-angle by VIEW_SLACK_RAD) into space the map has not seen (`_unseen_ahead`):
        VIEW_CRAWL_MPS (else no cap). The nose turns at CAMERA_YAW_RATE_RADPS: after a reversal the
        law flew 3 m at 1.5 m/s sideways and up into a trunk it had not looked at (the heading
        study's forest 43: the only contact in the sensing studies, docs/SENSING.md). Space the
        camera looked through before (flying back the way it came) is not capped: there the
        crawl only weakened the route's pull (it shortens the pull distance), and stalled. The
        camera looks along the body's x axis (the bundled and emulated mounts)."""
        hf, vf = self.onboard.camera_hfov_rad, self.onboard.camera_vfov_rad
        if hf is None or vf is None or s.v_ned is None or not s.has_attitude:
            return math.inf
        v = np.asarray(s.v_ned, float)
        if not np.all(np.isfinite(v)) or float(np.linalg.norm(v)) <= VIEW_CRAWL_MPS:
            return math.inf
        v_frd = frames.quat_to_rot(s.q_wxyz).T @ v
        az = math.atan2(float(v_frd[1]), float(v_frd[0]))
        el = math.atan2(-float(v_frd[2]), math.hypot(float(v_frd[0]), float(v_frd[1])))
        if not (abs(az) > 0.5 * hf + VIEW_SLACK_RAD or abs(el) > 0.5 * vf + VIEW_SLACK_RAD):
            return math.inf
        self.view_ticks["outside"] += 1
        if not self._unseen_ahead(s, v):
            return math.inf
        self.view_ticks["capped"] += 1
        return VIEW_CRAWL_MPS

    def _unseen_ahead(self, s, v_ned) -> bool:
        """Whether more than VIEW_UNKNOWN_FRAC of the tube the vehicle sweeps in the next
        VIEW_AHEAD_S (its radius wide, from VIEW_NEAR_M out) is unknown to the on-board map: no
        ray passed through it lately and nothing is known in it (VoxelMap.unknown_count)."""
        vox = getattr(self.onboard, "vox", None)
        if vox is None or not s.has_position:
            return True
        speed = float(np.linalg.norm(v_ned))
        u = np.asarray(v_ned, float) / speed
        r = float(self.ctl.vehicle.radius_m)
        a = np.cross(u, [0.0, 0.0, 1.0])         # across the velocity, horizontal (else north)
        n_a = float(np.linalg.norm(a))
        a = a / n_a if n_a > 1e-6 else np.array([1.0, 0.0, 0.0])
        b = np.cross(u, a)
        d = np.arange(VIEW_NEAR_M, VIEW_NEAR_M + r + speed * VIEW_AHEAD_S + 1e-9, 0.5 * vox.h)
        offs = np.array([[0.0, 0.0], [r, 0.0], [-r, 0.0], [0.0, r], [0.0, -r]])
        pts = (np.asarray(s.p_ned, float) + d[:, None, None] * u + offs[None, :, :1] * a + offs[None, :, 1:] * b)
        pts = pts.reshape(-1, 3)
        return vox.unknown_count(pts, float(s.t_pos_vehicle)) > VIEW_UNKNOWN_FRAC * len(pts)

    # A sensed surface that moves in on the vehicle by a little (a trunk's returns moved by the
    # estimate's heading error, a box's face refit a voxel nearer: the margin aborts of the
    # sensing studies came 0.01-0.02 m inside) gives way: the sensed objects are grown less, the
    # vehicle GIVE_WAY_SLACK_M outside them, so the law steers off instead of the flight ending.
    # At most GIVE_WAY_MAX_M of the margin is given (and never to within 0.1 m of the radius; 0.3:
    # a sensed object is placed from the estimate's own pose, so of the margin's 0.5 m for the
    # estimate's error only its drift since the object was seen applies; at 0.15 two camera
    # forests ended at a refit 0.05-0.11 m inside, a voxel's jump, both reach now):
    # deeper, the margin abort as before. The growth comes back at GIVE_WAY_RECOVER_MPS as the
    # vehicle leaves; it goes down only when a refit moves a surface in (never because the vehicle
    # flew closer), so at worst a vehicle pressed on a sensed surface flies with the margin less
    # GIVE_WAY_MAX_M. Sensing only: a map's obstacles keep the whole margin.
    GIVE_WAY_SLACK_M = 0.1
    GIVE_WAY_MAX_M = 0.3
    GIVE_WAY_RECOVER_MPS = 0.2

    def _sensed_growth(self, s, m):
        """The sensed objects' growth for this refit, as it comes back (None: the margin, as for
        every obstacle): GIVE_WAY_RECOVER_MPS, no nearer the vehicle than GIVE_WAY_SLACK_M (so
        coming back never triggers `_give_way`)."""
        g = self._g_sensed
        n = self.onboard.n_sensed
        t = self.mission_t()
        dt, self._t_g_sensed = max(0.0, t - self._t_g_sensed), t
        if g < self.margin:
            d = float(np.min(m.clearances_ned(s.p_ned)[-n:])) if n and s.has_position else math.inf
            # no nearer than the slack, in the law's distance (up to 0.05 m under the true one for a box)
            self._g_sensed = min(self.margin, g + self.GIVE_WAY_RECOVER_MPS * dt,
                                 max(g, d - self.GIVE_WAY_SLACK_M - 0.05))
        arr = self._growth_array(m, n)
        return None if np.all(arr >= self.margin) else arr

    def _give_way(self, s, m, before: float):
        """After a refit that brought a grown surface in on the vehicle (the law's distance down
        by more than 0.02 m from `before`, to below GIVE_WAY_SLACK_M: inside, or where its terms
        go as 1/d and the rates saturate), give way, when the nearest true surface is a sensed
        one and GIVE_WAY_MAX_M covers it: the new growth (set on the controller), or None (the
        flight goes on as the law and the margin checks have it)."""
        n = self.onboard.n_sensed
        if not n or not s.has_position or self.phase not in (CLIMB, FLY, AT_GOAL):
            return None
        law = clearance.at(self.ctl.obstacles, s.p_ned, 1.0)
        if law >= self.GIVE_WAY_SLACK_M or law > before - 0.02:
            return None
        c = m.clearances_ned(s.p_ned)
        if len(c) > n and float(np.min(c[:-n])) <= float(np.min(c[-n:])):
            return None                              # a map's obstacle is the nearer: no give
        want = self._g_sensed + law - self.GIVE_WAY_SLACK_M
        floor = max(float(self.ctl.vehicle.radius_m) + 0.1, self.margin - self.GIVE_WAY_MAX_M)
        if want < floor:
            return None
        self._g_sensed = want
        cnt = self.onboard.counts
        cnt["give_way"] = cnt.get("give_way", 0) + 1
        cnt["give_way_min_m"] = round(min(cnt.get("give_way_min_m", math.inf), want), 3)
        self.log("give_way", growth_m=round(want, 3), law_m=round(law, 3), t_mission=round(self.mission_t(), 3))
        g = self._growth_array(m, n)
        self.ctl.set_map(m, g, transfer=True)
        return g

    def _growth_array(self, m, n: int) -> np.ndarray:
        """Per obstacle: the margin; the sensed ones _g_sensed, and no more than leaves the goal
        MARGIN_SLACK_M outside them (as fitted_margins does for a map's): the wall 1 m behind
        double_pillar's goal, fitted 0.42 m from it (its box and the estimate's error), held the
        vehicle 0.8-1.5 m short of the goal until the stall monitor ended the flight."""
        g = np.full(len(m.clearances_ned(np.zeros(3))), float(self.margin))
        if n:
            c = m.clearances_ned(np.asarray(self.goal_ned, float))[len(g) - n:]
            g[len(g) - n:] = np.minimum(self._g_sensed, np.maximum(0.0, c - MARGIN_SLACK_M))
        return g

    SENSED_REPLAN_EVERY_S = 1.0   # at most one replan on what was sensed this often (mission time)

    def _replan_if_blocked(self, s) -> None:
        """Sensing: the route ahead now enters a sensed obstacle's grown surface: replan from here
        on what is known now (docs/SENSING.md). No route on it: fly on (the law goes round what
        it sees; the stall monitor has the last word). In real time the plan runs on a thread
        (its kernels release the GIL) and the follower changes on the tick after it is done;
        in lockstep it runs in the tick (simulated time waits, and runs repeat)."""
        job = self._replan_job
        if job is not None:
            if job.is_alive():
                return
            self._replan_job = None
            self._take_replan(job.result)
        t = self.mission_t()
        if (self.replan is None or not s.has_position or t - self._t_sensed_replan < self.SENSED_REPLAN_EVERY_S
                or not self.follower.blocked_ahead()):
            return
        self._t_sensed_replan = t
        p, avoid, m = np.array(s.p_ned, float), list(self._avoid), self._route_map(s)
        if self.clock.lockstep:
            self._take_replan(_replan(self.replan, p, avoid, m))
            return
        job = threading.Thread(target=lambda: setattr(job, "result", _replan(self.replan, p, avoid, m)), daemon=True)
        job.result = None
        self._replan_job = job
        job.start()

    def _route_map(self, s):
        """What a replan plans on: sensing, the on-board map's wider memory (OnboardMap.route_map);
        else None (the replan's own map)."""
        if self.onboard is None or not s.has_position:
            return None
        return self.onboard.route_map(s.p_ned, float(s.t_pos_vehicle))

    def _take_replan(self, f) -> None:
        key = "replans" if f is not None else "replans_failed"
        self.onboard.counts[key] = self.onboard.counts.get(key, 0) + 1
        if f is None or self.follower is None:
            return
        f.obs = self.ctl.obstacles
        self.follower = f
        self._t_route = -1e9

    def _stop_and_classify(self, why: str) -> None:
        """Telemetry stopped: stop streaming at once (PX4's failsafe takes over), then tell
        a stale stream (heartbeats still coming) from a lost link."""
        self.link.stop_streaming()
        if hasattr(self.clock, "forget"):
            self.clock.forget()
        t_hb0 = self.link.state.t_heartbeat_wall
        deadline = time.monotonic() + 2.5
        while time.monotonic() < deadline and self.link.state.t_heartbeat_wall == t_hb0:
            self.link.poll(0.1)
        alive = self.link.state.t_heartbeat_wall != t_hb0
        self._finish(Outcome.STALE if alive else Outcome.LINK_LOST,
                     why + ("; heartbeats continue" if alive else "; no heartbeat either"))

    def _check_aborts(self, s, now_wall: float) -> bool:
        if self.phase in (WAIT_POSITION, IDLE):
            return False
        if self._offboard_confirmed and self.phase in (CLIMB, FLY, AT_GOAL, EXIT_HOLD) and not s.armed:
            self._offboard_confirmed = False
            self._crashed(s, f"disarmed in flight (mode {s.mode})", now_wall)
            return True
        if self._offboard_confirmed and not self._hold_requested and s.mode != "OFFBOARD":
            self._offboard_confirmed = False
            self._finish(Outcome.PILOT_OVERRIDE, f"mode {s.mode}: stopped commanding")
            return True
        if self.phase in (FLY, AT_GOAL) and self._offboard_confirmed and not self._hold_requested:
            h = self._height(s)
            if h is not None and (h < self.cfg.ground_touch_m or s.landed_state == LANDED_ON_GROUND):
                why = ("PX4's land detector says on the ground" if s.landed_state == LANDED_ON_GROUND
                       else f"estimated height {h:.2f} m above the ground")
                self.report.crash = {"companion": f"ground contact in flight: {why}"}
                self._abort_with_hold(Outcome.CRASHED, f"ground contact in flight: {why}", neutral=False)
                return True
            if h is not None and self._sinking(s, h):
                self._abort_with_hold(Outcome.CLEARANCE, f"sinking {h:.2f} m above the ground, under the route's "
                                      f"floor, with its aim {self._aim_above(s):.2f} m up: Hold")
                return True
        if not self.clock.lockstep and s.age_s(now_wall) > self.cfg.stale_s:
            self._stop_and_classify(f"telemetry {s.age_s(now_wall):.2f} s old")
            return True
        if self._t_first_offboard is not None and self.phase not in (EXIT_HOLD, LANDING) and \
                self.clock.now() - self._t_first_offboard > self.cfg.t_max_s and not self.cfg.hold_at_goal:
            self._abort_with_hold(Outcome.TIMEOUT, f"goal not reached within {self.cfg.t_max_s:g} s")
        return False

    SINK_MPS = 0.05            # a descent faster than this is sinking
    AIM_ABOVE_M = 0.2          # ... with the law's aim at least this far above the vehicle

    def _aim_above(self, s) -> float:
        return float(s.p_ned[2]) - float(np.asarray(self.target_ned, float)[2])

    def _sinking(self, s, h: float) -> bool:
        """The vehicle sinks near the ground under an aim well above it (the law is not holding
        its height: the route's floor is 0.5 m): hand over before the ground does it. Seen once,
        with no map, in a wall's gap the depth camera had seen only high up: the law crept down
        at 0.2-0.3 m/s, 0.6 m under its subgoal, to a ground contact (the envelope's floor
        brakes a descent by v^2, which is weak at creeping speeds)."""
        v = s.v_ned
        if h >= self.cfg.sinking_guard_m or v is None or not np.isfinite(v[2]) or float(v[2]) <= self.SINK_MPS:
            return False
        return self._aim_above(s) >= self.AIM_ABOVE_M

    def _crashed(self, s, why: str, now_wall: float) -> None:
        """Disarmed while airborne: the vehicle's own last words (an EVENT or STATUSTEXT of the last
        3 s), then finish as CRASHED."""
        said = [e for e in getattr(self.link, "events", []) if now_wall - e.t_wall <= 3.0 and e.kind != "note"]
        vehicle = said[-1].text if said else None
        self.report.crash = {"companion": why, "vehicle": vehicle,
                             "position_map": ([round(float(x), 3) for x in self.map.to_map_frame(s.p_ned)]
                                              if s.has_position else None)}
        self._finish(Outcome.CRASHED, why + (f": {vehicle}" if vehicle else ""))

    def _which(self, s) -> str:
        """The obstacle nearest the estimate, for a margin abort: type, index, where it is."""
        near = self.map.nearest(s.p_ned) if s.has_position else None
        if near is None:
            return "an obstacle"
        self.report.nearest_obstacle = near
        where = ", ".join(f"{x:.2f}" for x in near["at_map"])
        return f"{near['label']} at ({where}) ({self.map.frame}), {near['clearance_m']:.2f} m from its surface"

    def _height(self, s) -> float | None:
        """Estimated height above the ground (the pad's estimate where the flight began on it)."""
        g = self.ctl.ground_z_ned()
        if g is None or not s.has_position:
            return None
        return float(g) - float(s.p_ned[2])

    # -- phases ------------------------------------------------------------------------------
    def _advance(self, s) -> None:
        cfg = self.cfg
        if self.phase == WAIT_POSITION:
            if s.has_position and s.has_attitude:
                self._choose_target(s)
                self._enter(PRESTREAM)
            elif self._phase_wall_s() > 10.0:
                self._finish(Outcome.CONNECT_FAILED, "no local position/attitude within 10 s")
        elif self.phase == PRESTREAM:
            if self._in_phase_s() >= cfg.prestream_s:
                self.link.set_mode("OFFBOARD")
                self._t_first_offboard = self.clock.now()
                self._enter(REQUEST_OFFBOARD)
        elif self.phase == REQUEST_OFFBOARD:
            refused = self._refusal(MAV_CMD_DO_SET_MODE)
            if refused is not None:
                self._finish(Outcome.REFUSED, f"OFFBOARD refused (MAV_RESULT {refused})")
            elif s.mode == "OFFBOARD" and s.t_heartbeat_wall >= self._phase_wall:
                self._offboard_confirmed = True
                self.log("offboard_confirmed", armed=s.armed)
                if s.armed:
                    self._take_over(s)
                else:
                    self.link.arm(True)
                    self._enter(ARMING)
            elif self._timed_out(cfg.mode_timeout_s):
                self._finish(Outcome.REFUSED, f"OFFBOARD not shown by HEARTBEAT after {cfg.mode_timeout_s:g} s")
        elif self.phase == ARMING:
            refused = self._refusal(MAV_CMD_COMPONENT_ARM_DISARM)
            if refused is not None:
                self._abort_with_hold(Outcome.REFUSED, f"arm refused (MAV_RESULT {refused})")
            elif s.armed:
                self.log("armed")
                self._take_over(s)
            elif self._timed_out(cfg.mode_timeout_s):
                self._finish(Outcome.REFUSED, "arm not shown by HEARTBEAT")
        elif self.phase == CLIMB:
            if self._held(s, self.target_ned, cfg.climb_tol_m, cfg.climb_vel_tol_mps) >= cfg.climb_dwell_s:
                self.target_ned = self.goal_ned
                self._t_fly = self.clock.now()
                self._held_since = None
                self._enter(FLY)
            elif self._timed_out(cfg.climb_timeout_s):
                self._abort_with_hold(Outcome.CLIMB_TIMEOUT, f"not at the take-off point ({cfg.climb_tol_m:g} m, "
                                      f"{cfg.climb_vel_tol_mps:g} m/s) within {cfg.climb_timeout_s:g} s",
                                      neutral=False)
        elif self.phase == FLY:
            if self._t_fly is None:
                self._t_fly = self.clock.now()
            self.target_ned = self._subgoal(s)
            if self._stalled(s):
                return
            if self._legs and _dist(s.p_ned, self.goal_ned) < cfg.pos_tol_m:
                goal, follower = self._legs.pop(0)
                self.log("waypoint", reached=[round(float(x), 3) for x in self.map.to_map_frame(self.goal_ned)],
                         left=len(self._legs), t_mission=round(self.mission_t(), 3))
                self.goal_ned, self.follower, self._t_route = np.asarray(goal, float), follower, -1e9
                self.progress.reset()
                self._held_since = None
                return
            if self._held(s, self.goal_ned, cfg.pos_tol_m, cfg.vel_tol_mps) >= cfg.dwell_s:
                self.report.reached = True
                self.report.time_to_goal = round(self._held_since - self._t_fly, 3)
                self.log("reached", time_to_goal=self.report.time_to_goal)
                self._held_since = None
                if cfg.hold_at_goal or cfg.loiter_s > 0:
                    self._enter(AT_GOAL)
                else:
                    self._leave_goal()
        elif self.phase == AT_GOAL:
            if not cfg.hold_at_goal and self._in_phase_s() >= cfg.loiter_s:
                self._leave_goal()
        elif self.phase == EXIT_HOLD:
            refused = self._refusal(mv.MAV_CMD_DO_REPOSITION) if self._reposition_wall is not None else None
            unanswered = (self._reposition_wall is not None and self._timed_out(self.REPOSITION_WAIT_S)
                          and not self._acks_since(mv.MAV_CMD_DO_REPOSITION, self._phase_wall))
            if s.mode == "OFFBOARD" and (refused is not None or unanswered):
                self.log("hold_point_refused", result=refused)
                self._reposition_wall = None
                self.report.hold_point = None
                self.link.set_mode("AUTO.LOITER")      # plain Hold, here
            if s.mode != "OFFBOARD" and s.t_heartbeat_wall >= self._phase_wall:
                self.report.hold_confirmed = s.mode == "AUTO.LOITER"
                self._finish(*self._pending_outcome)
            elif self._timed_out(cfg.mode_timeout_s):
                self.report.hold_confirmed = False
                self._finish(*self._pending_outcome)
        elif self.phase == LANDING:
            if (s.landed_state == LANDED_ON_GROUND and not s.armed) or \
                    self._timed_out(cfg.land_timeout_s):
                landed = s.landed_state == LANDED_ON_GROUND
                self._finish(Outcome.LANDED if landed else Outcome.TIMEOUT,
                             "landed" if landed else "landing not finished in time")

    MAX_REPLANS = 2
    MAX_REPLANS_SENSING = 6   # sensing: each stall's replan also plans on what was seen since
    STALL_REGION_M = 1.5      # the region marked after a stall: this radius, about 1 m ahead on the route

    def _stalled(self, s) -> bool:
        """Progress check (progress.py); on a stall, replan round the marked region, or Hold as
        STALLED when there is no route to replan or replanning did not help."""
        if not s.has_position:
            return False
        f = self.follower
        remaining = f.remaining_m if f is not None else _dist(s.p_ned, self.goal_ned)
        if not self.progress.update(self.mission_t(), remaining, self.cfg.pos_tol_m):
            return False
        where = [round(float(x), 3) for x in self.map.to_map_frame(s.p_ned)]
        self.report.stalls.append({"t_mission": round(self.mission_t(), 3), "at_map": where,
                                   "remaining_m": round(remaining, 3)})
        self.log("stall", at_map=where, remaining_m=round(remaining, 3), t_mission=round(self.mission_t(), 3))
        mark = f.ahead_ned(1.0) if f is not None else None
        near_goal = mark is not None and _dist(mark, self.goal_ned) < self.STALL_REGION_M + self.cfg.pos_tol_m
        # a stall with the goal itself inside the region to mark is no route's fault (a force holds
        # the vehicle off the goal, e.g. wind the force observer cannot take): no replan, stalled
        sensing = self.onboard is not None
        limit = self.MAX_REPLANS_SENSING if sensing else self.MAX_REPLANS
        if f is not None and self.replan is not None and self.report.replans < limit and not near_goal:
            self._avoid.append((mark, self.STALL_REGION_M))
            known = self._route_map(s)
            try:
                self.follower = self.replan(np.array(s.p_ned, float), list(self._avoid), known)
            except ValueError as exc:          # NoRouteError: nothing left round the stall
                # sensing: the region may close the one way seen (a corridor is 3 m wide): plan
                # on what is seen now without it; a map's flight has learnt nothing new
                self._avoid.pop()
                follower = _replan(self.replan, np.array(s.p_ned, float), list(self._avoid), known) if sensing else None
                if follower is None:
                    self._abort_with_hold(Outcome.STALLED, f"stalled {remaining:.1f} m from the goal and no route "
                                          f"round it ({exc})")
                    return True
                self.follower = follower
            self.report.replans += 1
            self.progress.reset()
            self._t_route = -1e9
            self.log("replan", waypoints=len(self.follower.route.waypoints_ned),
                     length_m=round(self.follower.route.length_m, 2))
            return False
        self._abort_with_hold(Outcome.STALLED, f"stalled {remaining:.1f} m from the goal: less than "
                              f"{self.progress.min_progress_m:g} m of progress in {self.progress.window_s:g} s"
                              + (f" after {self.report.replans} replans" if self.report.replans else ""))
        return True

    def _subgoal(self, s) -> np.ndarray:
        """The route follower's subgoal (re-chosen every route_update_s), else the goal."""
        f = self.follower
        if f is None or not s.has_position:
            return self.goal_ned
        now = self.clock.now()
        f.obs = self.ctl.obstacles                 # the law's surfaces (rebuilt when margins are fitted)
        if now - self._t_route >= self.cfg.route_update_s:
            f.update(s.p_ned)
            self._t_route = now
        return f.subgoal_ned

    def _fit_margin(self, points, pad_ned=None) -> None:
        for label, growth in self.ctl.fit_margin(points, pad_ned):
            self.log("margin_reduced", obstacle=label, margin_m=growth)

    def _held(self, s, target, pos_tol: float, vel_tol: float) -> float:
        """How long (mission clock) p has been within pos_tol of target and |v| below vel_tol; v is
        the controller's (PX4's velocity blended with its position, controller.py) once it runs."""
        v = self.ctl.v_ned if self.ctl.v_ned is not None else s.v_ned
        ok = _dist(s.p_ned, target) < pos_tol and _dist(v, None) < vel_tol
        if not ok:
            self._held_since = None
            return -1.0
        if self._held_since is None:
            self._held_since = self.clock.now()
        return self.clock.now() - self._held_since

    def _leave_goal(self) -> None:
        """At the goal: land if asked, else hand over to PX4 Hold (docs/COMPANION.md, end states)."""
        if self.cfg.land:
            self._hold_requested = True
            self.link.set_mode("AUTO.LAND")
            self._pending_outcome = (Outcome.LANDED, "landed at the goal")
            self._enter(LANDING)
        else:
            self._pending_outcome = (Outcome.REACHED, "holding at the goal (PX4 Hold)")
            self._neutral = False
            self._request_hold()

    def _take_over(self, s) -> None:
        """The law has the vehicle: CLIMB or FLY. A start judged airborne is judged again here on
        the height now: PX4's failsafe descent goes on through the prestream and the wait for
        OFFBOARD, and a vehicle that met the ground meanwhile climbs first (it is not a crash)."""
        if not self._needs_climb:
            h = self._height(s)
            if s.landed_state == LANDED_ON_GROUND or (h is not None and h < LOW_START_M):
                self.log("start_rejudged", height_m=None if h is None else round(h, 3))
                self._choose_target(s)
        if self.link.origin is None:
            self.link.request_origin()   # EKF2's origin: where an abort's Hold point is (_request_hold)
        self._enter(CLIMB if self._needs_climb else FLY)

    def _choose_target(self, s) -> None:
        h = self._height(s)
        # on the ground also when the estimate is near it before the land detector says so, or will
        # be by the time the law has the vehicle (a failsafe descent goes on through the prestream
        # and a heartbeat's confirmation of OFFBOARD): such a start climbs first; _take_over
        # judges again on the height then
        lead_s = self.cfg.prestream_s + 1.0
        sinking = max(float(s.v_ned[2]), 0.0) if np.all(np.isfinite(s.v_ned)) else 0.0
        on_ground = ((not s.armed) or s.landed_state == LANDED_ON_GROUND
                     or (h is not None and h - sinking * lead_s < LOW_START_M))
        self._needs_climb = on_ground
        if on_ground:
            if self.cfg.start_ned is not None:
                self.target_ned = np.asarray(self.cfg.start_ned, float)
            else:
                self.target_ned = s.p_ned + np.array([0.0, 0.0, -self.cfg.takeoff_alt_m])
        else:
            self.target_ned = self.goal_ned
        self.ctl.reset_thrust()
        self.ctl.hold_heading(s.q_wxyz)
        self._fit_margin([s.p_ned, self.target_ned, self.goal_ned], pad_ned=s.p_ned if on_ground else None)
        self.log("target", climb=on_ground, target_ned=[round(float(x), 3) for x in self.target_ned])

    # -- streaming ---------------------------------------------------------------------------
    def _clearance(self, s) -> float:
        """Nearest (true, not grown) obstacle surface when the law did not give it (nothing in its
        range, or no law this tick): the controller's spatial index over growing ranges, then the
        whole map."""
        if not s.has_position:
            return float("inf")
        obs = self.ctl.obstacles
        if len(obs):
            r = float(self.ctl.params.obstacle.skip_distance)
            for _ in range(4):
                r *= 4.0
                _, _, c_cyl, c_sph = obs.nearby(s.p_ned, r)
                ip, c_pr = obs.nearby_prims(s.p_ned, r)
                c_pr = c_pr[obs.pr_counts[ip]]          # the ground is no clearance
                if len(c_cyl) or len(c_sph) or len(c_pr):
                    return self.margin + min([float("inf"), *c_cyl, *c_sph, *c_pr])
        return float(self.map.clearance_ned(s.p_ned))

    def _watch_envelope(self, s, sp, tick) -> None:
        """Hold when the law's rates stay saturated within envelope_abort_band_m of a grown surface
        for envelope_abort_s. There the law's obstacle terms grow as 1/d (and faster in their
        derivatives): on real PX4 such a burst rolled the vehicle past 45 deg and down to the ground
        before the margin check fired (docs/ENVELOPE.md, section 7). PX4's Hold brakes from the
        tilt it has; the law would have gone on asking for more."""
        g = self.ctl.gains
        near = (tick is not None and sp.rate_saturated and self.phase in (FLY, AT_GOAL)
                and tick.cmd.clearance < g.envelope_abort_band_m)
        if not near or g.envelope_abort_s <= 0.0:
            self._sat_near_since = None
            return
        t = self.mission_t()
        if self._sat_near_since is None:
            self._sat_near_since = t
        if t - self._sat_near_since >= g.envelope_abort_s - 1e-9 and not self._hold_requested:
            self._abort_with_hold(Outcome.ENVELOPE, f"rates saturated for {t - self._sat_near_since:.2f} s "
                                  f"{tick.cmd.clearance:.2f} m from a grown surface: {self._which(s)}")

    def _what_to_send(self, s) -> str:
        """'law', 'neutral' or 'none'. Outside OFFBOARD, lockstep still ticks the clock."""
        if self.phase in LAW_PHASES:
            return "law" if (s.has_position and s.has_attitude) else "neutral"
        if self.phase in (EXIT_HOLD, LANDING) and s.mode == "OFFBOARD":
            return "neutral" if self._neutral else "law"
        return "neutral" if self.clock.lockstep else "none"

    def _stream(self, s) -> None:
        what = self._what_to_send(s)
        if what == "none":
            return
        clearance = tick = None
        V1 = Vdot1 = yaw = float("nan")
        f_hat = self.ctl.f_hat_ned
        if what == "law":
            flying = (self._offboard_confirmed and s.armed and self.phase in (CLIMB, FLY, AT_GOAL)
                      and s.landed_state != LANDED_ON_GROUND)
            try:
                tick = self.ctl.step(s.p_ned, s.v_ned, s.q_wxyz, self.target_ned, self.clock.last_dt, flying)
            except ControlLawError as exc:
                inside = isinstance(exc, InsideObstacleError)
                outcome = Outcome.CLEARANCE if inside else Outcome.LAW_FAULT
                why = (f"inside the {self.margin:.2f} m safety margin of {self._which(s)} ({exc})" if inside
                       else f"control law: {exc}")
                if self._offboard_confirmed and not self._hold_requested:
                    self._abort_with_hold(outcome, why)
                elif not self._offboard_confirmed:
                    self._finish(outcome, why)
                sp = self.ctl.mapper.neutral()
            else:
                sp, V1, Vdot1 = tick.setpoint, tick.cmd.V1, tick.cmd.Vdot1
                yaw, f_hat = tick.yaw_rad, tick.f_hat_ned
                # the law's clearance is to the grown obstacles in range: add the margin back
                # (a sensed surface given way to: the true distance, from the map)
                clearance = (tick.cmd.clearance + self.margin if self._g_sensed >= self.margin
                             else self.map.clearance_ned(s.p_ned))
                if sp.sanitized:
                    self._abort_with_hold(Outcome.LAW_FAULT, "non-finite setpoint replaced")
                if self.report.V1_start is None and self.phase in (CLIMB, FLY):
                    self.report.V1_start = V1
        else:
            sp = self.ctl.mapper.neutral()
        if clearance is None or not clearance < float("inf"):
            clearance = self._clearance(s)
        if self.phase in (CLIMB, FLY, AT_GOAL):
            if clearance < self.report.min_clearance:
                self.report.min_clearance = clearance
            limit = min(self.margin, self._g_sensed)     # a sensed surface given way to: its growth
            if clearance < limit and not self._hold_requested:
                self._abort_with_hold(Outcome.CLEARANCE, f"clearance {clearance:.2f} m < safety margin "
                                      f"{limit:.2f} m: {self._which(s)}")
            if self.phase == FLY or self.phase == AT_GOAL:
                self.report.final_error_m = _dist(s.p_ned, self.goal_ned)
        elif self.phase == EXIT_HOLD and self.report.reached and s.has_position:
            self.report.final_error_m = _dist(s.p_ned, self.goal_ned)   # through the hand-over to Hold
        if self.done:
            return
        self.clock.send(sp)
        if self.onboard is not None:
            self.onboard.sent()
        r = self.report
        r.setpoints_sent += 1
        r.rate_saturated_ticks += int(sp.rate_saturated)
        self._watch_envelope(s, sp, tick if what == "law" else None)
        if self.phase in (CLIMB, FLY, AT_GOAL) and s.has_attitude:
            r.max_tilt_deg = max(r.max_tilt_deg, tilt_deg(s.q_wxyz))
            if what == "law" and tick is not None and tick.cmd.envelope > 1e-3:
                r.envelope_ticks += 1
            h = self._height(s) if self.phase != CLIMB else None
            if h is not None and (r.lowest_height_m is None or h < r.lowest_height_m):
                r.lowest_height_m = h
        r.thrust_min_sent, r.thrust_max_sent = min(r.thrust_min_sent, sp.thrust), max(r.thrust_max_sent, sp.thrust)
        wx, wy, wz = sp.omega_frd.tolist()
        r.max_rate_sent = max(r.max_rate_sent, abs(wx), abs(wy), abs(wz))
        if self.certificate is not None and what == "law" and self.phase in (CLIMB, FLY, AT_GOAL):
            mp = self.ctl.mapper
            if self._cert_target is None or not np.array_equal(self._cert_target, self.target_ned):
                self._cert_target = np.array(self.target_ned, float)
                self.certificate.goal_changed()
            self.certificate.update(self.mission_t(), V1, s.p_ned, s.v_ned, sp.omega_frd, self.ctl.u_n,
                                    clearance=clearance, rate_saturated=sp.rate_saturated,
                                    thrust_saturated=not (mp.thrust_min + 1e-9 < sp.thrust < mp.thrust_max - 1e-9))
        if self.recorder is not None and s.has_position:
            self.recorder.add(self.mission_t(), s.p_ned, s.v_ned, self.ctl.u_n, V1, Vdot1, clearance,
                              sp, True, self.phase, s.mode, yaw, f_hat, s.q_wxyz, self.target_ned)
