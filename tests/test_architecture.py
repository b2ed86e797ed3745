"""The import rules of docs/CONTRACTS.md ("Packages and import rules"), checked on the source with
whitelists: what a layer may import is listed; anything else fails, naming the file and import.

- the control law (offboard/control) imports only numpy, numba, math, dataclasses, typing,
  __future__, its own package, the neutral exact geometry and the obstacle primitives;
- the obstacle primitives (offboard/primitives: one module per kind, docs/ARCHITECTURE.md) import
  only numpy, numba, the standard library's math/hashlib/dataclasses/typing, themselves, the frames,
  the key tables (offboard/tables.py) and the registry helper: the law, the route, the config
  loader, the viewer and the simulator all use them;
- the neutral modules (frames, geometry, dynamics, wind, config, paths, px4, spin, primitives,
  tables, registry) import only the standard library, numpy/numba/yaml/plyfile and each other:
  both sides may use them;
- the simulator imports the standard library, numpy, numba, yaml, pymavlink, mavlink_px4, itself
  and the neutral modules: never the companion's law, link, mission, daemon, CLI;
- the simulator's parts (every sim module but sim/app.py, the composition, and sim/__main__.py)
  never import sim/app.py, and sim/app.py hands no call `self`: no part takes the whole Simulator;
- the companion (offboard, benchmarks) never imports the simulator (it starts it as a process);
  two benchmarks, benchmarks/simcycle.py (the simulator's half of a cycle) and
  benchmarks/simsensors.py (the simulator's sensors), are run as processes of their own and import
  the simulator alone;
- the link never imports the mission or the daemon (nor anything above it);
- the flight summary and the outcomes (offboard/summary.py, offboard/outcome.py) import only the
  standard library and the atomic writer: the viewer, the mission and the batch all read them;
- no test outside tests/px4 (the real-PX4 suite, which skips without it) reads ../shared;
- no import cycle, function-level imports included, between top-level packages (offboard, sim,
  mavlink_px4, benchmarks, scripts), between offboard's subpackages and top-level modules, or
  between modules (tests/importgraph.py builds the graph with `ast`);
- the product (offboard, sim, mavlink_px4) never imports benchmarks, scripts or tests, and imports
  nothing by name at run time (importlib.import_module, __import__): the graph sees every import.
"""
import ast
import sys
from pathlib import Path

import pytest

from . import importgraph as ig
from .conftest import REPO

STDLIB = set(sys.stdlib_module_names) | {"__future__"}
LAW_ALLOWED = {"numpy", "numba", "math", "dataclasses", "typing", "__future__", "offboard.control",
               "offboard.geometry", "offboard.primitives"}
PRIMITIVES_ALLOWED = {"numpy", "numba", "math", "hashlib", "dataclasses", "typing", "__future__",
                      "offboard.primitives", "offboard.frames", "offboard.tables", "offboard.registry"}
NEUTRAL = {"offboard.frames", "offboard.geometry", "offboard.dynamics", "offboard.wind", "offboard.config",
           "offboard.paths", "offboard.px4", "offboard.spin", "offboard.raycast", "offboard.sense.wire",
           "offboard.primitives", "offboard.tables", "offboard.registry"}
NEUTRAL_ALLOWED = STDLIB | {"numpy", "numba", "yaml", "plyfile", "mavlink_px4"} | NEUTRAL   # mavlink_px4: neutral too
SIM_ALLOWED = STDLIB | {"numpy", "numba", "yaml", "pymavlink", "mavlink_px4", "sim"} | NEUTRAL
LINK_ALLOWED = STDLIB | {"numpy", "pymavlink", "mavsdk", "mavlink_px4", "offboard.link", "offboard.frames",
                        "offboard.px4", "offboard.setpoint"}
# casadi: the mpc baseline's QP (exact matrices, qpOASES/OSQP behind one interface; loaded only when an
# mpc controller is built); qpsolvers: the cbf's
BASELINES_ALLOWED = {"numpy", "scipy", "qpsolvers", "casadi", "math", "dataclasses", "typing", "__future__",
                     "offboard.baselines", "offboard.control", "offboard.geometry"}
METRICS_ALLOWED = {"numpy", "math", "__future__", "offboard.metrics"}
SUMMARY_ALLOWED = STDLIB | {"offboard.atomic", "offboard.outcome", "offboard.summary"}
ROUTE_ALLOWED = {"numpy", "numba", "math", "dataclasses", "typing", "__future__", "offboard.route",
                 "offboard.geometry", "offboard.registry",
                 "offboard.control.clearance"}   # the law's clearance of the obstacle set passed in (pure)


def imports_of(path: Path, package: str | None = None) -> set[str]:
    """Every imported name, absolute (relative imports resolved against the file's package, or
    `package`), `from m import x` as `m.x` (tests/importgraph.py reads them)."""
    return {name for name, _ in ig.imported_names(path, REPO, package)}


def covered(name: str, allowed: set[str]) -> bool:
    return any(name == a or name.startswith(a + ".") for a in allowed)


def sources(*folders: str) -> list[Path]:
    return sorted(p for f in folders for p in (REPO / f).rglob("*.py"))


def _ids(p: Path) -> str:
    return str(p.relative_to(REPO))


def _neutral_files() -> list[Path]:
    out = []
    for m in sorted(NEUTRAL):
        p = REPO / Path(*m.split("."))
        out += sorted(p.rglob("*.py")) if p.is_dir() else [p.with_suffix(".py")]
    return out


def _bad(path: Path, allowed: set[str], package: str | None = None) -> set[str]:
    return {n for n in imports_of(path, package) if not covered(n, allowed)}


@pytest.mark.parametrize("path", sources("offboard/route"), ids=_ids)
def test_the_route_planner_is_pure(path):
    bad = _bad(path, ROUTE_ALLOWED)
    assert not bad, f"{_ids(path)} imports {sorted(bad)} (the route: {sorted(ROUTE_ALLOWED)})"


@pytest.mark.parametrize("path", [REPO / "offboard/summary.py", REPO / "offboard/outcome.py"], ids=_ids)
def test_the_summary_and_the_outcomes_stand_below_the_companion(path):
    """The viewer reads the flight summary and the mission imports the viewer: no cycle, if these
    two import only the standard library and the atomic writer."""
    bad = _bad(path, SUMMARY_ALLOWED)
    assert not bad, f"{_ids(path)} imports {sorted(bad)} (the summary: {sorted(SUMMARY_ALLOWED - STDLIB)})"


@pytest.mark.parametrize("path", sources("offboard/baselines"), ids=_ids)
def test_the_baselines_are_pure(path):
    bad = _bad(path, BASELINES_ALLOWED)
    assert not bad, f"{_ids(path)} imports {sorted(bad)} (the baselines: {sorted(BASELINES_ALLOWED)})"


@pytest.mark.parametrize("path", sources("offboard/metrics"), ids=_ids)
def test_the_metrics_are_pure(path):
    bad = _bad(path, METRICS_ALLOWED)
    assert not bad, f"{_ids(path)} imports {sorted(bad)} (the metrics: {sorted(METRICS_ALLOWED)})"


@pytest.mark.parametrize("path", sources("offboard/control"), ids=_ids)
def test_control_law_imports_only_numpy_numba_and_itself(path):
    bad = _bad(path, LAW_ALLOWED)
    assert not bad, f"{_ids(path)} imports {sorted(bad)} (the law: {sorted(LAW_ALLOWED)})"


@pytest.mark.parametrize("path", sources("offboard/primitives"), ids=_ids)
def test_the_primitives_are_pure(path):
    bad = _bad(path, PRIMITIVES_ALLOWED)
    assert not bad, f"{_ids(path)} imports {sorted(bad)} (the primitives: {sorted(PRIMITIVES_ALLOWED)})"


@pytest.mark.parametrize("path", _neutral_files(), ids=_ids)
def test_neutral_modules_import_nothing_of_either_side(path):
    bad = _bad(path, NEUTRAL_ALLOWED)
    assert not bad, f"{_ids(path)} imports {sorted(bad)}"


@pytest.mark.parametrize("path", sources("sim"), ids=_ids)
def test_simulator_imports_only_itself_and_the_neutral_modules(path):
    bad = _bad(path, SIM_ALLOWED)
    assert not bad, f"{_ids(path)} imports {sorted(bad)}"


SIM_WHOLE = {"sim.app", "sim.__main__"}       # the composition (Simulator) and its command line
SIM_PARTS_NAMED = ("sim/handlers.py", "sim/telemetry.py")    # issue 19: they took the whole Simulator


def _sim_parts() -> list[Path]:
    return [p for p in sources("sim") if p.name not in ("app.py", "__main__.py")]


@pytest.mark.parametrize("path", _sim_parts(), ids=_ids)
def test_no_simulator_part_takes_the_whole(path):
    """The simulator's parts (docs/ARCHITECTURE.md, "The simulator's parts") never import the
    composition: each sees only what it is handed (the handlers a HandlerParts, telemetry a
    FlightView and the commander)."""
    bad = {n for n in imports_of(path) if covered(n, SIM_WHOLE)}
    assert not bad, f"{_ids(path)} imports {sorted(bad)}: hand it the parts it needs instead"


def test_the_simulator_parts_rule_covers_handlers_and_telemetry():
    assert {str(p.relative_to(REPO)) for p in _sim_parts()} >= set(SIM_PARTS_NAMED)


def _calls_given_self(path: Path) -> list[int]:
    """Lines of calls that pass `self` itself (not one of its attributes) as an argument."""
    return [n.lineno for n in ast.walk(ast.parse(path.read_text())) if isinstance(n, ast.Call)
            and any(isinstance(a, ast.Name) and a.id == "self" for a in [*n.args, *(k.value for k in n.keywords)])]


def test_the_simulator_hands_no_part_the_whole():
    """sim/app.py passes its parts, or its bound methods, never the Simulator itself."""
    lines = _calls_given_self(REPO / "sim/app.py")
    assert not lines, f"sim/app.py:{lines} passes self"


def test_the_simulator_parts_checks_see_a_violation(tmp_path):
    root = _plant(tmp_path, {"sim/__init__.py": "", "sim/app.py": "class Simulator:\n    pass\n",
                             "sim/handlers.py": "def f():\n    from sim.app import Simulator\n",
                             "sim/wire.py": "class S:\n    def __init__(self):\n        self.h = H(self)\n"})
    assert covered(next(iter(imports_of(root / "sim/handlers.py", "sim"))), SIM_WHOLE)
    assert _calls_given_self(root / "sim/wire.py") == [3]


def simulator_imports(root: Path, folders=("offboard", "benchmarks")) -> list[str]:
    """`file:line imports sim...` for every import of the simulator by the companion's files."""
    return [f"{e.file}:{e.line} imports {e.dst}" for e in ig.edges(root, ("sim", *folders))
            if e.dst.split(".")[0] == "sim" and e.src.split(".")[0] != "sim"]


SIM_SIDE_BENCHMARKS = ("benchmarks.simcycle", "benchmarks.simsensors")   # `python -m ...`, processes of their own


def test_companion_never_imports_the_simulator():
    bad = [b for b in simulator_imports(REPO)
           if not b.startswith(tuple(m.replace(".", "/") + ".py:" for m in SIM_SIDE_BENCHMARKS))]
    assert not bad, f"{bad}: start it as a process (offboard.mission.simproc)"


def test_the_simulator_side_benchmark_is_imported_by_no_one():
    """benchmarks/cycle.py and benchmarks/sensors.py run them as `python -m benchmarks.sim...`:
    they never share a process with the companion's half."""
    bad = [f"{e.file}:{e.line}" for e in ig.edges(REPO, TOPS) if e.dst in SIM_SIDE_BENCHMARKS]
    assert not bad, bad


@pytest.mark.parametrize("path", sources("offboard/link"), ids=_ids)
def test_link_never_imports_the_mission_or_the_daemon(path):
    bad = _bad(path, LINK_ALLOWED)
    assert not bad, f"{_ids(path)} imports {sorted(bad)}"


def test_the_checker_sees_a_violation(tmp_path):
    """The scan is not vacuous: a law file importing time, or a relative `from ..link import x`,
    is caught with its absolute name."""
    fake = tmp_path / "probe.py"
    fake.write_text("import time\nfrom ..link import open_link\nfrom .law import LawParams\n"
                    "def f():\n    import sim.app\n")
    assert _bad(fake, LAW_ALLOWED, "offboard.control") == {"time", "offboard.link.open_link", "sim.app"}


def _string_constants(tree: ast.AST) -> list[str]:
    docs = {id(n.body[0].value) for n in ast.walk(tree)
            if isinstance(n, (ast.Module, ast.FunctionDef, ast.ClassDef, ast.AsyncFunctionDef))
            and n.body and isinstance(n.body[0], ast.Expr) and isinstance(n.body[0].value, ast.Constant)}
    return [n.value for n in ast.walk(tree)
            if isinstance(n, ast.Constant) and isinstance(n.value, str) and id(n) not in docs]


@pytest.mark.parametrize("path", [p for p in sources("tests") if p.relative_to(REPO / "tests").parts[0] != "px4"
                                  and p != Path(__file__).resolve()], ids=_ids)
def test_no_test_reads_the_shared_folder(path):
    """The PX4 reference traces are in tests/data; only tests/px4 (real PX4 SITL) uses ../shared."""
    hits = [s for s in _string_constants(ast.parse(path.read_text())) if s == "shared" or "shared/" in s
            or s.endswith("/shared")]
    assert not hits, f"{_ids(path)} refers to {hits}"


# --- the import graph: no cycles, the product standing alone --------------------------------------
TOPS = ("offboard", "sim", "mavlink_px4", "benchmarks", "scripts")
PRODUCT = ("offboard", "sim", "mavlink_px4")
LEVELS = {"top-level packages": 1, "offboard's subpackages and modules": 2, "modules": None}


def cycles(root: Path, tops=TOPS) -> dict[str, str]:
    """{level: one cycle, described} for each level of the graph that has one."""
    es = ig.edges(root, tops)
    out = {}
    for name, depth in LEVELS.items():
        g = ig.graph(es, depth)
        c = ig.find_cycle(g)
        if c:
            out[name] = ig.describe(c, g)
    return out


def product_reaches_out(root: Path) -> list[str]:
    """Imports of benchmarks, scripts or tests by the product, and imports by name at run time."""
    tops = (*PRODUCT, "benchmarks", "scripts", "tests")
    bad = [f"{e.file}:{e.line} imports {e.dst}" for e in ig.edges(root, tops)
           if e.src.split(".")[0] in PRODUCT and e.dst.split(".")[0] not in PRODUCT]
    bad += [f"{p.relative_to(root)}:{line} imports by name" for p in ig.source_files(root, PRODUCT)
            for line in ig.dynamic_imports(p)]
    return bad


def test_no_import_cycles():
    found = cycles(REPO)
    assert not found, "import cycles (function-level imports count):\n" + "\n".join(
        f"  {k}: {v}" for k, v in found.items())


def test_the_product_imports_neither_benchmarks_scripts_nor_tests():
    bad = product_reaches_out(REPO)
    assert not bad, bad


def test_the_graph_sees_the_real_tree():
    """Not vacuous: the edges the rules rest on are there (a function-level one included)."""
    es = {(e.src, e.dst) for e in ig.edges(REPO, TOPS)}
    assert ("offboard.mission.plot", "offboard.viewer") in es          # inside write_plots
    assert ("sim.app", "offboard.config") in es
    assert ("offboard.config.mapfile", "offboard.config.importers") in es


def _plant(root: Path, files: dict[str, str]) -> Path:
    for rel, text in files.items():
        p = root / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text)
    return root


def test_the_checker_fails_on_a_planted_cycle(tmp_path):
    """A cycle made only by a function-level import is found, at every level it spans."""
    root = _plant(tmp_path, {
        "offboard/__init__.py": "",
        "offboard/mission/__init__.py": "",
        "offboard/mission/plot.py": "def f():\n    from ..viewer import page\n",
        "offboard/viewer/__init__.py": "",
        "offboard/viewer/page.py": "import numpy\nfrom offboard.mission.plot import f\n",
        "offboard/solo.py": "from . import frames\n",
        "offboard/frames.py": "",
    })
    found = cycles(root, ("offboard",))
    assert set(found) == {"offboard's subpackages and modules", "modules"}, found
    assert "offboard/mission/plot.py:2" in found["modules"] and "offboard/viewer/page.py:2" in found["modules"]
    (root / "offboard/mission/plot.py").write_text("def f():\n    pass\n")
    assert cycles(root, ("offboard",)) == {}


def test_the_checker_fails_on_a_planted_cycle_between_top_level_packages(tmp_path):
    root = _plant(tmp_path, {
        "offboard/__init__.py": "", "offboard/cli.py": "def bench():\n    from benchmarks import law\n",
        "benchmarks/__init__.py": "", "benchmarks/law.py": "from offboard.control import x\n",
        "offboard/control.py": "",
    })
    found = cycles(root, ("offboard", "benchmarks"))
    assert list(found) == ["top-level packages"], found
    assert product_reaches_out(root) == ["offboard/cli.py:2 imports benchmarks.law"]


def test_the_checker_fails_on_a_planted_import_of_the_simulator(tmp_path):
    """The companion importing the simulator, inside a function or at the top."""
    root = _plant(tmp_path, {
        "sim/__init__.py": "", "sim/app.py": "from offboard.config import load_map\n",
        "offboard/__init__.py": "", "offboard/config.py": "",
        "offboard/mission/__init__.py": "",
        "offboard/mission/fly.py": "import os\n\ndef run():\n    from sim.app import Simulator\n",
    })
    assert simulator_imports(root) == ["offboard/mission/fly.py:4 imports sim.app"]
    (root / "offboard/mission/fly.py").write_text("import sim.app as s\n")
    assert simulator_imports(root) == ["offboard/mission/fly.py:1 imports sim.app"]


def test_the_checker_fails_on_a_planted_import_by_name(tmp_path):
    root = _plant(tmp_path, {"offboard/__init__.py": "", "offboard/replay.py":
                             "import importlib\n\ndef f():\n    return importlib.import_module('offboard.viewer')\n"})
    assert product_reaches_out(root) == ["offboard/replay.py:4 imports by name"]


FLY_ENTRY_CALLERS = {"offboard/cli.py", "offboard/mission/px4mission.py"}    # they run a whole `fly`


def test_only_the_entry_points_import_fly():
    """What a flight is given (offboard/mission/inputs.py) is shared; `fly` itself is an entry
    point: the daemon, the batch and the rest never reach into it (issue 19)."""
    bad = [f"{e.file}:{e.line}" for e in ig.edges(REPO, TOPS)
           if e.dst == "offboard.mission.fly" and e.file not in FLY_ENTRY_CALLERS]
    assert not bad, bad


def test_the_daemon_uses_only_the_missions_public_names():
    """The daemon flies with what the mission package makes public (its options through
    offboard.mission.options.flight_options, the inputs, the runner): no private name (issue 19)."""
    bad = sorted(f"{_ids(p)}: {n}" for p in sources("offboard/daemon") for n in imports_of(p)
                 if n.startswith("offboard.mission.") and any(part.startswith("_") for part in n.split(".")[2:]))
    assert not bad, bad
    assert "offboard.mission.options.flight_options" in imports_of(REPO / "offboard/daemon/service.py")


def _foreign_private_reads(p: Path) -> list[str]:
    """`x._name` where x is not self/cls nor a class of the same module: a private name of
    another object (another module's internals, argparse's)."""
    tree = ast.parse(p.read_text())
    own = {n.name for n in ast.walk(tree) if isinstance(n, ast.ClassDef)} | {"self", "cls"}
    name = _ids(p) if p.is_relative_to(REPO) else p.name
    return [f"{name}:{n.lineno} {ast.unparse(n)}" for n in ast.walk(tree)
            if isinstance(n, ast.Attribute) and n.attr.startswith("_") and not n.attr.startswith("__")
            and not (isinstance(n.value, ast.Name) and n.value.id in own)]


def test_no_product_module_reads_another_objects_private_names(tmp_path):
    """The product's modules reach each other (and argparse) through public names only: the
    daemon queues a mission's legs with `Mission.queue_legs` and reads its config keys from the
    options' declaration, not `mission._legs` or `parser._actions` (issue 19)."""
    generated = REPO / "mavlink_px4" / "dialect.py"          # mavgen's output (pyproject's ruff exclude)
    bad = [b for p in sources("offboard", "sim", "mavlink_px4") if p != generated for b in _foreign_private_reads(p)]
    assert not bad, bad
    planted = tmp_path / "planted.py"
    planted.write_text("import argparse\n\nclass A:\n    _k = 1\n\n\ndef f(m, parser):\n"
                       "    return A._k, m._legs, parser._actions, argparse._SubParsersAction\n")
    assert [b.split(" ", 1)[1] for b in _foreign_private_reads(planted)] == [
        "m._legs", "parser._actions", "argparse._SubParsersAction"]
