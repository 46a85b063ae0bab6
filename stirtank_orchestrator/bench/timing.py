"""Time one scene three ways over the same window: coupled, LIGGGHTS alone, CFD alone.

All three are CPU seconds of the window only, start-up left out alike: on a machine shared
with other jobs wall time would measure their load. Coupled and CFD alone: OpenFOAM's
``ExecutionTime`` (CPU of rank 0; a waiting MPI rank busy-polls, so at np 2 it is close to
that rank's wall time) at the window's first and last step. LIGGGHTS alone: the CPU time
of a run through the window minus that of a run that stops where the window starts.
"""

from __future__ import annotations

import resource
import shutil
import subprocess
from pathlib import Path

from stirtank_orchestrator.case.insertion import batches
from stirtank_orchestrator.case.openfoam_files import write_system
from stirtank_orchestrator.case_model import CaseSpec, plan
from stirtank_orchestrator.geometry.tank import TankGeometry
from stirtank_orchestrator.runner.local import run_solver
from stirtank_orchestrator.runner.progress import LIGGGHTS_LOOP, execution_times


def window_seconds(log: Path, t_start: float) -> float:
    """ExecutionTime spent on the steps after simulated time ``t_start``."""
    steps = execution_times(log)
    before = [e for t, e in steps if t <= t_start + 1e-12]
    if not before or steps[-1][0] <= t_start:
        raise ValueError(f"{log}: no steps after t = {t_start}")
    return steps[-1][1] - before[-1]


def fresh_copy(case: Path, dest: Path) -> Path:
    """A copy of the written (not yet run) case: the solver starts from latestTime."""
    if dest.exists():
        shutil.rmtree(dest)
    shutil.copytree(case, dest, symlinks=True)
    return dest


def _solver(case: Path, n_procs: int, log: str) -> None:
    run_solver(case, n_procs, log_name=log.removeprefix("log."))


def coupled(case: Path, n_procs: int, t_start: float) -> float:
    """Window seconds of the coupled solver."""
    _solver(case, n_procs, "log.stirtankDemFoam")
    return window_seconds(case / "log.stirtankDemFoam", t_start)


def cfd_alone(case: Path, spec: CaseSpec, t_start: float) -> float:
    """The same solver without couplingProperties (pimpleFoam + MRF), serial."""
    for name in ("couplingProperties", "g"):
        (case / "constant" / name).unlink(missing_ok=True)
    write_system(case, spec, 1, steady=False, end_time=spec.schedule.end_time)
    _solver(case, 1, "log.cfd")
    return window_seconds(case / "log.cfd", t_start)


def _child_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def _liggghts(case: Path, script: list[str], name: str) -> float:
    """CPU seconds of Debian's ``liggghts`` running ``script`` in ``case``."""
    (case / f"in.{name}").write_text("\n".join(script) + "\n")
    exe = shutil.which("liggghts") or shutil.which("lmp") or "liggghts"
    before = _child_cpu()
    subprocess.run([exe, "-in", f"in.{name}", "-log", f"log.{name}", "-screen",
                    f"log.{name}.screen", "-echo", "none"], cwd=case, check=True,
                   stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                   stderr=subprocess.STDOUT)
    return _child_cpu() - before


def dem_alone(case: Path, spec: CaseSpec) -> tuple[float, int]:
    """(CPU seconds, DEM steps) of the window in LIGGGHTS alone, serial: the case's own
    script (particles, walls, turning impeller) without the two coupling fixes, plus the
    insertion batches."""
    pl = plan(spec)
    n = round(spec.numerics.cfd_dt / pl.dem_dt)
    insert = n  # the first coupling step, as in the coupled window (bench.scenes)
    window = round(spec.schedule.end_time / spec.numerics.cfd_dt) * n - insert
    script = [ln for ln in (case / "in.liggghts").read_text().splitlines()
              if not ln.startswith("fix cfd")]
    # the insertion batches the coupled solver defines (all at once here: same beads)
    script += [b.command for b in batches(spec, TankGeometry.from_spec(spec), pl)]
    head = _liggghts(case, [*script, f"run {insert}"], "dem-insert")
    whole = _liggghts(case, [*script, f"run {insert}", f"run {window}"], "dem")
    if not LIGGGHTS_LOOP.findall((case / "log.dem").read_text()):
        raise RuntimeError(f"{case / 'log.dem'}: no 'Loop time' line")
    return max(whole - head, 1e-9), window
