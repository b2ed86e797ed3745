"""A touchdown faster than a landing is a crash (a collision), never a landing; a landing-speed
touchdown is not. Thresholds MPC_Z_VEL_MAX_DN / LNDMC_XY_VEL_MAX (PX4 v1.16: 1.5 / 1.5 m/s)."""
import pytest

from sim.app import SimConfig, Simulator


def _sim(tmp_path, map_path=None):
    cfg = SimConfig(vehicle="px4_sih_quadx", map=map_path, start=(0.0, 0.0, 3.0), airborne=True,
                    api_port=0, api_listen=0, gcs_port=0, gcs_listen=0)
    return Simulator(cfg)


@pytest.mark.parametrize("v_ned,strike", [([4.0, 0.0, 1.2], True),     # the case
                                          ([0.0, 0.0, 2.0], True),     # straight down, fast
                                          ([0.0, 0.0, 0.7], False),    # MPC_LAND_SPEED
                                          ([1.0, 0.5, 1.0], False)])
def test_touchdown_speed_decides_crash_or_landing(tmp_path, v_ned, strike):
    s = _sim(tmp_path)
    try:
        s.flight.vehicle.state.p_ned[:] = [0.0, 0.0, -0.005]
        s.flight.vehicle.state.v_ned[:] = v_ned
        for _ in range(5):
            s.step()
        summary = s.summary()
        assert summary["ground_strikes"] == int(strike)
        assert summary["collisions"] == int(strike)
        assert s.commander.crashed == strike
    finally:
        for lk in s.links.values():
            lk.sock.close()


def test_floor_follows_the_maps_ground(tmp_path):
    p = tmp_path / "m.yaml"
    p.write_text("version: 2\nframe: ENU\nground: {z: -1.0}\n")
    s = Simulator(SimConfig(vehicle="px4_sih_quadx", map=str(p), start=(0.0, 0.0, 0.0),
                            api_port=0, api_listen=0, gcs_port=0, gcs_listen=0))
    try:
        assert s.flight.vehicle.state.p_ned[2] == 1.0 and s.flight.vehicle.grounded   # on the ground, 1 m down
        for _ in range(10):
            s.step()
        assert s.flight.vehicle.state.p_ned[2] == 1.0 and s.summary()["collisions"] == 0
    finally:
        for lk in s.links.values():
            lk.sock.close()
