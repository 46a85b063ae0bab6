"""The code keeps the shape the contributor notes ask for: no Python function worse than
radon's grade C (cyclomatic complexity above 20), no C++ function over 20 (lizard's CCN)
and no C++ file over 450 lines; and every package folder is one the install ships."""

from __future__ import annotations

from pathlib import Path

import lizard
from radon.complexity import cc_visit

import stirtank_orchestrator
from stirtank_orchestrator.case_model.io import tomllib

ROOT = Path(stirtank_orchestrator.__file__).resolve().parent
REPO = ROOT.parent
MAX_COMPLEXITY = 20  # radon: 11-20 is grade C; lizard's CCN counts the same branches
MAX_CPP_LINES = 450


def _cpp_files() -> list[Path]:
    return sorted(p for p in (REPO / "openfoam_solver").rglob("*")
                  if p.suffix in (".C", ".H") and "lnInclude" not in p.parts)


def test_no_python_function_is_worse_than_grade_c():
    worst = [f"{path.relative_to(REPO)}:{block.lineno} {block.name} ({block.complexity})"
             for path in sorted(ROOT.rglob("*.py"))
             for block in cc_visit(path.read_text())
             if block.complexity > MAX_COMPLEXITY]
    assert not worst, f"split these along what they do: {worst}"


def test_no_cpp_function_over_ccn_20_or_file_over_450_lines():
    files = _cpp_files()
    assert len(files) > 50  # the solver and its model library are there
    long = [f"{p.relative_to(REPO)} ({n})" for p in files
            if (n := len(p.read_text().splitlines())) > MAX_CPP_LINES]
    complex_ = [f"{p.relative_to(REPO)}:{f.start_line} {f.name} ({f.cyclomatic_complexity})"
                for p in files
                for f in lizard.analyze_file(str(p)).function_list
                if f.cyclomatic_complexity > MAX_COMPLEXITY]
    assert not long, f"files over {MAX_CPP_LINES} lines: {long}"
    assert not complex_, f"functions over CCN {MAX_COMPLEXITY}: {complex_}"


def test_every_package_folder_is_installed():
    """pyproject lists the packages (discovery would walk build/): a new folder left out
    would work in an editable checkout and be missing from an install."""
    listed = set(tomllib.loads((REPO / "pyproject.toml").read_text())
                 ["tool"]["setuptools"]["packages"])
    found = {".".join(p.parent.relative_to(REPO).parts) for p in ROOT.rglob("__init__.py")}
    assert found == listed, f"missing: {found - listed}; stale: {listed - found}"
