"""The primitives' registry (docs/ARCHITECTURE.md, "How to add a primitive"): a dummy primitive
(tests/data/primitives/dummy/cube.py, an axis-aligned cube of its own kind) is added by one
registration line and nothing else, then loaded from a map file, drawn, checked for collision
and flown in-process to the goal, its clearance computed here independently of the registry.

The flight runs in a subprocess with its own numba cache: the compiled dispatch is generated from
the registry at import, and callers cached with the built-in registry must not be reused."""
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from offboard.primitives import registry
from offboard.primitives.dispatch import prim_distance, prim_law_distance
from offboard.primitives.spec import Primitive
from offboard.registry import Registry

from ..conftest import REPO

DUMMY = REPO / "tests" / "data" / "primitives" / "dummy"
CUBES = [([4.0, 0.3, 2.0], 1.2), ([8.0, -0.4, 2.2], 1.0), ([8.5, 2.5, 1.5], 0.8)]   # ENU centre, edge
START, GOAL = [0.0, 0.0, 2.0], [12.0, 0.0, 2.0]                                  # ENU

FLIGHT = r"""
import json, sys
import numpy as np
sys.path.insert(0, sys.argv[1])
import cube                                            # the primitive's module ...
from offboard.primitives import registry
registry.register(cube.PRIMITIVE)                      # ... and its registration line: nothing else

from offboard.config import load_map
from offboard.control import LawParams, ObstacleParams, ObstacleSet
from offboard.inprocess import run
from offboard.viewer.meshes import obstacle_meshes
from sim.world import World

m = load_map(sys.argv[2]).with_ground_default(9.81)
op = ObstacleParams(kobs=1.5, katt=1.0, kreg=0.1, lam=0.1, delta=0.05, eps=0.5, k_d=10.0, k_e=5.0, rd=2.0)
P = LawParams(mass=0.5, J=np.array([0.003, 0.003, 0.005]), e=np.array([0.0, 0.0, -1.0]),
              f0_ned=np.array([0.0, 0.0, 0.5 * 9.81]), c_drag=0.1, kp=0.4, goal_saturation_m=2.0, kv=0.9,
              kz1=18.0, kz2=2.2, u_floor=0.2 * 0.5 * 9.81, observer_bw=0.0, f_hat_max=0.0, obstacle=op)
obs = ObstacleSet.from_map(m, inflate_m=0.25)
start, goal = m.from_map_frame(np.array(json.loads(sys.argv[3]))), m.from_map_frame(np.array(json.loads(sys.argv[4])))
tr = run(start, goal, P, obs, 0.002, 40.0, pos_tol=0.2, vel_tol=0.2)
w = World(m, 0.25)
meshes = {g.label: g.instances for g in obstacle_meshes(m, np.array([-5.0, -10, -1]), np.array([20.0, 10, 10]))}
print(json.dumps({"kinds": m.prims.kind.tolist(), "labels": list(m.prims.label), "reached": tr.reached,
                  "failure": tr.failure, "t": tr.time_to_goal, "p_ned": tr.p_ned[::10].tolist(),
                  "sim_min_clearance": min(w.clearance(p)[0] for p in tr.p_ned[::10]),
                  "law_cube_prims": int(np.sum(obs.pr_kind == cube.KIND)), "meshes": meshes}))
"""


def _cube_clearance(p_enu: np.ndarray) -> float:
    """Distance from each point to the nearest cube, ENU, computed here (not by the registry)."""
    best = np.full(len(p_enu), np.inf)
    for c, e in CUBES:
        q = np.abs(p_enu - np.asarray(c)) - e / 2
        d = np.linalg.norm(np.maximum(q, 0.0), axis=1) + np.minimum(q.max(axis=1), 0.0)
        best = np.minimum(best, d)
    return float(best.min())


@pytest.mark.slow
def test_a_dummy_primitive_added_by_registration_alone_flies_to_the_goal(tmp_path):
    lines = ["version: 2", "frame: ENU", "ground: {z: 0.0}", "obstacles:"]
    lines += [f"- {{type: cube, center: {c}, edge: {e}}}" for c, e in CUBES]
    lines += ["- {type: box, center: [6.0, -3.5, 1.5], size: [1.0, 1.0, 3.0]}"]      # a built-in beside it
    (tmp_path / "cubes.yaml").write_text("\n".join(lines) + "\n")
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "numba"), PYTHONPATH=str(REPO))
    r = subprocess.run([sys.executable, "-c", FLIGHT, str(DUMMY), str(tmp_path / "cubes.yaml"), json.dumps(START),
                        json.dumps(GOAL)], capture_output=True, text=True, env=env, cwd=tmp_path, timeout=280)
    assert r.returncode == 0, r.stderr[-3000:]
    out = json.loads(r.stdout.strip().splitlines()[-1])
    assert out["kinds"] == [7, 7, 7, 1] and out["labels"][0] == "cube obstacles[0]"
    assert out["law_cube_prims"] == 3 and out["meshes"]["cubes"] == 3
    assert out["reached"] and out["failure"] is None, out["failure"]
    p_enu = np.array(out["p_ned"])[:, [1, 0, 2]] * [1, 1, -1]
    clearance = _cube_clearance(p_enu)
    assert clearance > 0.25, clearance                 # the body (0.25 m) never touched a cube
    assert out["sim_min_clearance"] > 0.0              # the simulator's check agrees: no contact
    # the path went around the first cube (it stands on the straight line)
    assert np.abs(p_enu[:, 1]).max() > 0.5


def test_the_built_in_kinds_are_declared_once_and_in_order():
    assert registry.kinds() == {"plane": 0, "box": 1, "ellipsoid": 2}
    assert [p.kind for p in registry.PRIMITIVES.values()] == [0, 1, 2]
    assert registry.by_type("capsule")[0].name == "obstacle capsule"


def test_a_kind_code_is_refused_twice():
    r = Registry("obstacle primitive", unique=("kind",))
    r.register(registry.PRIMITIVES["box"])
    with pytest.raises(ValueError, match="kind 1"):
        r.register("other", registry.PRIMITIVES["box"])
    with pytest.raises(ValueError, match="registered already"):
        r.register(registry.PRIMITIVES["box"])
    with pytest.raises(KeyError, match="known: box"):
        r["torus"]


def test_an_unknown_kind_gives_nan_in_compiled_code():
    p, A, h = np.zeros(3), np.eye(3), np.ones(3)
    assert np.isnan(prim_distance(p, 99, np.ones(3), A, h, 0.0))
    assert np.isnan(prim_law_distance(p, 99, np.ones(3), A, h, 0.0, 0.0, 1.0))
    assert prim_distance(p, 1, np.full(3, 3.0), A, h, 0.0) == pytest.approx(np.sqrt(12.0))


def test_every_primitive_declares_every_part():
    for p in registry.PRIMITIVES.values():
        assert isinstance(p, Primitive)
        assert p.types and p.mesh is not None and p.plot is not None, p.name
        for part in ("distance", "law_surface", "law_distance", "law_surface_ref", "inflate", "bounding_radius"):
            assert callable(getattr(p, part)), (p.name, part)
    assert Path(registry.__file__).name == "registry.py"
