"""The extension points' registries (docs/ARCHITECTURE.md, "Extension points"): control methods,
route planners, sensors, obstacle primitives, all one `offboard.registry.Registry` each."""
import pytest

from offboard.baselines import METHODS
from offboard.mission.methods import CONTROLLERS
from offboard.primitives.registry import PRIMITIVES
from offboard.registry import Registry
from offboard.route import DEFAULT_PLANNER, PLANNERS, plan_route
from offboard.sensors import SENSORS, Sensor


def test_every_registry_is_one_registry():
    for r in (CONTROLLERS, PLANNERS, SENSORS, PRIMITIVES):
        assert isinstance(r, Registry)


def test_the_methods_registered_are_the_clis_choices():
    assert CONTROLLERS.names() == METHODS
    assert CONTROLLERS["gyro"].__name__ == "Controller"


def test_the_default_planner_is_the_voxel_astar():
    assert PLANNERS[DEFAULT_PLANNER] is plan_route


def test_a_registry_takes_a_decorated_entry_and_refuses_a_second_one():
    r = Registry("sensor")

    @r.register("planar")
    def planar():
        pass

    assert r["planar"] is planar and "planar" in r and list(r) == ["planar"]
    with pytest.raises(ValueError):
        r.register("planar", planar)
    with pytest.raises(KeyError, match="unknown sensor 'depth' \\(known: planar\\)"):
        r["depth"]
    r.register(Sensor("depth", "depth", to_points=lambda m, s: None))
    assert r.names() == ("planar", "depth")
    assert r.unregister("planar") is planar and r.names() == ("depth",)
