"""The companion's fast decoder of LOCAL_POSITION_NED / ATTITUDE_QUATERNION
(offboard/link/mavlink_link.py `_fast_decode`) gives pymavlink's messages, and leaves every frame
it does not take (other types, signed, bad length or CRC) to pymavlink."""
import math
import os

import numpy as np
import pytest

os.environ.setdefault("MAVLINK20", "1")
from pymavlink.dialects.v20 import common as mv  # noqa: E402

from offboard.link import mavlink_link as ml  # noqa: E402

pytestmark = pytest.mark.skipif(ml._mcrf4xx is None, reason="fastcrc not installed")


def _same(a, b):
    assert a.get_type() == b.get_type()
    assert (a.get_srcSystem(), a.get_srcComponent(), a.get_seq()) == \
        (b.get_srcSystem(), b.get_srcComponent(), b.get_seq())
    assert a.get_header().__dict__ == b.get_header().__dict__
    for f in b.fieldnames:
        x, y = getattr(a, f), getattr(b, f)
        if isinstance(y, list):
            assert len(x) == len(y) and all((u == v) or (math.isnan(u) and math.isnan(v)) for u, v in zip(x, y))
        else:
            assert x == y or (math.isnan(x) and math.isnan(y)), f
    assert a.to_dict() == b.to_dict() or "nan" in str(b.to_dict())


def test_fast_decode_matches_pymavlink():
    rng = np.random.default_rng(1)
    tx = mv.MAVLink(None, srcSystem=1, srcComponent=1)
    rx = mv.MAVLink(None)
    for k in range(3000):
        vals = [float(x) for x in rng.normal(0, 10, 10)]
        if k % 3 == 0:
            vals = [0.0 if rng.random() < 0.5 else x for x in vals]        # trailing-zero truncation
        if k % 2:
            m = mv.MAVLink_local_position_ned_message(int(rng.integers(0, 2**32)), *vals[:6])
        else:
            m = mv.MAVLink_attitude_quaternion_message(int(rng.integers(0, 2**32)), *vals[:7],
                                                       vals[7:10] + [0.0] if k % 5 else [0.0] * 4)
        buf = bytearray(m.pack(tx))
        if k % 7 == 0:                                # corrupt one byte: pymavlink must decide
            buf[int(rng.integers(0, len(buf)))] ^= 1 << int(rng.integers(0, 8))
        fast = ml._fast_decode(bytes(buf))
        try:
            ref = rx.decode(bytearray(buf))
        except mv.MAVError:
            ref = None
        if fast is None:
            assert k % 7 == 0 or ref is None
            continue
        assert ref is not None
        _same(fast, ref)


def test_fast_decode_leaves_other_frames():
    tx = mv.MAVLink(None, srcSystem=1, srcComponent=1)
    hb = mv.MAVLink_heartbeat_message(2, 12, 0, 0, 3, 3).pack(tx)
    assert ml._fast_decode(hb) is None
    lpn = mv.MAVLink_local_position_ned_message(5, 1, 2, 3, 4, 5, 6).pack(tx)
    assert ml._fast_decode(lpn) is not None
    assert ml._fast_decode(lpn + lpn) is None          # two frames in one datagram
    assert ml._fast_decode(lpn[:-1]) is None
    signed = bytearray(lpn)
    signed[2] |= 1
    assert ml._fast_decode(bytes(signed) + bytes(13)) is None
    assert ml._fast_decode(b"") is None
