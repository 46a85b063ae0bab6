"""The package keeps its layers (``stirtank_orchestrator.layers.LAYERS``): no import reaches
a unit (subpackage or top-level module) of its own layer or a higher one, and no chain of
imports closes a cycle, between units or between modules. Every import counts: top level,
inside functions, relative. The checker is shown to catch each kind of break planted in a
copy of the package."""

from __future__ import annotations

import ast
import shutil
from collections import deque
from pathlib import Path

import pytest

import stirtank_orchestrator
from stirtank_orchestrator.layers import LAYERS

PACKAGE = "stirtank_orchestrator"
ROOT = Path(stirtank_orchestrator.__file__).resolve().parent

Graph = dict[str, dict[str, int]]  # module -> {module it imports: line of the import}


def modules(root: Path) -> dict[str, Path]:
    """Dotted name -> file of every module under ``root`` (the package's folder)."""
    out = {}
    for path in sorted(root.rglob("*.py")):
        parts = [PACKAGE, *path.relative_to(root).with_suffix("").parts]
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path
    return out


def _absolute(node: ast.ImportFrom, module: str, is_package: bool) -> str:
    """The module a ``from ... import`` names, relative levels resolved."""
    if not node.level:
        return node.module or ""
    parts = module.split(".") if is_package else module.split(".")[:-1]
    parts = parts[: len(parts) - (node.level - 1)]
    return ".".join(parts + ([node.module] if node.module else []))


def _known(name: str, mods: dict[str, Path]) -> str | None:
    """The longest prefix of ``name`` that is a module of the package (None: outside it)."""
    parts = name.split(".")
    while parts:
        if ".".join(parts) in mods:
            return ".".join(parts)
        parts.pop()
    return None


def import_graph(root: Path) -> Graph:
    """Every import between the package's modules, wherever in a file it stands."""
    mods = modules(root)
    graph: Graph = {}
    for name, path in mods.items():
        found: dict[str, int] = {}
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = _absolute(node, name, path.name == "__init__.py")
                # ``from pkg import mod`` imports the module, ``from pkg import name`` pkg
                targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in mods else base
                           for a in node.names]
            else:
                continue
            for target in targets:
                known = _known(target, mods)
                if known is not None and known != name:
                    found.setdefault(known, node.lineno)
        graph[name] = found
    return graph


def unit(module: str) -> str:
    """``stirtank_orchestrator.case_model.io`` -> ``case_model``; the package -> ``__init__``."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "__init__"


def unit_graph(graph: Graph) -> dict[str, set[str]]:
    out: dict[str, set[str]] = {unit(m): set() for m in graph}
    for src, targets in graph.items():
        out[unit(src)] |= {unit(t) for t in targets if unit(t) != unit(src)}
    return out


def cycles(graph: dict[str, set[str]] | Graph) -> list[list[str]]:
    """One cycle (a -> ... -> a) through each strongly connected group of nodes (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    groups: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            group = []
            while True:
                w = stack.pop()
                group.append(w)
                if w == v:
                    break
            if len(group) > 1:
                groups.append(sorted(group))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return [_cycle_through(g[0], set(g), graph) for g in groups]


def _cycle_through(start: str, group: set[str], graph: dict) -> list[str]:
    """The shortest path start -> ... -> start inside ``group`` (breadth first)."""
    came: dict[str, str] = {}
    queue = deque([start])
    while queue:
        v = queue.popleft()
        for w in sorted(graph.get(v, ())):
            if w == start:
                path = [v]
                while path[-1] != start:
                    path.append(came[path[-1]])
                return [*reversed(path), start]
            if w in group and w not in came:
                came[w] = v
                queue.append(w)
    raise AssertionError(f"no cycle through {start}")  # pragma: no cover


def layer_index(layers: tuple[tuple[str, ...], ...]) -> dict[str, int]:
    return {u: i for i, units in enumerate(layers) for u in units}


def unlisted_units(graph: Graph, layers: tuple[tuple[str, ...], ...]) -> list[str]:
    have = {unit(m) for m in graph}
    listed = [u for units in layers for u in units]
    return ([f"{u}: in the package, in no layer of LAYERS" for u in sorted(have - set(listed))]
            + [f"{u}: in LAYERS, not in the package" for u in sorted(set(listed) - have)]
            + [f"{u}: in LAYERS twice" for u in sorted({u for u in listed
                                                         if listed.count(u) > 1})])


def layer_breaks(graph: Graph, layers: tuple[tuple[str, ...], ...]) -> list[str]:
    """Each import of a unit of the importer's own layer or a higher one, by file line."""
    at = layer_index(layers)
    out = []
    for src, targets in sorted(graph.items()):
        for dst, line in sorted(targets.items()):
            a, b = unit(src), unit(dst)
            if a != b and a in at and b in at and at[b] >= at[a]:
                where = "its own layer" if at[b] == at[a] else f"layer {at[b]}"
                out.append(f"{src}:{line} imports {dst}: {a} (layer {at[a]}) may only import "
                           f"layers below it, {b} is in {where}")
    return out


def problems(root: Path, layers: tuple[tuple[str, ...], ...] = LAYERS) -> list[str]:
    """Everything wrong with the package under ``root``: one line each."""
    graph = import_graph(root)
    return (unlisted_units(graph, layers) + layer_breaks(graph, layers)
            + ["unit cycle: " + " -> ".join(c) for c in cycles(unit_graph(graph))]
            + ["module cycle: " + " -> ".join(c) for c in cycles(graph)])


# The package as it is --------------------------------------------------------------------


@pytest.fixture(scope="module")
def graph() -> Graph:
    return import_graph(ROOT)


def test_every_unit_has_exactly_one_layer(graph):
    assert unlisted_units(graph, LAYERS) == []


def test_no_import_reaches_its_own_layer_or_a_higher_one(graph):
    assert layer_breaks(graph, LAYERS) == []


def test_no_import_cycle_between_units(graph):
    assert cycles(unit_graph(graph)) == []


def test_no_import_cycle_between_modules(graph):
    assert cycles(graph) == []


def test_the_checker_sees_the_imports_it_must(graph):
    # function-level (bench/suite.py), ``from pkg import module`` (runner/lock.py), package
    # ``__init__`` re-exports (case_model)
    assert "stirtank_orchestrator.bench.tables" in graph["stirtank_orchestrator.bench.suite"]
    assert "stirtank_orchestrator.contracts" in graph["stirtank_orchestrator.runner.lock"]
    assert "stirtank_orchestrator.case_model.io" in graph["stirtank_orchestrator.case_model"]
    assert unit_graph(graph)["contracts"] == set()


# The checker fails on each kind of break -------------------------------------------------

#: (what is planted, file of the copy, code appended to it, a line the checker must print)
PLANTS = [
    ("the case model importing ERT (the old case_model/checks.py), inside a function",
     "case_model/checks.py",
     "def _planted():\n    from stirtank_orchestrator.ert.layout import ErtLayout\n",
     "stirtank_orchestrator.case_model.checks:{line} imports stirtank_orchestrator.ert.layout: "
     "case_model (layer 1) may only import layers below it, ert is in layer 3"),
    ("the same, as the unit cycle it closes",
     "case_model/checks.py",
     "from stirtank_orchestrator.ert.layout import ErtLayout\n",
     "unit cycle: case_model -> ert -> case_model"),
    ("a mesher importing the case writer (the old mesh/snappy.py)",
     "mesh/snappy.py",
     "from stirtank_orchestrator.case.openfoam_files import render_to\n",
     "stirtank_orchestrator.mesh.snappy:{line} imports stirtank_orchestrator.case.openfoam_files: "
     "mesh (layer 3) may only import layers below it, case is in layer 4"),
    ("a relative import from the lowest module",
     "contracts.py",
     "def _planted():\n    from .case import openfoam_files\n",
     "stirtank_orchestrator.contracts:{line} imports stirtank_orchestrator.case.openfoam_files"),
    ("a peer import (same layer)",
     "verify/common.py",
     "import stirtank_orchestrator.case.writer\n",
     "verify (layer 4) may only import layers below it, case is in its own layer"),
    ("a module cycle inside one unit (the old bench/cost_accuracy.py), inside a function",
     "bench/cost_accuracy.py",
     "def _planted():\n    from stirtank_orchestrator.bench.suite import machine\n",
     "module cycle: stirtank_orchestrator.bench.cost_accuracy -> stirtank_orchestrator.bench.suite"
     " -> stirtank_orchestrator.bench.tables -> stirtank_orchestrator.bench.cost_accuracy"),
    ("a new subpackage in no layer",
     "planted/__init__.py",
     "",
     "planted: in the package, in no layer of LAYERS"),
]


@pytest.fixture(scope="module")
def clean_copy(tmp_path_factory) -> Path:
    copy = tmp_path_factory.mktemp("package") / PACKAGE
    shutil.copytree(ROOT, copy, ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
    return copy


def test_a_copy_of_the_package_checks_clean(clean_copy):
    assert problems(clean_copy) == []


@pytest.mark.parametrize("what, rel, code, expected", PLANTS, ids=[p[0] for p in PLANTS])
def test_the_checker_fails_on_a_planted_break(clean_copy, tmp_path, what, rel, code,
                                              expected):
    copy = tmp_path / PACKAGE
    shutil.copytree(clean_copy, copy)
    target = copy / rel
    target.parent.mkdir(parents=True, exist_ok=True)
    before = target.read_text() if target.is_file() else ""
    before = before if before.endswith("\n") or not before else before + "\n"
    target.write_text(before + code)
    line = before.count("\n") + code.rstrip("\n").count("\n") + 1  # the planted import's
    found = problems(copy)
    assert found, what
    assert any(expected.format(line=line) in p for p in found), "\n".join(found)


def test_a_synthetic_graph_shows_its_cycle_and_its_back_import():
    graph: Graph = {"stirtank_orchestrator.contracts": {"stirtank_orchestrator.case_model.io": 3},
                    "stirtank_orchestrator.case_model.io": {"stirtank_orchestrator.contracts": 1}}
    layers = (("contracts",), ("case_model",))
    assert layer_breaks(graph, layers) == [
        "stirtank_orchestrator.contracts:3 imports stirtank_orchestrator.case_model.io: contracts "
        "(layer 0) may only import layers below it, case_model is in layer 1"]
    assert cycles(unit_graph(graph)) == [["case_model", "contracts", "case_model"]]


def test_every_subcommand_lives_in_its_packages_commands_module():
    """One naming rule for command modules: each ``stirtank`` subcommand is defined in
    ``<package>.commands`` of the package that does its work, and ``cli.py`` defines none."""
    from stirtank_orchestrator.cli import main

    homes = {name: cmd.callback.__module__ for name, cmd in main.commands.items()}
    assert len(homes) >= 15  # every tool the README's quick start and docs/cli.md name
    wrong = {name: mod for name, mod in homes.items()
             if not (mod.startswith(f"{PACKAGE}.") and mod.endswith(".commands")
                     and mod.count(".") == 2)}
    assert not wrong, f"subcommands outside a package's commands.py: {wrong}"
    loose = [p.relative_to(ROOT).as_posix() for p in ROOT.rglob("*_command*.py")]
    assert not loose, f"command modules not named commands.py: {loose}"
