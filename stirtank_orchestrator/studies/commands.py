"""``stirtank study``: the numerical studies of the thesis tank (mesh, interval, average).

Each subcommand is the study module's own function with click's options; what each
measures, and against what limit, is in its module (and docs/validation.md)."""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

import click

from stirtank_orchestrator.exit_status import StatusCommand, StatusGroup


def _emit(result: dict[str, object], out: Path | None) -> None:
    text = json.dumps(result, indent=2)
    click.echo(text)
    if out is not None:
        from stirtank_orchestrator.studies.averaged_levels import write_whole

        write_whole(out, result)


@click.group("study", cls=StatusGroup)
def study_command() -> None:
    """The thesis tank's numerical studies: mesh independence, the coupling interval,
    and the time-averaged liquid flow on each mesh level.

    Exit status: 0 the study's table written, 2 bad input, 4 stopped (average goes on).

    Example: stirtank study mesh-independence work --out three_levels_steady.json
    """


@study_command.command("mesh-independence", cls=StatusCommand)
@click.argument("work", type=click.Path(file_okay=False, path_type=Path))
@click.option("--out", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="Also write the table (JSON) here.")
def mesh_independence(work: Path, out: Path | None) -> None:
    """The steady liquid flow on the coarse, medium and fine meshes, compared by Eq. 66
    (NRMSD of U) and the impeller torque against the thesis's limits (§4.3.2).

    Exit status: 0 the table written. Example: stirtank study mesh-independence w
    """
    from stirtank_orchestrator.studies.mesh_independence import study

    _emit(study(work), out)


@study_command.command("interval", cls=StatusCommand)
@click.option("--out", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="Also write the comparison (JSON) here.")
def interval(out: Path | None) -> None:
    """The thesis preset's coupling interval (1e-3 s) against a 5x shorter one, from the
    same state: spin-up torque, beads' mean vertical velocity, NRMSD of U.

    Exit status: 0 the comparison written. Example: stirtank study interval --out i.json
    """
    from stirtank_orchestrator.studies.interval import compare

    with tempfile.TemporaryDirectory(prefix="stirtank-interval-") as tmp:
        _emit(compare(Path(tmp)), out)


@study_command.command("average", cls=StatusCommand)
@click.argument("work", type=click.Path(file_okay=False, path_type=Path))
@click.argument("keep", type=click.Path(file_okay=False, path_type=Path))
@click.option("--out", type=click.Path(dir_okay=False, path_type=Path), default=None,
              help="Also write the table (JSON) here.")
@click.option("--levels", default=None, help="Comma-separated mesh levels "
              "[coarse,medium,fine].")
def average(work: Path, keep: Path, out: Path | None, levels: str | None) -> None:
    """The liquid flow averaged in time on each mesh level, compared level to level;
    each level's record is kept in KEEP, and a stopped average goes on from WORK.

    Exit status: 0 the table written, 2 bad input (nothing run), 4 a stop signal ended an
    average (checkpointed; the same command goes on).
    Example: stirtank study average w keep --out three_levels.json
    """
    from stirtank_orchestrator.studies.averaged_levels import (
        AVERAGE_TIME,
        START_ITERATIONS,
        averaged_study,
        kept_record,
        levels_of,
        settings_for,
    )

    chosen = levels_of(levels)
    for level in chosen:  # refused before anything runs
        kept_record(keep, level, settings_for(level, AVERAGE_TIME, START_ITERATIONS))
    _emit(averaged_study(work, keep, chosen), out)
