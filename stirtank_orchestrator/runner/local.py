"""Run OpenFOAM utilities and the coupled solver as local processes.

Commands are argument lists, never shell strings. Each tool logs to ``log.<tool>`` in the
case; a failure raises with the log's tail so the user sees OpenFOAM's own words.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from stirtank_orchestrator.contracts import DIVERGENCE_FILE
from stirtank_orchestrator.exit_status import ExitStatus, RunFailed
from stirtank_orchestrator.runner.divergence_mode import explain_case
from stirtank_orchestrator.templates import REPO_ROOT

DEBIAN_FOAM_ETC = Path("/usr/share/openfoam")
MPI_ROOT_FLAGS = ["--allow-run-as-root", "--oversubscribe"]
#: MPI ranks when a command is not told (run, mesh, sweep members): the 2 cores CI has
DEFAULT_NP = 2


class ToolError(RunFailed):
    """An OpenFOAM tool or the solver failed; the message holds its log tail."""


class DivergenceError(ToolError):
    """The solver's stability checks stopped the run (exit status 3)."""

    def __init__(self, message: str, diagnosis: dict[str, object]):
        super().__init__(message)
        self.diagnosis = diagnosis


def solver_path() -> Path:
    """The built coupled solver (``make solver``), or ``$STIRTANK_SOLVER``."""
    env = os.environ.get("STIRTANK_SOLVER")
    path = Path(env) if env else REPO_ROOT / "build" / "bin" / "stirtankDemFoam"
    if not path.is_file():
        raise ToolError(f"coupled solver not found at {path}: run 'make solver'")
    return path


def foam_env() -> dict[str, str]:
    """Environment for Debian's OpenFOAM binaries (they need ``WM_PROJECT_DIR``)."""
    env = dict(os.environ)
    env.setdefault("WM_PROJECT_DIR", str(DEBIAN_FOAM_ETC))
    env.setdefault("FOAM_SIGFPE", "false")
    env["OMPI_MCA_rmaps_base_oversubscribe"] = "1"
    return env


def run_tool(case: Path, args: Sequence[str], log_name: str | None = None) -> float:
    """Run one tool in ``case``; return its wall time in seconds."""
    exe = shutil.which(args[0]) if "/" not in args[0] else args[0]
    if exe is None:
        raise ToolError(f"{args[0]} not found on PATH: run 'make toolchain'")
    log = case / f"log.{log_name or Path(args[0]).name}"
    t0 = time.perf_counter()
    with log.open("w") as out:
        rc = subprocess.run(
            [exe, *args[1:]], cwd=case, env=foam_env(), stdout=out, stderr=subprocess.STDOUT,
            stdin=subprocess.DEVNULL, check=False,
        ).returncode
    wall = time.perf_counter() - t0
    if rc != 0:
        tail = "".join(log.read_text(errors="replace").splitlines(keepends=True)[-25:])
        diverged = divergence_error(case, args[0], rc) if rc == ExitStatus.RUN_FAILED \
            else None
        if diverged is not None:
            raise diverged
        raise ToolError(f"{args[0]} failed with status {rc} in {case}; log {log}:\n{tail}")
    return wall


def divergence_error(case: Path, app: str, status: int | None = None
                     ) -> DivergenceError | None:
    """The solver's own diagnosis (divergence.json) as an error, if it wrote one; else,
    when it exited with the diverged status 3, the coupling mode its log ends in, if any
    (a rank's abort can beat the master's write: the diagnosis is then written here)."""
    diagnosis_file = case / DIVERGENCE_FILE
    if not diagnosis_file.is_file():
        return _lost_diagnosis(case, app) if status == ExitStatus.RUN_FAILED else None
    diagnosis = json.loads(diagnosis_file.read_text())
    advice = diagnosis["advice"]
    if "mode" not in diagnosis:
        mode = explain_case(case)  # the cause, read from the steps before the trip
        if mode is not None:
            diagnosis["mode"] = mode
            _write_diagnosis(case, diagnosis)
    if "mode" in diagnosis:
        advice = f"{diagnosis['mode']['advice']} (the check's own advice: {advice})"
    return DivergenceError(
        f"{app} stopped by its stability checks: {diagnosis['criterion']} = "
        f"{diagnosis['value']} (limit {diagnosis['limit']}) at t = {diagnosis['time']}; "
        f"{advice}",
        diagnosis,
    )


def _write_diagnosis(case: Path, diagnosis: dict[str, Any]) -> None:
    """divergence.json replaced whole: a reader never sees half of it."""
    tmp = (case / DIVERGENCE_FILE).with_suffix(".json.tmp")
    tmp.write_text(json.dumps(diagnosis, indent=4))
    tmp.replace(case / DIVERGENCE_FILE)


def _lost_diagnosis(case: Path, app: str) -> DivergenceError | None:
    mode = explain_case(case)
    if mode is None:
        return None
    diagnosis = {"criterion": "unknown", "value": None, "limit": None,
                 "time": mode["end_time"], "mode": mode,
                 "advice": "the solver stopped with status 3 and wrote no divergence.json; "
                           "this diagnosis is read from its coupling log"}
    _write_diagnosis(case, diagnosis)
    return DivergenceError(f"{app} stopped with status 3 at t = {mode['end_time']:g} and "
                           f"left no diagnosis; its coupling log: {mode['advice']}", diagnosis)


@dataclass(frozen=True)
class SolverRun:
    """What one solver run cost."""

    wall_time_s: float
    n_procs: int


def foam_command(app: str, n_procs: int, *extra: str) -> list[str]:
    """How an OpenFOAM application runs on ``n_procs`` ranks: itself, or under mpirun on
    the decomposed case (``-parallel``)."""
    if n_procs > 1:
        return ["mpirun", *MPI_ROOT_FLAGS, "-np", str(n_procs), app, "-parallel", *extra]
    return [app, *extra]


def run_solver(case: Path, n_procs: int = 1,
               log_name: str = "stirtankDemFoam") -> SolverRun:
    """Run stirtankDemFoam in ``case``, decomposed over ``n_procs`` MPI ranks if > 1."""
    if n_procs > 1:
        run_tool(case, ["decomposePar", "-force"])
    args = foam_command(str(solver_path()), n_procs)
    (case / DIVERGENCE_FILE).unlink(missing_ok=True)
    wall = run_tool(case, args, log_name=log_name)
    # under mpirun the solver's status 3 can arrive as 0: its diagnosis file decides
    diverged = divergence_error(case, args[0])
    if diverged is not None:
        raise diverged
    return SolverRun(wall_time_s=wall, n_procs=n_procs)
