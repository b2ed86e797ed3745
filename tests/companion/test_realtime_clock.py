"""RealtimeClock's rule on a simulated timeline: ticks start on the state's arrival, one per window
of the grid at the asked rate, never later than the window's end. Time is a counter the scripted
link advances (the e2e flights in test_fly_e2e.py and tests/px4 run the clock on the wall)."""
from types import SimpleNamespace

import numpy as np
import pytest

from offboard.mission import clock as clock_mod
from offboard.mission.clock import RealtimeClock

COMPUTE_S = 0.0003          # the law's tick, between the clock's return and the next wait


class Timeline:
    """A link whose messages arrive at scripted instants: poll(timeout) moves time to the next
    arrival (handling it) or by the timeout, whichever is first."""

    def __init__(self, pos_times, att_times):
        self.t = 0.0
        self.events = sorted([(t, "pos") for t in pos_times] + [(t, "att") for t in att_times])
        self.i = 0
        self.state = SimpleNamespace(t_pos_wall=float("-inf"), t_att_wall=float("-inf"))

    def monotonic(self) -> float:
        return self.t

    def poll(self, timeout_s: float = 0.0) -> int:
        end = self.t + max(0.0, timeout_s)
        n = 0
        while self.i < len(self.events) and self.events[self.i][0] <= end:
            t, kind = self.events[self.i]
            self.i += 1
            self.t = max(self.t, t)
            setattr(self.state, "t_pos_wall" if kind == "pos" else "t_att_wall", self.t)
            n += 1
            if self.i < len(self.events) and self.events[self.i][0] > self.t:
                return n                     # select returns on the first datagram
        self.t = max(self.t, end)
        return n


@pytest.fixture
def run(monkeypatch):
    def _run(rate_hz, pos_times, att_times, seconds):
        tl = Timeline(pos_times, att_times)
        monkeypatch.setattr(clock_mod, "time", SimpleNamespace(monotonic=tl.monotonic))
        monkeypatch.setattr(clock_mod.gc, "collect", lambda *_: 0)
        c = RealtimeClock(tl, rate_hz)
        ticks, used = [], []
        try:
            while tl.t < seconds:
                c.wait_next()
                ticks.append(tl.t)
                used.append(max(tl.state.t_pos_wall, tl.state.t_att_wall))
                tl.t += COMPUTE_S
        finally:
            c.forget()
        return c, np.array(ticks), np.array(used)
    return _run


def test_state_at_the_rate_is_followed_tick_for_tick(run):
    """ODOMETRY at 250 Hz, 1.3 ms out of phase with the start, +-0.4 ms of jitter: every tick
    starts on an arrival, within the settle time."""
    rng = np.random.default_rng(1)
    arr = 0.0013 + np.arange(2500) * 0.004 + rng.uniform(-4e-4, 4e-4, 2500)
    c, ticks, used = run(250.0, arr, arr, 9.0)
    age = (ticks - used)[10:]
    assert np.max(age) < 1e-6, np.max(age)                 # both stamps at once: no settle wait
    assert c.late_ticks == 0
    assert abs(len(ticks) / ticks[-1] - 250.0) < 1.0
    st = c.stats()                              # the summary's realtime_clock
    assert st["ticks"] == len(ticks) and st["late_ticks"] == 0
    assert abs(st["period_ms_p50"] - 4.0) < 0.1 and st["state_age_ms_p99"] < 0.001
    assert abs(st["state_dt_ms"] - 4.0) < 0.2, st


def test_faster_state_gives_the_asked_rate_on_fresh_state(run):
    """ODOMETRY at 250 Hz, the law at 100 Hz: 100 ticks a second (not the 107 of ticking at the
    first arrival after 0.92 of a period), each on a state at most the settle time old."""
    arr = 0.0007 + np.arange(2500) * 0.004
    c, ticks, used = run(100.0, arr, arr, 9.0)
    rate = (len(ticks) - 1) / (ticks[-1] - ticks[0])
    assert abs(rate - 100.0) < 0.5, rate
    assert np.max((ticks - used)[5:]) < 1e-6
    assert c.late_ticks == 0


def test_missing_state_never_stalls_the_stream(run):
    """No state for 0.5 s in the middle: a tick at every window's end (period dt), counted late;
    the ticks on arrival resume after it."""
    arr = np.concatenate([np.arange(0.0, 2.0, 0.004), np.arange(2.5, 4.0, 0.004)]) + 0.001
    c, ticks, used = run(250.0, arr, arr, 4.0)
    gap = (ticks > 2.01) & (ticks < 2.49)
    assert gap.sum() >= 115 and np.all(np.diff(ticks[gap]) < 0.0041)
    assert 115 <= c.late_ticks <= 126
    after = (ticks > 2.6) & (ticks < 3.99)
    assert np.max((ticks - used)[after]) < 1e-6


def test_the_pair_at_px4s_rates(run):
    """PX4 at 250 Hz asked: ATTITUDE_QUATERNION ~220 Hz, LOCAL_POSITION_NED ~122 Hz. The clock
    keeps 250 windows a second; a tick waits the settle time for the other of the pair at most."""
    att = np.arange(0.0, 6.0, 1 / 220.0) + 0.0002
    pos = np.arange(0.0, 6.0, 1 / 122.0) + 0.0011
    c, ticks, used = run(250.0, pos, att, 6.0)
    rate = (len(ticks) - 1) / (ticks[-1] - ticks[0])
    assert abs(rate - 250.0) < 1.0, rate
    age = (ticks - used)[(ticks > 0.4) & (ticks < 5.9)]
    # about 220 of the 250 windows hold an arrival: those ticks run within the settle time of it,
    # the others on the newest state, never older than a window
    assert np.mean(age <= RealtimeClock.SETTLE_S + 1e-9) > 0.8, np.mean(age <= RealtimeClock.SETTLE_S + 1e-9)
    assert np.max(age) < 1.0 / 220.0 + 1e-9
    assert 0.05 * len(ticks) < c.late_ticks < 0.2 * len(ticks)


def test_the_grid_moves_onto_a_stream_at_its_edge(run):
    """ODOMETRY at the rate, arriving right at the windows' edges with jitter: the grid's phase
    follows the arrivals into the windows, so after the first second every tick runs on arrival."""
    rng = np.random.default_rng(2)
    arr = 0.002 + np.arange(2500) * 0.004 + rng.uniform(-3e-4, 3e-4, 2500)   # t0 + dt/2: the edge
    c, ticks, used = run(250.0, arr, arr, 9.0)
    late = ticks > 1.0
    assert np.max((ticks - used)[late]) < 1e-6
    assert np.all(np.diff(ticks[late]) > 0.0025)             # one tick per arrival, no doubles
