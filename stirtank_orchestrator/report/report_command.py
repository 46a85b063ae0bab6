"""``stirtank report``: one HTML page that answers "how good, at what cost"."""

from __future__ import annotations

import json
from pathlib import Path

import click

from stirtank_orchestrator.exit_status import Failed, StatusCommand


@click.command("report", cls=StatusCommand)
@click.argument("target", metavar="RUN_OR_SWEEP", type=click.Path(path_type=Path))
@click.option("--out", type=click.Path(file_okay=False, path_type=Path), default=None,
              help="Output folder for report.html and its PNGs [RUN_OR_SWEEP/report].")
@click.option("--verify", "verify", multiple=True,
              type=click.Path(dir_okay=False, path_type=Path),
              help="A `stirtank verify SCENE --json FILE` record to add to the error-against-"
                   "run-time table (repeatable).")
@click.option("--experiment", "experiment_csv", type=click.Path(dir_okay=False, path_type=Path),
              default=None, help="Experimental tomograms (CSV, docs/ert.md) for the ring plot.")
@click.option("--post", "post", is_flag=True,
              help="Run `stirtank post --skip-empty` first where a run has particle "
                   "dumps but no post/results.h5.")
@click.option("--no-render", is_flag=True,
              help="Skip the pyvista particle snapshot and flow slice.")
@click.option("--json", "as_json", is_flag=True,
              help="Print report path, images, missing sections and error-vs-cost rows as JSON.")
def report_command(target: Path, out: Path | None, verify: tuple[Path, ...],
                   experiment_csv: Path | None, post: bool, no_render: bool,
                   as_json: bool) -> None:
    """Write report.html (+ PNGs beside it) for a run, a sweep or verification records.

    Case summary, SI/DI with the steady window, rings per plane, all indexes, virtual ERT,
    Table 9 and trends for sweeps, error against run time with its Pareto front, and a
    pyvista particle snapshot and flow slice. Missing data is named, not fatal.

    Exit status: 0 written, 2 bad input, 3 failed while drawing.

    Example: stirtank report runs/550rpm --out runs/550rpm/report
    """
    from stirtank_orchestrator.report.build import build_report

    try:
        rep = build_report(target, out, verify=verify, experiment_csv=experiment_csv,
                           render=not no_render, post=post)
    except (OSError, RuntimeError) as err:  # the input was accepted: drawing failed
        raise Failed(str(err)) from err
    if as_json:
        click.echo(json.dumps(rep.to_mapping(), indent=2))
        return
    click.echo(f"wrote {rep.html} ({len(rep.images)} images beside it)")
    for line in rep.missing:
        click.echo(f"  missing: {line}")
    for r in rep.cost:
        mark = " (Pareto)" if r.pareto else ""
        click.echo(f"  {r.name}: error {r.error:.2f} % ({r.measure}), "
                   f"{r.core_seconds:.1f} core-s{mark}")
