"""``stirtank bench``: the benchmark (``make bench``) and the cost measurements beside it."""

from __future__ import annotations

import json
import os
from pathlib import Path

import click

from stirtank_orchestrator.exit_status import BadInput, StatusCommand, StatusGroup


@click.group("bench", cls=StatusGroup, invoke_without_command=True)
@click.option("--quick", is_flag=True, help="The demo scene only, one repeat (BENCH_QUICK).")
@click.option("--scenes", default=None, help="Comma-separated scenes (BENCH_SCENES).")
@click.option("--thesis-run", type=click.Path(file_okay=False, path_type=Path), default=None,
              help="A thesis-550rpm run in suspension: its own scenes (BENCH_THESIS_RUN).")
@click.option("--work", type=click.Path(file_okay=False, path_type=Path), default=None,
              help="Keep the scenes' folders here (BENCH_WORK) [a temporary folder].")
@click.pass_context
def bench_command(ctx: click.Context, quick: bool, scenes: str | None,
                  thesis_run: Path | None, work: Path | None) -> None:
    """Time what a real run costs: moving beads, the real schedule and mesh; writes
    bench/results.json, bench/results.md and the table in docs/benchmark.md.

    Exit status: 0 written, 2 an unknown scene.
    Example: stirtank bench --quick; stirtank bench --thesis-run runs/t --scenes thesis-run
    """
    if ctx.invoked_subcommand is not None:
        return
    from stirtank_orchestrator.bench.suite import (
        SCENES_ENV,
        THESIS_RUN_ENV,
        main,
        selected_scenes,
    )

    selected_scenes(scenes or "")  # an unknown scene: BadInput before anything runs
    for env, value in (("BENCH_QUICK", "1" if quick else None), (SCENES_ENV, scenes),
                       (THESIS_RUN_ENV, str(thesis_run) if thesis_run else None),
                       ("BENCH_WORK", str(work) if work else None)):
        if value is not None:
            os.environ[env] = value
    main()


@bench_command.command("cost-accuracy", cls=StatusCommand)
@click.argument("sweep_dir", type=click.Path(exists=True, file_okay=False, path_type=Path))
@click.option("--repeat", multiple=True, type=click.Path(exists=True, file_okay=False,
                                                         path_type=Path),
              help="Another run of the same sweep: costs are the least of the repeats.")
@click.option("--out", type=click.Path(path_type=Path), default=Path("bench/cost_accuracy"),
              show_default=True, help="Stem of the .json and .md written.")
def cost_accuracy(sweep_dir: Path, repeat: tuple[Path, ...], out: Path) -> None:
    """Error against run time of each member of a cost-accuracy sweep (posted), with
    the Pareto front. Example: stirtank bench cost-accuracy ca --repeat ca2"""
    from stirtank_orchestrator.bench.cost_accuracy import main

    main([str(sweep_dir), *(a for r in repeat for a in ("--repeat", str(r))),
          "--out", str(out)])


@bench_command.command("ert-throughput", cls=StatusCommand)
def ert_throughput() -> None:
    """Ring concentrations per second on the thesis's bead count (centre and exact
    ring assignment). Example: stirtank bench ert-throughput"""
    from stirtank_orchestrator.ert.throughput import main

    main()


@bench_command.command("floor", cls=StatusCommand)
@click.argument("case_dir", type=click.Path(exists=True, file_okay=False, path_type=Path))
@click.option("--steps", type=click.IntRange(1), default=200, show_default=True,
              help="Coupling steps timed.")
@click.option("--checkpoint", default=None, help="The DEM checkpoint's time name [latest].")
@click.option("--np", "n_procs", type=click.IntRange(1), default=None, help="Ranks [the run's].")
@click.option("--overwrite", is_flag=True, help="Replace an earlier floor.json and floor/.")
def floor_command(case_dir: Path, steps: int, checkpoint: str | None, n_procs: int | None,
                  overwrite: bool) -> None:
    """The floor under a run's cost: LIGGGHTS alone and the liquid alone per coupling
    step, from the run's own checkpoint; writes CASE/floor.json.

    Exit status: 0 written, 2 an earlier floor without --overwrite.
    Example: stirtank bench floor runs/t --checkpoint 6.5 --np 2
    """
    from stirtank_orchestrator.contracts import FLOOR_DIR, FLOOR_FILE
    from stirtank_orchestrator.cost.floor import floor

    earlier = [p for p in (case_dir / FLOOR_FILE, case_dir / FLOOR_DIR) if p.exists()]
    if earlier and not overwrite:
        raise BadInput(f"{earlier[0]} holds an earlier floor measurement; hint: --overwrite "
                       "replaces it")
    record = floor(case_dir, steps, checkpoint, n_procs)
    (case_dir / FLOOR_FILE).write_text(json.dumps(record, indent=2) + "\n")
    click.echo(json.dumps(record, indent=2))


@bench_command.command("option-costs", cls=StatusCommand)
@click.argument("run_dir", type=click.Path(exists=True, file_okay=False, path_type=Path))
@click.option("--checkpoint", required=True, help="The run's checkpoint (time name) to fork.")
@click.option("--steps", type=click.IntRange(5), default=30, show_default=True,
              help="Coupling steps in each window.")
@click.option("--np", "n_procs", type=click.IntRange(1), default=2, show_default=True,
              help="Ranks (the run's own count: a checkpoint is not re-decomposed).")
@click.option("--work", type=click.Path(file_okay=False, path_type=Path), required=True,
              help="Folder for the scratch forks (one per option).")
@click.option("--out", type=click.Path(dir_okay=False, path_type=Path), required=True,
              help="The record (JSON) to write.")
@click.option("--rounds", type=click.IntRange(1), default=3, show_default=True,
              help="Times every window is run, in turn.")
@click.option("--check", "check_record", type=click.Path(exists=True, dir_okay=False,
                                                          path_type=Path), default=None,
              help="A record measured elsewhere: its rates are checked against these windows.")
@click.option("--overwrite", is_flag=True, help="Replace an earlier record.")
def option_costs_command(run_dir: Path, checkpoint: str, steps: int, n_procs: int,
                         work: Path, out: Path, rounds: int, check_record: Path | None,
                         overwrite: bool) -> None:
    """What turbulent drag, implicit virtual mass, Basset and spin each add per bead and
    coupling step, each forked alone from a real run's checkpoint beside the base.

    Exit status: 0 written, 2 an earlier record without --overwrite.
    Example: stirtank bench option-costs runs/1c --checkpoint 7.1 --work /tmp/oc
    --out validation/option-costs/option_costs.json
    """
    from stirtank_orchestrator.bench.option_costs import check, measure, write_record

    if out.exists() and not overwrite:
        raise BadInput(f"{out} holds an earlier record; hint: --overwrite replaces it")
    rates = None
    if check_record is not None:
        try:
            rates = json.loads(check_record.read_text())["option_core_s_per_bead_step"]
        except (ValueError, KeyError, TypeError) as err:
            raise BadInput(f"{check_record}: not an option-costs record ({err})") from None
    record = measure(run_dir, work, checkpoint, steps, n_procs, rounds)
    click.echo(json.dumps(record["option_core_s_per_bead_step"], indent=2))
    if rates is not None:
        record["check"] = {"rates_from": check_record.name,
                           **check(rates, record["windows"], n_procs)}
        click.echo(json.dumps(record["check"], indent=2))
    click.echo(f"wrote {write_record(record, out)}")
