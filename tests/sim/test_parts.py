"""The simulator's parts, each built and driven alone, without a Simulator (docs/ARCHITECTURE.md,
"The simulator's parts"): the commander's mode and arming rules, the vehicle part (sim/flight.py),
telemetry built from a vehicle part and checked field by field in PX4's conventions, the setpoint
input and lockstep advance (sim/lockstep.py), and the MAVLink handlers on a `HandlerParts` bundle of
real parts. Only the parts that send (lockstep, handlers) get real links (sim/transport.py) on free
loopback ports, answered to a socket of the test's; nothing is mocked.
"""
from __future__ import annotations

import math
import os
import socket

import numpy as np
import pytest

os.environ.setdefault("MAVLINK20", "1")
from mavlink_px4 import adapter, dialect as mv  # noqa: E402
from offboard import frames, px4  # noqa: E402
from offboard.config import load_map  # noqa: E402
from sim import commander as cmdr, telemetry  # noqa: E402
from sim.commander import Commander  # noqa: E402
from sim.estimator import Estimator, model_named  # noqa: E402
from sim.flight import Flight  # noqa: E402
from sim.handlers import HandlerParts, Handlers  # noqa: E402
from sim.lockstep import MAX_LOCKSTEP_ADVANCE_S, Lockstep  # noqa: E402
from sim.mission import MissionStore  # noqa: E402
from sim.navigator import Navigator  # noqa: E402
from sim.notices import Notices  # noqa: E402
from sim.params import RATE_MAX_NAMES, Params  # noqa: E402
from sim.profile import load_profile  # noqa: E402
from sim.robustness import Gate  # noqa: E402
from sim.shown import ObstacleDistanceSeen  # noqa: E402
from sim.telemetry import Streams  # noqa: E402
from sim.transport import Link  # noqa: E402
from sim.truthlog import TruthLog  # noqa: E402
from sim.vehicle import VehicleModel  # noqa: E402
from sim.world import World  # noqa: E402

PROFILE = load_profile("px4_sih_quadx")
GCS = (245, 190)                              # the sender of the test's messages


def make_flight(p_ned=(0.0, 0.0, -3.0), R=None, obstacle_map=None, params=None, estimator="off") -> Flight:
    """The vehicle part of the bundled quadrotor, in the air at p_ned unless p_ned is on the ground."""
    v = VehicleModel(PROFILE, np.array(p_ned, float), R)
    est = Estimator(model_named(estimator), 1, PROFILE.physics_dt_s, PROFILE.gyro_cutoff_hz)
    return Flight(PROFILE, params or Params(), v, est, World(obstacle_map, PROFILE.vehicle.radius_m), TruthLog(None),
                  home_ned=np.zeros(3), ground_z=0.0, frame="ENU")


def wire(msg, sender=GCS):
    """The message as it arrives: packed by a peer, parsed back (its source ids set)."""
    return adapter.Parser().parse(msg.pack(adapter.encoder(*sender)))[0]


class Peer:
    """A UDP socket of the test's: the other end of a link."""

    def __init__(self):
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))
        self.sock.settimeout(2.0)
        self.addr = self.sock.getsockname()

    def datagram(self) -> list:
        return adapter.Parser().parse(self.sock.recvfrom(65536)[0])

    def messages(self, n_datagrams: int) -> list:
        return [m for _ in range(n_datagrams) for m in self.datagram()]

    def close(self):
        self.sock.close()


@pytest.fixture
def peer():
    p = Peer()
    yield p
    p.close()


@pytest.fixture
def links(peer):
    """One real link ("api") sending to the test's socket; the gcs link sends nowhere."""
    lks = {"api": Link("api", "127.0.0.1", 0, peer.addr[1]), "gcs": Link("gcs", "127.0.0.1", 0, 0)}
    yield lks
    for lk in lks.values():
        lk.close()


# --- commander and modes ---------------------------------------------------------------------------
def test_commander_arms_in_hold_and_refuses_offboard_without_a_stream():
    c = Commander(Params(), True)
    assert c.mode == "AUTO.LOITER" and not c.armed and c.prearm_ok(0.0)
    assert c.arm(0.0) == cmdr.ACCEPTED and c.armed
    assert c.events[-1] == ("event", "commander_armed_by", (cmdr.ARM_REASON["external command"],))
    assert c.request_mode("OFFBOARD", 1.0) == cmdr.TEMPORARILY_REJECTED        # no setpoint stream
    assert c.events[-1][1] == "commander_modeswitch_not_avail" and c.mode == "AUTO.LOITER"
    c.setpoint_received(1.0)
    assert c.request_mode("OFFBOARD", 1.2) == cmdr.ACCEPTED and c.mode == "OFFBOARD"
    assert c.prearm_ok(1.5) and not c.prearm_ok(2.5)                         # COM_OF_LOSS_T 1 s
    assert c.request_mode("POSCTL", 1.5) == cmdr.TEMPORARILY_REJECTED       # no RC


def test_commander_offboard_loss_failsafe_and_disarm_rules():
    c = Commander(Params(), True)
    c.setpoint_received(0.0)
    c.request_mode("OFFBOARD", 0.0)
    c.arm(0.0)
    c.update(0.5, cmdr.IN_AIR)
    assert c.failsafe is None and c.took_off
    assert c.disarm(0.6) == cmdr.TEMPORARILY_REJECTED                        # in the air
    c.update(1.1, cmdr.IN_AIR)                                               # 1.1 s without a setpoint
    # COM_OBL_RC_ACT 0 without RC: shown as Position mode, the vehicle descends (PX4 v1.16)
    assert (c.failsafe, c.behaviour, c.mode, c.nav) == ("POSCTL", "descend", "POSCTL", "descend")
    assert c.events[-1] == ("event", "commander_failsafe_enter_generic",
                            (px4.mode_to_custom("OFFBOARD"), cmdr.FAILSAFE_ACTION["POSCTL"]))
    assert c.system_status() == mv.MAV_STATE_CRITICAL
    c.crash("Crash: test")
    assert c.crashed and not c.armed and c.system_status() == mv.MAV_STATE_EMERGENCY
    assert not c.prearm_ok(2.0) and c.arm(2.0) == cmdr.TEMPORARILY_REJECTED


# --- the vehicle part ------------------------------------------------------------------------------
def test_flight_clock_land_detector_battery_and_rangefinder():
    f = make_flight((0.0, 0.0, 0.0))                                          # on the ground
    assert f.grounded and f.rangefinder_cm() == 0
    f.command(np.zeros(3), 0.0)
    for _ in range(250):
        assert f.physics(True, True) is None
        f.tick(True)
    assert f.n_steps == 250 and f.t_sim == 250 * f.dt and f.flight_s == pytest.approx(1.0)
    assert f.land_detector(True, cmdr.ON_GROUND, "AUTO.LOITER") == cmdr.ON_GROUND
    f.command(np.zeros(3), 1.0)                                               # full thrust: lifting
    assert f.land_detector(True, cmdr.ON_GROUND, "OFFBOARD") == cmdr.IN_AIR
    assert (f.battery_pct(), f.battery_mv()) == (99, 16776)
    up = make_flight((0.0, 0.0, -3.0))
    assert not up.grounded and up.rangefinder_cm() == 300
    assert up.land_detector(True, cmdr.IN_AIR, "AUTO.LAND") == cmdr.LANDING


def test_flight_collision_and_ground_strike_are_returned_for_the_commander(tmp_path):
    p = tmp_path / "m.yaml"
    p.write_text("version: 1\nframe: NED\nobstacles:\n  - {type: sphere, center: [0.1, 0, -3], radius: 0.4}\n")
    f = make_flight((0.0, 0.0, -3.0), obstacle_map=load_map(str(p)))
    assert f.check_collision() == "Crash: collision with sphere obstacles[0]"
    assert f.collisions == 1 and f.clearance < 0 and f.collision_idx == 0
    g = make_flight((0.0, 0.0, -0.005))
    g.vehicle.state.v_ned[:] = [4.0, 0.0, 1.2]                                # the touchdown
    g.command(np.zeros(3), 0.0)
    texts = [g.physics(True, False) for _ in range(5)]                      # 5 mm to fall
    text = next(t for t in texts if t)
    assert text == "Crash: ground strike, 1.2 m/s down 4.0 m/s across"
    assert g.ground_strikes == g.collisions == 1 and not g.vehicle.state.v_ned.any()


# --- telemetry, from a vehicle part and a commander ------------------------------------------------
def test_telemetry_fields_in_px4_conventions():
    yaw = math.radians(90.0)                                                  # facing east
    f = make_flight((2.0, -1.0, -3.0), R=frames.rot_from_euler(0.0, 0.0, yaw))
    f.vehicle.state.v_ned[:] = [0.0, 1.5, -0.5]                                # east, climbing
    f.home_ned[:] = [0.0, 0.0, 0.5]
    f.n_steps, f.t_sim, f.thrust_cmd = 1250, 5.0, 0.42
    c = Commander(Params(), True)
    c.arm(0.0)
    c.landed_state = cmdr.IN_AIR
    m = telemetry.build("LOCAL_POSITION_NED", f, c)
    assert (m.time_boot_ms, m.x, m.y, m.z, m.vx, m.vy, m.vz) == (5000, 2.0, -1.0, -3.0, 0.0, 1.5, -0.5)
    a = telemetry.build("ATTITUDE", f, c)
    assert (a.roll, a.pitch) == pytest.approx((0.0, 0.0), abs=1e-7) and a.yaw == pytest.approx(yaw, abs=1e-6)
    q = telemetry.build("ATTITUDE_QUATERNION", f, c)
    assert [q.q1, q.q2, q.q3, q.q4] == pytest.approx([math.cos(yaw / 2), 0, 0, math.sin(yaw / 2)], abs=1e-6)
    o = telemetry.build("ODOMETRY", f, c)           # PX4 v1.16: LOCAL_NED pose, velocity NED
    assert (o.frame_id, o.child_frame_id, o.time_usec) == (mv.MAV_FRAME_LOCAL_NED, mv.MAV_FRAME_LOCAL_NED, 5000000)
    assert [o.x, o.y, o.z, o.vx, o.vy, o.vz] == pytest.approx([2.0, -1.0, -3.0, 0.0, 1.5, -0.5], abs=1e-6)
    assert math.isnan(o.pose_covariance[0]) and o.estimator_type == mv.MAV_ESTIMATOR_TYPE_AUTOPILOT
    g = telemetry.build("GLOBAL_POSITION_INT", f, c)
    assert g.lat == round((telemetry.LAT0_DEG + math.degrees(2.0 / telemetry.EARTH_R)) * 1e7)
    assert g.lat > telemetry.LAT0_DEG * 1e7 and g.lon < telemetry.LON0_DEG * 1e7       # north, west
    assert (g.alt, g.relative_alt) == (491000, 3500)                          # mm AMSL, mm above home
    assert (g.vx, g.vy, g.vz, g.hdg) == (0, 150, -50, 9000)                   # cm/s NED, cdeg
    h = telemetry.build("HOME_POSITION", f, c)
    assert (h.x, h.y, h.z, h.altitude) == (0.0, 0.0, 0.5, 487500)
    hud = telemetry.build("VFR_HUD", f, c)
    assert (hud.heading, hud.throttle, hud.climb) == (90, 42, 0.5) and hud.alt == pytest.approx(491.0)
    assert hud.groundspeed == pytest.approx(1.5)
    d = telemetry.build("DISTANCE_SENSOR", f, c)
    assert (d.current_distance, d.max_distance, d.orientation) == (
        300, round(PROFILE.rangefinder_max_m * 100), mv.MAV_SENSOR_ROTATION_PITCH_270)
    ext = telemetry.build("EXTENDED_SYS_STATE", f, c)
    assert ext.landed_state == mv.MAV_LANDED_STATE_IN_AIR
    s = telemetry.build("SYS_STATUS", f, c)
    assert s.onboard_control_sensors_health & telemetry.PREARM_BIT and s.current_battery == 500
    hb = telemetry.heartbeat(mv.MAV_TYPE_QUADROTOR, c)
    assert hb.base_mode & mv.MAV_MODE_FLAG_SAFETY_ARMED and hb.custom_mode == px4.mode_to_custom("AUTO.LOITER")
    assert hb.system_status == mv.MAV_STATE_ACTIVE and hb.autopilot == mv.MAV_AUTOPILOT_PX4
    c.crash("Crash: test")
    s = telemetry.build("SYS_STATUS", f, c)
    assert not s.onboard_control_sensors_health & telemetry.PREARM_BIT and s.current_battery == 0


def test_telemetry_estimate_not_truth():
    f = make_flight((0.0, 0.0, -3.0), estimator="px4_sih")
    f.estimator.level = 1.0
    for _ in range(500):
        f.estimator.step(True, True)
    m = telemetry.build("LOCAL_POSITION_NED", f, Commander(Params(), True))
    est = f.estimate()
    assert (m.x, m.y, m.z) == pytest.approx(tuple(est.p_ned), abs=1e-6)
    assert abs(m.x) + abs(m.y) + abs(m.z + 3.0) > 1e-4                        # the estimate's error


def test_streams_offer_only_what_the_vehicle_has(links):
    f, c = make_flight(), Commander(Params(), True)
    full = Streams(links, f, c, mv.MAV_TYPE_QUADROTOR)
    assert full.has("ODOMETRY") and full.has("DISTANCE_SENSOR")
    bare = Streams(links, f, c, mv.MAV_TYPE_QUADROTOR, odometry=False)
    assert not bare.has("ODOMETRY") and bare.sched["api"].interval["ODOMETRY"] is None
    assert bare.sched["api"].step_done() == ("LOCAL_POSITION_NED", "ATTITUDE_QUATERNION")


# --- setpoints and lockstep ------------------------------------------------------------------------
def _sat(t_ms: int, thrust: float = 0.5, rates=(0.0, 0.0, 0.0)):
    return wire(mv.MAVLink_set_attitude_target_message(t_ms, 1, 1, 128, [1.0, 0.0, 0.0, 0.0], *rates, thrust))


def _lockstep(links, f, c, notes):
    tel = Streams(links, f, c, mv.MAV_TYPE_QUADROTOR)
    params = Params()
    rate_max = np.radians([float(np.float32(params[n])) for n in RATE_MAX_NAMES])
    v = PROFILE.vehicle
    return Lockstep(f, c, tel, links, TruthLog(None), lambda sev, text: notes.append(text),
                    lambda: f.tick(c.armed), rate_max=rate_max, thrust_range=(v.thrust_min, v.thrust_max),
                    lockstep=True)


def test_lockstep_steps_to_the_stamp_then_sends_the_step_done_datagram(links, peer):
    f, c, notes = make_flight(), Commander(Params(), True), []
    ls = _lockstep(links, f, c, notes)
    ls.on_setpoint(_sat(100), "api")
    assert f.n_steps == 25 and f.t_sim == pytest.approx(0.1)
    assert ls.setpoint.thrust == 0.5 and c.last_setpoint_t == 0.0 and ls.stats.accepted == 1
    msgs = [m for m in peer.messages(1)]                                     # held: one datagram
    step_done = [m for m in msgs if m.get_type() in ("LOCAL_POSITION_NED", "ATTITUDE_QUATERNION")]
    assert {m.time_boot_ms for m in step_done[-2:]} == {100}
    ls.on_setpoint(_sat(10_000), "api")                                       # capped per message
    assert f.t_sim == pytest.approx(0.1 + MAX_LOCKSTEP_ADVANCE_S)
    ls.on_setpoint(_sat(300, thrust=float("nan")), "api")
    assert ls.stats.rejected == 1 and notes and notes[-1].startswith("Offboard setpoint rejected")
    assert ls.setpoint.thrust == 0.5                                          # the last good one stays


# --- handlers on a bundle of real parts ------------------------------------------------------------
@pytest.fixture
def handled(links, peer):
    f, c, params, notes = make_flight((0.0, 0.0, 0.0)), Commander(Params(), True), Params(), []
    tel = Streams(links, f, c, mv.MAV_TYPE_QUADROTOR)
    log = TruthLog(None)
    notices = Notices(links, log)
    ls = _lockstep(links, f, c, notes)
    gate = Gate(log, notices.statustext)
    parts = HandlerParts(commander=c, flight=f, params=params, telemetry=tel, links=links, notices=notices,
                         mission=MissionStore(), log=log, obstacle_distance=ObstacleDistanceSeen(),
                         navigator=Navigator(params, 9.81, True), on_setpoint=ls.on_setpoint,
                         sender_ok=gate.sender_ok)
    return Handlers(parts), parts, ls, gate


def _acks(peer, n):
    return [m for m in peer.messages(n) if m.get_type() == "COMMAND_ACK"]


def test_handlers_arm_sets_home_and_acks_the_sender(handled, peer):
    h, parts, _, _ = handled
    parts.flight.vehicle.state.p_ned[:] = [1.0, 2.0, 0.0]
    h.handle(wire(mv.MAVLink_command_long_message(1, 1, 400, 0, 1, 0, 0, 0, 0, 0, 0)), "api", peer.addr)
    assert parts.commander.armed and list(parts.flight.home_ned) == [1.0, 2.0, 0.0]
    msgs = peer.messages(2)                                                   # the EVENT, then the ACK
    ack = [m for m in msgs if m.get_type() == "COMMAND_ACK"][0]
    assert (ack.command, ack.result, ack.target_system, ack.target_component) == (400, 0, *GCS)
    assert any(m.get_type() == "EVENT" for m in msgs)


def test_handlers_refuse_other_targets_and_unexpected_senders(handled, peer):
    h, parts, _, gate = handled
    arm = mv.MAVLink_command_long_message(7, 1, 400, 0, 1, 0, 0, 0, 0, 0, 0)  # for system 7
    h.handle(wire(arm), "api", peer.addr)
    h.handle(wire(mv.MAVLink_command_long_message(1, 1, 400, 0, 1, 0, 0, 0, 0, 0, 0), sender=(1, 1)),
             "api", peer.addr)
    assert not parts.commander.armed and gate.rejected_sender == 1          # our own 1/1: counted, no answer


def test_handlers_parameters_modes_intervals_and_setpoints(handled, peer):
    h, parts, ls, _ = handled
    h.handle(wire(mv.MAVLink_param_request_read_message(1, 1, b"COM_OF_LOSS_T", -1)), "api", peer.addr)
    pv = peer.datagram()[0]
    assert pv.get_type() == "PARAM_VALUE" and pv.param_id == "COM_OF_LOSS_T" and pv.param_value == 1.0
    h.handle(wire(mv.MAVLink_param_set_message(1, 1, b"COM_OF_LOSS_T", 2.5, mv.MAV_PARAM_TYPE_REAL32)),
             "api", peer.addr)
    assert parts.params["COM_OF_LOSS_T"] == 2.5 and peer.datagram()[0].param_value == 2.5    # broadcast
    h.handle(wire(mv.MAVLink_command_long_message(1, 1, 511, 0, 331, -1, 0, 0, 0, 0, 0)), "api", peer.addr)
    assert _acks(peer, 1)[0].result == 0 and parts.telemetry.sched["api"].interval["ODOMETRY"] is None
    h.handle(wire(mv.MAVLink_command_long_message(1, 1, 176, 0, *px4.do_set_mode_params("AUTO.LAND"), 0, 0, 0, 0)),
             "api", peer.addr)
    # the MAVLink layer's immediate ACK, PX4's EVENT (landing at the current position), the result
    assert [a.result for a in _acks(peer, 3)] == [0, 0] and parts.commander.mode == "AUTO.LAND"
    h.handle(_sat(40), "api", peer.addr)                                      # to the setpoint input
    assert parts.flight.n_steps == 10 and ls.stats.accepted == 1
