"""``stirtank post DIR``: the command around ert/post.py (options in, summary out)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

from stirtank_orchestrator.contracts import SUMMARY_FILE
from stirtank_orchestrator.ert.post import (
    DEFAULT_DUMP_GLOB,
    PostOptions,
    post_process,
    read_case,
    summary_text,
    write_outputs,
)
from stirtank_orchestrator.exit_status import BadInput, Failed, StatusCommand


@click.command("post", cls=StatusCommand)
@click.argument("run_dir", type=click.Path(exists=True, file_okay=False, path_type=Path))
@click.option("--dumps", "dump_glob", default=DEFAULT_DUMP_GLOB, show_default=True,
              help="Glob of LIGGGHTS dump files, relative to RUN_DIR.")
@click.option("--xt", type=click.FloatRange(0, 1, min_open=True, max_open=True), default=None,
              help="True solid fraction X_t (default: particle volume / liquid volume).")
@click.option("--solid-internals-volume", type=click.FloatRange(min=0), default=0.0,
              show_default=True,
              help="Baffle + impeller volume (m³) subtracted from the liquid volume.")
@click.option("--radial", type=click.Choice(["centre", "exact"]), default="centre",
              show_default=True, help="Ring assignment: particle centre, or exact split.")
@click.option("--no-virtual-ert", is_flag=True, help="Skip the virtual ERT instrument.")
@click.option("--dt", "dem_dt", type=click.FloatRange(min=0, min_open=True), default=None,
              help="DEM time step (s) to turn timesteps into times [the case's plan, else "
                   "plan.json, else 2e-5].")
@click.option("--window", "n_window", type=click.IntRange(min=2), default=30, show_default=True,
              help="Frames in the steady-state test window.")
@click.option("--drift-tol", type=click.FloatRange(min=0, min_open=True), default=0.02,
              show_default=True,
              help="Largest fitted SI/DI change across the window that counts as steady.")
@click.option("--steady", "steady_rule", type=click.Choice(["drift", "mser"]), default="drift",
              show_default=True, help="Where the averaging window starts: the first window "
              "that passes the drift test, or where MSER-5 ends the transient (the series "
              "alone decides; what a forked member uses).")
@click.option("--rpm", type=click.IntRange(min=1), default=None,
              help="Impeller speed for the experiment match.")
@click.option("--skip-empty/--keep-empty", default=True, show_default=True,
              help="Skip dumps with no particles (written before the first insertion); "
                   "--keep-empty makes such a dump an error.")
@click.option("--foam-case", default=None,
              help="OpenFOAM case (relative to RUN_DIR) with voidfraction, C, V [CFD if present].")
def post_command(run_dir: Path, **kw: Any) -> None:
    """Mixing indexes, steady state and virtual ERT for one run.

    Writes RUN_DIR/post/results.h5 and summary.txt (nothing when anything fails).
    Exit status: 0 written, 2 an option the run does not have (--window, --rpm, --dt,
    --solid-internals-volume), nothing written; 3 the run's files give no results.

    Example: stirtank post runs/550rpm --xt 0.0216
    """
    opts = PostOptions(
        dump_glob=kw["dump_glob"], radial=kw["radial"], virtual_ert=not kw["no_virtual_ert"],
        xt=kw["xt"], solid_internals_volume=kw["solid_internals_volume"],
        dem_dt=kw["dem_dt"], n_window=kw["n_window"], drift_tol=kw["drift_tol"],
        rpm=kw["rpm"], skip_empty=kw["skip_empty"], foam_case=kw["foam_case"],
        steady_rule=kw["steady_rule"],
    )
    try:
        given = click.get_current_context().get_parameter_source("n_window")
        results = post_process(run_dir, opts,
                               window_given=given == click.core.ParameterSource.COMMANDLINE)
        if results is None:
            return
        h5 = write_outputs(run_dir, results, read_case(run_dir).text)
    except BadInput:  # an option the run does not have: 2, nothing written
        raise
    except ValueError as exc:  # the run's files cannot give results: 3 (docs/cli.md)
        raise Failed(str(exc)) from exc
    click.echo(summary_text(results), nl=False)
    click.echo(f"wrote {h5} and {Path(run_dir) / SUMMARY_FILE}")
