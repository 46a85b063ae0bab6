"""``stirtank sweep`` and ``stirtank status``: expand a sweep, launch what needs a run.

Exit status: 0 launched (slurm) or all members complete (local), 2 the sweep file, an
option or a member's pre-flight check was refused (nothing written or launched), 3 a
member failed (local) or sbatch refused the job.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import click

from stirtank_orchestrator.exit_status import BadInput, RunFailed, StatusCommand
from stirtank_orchestrator.runner.local import DEFAULT_NP
from stirtank_orchestrator.sweep.safety import check_name, check_path
from stirtank_orchestrator.sweep.slurm import check_nodes
from stirtank_orchestrator.sweep.state import (
    MemberStatus,
    sweep_status,
    to_launch,
    write_marker,
)
from stirtank_orchestrator.sweep.sweep_file import Overrides, Sweep, load_sweep, shipped_names


def _refusals(sweep: Sweep) -> dict[str, str]:
    """member -> its pre-flight refusal, for every member the real launch would refuse."""
    from stirtank_orchestrator.case.preflight import preflight

    refused = {}
    for m in sweep.members:
        issues, _ = preflight(m.spec, need_solver=True)
        if issues:
            refused[m.name] = "pre-flight: " + "; ".join(str(i) for i in issues)
    return refused


def _preflight(sweep: Sweep, skip_refused: bool) -> dict[str, str]:
    """Every member's pre-flight checks, all refusals at once, before anything is written.

    Returns member -> refusal for the members left out (only with ``skip_refused``)."""
    refused = _refusals(sweep)
    if refused and (not skip_refused or len(refused) == len(sweep.members)):
        raise BadInput(f"sweep {sweep.name}: {len(refused)} member(s) refused by the "
                       "pre-flight\n"
                       + "\n".join(f"  - member {n}: {p}" for n, p in refused.items())
                       + ("\nhint: --skip-refused launches the others" if not skip_refused else ""))
    return refused


def sweep_cost(sweep: Sweep, n_procs: int) -> dict[str, float]:
    """The whole sweep's estimated wall and core hours at ``n_procs`` ranks a member. A
    forked member is priced at its stop rule's cap with no initial flow; members from
    rest that share a liquid flow pay for it once."""
    from stirtank_orchestrator.cost.estimate import estimate
    from stirtank_orchestrator.sweep.spinup import liquid_key

    wall, flows = 0.0, set()
    for m in sweep.members:
        cost = estimate(m.spec, n_procs)
        if m.start == "fork" and sweep.fork is not None:
            with_beads = max(m.spec.schedule.end_time - m.spec.schedule.insertion_start, 1e-9)
            wall += cost.coupled_s * min(1.0, sweep.fork.stop.max_time / with_beads)
            continue
        key = liquid_key(m.spec)
        wall += cost.coupled_s + (0.0 if key in flows or sweep.flow_from else
                                  cost.initial_flow_s)
        flows.add(key)
    return {"wall_hours": wall / 3600.0, "core_hours": wall * n_procs / 3600.0}


def _dry_run(sweep: Sweep, as_json: bool, n_procs: int = DEFAULT_NP) -> None:
    """The members and the same pre-flight verdict the launch gives each (the dry run
    must not list as runnable what the launch then refuses)."""
    refused = _refusals(sweep)
    members = [{"name": m.name, "settings": m.settings, "refused": refused.get(m.name),
                "start": m.start, "start_note": m.start_note} for m in sweep.members]
    cost = sweep_cost(sweep, n_procs)
    if as_json:
        click.echo(json.dumps({"name": sweep.name, "file": sweep.source,
                               "reference": sweep.reference, "experiment": sweep.experiment,
                               "members": members, "estimated_cost": cost}, indent=2))
        return
    click.echo(f"sweep {sweep.name}: {len(members)} member(s), estimated {cost['wall_hours']:.3g}"
               f" h one after another at --np {n_procs} ({cost['core_hours']:.3g} core-hours)"
               + (f", reference {sweep.reference}" if sweep.reference else "")
               + (f"; {len(refused)} refused by the pre-flight (the launch stops unless "
                  "--skip-refused)" if refused else "; every member passes the pre-flight"))
    for m in members:
        settings = ", ".join(f"{k} = {v!r}" for k, v in m["settings"].items()) or "(base)"
        start = ("forked from " + str(sweep.fork.parent) if m["start"] == "fork" and sweep.fork
                 else "from rest" + (f" ({m['start_note']})" if m["start_note"] else ""))
        click.echo(f"  {m['name']}: {settings}; {start}")
        if m["refused"]:
            click.echo(f"    REFUSED {m['refused']}")


@click.command("sweep", cls=StatusCommand)
@click.argument("sweep_file")
@click.option("--backend", type=click.Choice(["local", "slurm"]), default="local",
              show_default=True, help="local: a process pool (cores // np members at a "
              "time); slurm: one sbatch --array job.")
@click.option("--np", "n_procs", type=click.IntRange(1, 4096), default=DEFAULT_NP,
              show_default=True,
              help="MPI ranks per member.")
@click.option("--nodes", type=click.IntRange(1, 4096), default=1, show_default=True,
              help="Slurm nodes per member: its --np ranks are spread over them (one MPI "
              "job; the sweep folder must be on a shared file system).")
@click.option("--partition", default=None, help="Slurm partition.")
@click.option("--time", "time_limit", default=None, help="Slurm time limit per member, "
              "HH:MM:SS; the solver checkpoints shortly before it.")
@click.option("--out", type=click.Path(file_okay=False, path_type=Path), default=None,
              help="Sweep folder (default: ./<sweep name>).")
@click.option("--dry-run", is_flag=True, help="Print the members; write and launch nothing.")
@click.option("--skip-refused", is_flag=True, help="Launch the members the pre-flight "
              "accepts; mark the others failed with the refusal (stirtank status shows it).")
@click.option("--fork-from", "fork_from", type=click.Path(file_okay=False, path_type=Path),
              default=None, help="Members start from this run's checkpoint (its latest, or "
              "--fork-time) with their own changes, and stop by the sweep's [stop] rule; a "
              "member whose change a restart cannot take starts from rest.")
@click.option("--fork-time", "fork_time", type=click.FloatRange(min=0, min_open=True),
              default=None, help="The parent's checkpoint time to fork from [s].")
@click.option("--flow-from", "flow_from", type=click.Path(file_okay=False, path_type=Path),
              default=None, help="Members from rest take this run's developed liquid flow "
              "(else the first of a group develops it and the others reuse it).")
@click.option("--only", default=None, help="Comma-separated member names: expand and launch "
              "only these.")
@click.option("--max-members", type=click.IntRange(1), default=1000, show_default=True,
              help="Refuse a sweep file that makes more members (counted before expanding).")
@click.option("--recorded", type=click.Path(file_okay=False, path_type=Path), default=None,
              help="A folder of member records (stirtank validate SWEEP --out DIR): members "
              "recorded there are not launched again, also when the sweep folder was lost.")
@click.option("--json", "as_json", is_flag=True, help="Machine-readable output.")
def sweep_command(sweep_file: str, backend: str, n_procs: int, nodes: int,
                  partition: str | None,
                  time_limit: str | None, out: Path | None, dry_run: bool,
                  skip_refused: bool, fork_from: Path | None, fork_time: float | None,
                  flow_from: Path | None, only: str | None, max_members: int,
                  recorded: Path | None, as_json: bool) -> None:
    """Expand a sweep (a TOML file or a shipped name) into member runs and launch them.

    Shipped: thesis-table8, thesis-rpm, thesis-rpm-pinelli-vm, cost-accuracy,
    cost-accuracy-thesis. Re-running on
    an existing sweep launches only members that are missing, failed or incomplete (they
    resume from their last checkpoint); finished members are never rerun.

    Exit status: 0 launched (slurm) or all complete (local), 2 refused before anything is
    written or launched, 3 a member failed (local) or sbatch refused the job.

    Example: stirtank sweep thesis-table8 --dry-run --json;
    stirtank sweep thesis-rpm --backend slurm --np 8 --time 12:00:00 --out rpm;
    stirtank sweep thesis-table8 --backend slurm --np 64 --nodes 4 --time 24:00:00
    """
    opts = LaunchOptions(backend, n_procs, nodes, partition, time_limit, skip_refused,
                         recorded, as_json)
    sweep, folder = _checked(sweep_file, opts, out, Overrides(
        fork_from=str(fork_from) if fork_from else None, fork_time=fork_time,
        flow_from=str(flow_from) if flow_from else None,
        only=tuple(n.strip() for n in only.split(",") if n.strip()) if only else (),
        max_members=max_members))
    if dry_run:
        _dry_run(sweep, as_json, n_procs)
        return
    _launch(sweep, folder, opts)


@dataclass(frozen=True)
class LaunchOptions:
    """How the members are launched (the command line's)."""

    backend: str
    n_procs: int
    nodes: int
    partition: str | None
    time_limit: str | None
    skip_refused: bool
    recorded: Path | None
    as_json: bool


def _checked(sweep_file: str, opts: LaunchOptions, out: Path | None,
             over: Overrides) -> tuple[Sweep, Path]:
    """The sweep and its folder, every option checked before anything is written."""
    try:
        sweep = load_sweep(sweep_file, over)
        if opts.partition is not None:
            check_name(opts.partition, "--partition")
        if opts.nodes > 1 and opts.backend != "slurm":
            raise BadInput(f"--nodes = {opts.nodes}: only a Slurm member spans nodes; allowed "
                           "with --backend local: 1; hint: --backend slurm")
        check_nodes(opts.nodes, opts.n_procs)
        folder = check_path(out if out is not None else Path(sweep.name), "--out")
        if opts.time_limit is not None:
            from stirtank_orchestrator.sweep.slurm import (
                measured_checkpoint,
                signal_lead,
                time_limit_seconds,
            )

            # the same lead sbatch will get: a limit too short to checkpoint is refused now
            signal_lead(time_limit_seconds(opts.time_limit), measured_checkpoint(folder))
    except ValueError as err:  # the sweep file, a name, or a time limit too short
        raise BadInput(f"{err}" + ("" if Path(sweep_file).exists() or "/" in sweep_file else
                                   f" (shipped sweeps: {', '.join(shipped_names())})")) from err
    return sweep, folder


def _plan_launch(sweep: Sweep, folder: Path, opts: LaunchOptions
                 ) -> tuple[list[str], list[str], dict[str, str], set[str]]:
    """(to run, kept, refused -> why, recorded elsewhere): the folder written, refused
    members marked failed with the refusal."""
    from stirtank_orchestrator.sweep.expand import write_sweep

    refused = _preflight(sweep, opts.skip_refused)
    folder = write_sweep(sweep, folder)
    rows = sweep_status(folder)
    launchable = to_launch(rows)
    done = {n for n in launchable if opts.recorded is not None and
            (opts.recorded / n / "summary.json").is_file()}
    todo = [n for n in launchable if n not in refused and n not in done]
    for name in launchable:  # a finished or running member keeps its marker
        if name in refused:
            write_marker(folder, name, "failed", error=refused[name])
    kept = [r.name for r in rows if r.name not in todo and r.name not in refused]
    return todo, kept, refused, done


def _submit(sweep: Sweep, folder: Path, todo: list[str], opts: LaunchOptions) -> str:
    from stirtank_orchestrator.sweep.slurm import SlurmError, submit

    try:
        return submit(folder, sweep.name, todo, opts.n_procs, opts.partition,
                      opts.time_limit, opts.nodes)
    except SlurmError as err:  # status then says why, not "pending"
        for name in todo:
            write_marker(folder, name, "failed", error=str(err))
        raise


def _launch(sweep: Sweep, folder: Path, opts: LaunchOptions) -> None:
    folder = folder.resolve()
    todo, kept, refused, done = _plan_launch(sweep, folder, opts)
    say = (lambda _: None) if opts.as_json else click.echo
    if done:
        say(f"recorded in {opts.recorded}, not launched again: {', '.join(sorted(done))}")
    summary: dict[str, object] = {"sweep": str(folder), "backend": opts.backend,
                                  "launched": todo, "kept": kept, "refused": sorted(refused),
                                  "job_id": None}
    say(f"sweep {sweep.name} in {folder}: {len(todo)} to run, {len(kept)} finished or in "
        "flight (kept)" + (f", {len(refused)} refused: {', '.join(refused)}" if refused else ""))
    failed: list[str] = []
    if todo and opts.backend == "slurm":
        summary["job_id"] = _submit(sweep, folder, todo, opts)
        say(f"submitted array job {summary['job_id']} ({len(todo)} element(s)); follow it "
            f"with: stirtank status {folder}")
    elif todo:
        from stirtank_orchestrator.sweep.local import run_local

        results = run_local(folder, todo, opts.n_procs, echo=say)
        failed = [name for name, rc in results.items() if rc != 0]
    if opts.as_json:
        summary["members"] = [s.to_dict() for s in sweep_status(folder)]
        click.echo(json.dumps(summary, indent=2))
    elif opts.backend == "local" and todo:
        _table(sweep_status(folder))
    if failed:
        raise RunFailed(f"{len(failed)} member(s) did not complete: {', '.join(failed)}; "
                        f"see stirtank status {folder}")


def _fmt(value: float | None, unit: str = "") -> str:
    return "-" if value is None else f"{value:.4g}{unit}"


def _table(rows: list[MemberStatus]) -> None:
    width = max([len("member")] + [len(r.name) for r in rows])
    click.echo(f"{'member':<{width}}  {'state':<11}  {'t reached':>10}  {'wall':>9}  error")
    for r in rows:
        t = _fmt(r.simulated_time) + (f"/{r.end_time:g}" if r.end_time else "")
        click.echo(f"{r.name:<{width}}  {r.state:<11}  {t:>10}  {_fmt(r.wall_time_s, ' s'):>9}"
                   f"  {(r.error or '').splitlines()[0][:80] if r.error else ''}")


@click.command("status", cls=StatusCommand)
@click.argument("sweep_dir", type=click.Path(file_okay=False, path_type=Path))
@click.option("--json", "as_json", is_flag=True, help="Machine-readable output.")
def status_command(sweep_dir: Path, as_json: bool) -> None:
    """Where each member of a sweep stands: state, simulated time reached, wall time,
    last error (from marker files, run.json and squeue).

    Exit status: 0 shown, 2 not a sweep folder.

    Example: stirtank status rpm --json
    """
    try:
        rows = sweep_status(sweep_dir)
    except FileNotFoundError as err:
        raise BadInput(str(err)) from err
    if as_json:
        click.echo(json.dumps([r.to_dict() for r in rows], indent=2))
        return
    _table(rows)
    counts = {s: sum(r.state == s for r in rows) for s in sorted({r.state for r in rows})}
    click.echo(", ".join(f"{n} {s}" for s, n in counts.items()))
