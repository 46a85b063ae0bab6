"""Time one scene three ways over the same window: coupled, LIGGGHTS alone, CFD alone.

Window times come from the codes' own logs, so start-up (mesh reading, LIGGGHTS set-up)
is left out of all three alike: OpenFOAM's ``ExecutionTime`` at the window's first and
last step (coupled and CFD alone; CPU seconds of rank 0, which equal wall seconds on an
otherwise busy-polling MPI rank), LIGGGHTS' ``Loop time`` of the window's ``run``.
"""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

from stirtank_orchestrator.case.foam import write_system
from stirtank_orchestrator.runner.local import MPI_ROOT_FLAGS, foam_env, run_tool, solver_path
from stirtank_orchestrator.spec import CaseSpec, plan

_STEP = re.compile(r"^Time = ([-+\d.eE]+)\s*$.*?^ExecutionTime = ([\d.eE+-]+) s", re.M | re.S)
_LOOP = re.compile(r"^Loop time of ([\d.eE+-]+) on (\d+) procs for (\d+) steps", re.M)


def execution_times(log: Path) -> list[tuple[float, float]]:
    """(simulated time, ExecutionTime) of every step in an OpenFOAM log."""
    return [(float(t), float(e)) for t, e in _STEP.findall(log.read_text(errors="replace"))]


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
    app = str(solver_path())
    if n_procs > 1:
        run_tool(case, ["decomposePar", "-force"])
        args = ["mpirun", *MPI_ROOT_FLAGS, "-np", str(n_procs), app, "-parallel"]
    else:
        args = [app]
    with (case / log).open("w") as out:
        proc = subprocess.run(args, cwd=case, env=foam_env(), stdout=out,
                              stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, check=False)
    if proc.returncode != 0 or (case / "divergence.json").is_file():
        raise RuntimeError(f"{app} failed in {case} (status {proc.returncode}); see {log}")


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


def dem_alone(case: Path, spec: CaseSpec) -> tuple[float, int]:
    """(Loop seconds, steps) of the window in Debian's ``liggghts``, serial: the case's own
    script (particles, walls, turning impeller) without the two coupling fixes."""
    pl = plan(spec)
    n = round(spec.numerics.cfd_dt / pl.dem_dt)
    t_ins = spec.schedule.insertion_start + spec.schedule.insertion_duration
    insert = round(t_ins / spec.numerics.cfd_dt) * n
    window = round(spec.schedule.end_time / spec.numerics.cfd_dt) * n - insert
    script = [ln for ln in (case / "in.liggghts").read_text().splitlines()
              if not ln.startswith("fix cfd")]
    script += [f"run {insert}", f"run {window}"]
    (case / "in.dem").write_text("\n".join(script) + "\n")
    exe = shutil.which("liggghts") or shutil.which("lmp") or "liggghts"
    subprocess.run([exe, "-in", "in.dem", "-log", "log.dem", "-screen", "log.dem.screen",
                    "-echo", "none"], cwd=case, check=True, stdin=subprocess.DEVNULL,
                   stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
    loops = _LOOP.findall((case / "log.dem").read_text())
    if not loops:
        raise RuntimeError(f"{case / 'log.dem'}: no 'Loop time' line")
    seconds, _, steps = loops[-1]
    return float(seconds), int(steps)
