"""``stirtank verify``: run a verification scene and print or save its JSON record."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import click

from stirtank_orchestrator.exit_status import Failed, StatusCommand
from stirtank_orchestrator.verify.registry import SCENES, run_scene


def _parse_sets(values: tuple[str, ...]) -> dict[str, str]:
    out = {}
    for item in values:
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise click.BadParameter(f"{item!r}: expected key=value", param_hint="--set")
        out[key.strip()] = value.strip()
    return out


@click.command("verify", cls=StatusCommand)
@click.argument("scene", type=click.Choice(sorted(SCENES)))
@click.option("--set", "sets", multiple=True, metavar="KEY=VALUE",
              help="Override a scene parameter, e.g. --set dp=0.003 --set drag=Gidaspow.")
@click.option("--json", "json_path", type=click.Path(dir_okay=False, path_type=Path),
              help="Write the result record here (atomically).")
@click.option("--keep", type=click.Path(file_okay=False, path_type=Path),
              help="Build the case in this folder and leave it for inspection.")
def verify_command(scene: str, sets: tuple[str, ...], json_path: Path | None,
                   keep: Path | None) -> None:
    """Run a small coupled scene and judge it against analytic physics.

    Exit status: 0 target met, 1 target missed, 2 bad input, 3 the run failed.

    Example: stirtank verify settling --set dp=0.003 --json out.json
    """
    result = run_scene(scene, _parse_sets(sets), keep)
    text = result.to_json()
    if json_path:
        json_path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=json_path.parent, prefix=".verify-")
        with os.fdopen(fd, "w") as fh:
            fh.write(text + "\n")
        os.replace(tmp, json_path)
    verdict = "PASS" if result.passed else "FAIL"
    for key, err in result.relative_error.items():
        limit = result.target.get(key)
        bound = f" (target ±{limit:.3%})" if limit is not None else ""
        click.echo(f"{scene}: {key} relative error {err:+.3%}{bound} -> {verdict}")
    if not json_path:
        click.echo(text)
    if not result.passed:
        raise Failed(f"{scene}: target missed")
