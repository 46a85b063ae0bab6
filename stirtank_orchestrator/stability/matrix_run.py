"""Run the stability matrix: each case is refused at pre-flight or run and judged.

A verdict is ``stable`` (every check within its limit) or ``refused`` (validation or
pre-flight said no, with the key, value, limit and fix). Anything else (a run that
diverged, crashed or failed a check) is a defect of the refusal rules: it is recorded
with ``verdict`` ``defect`` and makes ``stirtank stability`` exit 1.
"""

from __future__ import annotations

import io
import shutil
import time
from contextlib import redirect_stdout
from pathlib import Path
from typing import Any

from stirtank_orchestrator.case.preflight import case_setup, preflight
from stirtank_orchestrator.case.writer import STATE_DIR, mesh_key, write_case
from stirtank_orchestrator.case_model import CaseSpec, SpecError, plan
from stirtank_orchestrator.launch.run_case import run_case
from stirtank_orchestrator.numerical_limits import judge
from stirtank_orchestrator.stability.checks import measure
from stirtank_orchestrator.stability.matrix import Case
from stirtank_orchestrator.stability.scene import scene_data, scene_spec

VERDICTS = ("stable", "refused")


def _figures(spec: CaseSpec) -> dict[str, float]:
    pl = plan(spec)
    figures = {"dem_dt": pl.dem_dt, "cfd_dt": spec.numerics.cfd_dt,
               "tip_speed": pl.tip_speed, "n_particles": float(pl.n_particles),
               "liquid_volume": pl.liquid_volume}
    return figures | judge(case_setup(spec)).figures


def _refused(case: Case, issues: list[Any], figures: dict[str, float], t0: float
             ) -> dict[str, Any]:
    first = issues[0]
    return {"name": case.name, "purpose": case.purpose, "verdict": "refused",
            "criterion": first.path, "reason": first.problem, "limit": first.allowed,
            "fix": first.hint, "refusals": [str(i) for i in issues], "figures": figures,
            "checks": [], "wall_time_s": time.perf_counter() - t0}


def _seed_mesh(target: Path, spec: CaseSpec, meshes: dict[str, Path]) -> None:
    """Copy an earlier case's mesh of the same key so the writer reuses it."""
    source = meshes.get(mesh_key(spec))
    if source is None or target.exists():
        return
    target.mkdir(parents=True)
    for part in ("constant/polyMesh", "meshes", STATE_DIR):
        shutil.copytree(source / part, target / part)


def run_one(case: Case, work: Path, n_procs: int, meshes: dict[str, Path]) -> dict[str, Any]:
    """Judge one case; ``meshes`` (mesh key -> case folder) is shared between calls."""
    t0 = time.perf_counter()
    try:
        spec = scene_spec(case.name, case.overrides, case.base)
    except SpecError as err:
        try:  # the figures still say what the set-up would need
            figures = _figures(CaseSpec.model_validate(
                scene_data({"name": case.name, **case.overrides})))
        except Exception:
            figures = {}
        return _refused(case, err.issues, figures, t0)
    figures = _figures(spec)
    issues, warnings = preflight(spec, need_solver=True)
    if issues:
        return _refused(case, issues, figures, t0)
    folder = work / case.name
    if folder.exists():
        shutil.rmtree(folder)
    _seed_mesh(folder, spec, meshes)
    record: dict[str, Any] = {"name": case.name, "purpose": case.purpose,
                              "warnings": warnings, "figures": figures}
    log = io.StringIO()
    try:
        with redirect_stdout(log):
            write_case(folder, spec, n_procs=n_procs)
            meshes.setdefault(mesh_key(spec), folder)
            report = run_case(folder, spec, n_procs, echo=lambda s: None)
        checks = measure(folder, spec)
    except Exception as err:  # any failure of a case that passed pre-flight is a defect
        return record | {"verdict": "defect", "criterion": "run", "reason": str(err)[-2000:],
                         "checks": [], "wall_time_s": time.perf_counter() - t0}
    failed = [c for c in checks if not c.ok]
    limiting = failed[0] if failed else max(checks, key=lambda c: c.use)
    record |= {
        "verdict": "defect" if failed else "stable", "criterion": limiting.name,
        "checks": [c.to_dict() for c in checks],
        "solver_wall_time_s": report["solver_wall_time_s"],
        "wall_time_s": time.perf_counter() - t0,
    }
    return record


def run_matrix(cases: list[Case], work: Path, n_procs: int = 2,
               echo: Any = print) -> list[dict[str, Any]]:
    """Every case in order; prints one line per case."""
    work.mkdir(parents=True, exist_ok=True)
    meshes: dict[str, Path] = {}
    out = []
    for case in cases:
        rec = run_one(case, work, n_procs, meshes)
        echo(line(rec))
        out.append(rec)
    return out


def line(rec: dict[str, Any]) -> str:
    text = f"{rec['name']:<26} {rec['verdict']:<8} {rec['criterion']:<34}"
    if rec["verdict"] == "refused":
        return text + f" fix: {rec['fix']}"
    return text + f" {rec['wall_time_s']:.0f} s"

