"""``stirtank init | mesh | check | run``: a stirred-tank case from one TOML file.

Exit status: 0 done, 2 the case file (or a pre-flight check) was refused, 3 a tool or the
solver failed, 4 the run stopped on a signal after writing a checkpoint (continue with
--resume). Refusals print the TOML key path, the value, the allowed range and a hint.
"""

from __future__ import annotations

import json
from pathlib import Path

import click

from stirtank_orchestrator.case_model import CaseSpec, SpecError, load, plan
from stirtank_orchestrator.case_model.presets import PRESETS, preset_names
from stirtank_orchestrator.contracts import CASE_FILE, MESH_FILE, RUN_FILE
from stirtank_orchestrator.exit_status import BadInput, StatusCommand
from stirtank_orchestrator.runner.local import DEFAULT_NP

DirPath = click.Path(file_okay=False, path_type=Path)


def _load(case_dir: Path, to_run: bool = True) -> CaseSpec:
    """The case file, refused (:class:`SpecError`, exit 2) with every problem; ``to_run``:
    also the folder's path, which OpenFOAM must be able to open unchanged."""
    spec = load(case_dir)
    if to_run:
        from stirtank_orchestrator.case.preflight import case_path_issues

        bad = case_path_issues(case_dir)
        if bad:
            raise SpecError(bad, str(case_dir))
    return spec


def _print_plan(spec: CaseSpec) -> None:
    p = plan(spec)
    click.echo(f"case {spec.name}: liquid volume {p.liquid_volume:.6g} m3, "
               f"{p.n_particles} particles planned ({100 * p.weight_fraction:.3g} wt%, "
               f"X_t = {100 * p.x_t:.4g} vol%)")
    if spec.impeller:
        click.echo(f"  impeller {spec.impeller.rpm:g} RPM -> omega = {p.omega:.4f} rad/s "
                   f"({spec.impeller.rotation}), tip speed {p.tip_speed:.3g} m/s, "
                   f"Re = {p.reynolds:.3g}")
    click.echo(f"  dt_DEM = {p.dem_dt:.6g} s ({100 * p.rayleigh_fraction:.3g} % of the "
               f"Rayleigh step {p.rayleigh_dt:.3g} s), dt_CFD = {p.cfd_dt:g} s "
               f"({p.dem_steps_per_cfd:g} DEM steps per CFD step)")


def _preflight_or_exit(spec: CaseSpec, need_solver: bool) -> None:
    from stirtank_orchestrator.case.preflight import preflight

    issues, warnings = preflight(spec, need_solver=need_solver)
    for w in warnings:
        click.echo(f"warning: {w}", err=True)
    if issues:
        raise SpecError(issues, "pre-flight")


@click.command("init", cls=StatusCommand,
               help=f"""Write a commented case file DIR/{CASE_FILE} from a preset.

    Exit status: 0 written, 2 {CASE_FILE} exists (use --force) or is refused.

    Example: stirtank init --preset demo d && stirtank run d
    """)
@click.option("--preset", type=click.Choice(preset_names()), default="demo", show_default=True,
              help="Starting point: " + "; ".join(f"{k}: {v[0].split(':')[0]}"
                                                  for k, v in PRESETS.items()))
@click.option("--force", is_flag=True, help=f"Overwrite an existing {CASE_FILE}.")
@click.argument("case_dir", type=DirPath)
def init_command(preset: str, force: bool, case_dir: Path) -> None:
    """``stirtank init`` (its help text is the decorator's: it names the case file)."""
    from stirtank_orchestrator.case_model.io import write_preset

    if (case_dir / CASE_FILE).exists() and not force:
        raise BadInput(f"{case_dir / CASE_FILE} exists; use --force to overwrite")
    out = write_preset(preset, case_dir)
    click.echo(f"wrote {out} (preset {preset})")
    _print_plan(_load(case_dir, to_run=False))
    from stirtank_orchestrator.case.preflight import case_path_issues

    for issue in case_path_issues(case_dir):  # written, but say now that it cannot run
        click.echo(f"warning: {issue}", err=True)


def _write(case_dir: Path, spec: CaseSpec, n_procs: int):
    from stirtank_orchestrator.case.writer import write_case

    return write_case(case_dir, spec, n_procs=n_procs)


@click.command("mesh", cls=StatusCommand)
@click.option("--np", "n_procs", type=click.IntRange(1, 4096), default=DEFAULT_NP,
              show_default=True,
              help="MPI ranks to decompose the case for.")
@click.argument("case_dir", type=DirPath)
def mesh_command(n_procs: int, case_dir: Path) -> None:
    """Mesh the tank and write the whole OpenFOAM + LIGGGHTS case (atomically).

    Exit status: 0 written, 2 case file refused, 3 gmsh or an OpenFOAM tool failed.

    Example: stirtank mesh t
    """
    from stirtank_orchestrator.case.writer import check_writable
    from stirtank_orchestrator.runner.checkpoint import results_present
    from stirtank_orchestrator.runner.lock import case_lock

    spec = _load(case_dir)
    _print_plan(spec)
    if case_dir.is_dir():
        check_writable(case_dir)
    with case_lock(case_dir):  # never under a running solver
        earlier = results_present(case_dir)
        if earlier:
            raise BadInput(f"{case_dir} holds a run's results ({_shown(earlier)}); meshing "
                           "would rewrite its initial fields and dictionaries under them. "
                           "hint: stirtank run --overwrite meshes and starts again, or init "
                           "a new folder")
        written = _write(case_dir, spec, n_procs)
    m = written.mesh
    click.echo(f"mesh: {m.cells} cells ({'new' if written.remeshed else 'kept'}), zones "
               f"{m.cell_zones}, checkMesh {'OK' if m.ok else 'FAILED'} (max non-orthogonality "
               f"{m.max_non_orthogonality:.3g}, max skewness {m.max_skewness:.3g})")


@click.command("check", cls=StatusCommand)
@click.option("--np", "n_procs", type=click.IntRange(1, 4096), default=DEFAULT_NP,
              show_default=True, help="MPI ranks the cost estimate is for.")
@click.argument("case_dir", type=DirPath)
def check_command(n_procs: int, case_dir: Path) -> None:
    """Pre-flight checks alone: case file, models, toolchain, mesh if present; and what
    the run will cost (wall time per phase and core-hours at --np ranks).

    Exit status: 0 every check passes, 2 the case file or a check refused it.

    Example: stirtank check d --np 8
    """
    from stirtank_orchestrator.cost.estimate import estimate, meshed_cells

    spec = _load(case_dir)
    _print_plan(spec)
    cost = estimate(spec, n_procs, cells=meshed_cells(case_dir))
    click.echo(f"  {cost.line()}")
    if cost.warning():
        click.echo(f"warning: {cost.warning()}", err=True)
    _preflight_or_exit(spec, need_solver=True)
    mesh = case_dir / MESH_FILE
    if mesh.is_file():
        check = json.loads(mesh.read_text()).get("check", {})
        click.echo(f"mesh: {check.get('cells')} cells, checkMesh "
                   f"{'OK' if check.get('ok') else 'FAILED'}")
    click.echo("pre-flight: OK")


@click.command("run", cls=StatusCommand)
@click.option("--np", "n_procs", type=click.IntRange(1, 4096), default=DEFAULT_NP,
              show_default=True,
              help="MPI ranks for the solver.")
@click.option("--resume", is_flag=True,
              help="Continue from the last checkpoint (fluid time + LIGGGHTS restart); "
                   "starts from the beginning when there is none, does nothing when the "
                   "run is complete. SIGUSR1 makes a running solver checkpoint and stop.")
@click.option("--overwrite", is_flag=True,
              help="Delete an earlier run's results in DIR (time folders, logs, dumps, "
                   "post/, report/) and start again; without it such a case is refused.")
@click.option("--flow-from", "flow_from", type=DirPath, default=None,
              help="Take the developed liquid flow of this case folder instead of "
                   "developing one (fresh runs only): its case must match this one in "
                   "every key but the beads' (particles, force models, DEM step, "
                   "insertion, end_time, dumps, ERT), and in its mesh.")
@click.argument("case_dir", type=DirPath)
def run_command(n_procs: int, resume: bool, overwrite: bool, flow_from: Path | None,
                case_dir: Path) -> None:
    """Mesh (if needed), develop the flow, run the coupled solver with live progress.

    Logs stay in DIR (log.*); DIR/run.json says what ran (status, initial-flow method,
    simulated time reached, wall and core seconds), also when the run fails or stops.

    Exit status: 0 complete, 2 case file, pre-flight or --resume refused, 3 a tool or the
    solver failed (divergence: DIR/divergence.json), 4 stopped after a checkpoint.

    Example: stirtank run d --np 2; stirtank run d --np 2 --resume;
    stirtank run d2 --np 2 --flow-from d
    """
    from stirtank_orchestrator.launch.run_case import run_case
    from stirtank_orchestrator.runner.lock import case_lock
    from stirtank_orchestrator.runner.signals import Interrupted, stop_signals_interrupt

    if resume and overwrite:
        raise BadInput("--resume continues the earlier run, --overwrite deletes it: give one")
    if resume and flow_from is not None:
        raise BadInput("--flow-from starts a fresh run from another case's liquid flow, "
                       "--resume continues this one: give one")
    spec = _load(case_dir)
    _print_plan(spec)
    _preflight_or_exit(spec, need_solver=True)
    if flow_from is not None:  # refused before anything is written
        from stirtank_orchestrator.flow.reuse import donor_flow

        if flow_from.resolve() == case_dir.resolve():
            raise BadInput(f"--flow-from {flow_from} is this case itself: a fresh run here "
                           "clears the flow it would take; hint: give another case's folder")
        donor_flow(flow_from, spec)
    # one scope from the lock to the end: a stop between writing and running (a moment with
    # no handler of ours) would otherwise kill the process with nothing recorded
    stage = ["setting up the run"]
    try:
        with stop_signals_interrupt(stage), case_lock(case_dir) as lock_fd:
            if _ready_to_run(case_dir, spec, n_procs, resume, overwrite):
                stage[0] = "meshing and writing the case"
                written = _write(case_dir, spec, n_procs)
                click.echo(f"case written: {written.mesh.cells} cells")
            stage[0] = "setting up the run"
            report = run_case(case_dir, spec, n_procs, echo=click.echo, resume=resume,
                              lock_fd=lock_fd, flow_donor=flow_from)
    except Interrupted as err:
        if not (case_dir / RUN_FILE).is_file():  # stopped before anything ran
            (case_dir / RUN_FILE).write_text(json.dumps(
                {"status": "interrupted", "error": str(err), "simulated_time": 0.0,
                 "n_procs": n_procs}, indent=2))
        raise
    if report.get("status") == "interrupted":
        raise Interrupted(report["error"])
    click.echo(f"done: initial flow {report['initial_flow']['method']}, "
               f"{report['particles_final']} particles, max Courant {report['max_courant']:.3g},"
               f" wall time {report['wall_time_s']:.0f} s; report in {case_dir / RUN_FILE}")


def _ready_to_run(case_dir: Path, spec: CaseSpec, n_procs: int, resume: bool,
                  overwrite: bool) -> bool:
    """Refuse (exit 2) what would lose results or resume a different case; clear what
    --overwrite says; move a raised end_time. True when the case must be (re)written."""
    from stirtank_orchestrator.case.run_record import read_run, run_complete
    from stirtank_orchestrator.case.writer import is_current
    from stirtank_orchestrator.runner.checkpoint import delete_results, results_present

    if resume and run_complete(read_run(case_dir), spec):
        return False  # nothing to do, whatever --np says: run_case says so, writes nothing
    earlier = results_present(case_dir)
    if earlier and not resume:
        if not overwrite:
            raise BadInput(f"{case_dir} holds an earlier run's results ({_shown(earlier)}); "
                           "a fresh run would delete them. hint: --resume continues that run, "
                           "--overwrite deletes them and starts again, or init a new folder")
        delete_results(case_dir)
    stale = not is_current(case_dir, spec) or _procs_changed(case_dir, n_procs)
    if resume and stale:
        return _resume_changes(case_dir, spec, n_procs)
    return stale


def _resume_changes(case_dir: Path, spec: CaseSpec, n_procs: int) -> bool:
    """A stale case on --resume: only a moved end_time continues; else refuse by name."""
    from stirtank_orchestrator.case.writer import (
        RESUMABLE_CHANGES,
        changed_keys,
        extend_end_time,
        record_written,
    )
    from stirtank_orchestrator.flow.spinup import spinup_checkpoint
    from stirtank_orchestrator.runner.checkpoint import CheckpointError, latest_checkpoint

    try:
        checkpoint = latest_checkpoint(case_dir, n_procs)
    except CheckpointError as err:
        raise CheckpointError(f"--resume: {err}") from err
    if checkpoint is None and (flow := spinup_checkpoint(case_dir, spec, n_procs)):
        checkpoint = f"{flow} of the initial flow"  # a stopped spin-up is kept alike
    if checkpoint is None:  # nothing to continue: the run starts from the beginning
        return True
    changed = changed_keys(case_dir, spec)
    procs = _procs_changed(case_dir, n_procs)
    if changed == [] and not procs:  # same values; only the schema or its key grew
        record_written(case_dir, spec)
        return False
    if changed and set(changed) <= set(RESUMABLE_CHANGES) and not procs:
        extend_end_time(case_dir, spec)
        click.echo(f"--resume: end_time moved to {spec.schedule.end_time:g} s")
        return False
    what = (f"--np (the checkpoint is decomposed for {_written_procs(case_dir)} ranks)"
            if procs else f"{CASE_FILE} keys {', '.join(changed)}" if changed
            else f"{CASE_FILE} (this case was written by an older version that does not "
                 "record its keys)")
    raise BadInput(f"--resume: {what} changed since the checkpoint at t = {checkpoint}; only "
                   f"{', '.join(RESUMABLE_CHANGES)} may change on a resume; hint: undo the "
                   "change, or run with --overwrite to start again")


def _shown(names: list[str]) -> str:
    return ", ".join(names[:8]) + (f" and {len(names) - 8} more" if len(names) > 8 else "")


def _written_procs(case_dir: Path) -> str:
    import re

    decompose = case_dir / "system" / "decomposeParDict"
    m = re.search(r"numberOfSubdomains\s+(\d+);", decompose.read_text()) \
        if decompose.is_file() else None
    return m.group(1) if m else "?"


def _procs_changed(case_dir: Path, n_procs: int) -> bool:
    decompose = case_dir / "system" / "decomposeParDict"
    return not decompose.is_file() or f"numberOfSubdomains {n_procs};" not in \
        decompose.read_text()
