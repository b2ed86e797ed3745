"""Serial URLs, the line budget, PARAM_VALUE decoding, TIMESYNC arithmetic and the test relay's framer."""
from __future__ import annotations

import struct

import pytest

from offboard.link import LinkError, budget, parse_url
from offboard.link.mavlink_link import TimeSync, decode_param

from .serialrig import _Framer


@pytest.mark.parametrize("text, words", [
    ("serial:///dev/ttyS1:0", "baud 0 out of range"),
    ("serial:///dev/ttyS1:9000000", "out of range"),
    ("serial://ttyS1:57600", "expected serial:///dev/NAME:BAUD"),
    ("serial:///dev/ttyS1", "expected serial:///dev/NAME:BAUD"),
])
def test_bad_serial_urls_name_the_url(text, words):
    with pytest.raises(LinkError) as e:
        parse_url(text)
    assert text in str(e.value) and words in str(e.value)


def test_serial_url_for_both_backends():
    u = parse_url("serial:///dev/ttyS1:921600")
    assert (u.device, u.baud, u.pymavlink_device(), u.mavsdk_url()) == \
        ("/dev/ttyS1", 921600, "/dev/ttyS1", "serial:///dev/ttyS1:921600")


def test_budget_by_baud():
    assert budget.for_link(None).state == "odometry" and budget.for_link(None).state_hz == 250.0
    fast = budget.for_link(921600)
    assert fast.state == "odometry" and 100 < fast.state_hz < 120          # 60 % of 46,080 B/s / 245 B
    slow = budget.for_link(57600)
    assert slow.state == "local_position+attitude" and 15 < slow.state_hz < 20
    assert budget.for_link(57600, px4_rate_Bps=5000).state_hz > slow.state_hz
    assert budget.uplink_problem(921600, 250) is None
    assert budget.uplink_problem(57600, 100)[0] == "refuse" and budget.uplink_problem(57600, 50) is None
    assert budget.uplink_problem(57600, 70)[0] == "warn"


def test_trim_only_unused_streams_when_starved():
    rates = {"ATTITUDE": 45.0, "LOCAL_POSITION_NED": 10.0, "HEARTBEAT": 1.0, "VFR_HUD": 2.0, "HOME_POSITION": 0.5}
    asked = {"LOCAL_POSITION_NED": 17.0, "ATTITUDE_QUATERNION": 17.0}
    assert budget.to_trim(rates, asked, rates, 3000, 5760) == ["ATTITUDE", "VFR_HUD"]
    fine = {**rates, "LOCAL_POSITION_NED": 17.0, "ATTITUDE_QUATERNION": 17.0}
    assert budget.to_trim(fine, asked, fine, 3000, 5760) == []
    assert budget.to_trim(fine, asked, fine, 5000, 5760) == ["ATTITUDE", "VFR_HUD"]   # the line too full


def test_the_trimmer_keeps_every_message_the_link_reads():
    """budget.USED is every message kind mavlink_link.py's dispatch reads (`kind == "X"`, `kind in
    (...)`), so trimming a starved serial line never switches one off: DISTANCE_SENSOR (the range
    height, ~35 Hz) was missing and would have been trimmed."""
    import ast
    import inspect

    from offboard.link import mavlink_link
    read = set()
    for node in ast.walk(ast.parse(inspect.getsource(mavlink_link))):
        if isinstance(node, ast.Compare) and isinstance(node.left, ast.Name) and node.left.id == "kind":
            for c in node.comparators:
                for e in (c.elts if isinstance(c, ast.Tuple) else [c]):
                    if isinstance(e, ast.Constant) and isinstance(e.value, str) and e.value != "BAD_DATA":
                        read.add(e.value)
    assert {"ODOMETRY", "DISTANCE_SENSOR", "HEARTBEAT"} <= read, read
    assert read <= budget.USED, read - budget.USED
    rates = {"DISTANCE_SENSOR": 35.0, "ATTITUDE": 45.0, "LOCAL_POSITION_NED": 10.0}
    asked = {"LOCAL_POSITION_NED": 17.0, "ATTITUDE_QUATERNION": 17.0}
    assert budget.to_trim(rates, asked, rates, 3000, 5760) == ["ATTITUDE"]


def test_param_decoding_is_bytewise_for_integers():
    wire = struct.unpack("<f", struct.pack("<i", 921600))[0]
    assert decode_param(wire, 6) == 921600
    assert decode_param(1.5, 9) == 1.5


def test_timesync_takes_the_lowest_round_trip():
    ts = TimeSync()
    ts.on_reply(tc1=10_000_000_000 + 5_000_000, ts1=1_000_000_000, t_rx_ns=1_010_000_000)     # rtt 10 ms
    ts.on_reply(tc1=10_000_000_000 + 51_000_000, ts1=1_050_000_000, t_rx_ns=1_052_000_000)    # rtt 2 ms
    s = ts.summary()
    assert s["rtt_ms"] == 2.0 and s["offset_ns"] == 10_000_000_000 + 51_000_000 - 1_051_000_000
    ts.on_reply(tc1=1, ts1=2_000_000_000, t_rx_ns=1_000_000_000)     # negative round trip: ignored
    assert ts.summary()["samples"] == 2


def test_timesync_follows_a_clock_that_runs_off_rate():
    """PX4's clock 5000 ppm slow against ours (SITL under load), 2 ms round trips with jitter."""
    import numpy as np
    rng = np.random.default_rng(3)
    ts = TimeSync()
    for k in range(30):
        t_tx = 1_000_000_000 * (k + 1)
        rtt = int(2_000_000 + rng.uniform(0, 3_000_000))
        mid = t_tx + rtt // 2
        px4 = int(500_000_000_000 + mid * (1 - 5e-3))
        ts.on_reply(tc1=px4, ts1=t_tx, t_rx_ns=t_tx + rtt)
    s = ts.summary()
    assert abs(s["skew_ppm"] + 5000) < 100
    t = 31_000_000_000
    assert abs(ts.offset_ns(t) - (500_000_000_000 - 5e-3 * t)) < 1_000_000       # within 1 ms


def test_framer_resyncs_on_junk():
    f = _Framer()
    frame = bytes([0xFD, 3, 0, 0, 0, 1, 1, 0, 0, 0, 7, 7, 7, 0xAA, 0xBB])
    assert f.feed(b"\x00\x11" + frame[:5]) == []
    assert f.feed(frame[5:] + frame) == [frame, frame]
    assert f.skipped == 2
