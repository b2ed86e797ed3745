"""Every file and module the docs name exists (README.md, every .md under docs/ and tests/data/,
mavlink_px4/README.md).

Checked: backticked repository paths (`offboard/link/state.py`, `scripts/test.sh`,
`configs/gains/*.yaml`: a glob needs one match; a `:line` or `::test` suffix is dropped),
backticked dotted module names (`offboard.mission.simproc`, `offboard.control.rate_command`: the
longest prefix that is a module must exist, and the next part must be a submodule or a name that
module defines), and relative markdown links (`[x](docs/VIEWER.md#anchor)`, from the file's folder).
Placeholders (`...`, `<name>`, `{x}`, `N`) and paths outside the repository (`out/`, `../shared/`,
`/dev/`) are not repository references and are skipped.
"""
from __future__ import annotations

import ast
import re
from functools import cache
from pathlib import Path

import pytest

from .conftest import REPO

DOCS = [REPO / "README.md", *sorted((REPO / "docs").rglob("*.md")), *sorted((REPO / "tests" / "data").rglob("*.md")),
        REPO / "mavlink_px4" / "README.md"]
ROOTS = ("offboard", "sim", "mavlink_px4", "benchmarks", "scripts", "tests", "configs", "docs", "packaging",
         ".ci")
PACKAGES = ("offboard", "sim", "mavlink_px4", "benchmarks")
# dotted names that are not modules: PARAMETERS.md's are config keys (`sim.rate_pid.roll.p`, the
# vehicle file's `sim:` block; tests/config/test_parameters.py checks those); MAVSDK's API
NOT_MODULES = {"offboard.stop": "MAVSDK's System.offboard.stop()"}
KEY_DOCS = {"PARAMETERS.md"}
PATH_RE = re.compile(r"^(?:\./)?((?:%s)/[\w./*+-]*)" % "|".join(re.escape(r) for r in ROOTS))
DOTTED_RE = re.compile(r"^((?:%s)(?:\.[A-Za-z_]\w*)+)" % "|".join(PACKAGES))
CODE_RE = re.compile(r"`([^`\n]+)`")
LINK_RE = re.compile(r"\]\(([^)\s]+)\)")


def _placeholder(s: str) -> bool:
    return any(t in s for t in ("...", "<", ">", "{", "}", "YYYY", "NAME"))


def references(text: str) -> tuple[set[str], set[str], set[str]]:
    """(paths, dotted names, link targets) named in a markdown text."""
    paths, dotted, links = set(), set(), set()
    for span in CODE_RE.findall(text):
        for token in span.split():
            token = token.strip("()[],;\"'")
            if _placeholder(token):
                continue
            m = PATH_RE.match(token)
            if m:
                paths.add(re.split(r"::|:", m.group(1))[0].rstrip("."))
                continue
            m = DOTTED_RE.match(token)
            if m and not token.startswith(tuple(f"{p}/" for p in PACKAGES)):
                dotted.add(m.group(1))
    for target in LINK_RE.findall(text):
        if not re.match(r"^[a-z]+:", target) and not target.startswith("#"):
            links.add(target.split("#")[0])
    return paths, dotted, links


@cache
def _defined(module_file: Path) -> frozenset[str]:
    """Top-level names a module defines or imports (its public surface, for `module.name`)."""
    names = set()
    for node in ast.parse(module_file.read_text()).body:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, (ast.Assign, ast.AnnAssign)):
            for t in (node.targets if isinstance(node, ast.Assign) else [node.target]):
                names |= {n.id for n in ast.walk(t) if isinstance(n, ast.Name)}
        elif isinstance(node, (ast.Import, ast.ImportFrom)):
            names |= {(a.asname or a.name).split(".")[0] for a in node.names}
    return frozenset(names)


def _module_file(parts: list[str], root: Path) -> Path | None:
    p = root.joinpath(*parts)
    if (p / "__init__.py").is_file():
        return p / "__init__.py"
    if p.with_suffix(".py").is_file():
        return p.with_suffix(".py")
    return None


def dotted_exists(name: str, root: Path = REPO) -> bool:
    parts = name.split(".")
    for k in range(len(parts), 0, -1):
        f = _module_file(parts[:k], root)
        if f is not None:
            rest = parts[k:]
            return not rest or rest[0] in _defined(f)
    return False


def path_exists(rel: str, root: Path = REPO) -> bool:
    """A file or folder (a glob: one match), or `folder/module.Name` (a name the module defines)."""
    if any(c in rel for c in "*?["):
        return any(root.glob(rel))
    if (root / rel).exists():
        return True
    m = re.match(r"^(.+/\w+)\.([A-Za-z_]\w*)$", rel)
    return bool(m) and (root / f"{m.group(1)}.py").is_file() and m.group(2) in _defined(root / f"{m.group(1)}.py")


@pytest.mark.parametrize("doc", DOCS, ids=lambda p: str(p.relative_to(REPO)))
def test_every_file_and_module_the_docs_name_exists(doc):
    paths, dotted, links = references(doc.read_text())
    missing = sorted(p for p in paths if not path_exists(p))
    if doc.name not in KEY_DOCS:
        missing += sorted(d for d in dotted if d not in NOT_MODULES and not dotted_exists(d))
    missing += sorted(t for t in links if t and not (doc.parent / t).exists())
    assert not missing, f"{doc.relative_to(REPO)} names what is not in the repository: {missing}"


def test_the_scan_finds_what_is_missing(tmp_path):
    """Not vacuous: a moved module, a stale path, a wrong name and a dead link are all caught;
    placeholders and paths outside the repository are not references."""
    (tmp_path / "offboard" / "mission").mkdir(parents=True)
    (tmp_path / "offboard" / "__init__.py").write_text("")
    (tmp_path / "offboard" / "mission" / "__init__.py").write_text("")
    (tmp_path / "offboard" / "mission" / "fly.py").write_text("def run_fly():\n    pass\nLIMIT = 3\n")
    text = ("See `offboard/mission/fly.py`, `offboard/mission/gone.py:12`, `offboard.mission.fly.run_fly`, "
            "`offboard.mission.fly.LIMIT`, `offboard.mission.fly.walk`, `offboard.batch.bench`, "
            "`out/replay.html`, `configs/...`, `offboard/<pkg>/x.py`, [a](docs/A.md#x), [b](https://x.org), "
            "`offboard/mission/fly.run_fly`, `offboard/mission/fly.Gone`.")
    paths, dotted, links = references(text)
    assert paths == {"offboard/mission/fly.py", "offboard/mission/gone.py", "offboard/mission/fly.run_fly",
                     "offboard/mission/fly.Gone"}
    assert links == {"docs/A.md"}
    assert [p for p in sorted(paths) if not path_exists(p, tmp_path)] == ["offboard/mission/fly.Gone",
                                                                       "offboard/mission/gone.py"]
    assert sorted(d for d in dotted if not dotted_exists(d, tmp_path)) == ["offboard.batch.bench",
                                                                         "offboard.mission.fly.walk"]


def test_the_contract_lists_the_law_commands_fields_as_they_are():
    """CONTRACTS' "Control law API" names each field of RateCommand and TorqueCommand (it once
    said `clearance_hint` for `clearance`)."""
    import dataclasses

    from offboard.control import law
    text = (REPO / "docs" / "CONTRACTS.md").read_text()
    for cls in (law.RateCommand, law.TorqueCommand):
        m = re.search(rf"-> {cls.__name__}: (.+)", text)
        assert m, f"CONTRACTS.md does not list {cls.__name__}'s fields"
        listed = [f.strip() for f in re.sub(r"\([^)]*\)", "", m.group(1)).split(",")]
        assert listed == [f.name for f in dataclasses.fields(cls)], (cls.__name__, listed)


def test_every_markdown_file_of_the_docs_is_scanned():
    """A doc added in a subfolder of docs/ is checked too (issue 19: every doc naming a path)."""
    scanned = set(DOCS)
    assert all(p in scanned for p in (REPO / "docs").rglob("*.md")), "docs/ has a .md file the scan misses"
    assert REPO / "docs" / "ARCHITECTURE.md" in scanned
