"""``stirtank report`` (one HTML page that answers "how good, at what cost") and
``stirtank validate`` (the committable record of a run or a study)."""

from __future__ import annotations

import json
from pathlib import Path

import click

from stirtank_orchestrator.case.run_record import read_run
from stirtank_orchestrator.contracts import MEMBERS_DIR, SWEEP_FILE
from stirtank_orchestrator.exit_status import BadInput, Failed, StatusCommand
from stirtank_orchestrator.report.validation import write_validation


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


@click.command("validate", cls=StatusCommand)
@click.argument("case_dir", type=click.Path(exists=True, file_okay=False, path_type=Path))
@click.option("--out", type=click.Path(file_okay=False, path_type=Path), required=True,
              help="Folder for summary.json, summary.md and the report's PNGs.")
@click.option("--overwrite", is_flag=True, help="Replace an existing summary.")
def validate_command(case_dir: Path, out: Path, overwrite: bool) -> None:
    """Write the committable summary of a run (after `stirtank post` and `report`), or of
    each complete member of a sweep folder into OUT/<member>/, then the study's summary
    from every member record in OUT (members recorded earlier are kept as they are).

    Exit status: 0 written, 2 refused, nothing written (the summary exists: give
    --overwrite; the case has not run; its run.json is damaged).

    Example: stirtank validate runs/thesis-550rpm --out validation/thesis-550rpm;
    stirtank validate t8 --out validation/thesis-table8
    """
    if (case_dir / SWEEP_FILE).is_file():
        _validate_sweep(case_dir, out, overwrite)
        return
    path = write_validation(case_dir, out, overwrite)
    click.echo(f"wrote {path} and {path.with_suffix('.md')}")


def _member_done(case: Path, forked: bool) -> bool:
    """Run complete, and for a forked member its stop rule satisfied (stop.json)."""
    try:
        if read_run(case).get("status") != "complete":
            return False
        return not forked or bool(json.loads((case / "stop.json").read_text()).get("done"))
    except (BadInput, OSError, ValueError):
        return False


def _validate_sweep(sweep: Path, out: Path, overwrite: bool) -> None:
    """Each complete member not recorded yet (all with --overwrite), then the study."""
    from stirtank_orchestrator.report.study import (
        FROM_REST,
        RPM_STUDIES,
        write_rpm_study,
        write_table8_study,
    )

    manifest = json.loads((sweep / SWEEP_FILE).read_text())
    for m in manifest.get("members", []):
        case, target = sweep / MEMBERS_DIR / m["name"], out / m["name"] / "summary.json"
        if not _member_done(case, m.get("start") == "fork") or \
                (target.exists() and not overwrite):
            continue
        path = write_validation(case, out / m["name"], overwrite)
        click.echo(f"wrote {path}")
    if manifest.get("name") == "thesis-table8":
        click.echo(f"wrote {write_table8_study(out)}")
        if out.name == FROM_REST and (out.parent / "summary.json").is_file():
            # the forked members' study beside it: its fork check pairs them with these
            click.echo(f"wrote {write_table8_study(out.parent)}")
    elif manifest.get("name") in RPM_STUDIES:  # OUT is one force set's folder
        click.echo(f"wrote {write_rpm_study(out.parent)}")
