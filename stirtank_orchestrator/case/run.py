"""Run a written case: develop the liquid flow, decompose, run the coupled solver with live
progress, keep every log, and write ``run.json`` saying what was done.

Initial flow (``schedule.initial_flow``): ``steady`` solves the MRF flow with Debian's
simpleFoam in ``initial-flow/`` (same mesh) and copies the converged fields into ``0/``;
``transient`` spins the liquid up with the solver itself (no couplingProperties: it is
pimpleFoam) for ``spinup_time``; ``none`` starts from rest.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

from stirtank_orchestrator.case.foam import turbulent, write_system
from stirtank_orchestrator.runner.local import (
    MPI_ROOT_FLAGS,
    DivergenceError,
    ToolError,
    foam_env,
    run_tool,
    solver_path,
)
from stirtank_orchestrator.runner.progress import Progress, read_coupling_log
from stirtank_orchestrator.spec import CaseSpec

INIT_DIR = "initial-flow"
PROGRESS_EVERY = 5.0  # s of wall time between progress lines


def _fields(spec: CaseSpec) -> list[str]:
    return ["U", "p"] + (["k", "epsilon", "nut"] if turbulent(spec) else [])


def _latest_time(case: Path) -> Path:
    times = []
    for d in case.iterdir():
        try:
            times.append((float(d.name), d))
        except ValueError:
            continue
    return max(times)[1]


def _init_case(case: Path, spec: CaseSpec, n_procs: int, steady: bool) -> Path:
    """``initial-flow/``: the case's mesh, constant and 0/, its own system/, no particles."""
    init = case / INIT_DIR
    if init.exists():
        shutil.rmtree(init)
    (init / "constant").mkdir(parents=True)
    for item in (case / "constant").iterdir():
        if item.name in ("couplingProperties", "g"):
            continue  # liquid only: the solver is pimpleFoam without them
        dest = init / "constant" / item.name
        if item.is_dir():
            dest.symlink_to(item.resolve(), target_is_directory=True)
        else:
            shutil.copy2(item, dest)
    shutil.copytree(case / "0", init / "0")
    end = spec.schedule.spinup_time
    write_system(init, spec, n_procs, steady=steady, end_time=end)
    return init


def develop_flow(case: Path, spec: CaseSpec, n_procs: int,
                 echo: Callable[[str], None]) -> dict[str, object]:
    """Run the chosen initial-flow method; copy its final fields into ``case/0``."""
    method = spec.schedule.initial_flow
    if method == "none" or spec.impeller is None:
        return {"method": "none", "seconds": 0.0}
    t0 = time.perf_counter()
    steady = method == "steady"
    init = _init_case(case, spec, n_procs, steady)
    if steady:
        app = shutil.which("simpleFoam") or "simpleFoam"
        end = float(spec.schedule.steady_iterations)
        label = f"steady MRF flow (simpleFoam, {spec.schedule.steady_iterations} iterations)"
    else:
        app = str(solver_path())
        end = spec.schedule.spinup_time
        label = f"transient spin-up ({end:g} s, stirtankDemFoam without particles)"
    echo(f"initial flow: {label}")
    _run_logged(init, app, n_procs, end, echo, log_name=Path(app).name)
    if n_procs > 1:
        run_tool(init, ["reconstructPar", "-latestTime"])
    last = _latest_time(init)
    for name in _fields(spec):
        shutil.copy2(last / name, case / "0" / name)
    return {"method": method, "seconds": time.perf_counter() - t0, "from": str(last),
            "final_time": float(last.name)}


def _run_logged(case: Path, app: str, n_procs: int, end: float,
                echo: Callable[[str], None], log_name: str) -> Progress:
    """Run ``app`` (decomposed if n_procs > 1), printing progress every few seconds."""
    if n_procs > 1:
        run_tool(case, ["decomposePar", "-force"])
        args = ["mpirun", *MPI_ROOT_FLAGS, "-np", str(n_procs), app, "-parallel"]
    else:
        args = [app]
    log = case / f"log.{log_name}"
    (case / "divergence.json").unlink(missing_ok=True)
    progress = Progress(start_time=0.0, end_time=end)
    with log.open("w") as out:
        proc = subprocess.Popen(args, cwd=case, env=foam_env(), stdout=out,
                                stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
        last = 0.0
        while proc.poll() is None:
            time.sleep(0.5)
            progress.update(log)
            if time.perf_counter() - last >= PROGRESS_EVERY:
                echo("  " + progress.line())
                last = time.perf_counter()
    progress.update(log)
    echo("  " + progress.line())
    diagnosis = case / "divergence.json"
    # under mpirun the solver's exit status 3 can arrive as 0: trust the diagnosis file
    if proc.returncode != 0 or diagnosis.is_file():
        tail = "".join(log.read_text(errors="replace").splitlines(keepends=True)[-25:])
        if diagnosis.is_file():
            d = json.loads(diagnosis.read_text())
            raise DivergenceError(
                f"{Path(app).name} stopped by its stability checks: {d['criterion']} = "
                f"{d['value']} (limit {d['limit']}) at t = {d['time']}; {d['advice']}", d)
        raise ToolError(f"{Path(app).name} failed with status {proc.returncode}; log {log}:"
                        f"\n{tail}")
    return progress


def run_case(case: Path, spec: CaseSpec, n_procs: int,
             echo: Callable[[str], None] = print) -> dict[str, object]:
    """Initial flow, then the coupled (or single-phase) run; returns and writes run.json."""
    t0 = time.perf_counter()
    flow = develop_flow(case, spec, n_procs, echo)
    echo(f"coupled run: {spec.schedule.end_time:g} s on {n_procs} rank(s)")
    progress = _run_logged(case, str(solver_path()), n_procs, spec.schedule.end_time, echo,
                           log_name="stirtankDemFoam")
    rows = read_coupling_log(case / "postProcessing" / "coupling.dat")
    report = {
        "initial_flow": flow,
        "n_procs": n_procs,
        "end_time": progress.sim_time,
        "steps": progress.steps,
        "particles_final": int(rows[-1]["nParticles"]) if rows else progress.particles,
        "lost_particles_max": max((int(r["nLost"]) for r in rows), default=0),
        "max_courant": progress.max_courant,
        "wall_time_s": time.perf_counter() - t0,
        "solver_wall_time_s": progress.elapsed,
        "python": sys.version.split()[0],
    }
    (case / "run.json").write_text(json.dumps(report, indent=2))
    return report
