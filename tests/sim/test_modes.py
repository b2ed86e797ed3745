"""Mode and command logic as PX4 v1.16 answers it (px4_reference/*_events.jsonl)."""
from __future__ import annotations

import math
import struct
import time

from offboard import px4

from simharness import Streamer, free_udp_port

ARM, SET_MODE = 400, 176
NaN = float("nan")


def connect(start_sim, client_factory, *args):
    port = free_udp_port()
    c = client_factory(f"udpin:127.0.0.1:{port}")
    sim = start_sim(*args, api_port=port)
    c.wait_heartbeat()
    return sim, c


def test_offboard_accepted_disarmed_then_arming_refused(start_sim, client_factory):
    sim, c = connect(start_sim, client_factory)
    assert c.command(SET_MODE, *px4.do_set_mode_params("OFFBOARD"), acks=2) == [0, 0]
    hb = c.fresh("HEARTBEAT", 3)
    assert px4.mode_name(hb.custom_mode) == "OFFBOARD" and not px4.is_armed(hb.base_mode)
    assert c.command(ARM, 1, NaN, NaN, NaN, NaN, NaN, NaN) == 1   # TEMPORARILY_REJECTED


def test_offboard_refused_while_armed_without_stream(start_sim, client_factory):
    sim, c = connect(start_sim, client_factory, "--airborne", "--start", "0", "0", "5")
    hb = c.fresh("HEARTBEAT", 3)
    assert px4.is_armed(hb.base_mode) and px4.mode_name(hb.custom_mode) == "AUTO.LOITER"
    assert c.command(SET_MODE, *px4.do_set_mode_params("OFFBOARD"), acks=2) == [0, 1]
    assert px4.mode_name(c.fresh("HEARTBEAT", 3).custom_mode) == "AUTO.LOITER"
    # modes that need RC are refused in the air; in-air disarm needs the force magic
    assert c.command(SET_MODE, *px4.do_set_mode_params("POSCTL"), acks=2) == [0, 1]
    assert c.command(ARM, 0) == 1
    with Streamer(c) as st:
        st.set(thrust=0.49)
        st.wait_sent(10)
        assert c.command(SET_MODE, *px4.do_set_mode_params("OFFBOARD"), acks=2) == [0, 0]
    assert c.command(ARM, 0, px4.FORCE_MAGIC) == 0


def test_commands_answered_never_silent(start_sim, client_factory):
    sim, c = connect(start_sim, client_factory)
    assert c.command(183, 1, 1500) == 3                       # DO_SET_SERVO: UNSUPPORTED
    assert c.command(512, 148, NaN, NaN, NaN, NaN, NaN, NaN) == 0   # REQUEST_MESSAGE AUTOPILOT_VERSION
    av = c.recv("AUTOPILOT_VERSION", 3)
    assert av is not None and av.capabilities & 16            # bytewise param encoding
    assert c.command(512, 242) == 0
    home = c.recv("HOME_POSITION", 3)
    assert home is not None and abs(home.latitude / 1e7 - 47.397742) < 1e-3
    c.m.mav.command_int_send(1, 1, 0, 21, 0, 0, NaN, NaN, NaN, NaN, 0, 0, NaN)  # NAV_LAND as COMMAND_INT
    ack = c.recv("COMMAND_ACK", 3, cond=lambda m: m.command == 21)
    assert ack is not None and ack.result == 0
    c.m.mav.ping_send(12345, 7, 0, 0)
    pong = c.recv("PING", 3)
    assert pong is not None and (pong.seq, pong.target_system) == (7, 245)


def test_params_bytewise(start_sim, client_factory):
    sim, c = connect(start_sim, client_factory, "--param", "COM_OBL_RC_ACT=4")
    c.m.mav.param_request_read_send(1, 1, b"COM_OBL_RC_ACT", -1)
    pv = c.recv("PARAM_VALUE", 3, cond=lambda m: m.param_id == "COM_OBL_RC_ACT")
    assert pv.param_type == 6
    assert struct.unpack("<i", struct.pack("<f", pv.param_value))[0] == 4
    c.m.mav.param_set_send(1, 1, b"COM_OF_LOSS_T", 2.5, 9)
    pv = c.recv("PARAM_VALUE", 3, cond=lambda m: m.param_id == "COM_OF_LOSS_T")
    assert math.isclose(pv.param_value, 2.5)
    c.m.mav.param_set_send(1, 1, b"COM_OBL_RC_ACT", struct.unpack("<f", struct.pack("<i", 5))[0], 6)
    pv = c.recv("PARAM_VALUE", 3, cond=lambda m: m.param_id == "COM_OBL_RC_ACT")
    assert struct.unpack("<i", struct.pack("<f", pv.param_value))[0] == 5
    c.m.mav.param_request_list_send(1, 1)
    seen = set()
    end = time.monotonic() + 5
    while time.monotonic() < end and (not seen or len(seen) < pv.param_count):
        m = c.recv("PARAM_VALUE", 1)
        if m:
            seen.add(m.param_id)
    assert len(seen) == pv.param_count and "MPC_THR_HOVER" in seen


def test_auto_disarm_without_takeoff(start_sim, client_factory):
    sim, c = connect(start_sim, client_factory, "--param", "COM_DISARM_PRFLT=1.5")
    assert c.command(ARM, 1) == 0                               # Hold on the ground
    assert px4.is_armed(c.fresh("HEARTBEAT", 3).base_mode)
    off = c.recv("HEARTBEAT", 5, cond=lambda m: not px4.is_armed(m.base_mode))
    assert off is not None


def test_takeoff_then_hold(start_sim, client_factory):
    sim, c = connect(start_sim, client_factory, "--param", "MIS_TAKEOFF_ALT=2.0")
    assert c.command(22, NaN, NaN, NaN, NaN, NaN, NaN, NaN) == 0
    assert c.command(ARM, 1) == 0
    lp = c.recv("LOCAL_POSITION_NED", 10, cond=lambda m: m.z < -1.9)
    assert lp is not None
    hold = c.recv("HEARTBEAT", 6, cond=lambda m: px4.mode_name(m.custom_mode) == "AUTO.LOITER")
    assert hold is not None and abs(c.fresh("LOCAL_POSITION_NED", 2).z + 2.0) < 0.3




def _airborne_in_offboard(start_sim, client_factory):
    """(client, Lockstep, position NED getter) of a lockstep simulator started airborne at 5 m up,
    1 s of hover thrust streamed and OFFBOARD acknowledged."""
    import numpy as np

    from lockstep import Lockstep
    port = free_udp_port()
    c = client_factory(f"udpin:127.0.0.1:{port}")
    start_sim("--lockstep", "--airborne", "--start", "0", "0", "5", api_port=port)
    c.wait_heartbeat()
    ls = Lockstep(c)
    pos = lambda: np.array([(m := ls.last["LOCAL_POSITION_NED"]).x, m.y, m.z])  # noqa: E731
    ls.hold(1.0, thrust=0.49)
    assert c.command(SET_MODE, *px4.do_set_mode_params("OFFBOARD"), acks=2) == [0, 0]
    return c, ls, pos

def test_hold_after_offboard_holds_where_entered_not_at_the_airborne_start(start_sim, client_factory):
    """Regression (issue 5's lossy-forest collisions): after an --airborne start (Hold at the start),
    an OFFBOARD flight and then Hold, the navigator kept its old Hold point and integral and flew
    back to the start (through the trees). Hold must hold where it is entered."""
    import numpy as np

    c, ls, pos = _airborne_in_offboard(start_sim, client_factory)
    ls.hold(0.5, thrust=0.49, q=0.3)      # pitch up: accelerates to -x
    ls.hold(0.5, thrust=0.49, q=-0.3)     # level again
    ls.hold(1.5, thrust=0.7)              # climb
    ls.hold(1.0, thrust=0.45)
    assert c.command(SET_MODE, *px4.do_set_mode_params("AUTO.LOITER"), acks=2) == [0, 0]
    ls.hold(0.04)
    p_hold = pos()
    assert p_hold[2] < -6.0 and np.hypot(*p_hold[:2]) > 0.5, p_hold      # really away from the start
    worst = 0.0
    for _ in range(300):                  # 6 s of neutral setpoints: the lockstep clock only
        ls.hold(0.02)
        worst = max(worst, float(np.linalg.norm(pos() - p_hold)))
    assert px4.mode_name(c.fresh("HEARTBEAT", 3).custom_mode) == "AUTO.LOITER"
    assert worst < 1.5 and np.linalg.norm(pos() - p_hold) < 0.5, (p_hold, pos(), worst)


def test_a_lockstep_keep_alive_heartbeat_shows_nothing_new_while_a_client_drives_the_clock(start_sim,
                                                                                             client_factory):
    """Lockstep slower than real time: the 1 s-of-wall-time keep-alive HEARTBEAT repeats the last
    one. A mode the client asked for shows first in the HEARTBEAT of the next whole simulated
    second (as PX4 in lockstep sends it), not whenever the wall clock says: else the same flight
    on a slower machine sees OFFBOARD some ticks earlier and is another flight."""
    from lockstep import Lockstep
    port = free_udp_port()
    c = client_factory(f"udpin:127.0.0.1:{port}")
    start_sim("--lockstep", "--airborne", "--start", "0", "0", "5", api_port=port)
    c.wait_heartbeat()
    ls = Lockstep(c)
    ls.hold(1.5, thrust=0.49)
    assert c.command(SET_MODE, *px4.do_set_mode_params("OFFBOARD"), acks=2) == [0, 0]
    seen = []                                  # (mode, simulated ms of the next position after it)
    pending, t_ms = [], ls.t_ms
    end = time.monotonic() + 30.0
    while t_ms < 2400 and time.monotonic() < end:
        t_ms += 20
        c.setpoint(thrust=0.49, time_boot_ms=t_ms)
        pace = time.monotonic() + 0.15         # 20 ms of simulated time per 150 ms of wall time
        while time.monotonic() < pace:
            m = c.m.recv_match(blocking=True, timeout=0.05)
            if m is None or m.get_srcSystem() != 1:
                continue
            if m.get_type() == "HEARTBEAT":
                pending.append(px4.mode_name(m.custom_mode))
            elif m.get_type() == "LOCAL_POSITION_NED":
                seen += [(mode, m.time_boot_ms) for mode in pending]
                pending = []
    first = next(i for i, (mode, _) in enumerate(seen) if mode == "OFFBOARD")
    assert seen[first][1] >= 2000, seen                    # shown at the next whole second ...
    assert len(seen[:first]) >= 2, seen                    # ... after keep-alives that showed the old mode
    assert all(mode == "AUTO.LOITER" for mode, _ in seen[:first]), seen


def test_do_reposition_takes_hold_to_the_point_at_the_speed_asked(start_sim, client_factory):
    """MAV_CMD_DO_REPOSITION as PX4 v1.16 takes it (COMMAND_INT, global frame): without the
    change-mode flag and not in Hold it is refused; with it, from OFFBOARD, the vehicle switches to
    Hold, flies to the point at the speed asked and holds there, its altitude kept (NaN). The
    point comes from sim.telemetry's projection, the one its GLOBAL_POSITION_INT uses."""
    import numpy as np

    from sim import telemetry

    c, ls, pos = _airborne_in_offboard(start_sim, client_factory)
    ls.hold(0.5, thrust=0.49)
    p0 = pos()
    target = p0 + np.array([-3.0, 2.0, 0.0])
    lat, lon, _ = telemetry.ned_to_geodetic(target)

    def reposition(flags):
        c.drain()
        c.m.mav.command_int_send(1, 1, 0, 192, 0, 0, 1.0, float(flags), 0.0, NaN, lat, lon, NaN)
        a = c.recv("COMMAND_ACK", 3.0, cond=lambda m: m.command == 192)
        assert a is not None
        return a.result
    assert reposition(0) == 1                    # TEMPORARILY_REJECTED: not in Hold, no flag
    assert reposition(1) == 0
    fastest, t, late = 0.0, 0.0, 0.0
    while t < 12.0:
        ls.hold(0.02)
        t += 0.02
        v = ls.last["LOCAL_POSITION_NED"]
        fastest = max(fastest, float(np.hypot(v.vx, v.vy)))
        if t > 8.0:
            late = max(late, float(np.linalg.norm(pos()[:2] - target[:2])))
    assert px4.mode_name(c.fresh("HEARTBEAT", 3).custom_mode) == "AUTO.LOITER"
    # there and holding (the estimate's Hold wander, as PX4's: docs/SIMULATOR.md), 3.6 m from p0
    assert late < 0.8, (late, pos(), target)
    assert abs(pos()[2] - p0[2]) < 0.4
    assert 0.7 < fastest < 1.3, fastest
