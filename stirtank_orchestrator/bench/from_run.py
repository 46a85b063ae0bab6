"""Benchmark scenes taken from a real thesis run: its suspended charge at a checkpoint,
run on for a window in scratch copies (``case.scratch_runs``), coupled at np 1 and np 2,
LIGGGHTS alone and the CFD alone beside them (``cost.floor``).

Why: the moving scenes (``bench.scenes``) spread the charge evenly through the liquid at
t = 0, which the DEM finds cheap (0.30 s per step at np 2 on the thesis tank); the real
suspension gathers in the outer rings of the lower planes and costs 0.49 s. A benchmark
must measure what a real run costs, so these scenes time the run's own state. They need
a run of ``thesis-550rpm`` that has reached the suspended state (``BENCH_THESIS_RUN``);
without one they are reported as not measured, never as passed.
"""

from __future__ import annotations

import shutil
from pathlib import Path
from typing import Any

from stirtank_orchestrator.bench import metrics
from stirtank_orchestrator.bench.timing import window_seconds
from stirtank_orchestrator.case.scratch_runs import resume_copy, solver_args
from stirtank_orchestrator.case_model import CaseSpec, from_preset, load, plan
from stirtank_orchestrator.case_model.presets import PRESETS
from stirtank_orchestrator.cost.estimate import (
    fluid_iteration_weight,
    meshed_cells,
    pressure_solves,
)
from stirtank_orchestrator.cost.floor import cfd_alone, checkpoints, dem_alone
from stirtank_orchestrator.exit_status import BadInput
from stirtank_orchestrator.runner.local import run_tool
from stirtank_orchestrator.runner.progress import read_coupling_log

#: scene -> coupling interval (None: the run's own, 50 DEM steps for the thesis preset)
RUN_SCENES: dict[str, float | None] = {"thesis-run": None, "thesis-run-10": 2.0e-4}
#: the charge counts as suspended this long after the insertion ends [s] (the thesis run's
#: indexes stop drifting from ~1.35 s)
SUSPENDED_AFTER = 1.0


#: the fluid solution settings a run's cost depends on, beside its models and mesh
FLUID_SOLVES = ("n_outer_correctors", "n_correctors", "n_non_orthogonal_correctors",
                "final_p_rel_tol", "final_u_rel_tol")


def preset_differences(spec: CaseSpec) -> dict[str, tuple[object, object]]:
    """The fluid solution settings in which a run of a preset differs from that preset
    as it is now (name: (run's, preset's)); none for a run not named after a preset.
    Why: a run made before a preset changed is timed with the settings it ran with, which
    is not what a new run of the preset costs."""
    if spec.name not in PRESETS:
        return {}
    now = from_preset(spec.name).numerics
    return {k: (getattr(spec.numerics, k), getattr(now, k)) for k in FLUID_SOLVES
            if getattr(spec.numerics, k) != getattr(now, k)}


def suspended_checkpoint(run: Path, spec: CaseSpec, after: float = SUSPENDED_AFTER) -> str:
    """The run's latest DEM checkpoint ``after`` s or more past the insertion's end."""
    s = spec.schedule
    ready = s.insertion_start + s.insertion_duration + after
    names = [n for n in checkpoints(run) if float(n) >= ready]
    if not names:
        raise BadInput(f"{run}: no checkpoint at t >= {ready:g} s (the suspended state); "
                       f"checkpoints: {', '.join(checkpoints(run)) or 'none'}")
    return names[-1]


def scene_spec(run: Path, scene: str) -> CaseSpec:
    """The run's case at the scene's coupling interval."""
    spec = load(run)
    dt = RUN_SCENES[scene]
    if dt is None:
        return spec
    return spec.model_copy(update={"numerics": spec.numerics.model_copy(
        update={"cfd_dt": dt})})


def _coupled(run: Path, spec: CaseSpec, checkpoint: str, window: int, n_procs: int,
             work: Path) -> tuple[float, list[dict[str, float]]]:
    """ExecutionTime seconds of the window (the steps after the first, which holds
    LIGGGHTS' set-up after the restart) and its coupling-log rows."""
    resume_copy(run, spec, checkpoint, window + 1, n_procs, work)
    run_tool(work, solver_args(n_procs), log_name="stirtankDemFoam")
    t_start = float(checkpoint) + spec.numerics.cfd_dt
    rows = [r for r in read_coupling_log(work / "postProcessing" / "coupling.dat")
            if r["time"] > t_start + 1e-12]
    return window_seconds(work / "log.stirtankDemFoam", t_start), rows


def bench_run_scene(scene: str, run: Path, work: Path, repeats: int, window: int,
                    echo: Any = print, after: float = SUSPENDED_AFTER) -> dict[str, Any]:
    """The figures ``bench.suite.bench_scene`` gives a scene, for a real run's state."""
    spec = scene_spec(run, scene)
    checkpoint = suspended_checkpoint(run, spec, after)
    pl = plan(spec)
    n = round(spec.numerics.cfd_dt / pl.dem_dt)
    echo(f"{scene}: {run} at its checkpoint t = {checkpoint} s; window {window} coupling "
         f"steps x {n} DEM steps")
    differ = preset_differences(spec)
    if differ:
        echo(f"  note: the run's fluid settings differ from preset {spec.name} now: "
             + ", ".join(f"{k} {a} (preset {b})" for k, (a, b) in differ.items())
             + "; a new run of the preset costs what its own settings cost")
    runs: dict[str, list[float]] = {"coupled_np1": [], "coupled_np2": [], "dem": [], "cfd": [],
                                    "dem_np2": [], "cfd_np2": []}
    split: dict[int, list[dict[str, float]]] = {1: [], 2: []}
    base = work / scene
    for r in range(repeats):
        for procs in (1, 2):
            seconds, rows = _coupled(run, spec, checkpoint, window, procs,
                                     base / f"np{procs}-{r}")
            runs[f"coupled_np{procs}"].append(seconds)
            split[procs] += rows
        # the floor at both rank counts: how far its own parts scale on this host bounds
        # the coupled run's parallel efficiency
        for procs, tag in ((1, ""), (2, "_np2")):
            dem = dem_alone(run, spec, checkpoint, window, procs, base / f"dem{tag}-{r}")
            runs[f"dem{tag}"].append(dem["s_per_coupling_step"] * window)
            runs[f"cfd{tag}"].append(cfd_alone(run, spec, window + 1, procs,
                                               base / f"cfd{tag}-{r}") * window)
        echo(f"  repeat {r + 1}: " + ", ".join(f"{k} {v[-1]:.2f} s" for k, v in runs.items()))
        if r < repeats - 1:  # the last repeat's copies are kept to look into; fields are large
            for name in ("np1", "np2", "dem", "cfd", "dem_np2", "cfd_np2"):
                shutil.rmtree(base / f"{name}-{r}", ignore_errors=True)
    med = {k: metrics.median(v) for k, v in runs.items()}
    particles = metrics.median([row["nParticles"] for row in split[1]])
    dem_steps = window * n
    one, two = metrics.phase_split(split[1]), metrics.phase_split(split[2])
    return {
        # the run by its folder's name: the table is committed, a clone has no such path
        "scene": scene, "from_run": Path(run).name, "checkpoint": float(checkpoint),
        "cells": meshed_cells(run),
        "n_particles_planned": pl.n_particles, "n_particles_in_window": particles,
        "window_coupling_steps": window, "dem_steps_per_coupling_step": n,
        "runs_s": runs,
        **metrics.scene_figures(med, particles, dem_steps, one, two, runs),
        "n_outer_correctors": spec.numerics.n_outer_correctors,
        "pressure_solves_per_outer": pressure_solves(spec.numerics),
        "differs_from_preset": {k: list(v) for k, v in differ.items()},
        "fluid_iteration_weight": fluid_iteration_weight(spec.numerics),
        "iterations": {}, "iteration_note": "",
    }
