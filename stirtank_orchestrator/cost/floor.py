"""The floor under a run's cost: LIGGGHTS alone and the fluid alone, per coupling step.

Why: a coupled step can cost no less than its DEM and its fluid solve; what it costs above
their sum is the coupling's price (the thesis study's goal: coupled <= 1.3 x the floor).
All three come from the run itself, on its particles, mesh and step:

- the fluid alone is the run's own solver without beads, restarted from the spin-up's
  developed liquid (same mesh, step, correctors and ranks) for the same number of steps,
  timed right after LIGGGHTS alone: the host's speed wanders by tens of per cent over
  hours, so a figure taken during the spin-up, hours before, is kept only beside it;
- LIGGGHTS alone restarts from one of the run's checkpoints of the suspended charge and
  runs its own script without the two coupling fixes for a stretch of coupling intervals.
  The fluid's pull is replaced by a linear drag that gives a bead its settling velocity in
  still liquid (``fix viscous``), so the charge stays spread through the tank over the
  stretch instead of falling freely onto the bottom;
- coupled is the run's own solver resumed from that checkpoint in a scratch copy for the
  same stretch, timed just before the two alone (the sum of its coupling log's phases,
  median per step); the run's own log over that stretch, hours earlier, is kept beside it.

``stirtank bench floor CASE`` writes ``CASE/floor.json``.
"""

from __future__ import annotations

import re
import shutil
import statistics
from pathlib import Path
from typing import Any

from stirtank_orchestrator.case.liggghts_script import MESH_DIR, write_script
from stirtank_orchestrator.case.run_record import read_run
from stirtank_orchestrator.case.scratch_runs import restart_control, resume_copy, solver_args
from stirtank_orchestrator.case_model import CaseSpec, load, plan
from stirtank_orchestrator.contracts import FLOOR_DIR, INIT_DIR
from stirtank_orchestrator.ert.readers import latest_foam_time_name
from stirtank_orchestrator.exit_status import BadInput, RunFailed
from stirtank_orchestrator.geometry.tank import TankGeometry
from stirtank_orchestrator.physics.forces import sphere_volume
from stirtank_orchestrator.physics.references import G, terminal_velocity
from stirtank_orchestrator.runner.checkpoint import RESTART_DIR, RESTART_PREFIX
from stirtank_orchestrator.runner.local import MPI_ROOT_FLAGS, run_tool
from stirtank_orchestrator.runner.progress import (
    COUPLING_PHASES,
    LIGGGHTS_LOOP,
    execution_times,
    read_coupling_log,
)

#: coupled <= GOAL x (DEM alone + CFD alone)
GOAL = 1.3
#: the spin-up's last seconds whose steps give the fluid alone
CFD_WINDOW_S = 0.5
_FIX = re.compile(r"^(fix\s+cfd\S*|dump\s|dump_modify\s)")


def settling_drag(spec: CaseSpec) -> tuple[float, float]:
    """(gamma [kg/s] of ``fix viscous``, settling velocity [m/s]): a bead of the case's
    size and density falling through still liquid at its drag law's terminal velocity
    under LIGGGHTS' full gravity settles at that velocity, m g = gamma v_t."""
    p, f = spec.particles, spec.fluid
    v_t = terminal_velocity(spec.models.drag, 1.0, p.diameter, p.density, f.density,
                            f.viscosity)
    mass = p.density * sphere_volume(p.diameter)
    return mass * G / v_t, v_t


def dem_alone_script(resume_script: str, gamma: float, steps: int) -> str:
    """The case's resume script with the coupling fixes and dumps taken out, the settling
    drag in, and one ``run`` of ``steps`` DEM steps."""
    kept = [ln for ln in resume_script.splitlines() if not _FIX.match(ln)]
    return "\n".join([*kept, "", "# the floor: LIGGGHTS alone, the fluid's pull replaced by "
                      "a settling drag", f"fix settle all viscous {gamma!r}",
                      f"run {steps}", ""])


def checkpoints(case: Path) -> list[str]:
    """The DEM checkpoints' time names, earliest first."""
    names = [p.name.removeprefix(RESTART_PREFIX)
             for p in (case / RESTART_DIR).glob(RESTART_PREFIX + "*")]
    return sorted(names, key=float)


def steps_logged(case: Path, dt: float) -> dict[int, dict[str, float]]:
    """The coupling log by step number (the last record of a step counts, when a resumed
    segment wrote it again)."""
    return {round(r["time"] / dt): r
            for r in read_coupling_log(case / "postProcessing" / "coupling.dat")}


def coupled_rows(by_step: dict[int, dict[str, float]], start: float, steps: int,
                 dt: float) -> list[dict[str, float]]:
    """The logged rows of the ``steps`` steps after ``start``."""
    first = round(start / dt) + 1
    return [by_step[i] for i in range(first, first + steps) if i in by_step]


def pick_checkpoint(case: Path, by_step: dict[int, dict[str, float]], steps: int, dt: float,
                    chosen: str | None) -> str:
    """``chosen``, else the latest checkpoint the coupling log covers for ``steps`` steps."""
    names = checkpoints(case)
    if chosen is not None:
        if chosen not in names:
            raise BadInput(f"--checkpoint = {chosen!r}: no DEM checkpoint of that time; "
                           f"allowed: {', '.join(names) or 'none'}")
        return chosen
    covered = [n for n in names if len(coupled_rows(by_step, float(n), steps, dt)) == steps]
    if not covered:
        raise BadInput(f"{case}: no DEM checkpoint with {steps} logged coupling steps after "
                       f"it (checkpoints: {', '.join(names) or 'none'}); hint: --steps fewer")
    return covered[-1]


def cfd_spinup(case: Path) -> float:
    """Median CPU seconds per step of the spin-up's last :data:`CFD_WINDOW_S` seconds."""
    log = case / INIT_DIR / "log.stirtankDemFoam"
    steps = execution_times(log) if log.is_file() else []
    if len(steps) < 3:
        raise BadInput(f"{log}: no transient spin-up log to time the fluid alone by")
    end = steps[-1][0]
    deltas = [b[1] - a[1] for a, b in zip(steps, steps[1:], strict=False)
              if b[0] > end - CFD_WINDOW_S]
    return statistics.median(deltas)


def cfd_alone(case: Path, spec: CaseSpec, steps: int, n_procs: int, work: Path) -> float:
    """Median CPU seconds per step of the run's solver without beads over ``steps`` steps,
    from the spin-up's developed liquid, on ``n_procs`` ranks, in ``work``."""
    init = case / INIT_DIR
    ranks = sorted(init.glob("processor*")) if n_procs > 1 else []
    if n_procs > 1 and len(ranks) != n_procs:
        raise BadInput(f"{init}: {len(ranks)} processor folders for --np {n_procs}")
    folder = ranks[0] if ranks else init
    last = latest_foam_time_name(folder, "U", BadInput(
        f"{folder}: no time folder of the developed liquid"))
    if work.exists():
        shutil.rmtree(work)
    work.mkdir(parents=True)
    shutil.copytree(init / "system", work / "system")
    shutil.copytree(init / "constant", work / "constant", symlinks=True)
    for folder in ranks or [init]:
        dest = work / folder.name if ranks else work
        dest.mkdir(exist_ok=True)
        if ranks:
            shutil.copytree(folder / "constant", dest / "constant", symlinks=True)
        shutil.copytree(folder / last, dest / last)
    control = work / "system" / "controlDict"
    end = float(last) + steps * spec.numerics.cfd_dt
    control.write_text(restart_control(control.read_text(), end, spec.numerics.cfd_dt))
    run_tool(work, solver_args(n_procs), log_name="cfd")
    times = execution_times(work / "log.cfd")
    if len(times) < min(steps, 3):
        raise RunFailed(f"{work / 'log.cfd'}: {len(times)} steps logged, asked {steps}")
    # the first step carries the set-up (fields read, matrices first built)
    return statistics.median(b[1] - a[1] for a, b in zip(times[1:], times[2:], strict=False))


def coupled_again(case: Path, spec: CaseSpec, checkpoint: str, steps: int, n_procs: int,
                  work: Path) -> dict[str, float]:
    """Median seconds per coupling step (sum of the logged phases; DEM; fluid) of the run's
    own solver resumed from ``checkpoint`` for ``steps`` steps in the scratch copy
    ``work`` (:func:`resume_copy`)."""
    resume_copy(case, spec, checkpoint, steps, n_procs, work)
    run_tool(work, solver_args(n_procs), log_name="coupled")
    rows = read_coupling_log(work / "postProcessing" / "coupling.dat")
    if len(rows) < min(steps, 3):
        raise RunFailed(f"{work}: {len(rows)} coupling steps logged, asked {steps}")
    rows = rows[1:]  # the first step carries LIGGGHTS' set-up after the restart
    return {"s_per_step": statistics.median(sum(r[k] for k in COUPLING_PHASES) for r in rows),
            "dem": statistics.median(r["tDEM"] for r in rows),
            "fluid": statistics.median(r["tFluid"] for r in rows)}


def dem_alone(case: Path, spec: CaseSpec, checkpoint: str, steps: int, n_procs: int,
              work: Path) -> dict[str, Any]:
    """Run LIGGGHTS alone from ``checkpoint`` in ``work``; its loop seconds per coupling
    step."""
    if work.exists():
        shutil.rmtree(work)
    (work / RESTART_DIR).mkdir(parents=True)
    (work / MESH_DIR).symlink_to((case / MESH_DIR).resolve(), target_is_directory=True)
    restart = RESTART_DIR / (RESTART_PREFIX + checkpoint)
    (work / restart).symlink_to((case / restart).resolve())
    pl = plan(spec)
    stl = sorted(p.stem for p in (case / MESH_DIR).glob("*.stl"))
    resume = write_script(work, spec, TankGeometry.from_spec(spec), pl, stl,
                          restart=restart.as_posix())
    n_dem = round(pl.dem_steps_per_cfd) * steps
    gamma, v_t = settling_drag(spec)
    (work / "in.floor").write_text(dem_alone_script(resume.read_text(), gamma, n_dem))
    dem_args = [shutil.which("liggghts") or "liggghts", "-in", "in.floor",
                "-log", "log.floor.liggghts", "-screen", "log.floor.screen"]
    mpi = ["mpirun", *MPI_ROOT_FLAGS, "-np", str(n_procs)] if n_procs > 1 else []
    run_tool(work, [*mpi, *dem_args], log_name="floor")
    loops = LIGGGHTS_LOOP.findall((work / "log.floor.liggghts").read_text(errors="replace"))
    if not loops:
        raise RunFailed(f"{work / 'log.floor.liggghts'}: no 'Loop time' line")
    seconds, procs, done = float(loops[-1][0]), int(loops[-1][1]), int(loops[-1][2])
    if done != n_dem or procs != n_procs:
        raise RunFailed(f"LIGGGHTS alone ran {done} steps on {procs} procs, asked {n_dem} "
                        f"on {n_procs}")
    return {"s_per_coupling_step": seconds / steps, "dem_steps": n_dem,
            "settling_drag_gamma": gamma, "settling_velocity": v_t}


def floor(case: Path, steps: int = 200, checkpoint: str | None = None,
          n_procs: int | None = None) -> dict[str, Any]:
    """The floor record of a run (what :data:`FLOOR_FILE` holds)."""
    spec = load(case)
    dt = spec.numerics.cfd_dt
    procs = int(n_procs or read_run(case).get("n_procs") or 1)
    by_step = steps_logged(case, dt)
    chosen = pick_checkpoint(case, by_step, steps, dt, checkpoint)
    rows = coupled_rows(by_step, float(chosen), steps, dt)
    in_run = statistics.median(sum(r[k] for k in COUPLING_PHASES) for r in rows)
    # the three in one sitting, minutes apart: the host's speed wanders over hours
    again = coupled_again(case, spec, chosen, steps, procs, case / FLOOR_DIR / "coupled")
    coupled = again["s_per_step"]
    dem = dem_alone(case, spec, chosen, steps, procs, case / FLOOR_DIR / "dem")
    cfd = cfd_alone(case, spec, steps, procs, case / FLOOR_DIR / "cfd")
    total = dem["s_per_coupling_step"] + cfd
    return {
        "checkpoint": float(chosen), "coupling_steps": len(rows), "n_procs": procs,
        "particles": int(statistics.median(r["nParticles"] for r in rows)),
        "coupled_s_per_step": coupled, "coupled_in_run_s_per_step": in_run,
        "coupled_dem_s_per_step": again["dem"], "coupled_fluid_s_per_step": again["fluid"],
        "dem_alone": dem, "cfd_alone_s_per_step": cfd,
        "cfd_spinup_s_per_step": cfd_spinup(case),
        "coupled_over_floor": coupled / total, "goal": GOAL, "met": coupled <= GOAL * total,
        "how": "coupled: median sum of the coupling log's phases per step of the run's "
               "solver resumed from the checkpoint in floor/coupled/ for as many steps, just "
               "before the two alone (coupled_dem/fluid: its DEM and fluid phases; "
               "coupled_in_run: the run's own log over those steps); DEM alone: LIGGGHTS' loop "
               "time from that checkpoint in floor/dem/, coupling fixes out, settling drag "
               "in, same ranks; CFD alone: median ExecutionTime "
               "per step of the run's solver without beads from the spin-up's developed "
               "liquid, as many steps, same ranks, timed right after the DEM alone "
               f"(cfd_spinup: the spin-up's own last {CFD_WINDOW_S} s, hours earlier)",
    }
