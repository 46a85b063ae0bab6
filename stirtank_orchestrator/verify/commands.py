"""``stirtank verify``: run a verification scene and print or save its JSON record."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import click

from stirtank_orchestrator.exit_status import BadInput, Failed, StatusCommand
from stirtank_orchestrator.verify.registry import SCENES, run_scene


def _parse_sets(values: tuple[str, ...]) -> dict[str, str]:
    out = {}
    for item in values:
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise click.BadParameter(f"{item!r}: expected key=value", param_hint="--set")
        out[key.strip()] = value.strip()
    return out


def _write_atomic(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".verify-")
    with os.fdopen(fd, "w") as fh:
        fh.write(text + "\n")
    os.replace(tmp, path)


def _run_one(scene: str, sets: dict[str, str], json_path: Path | None, keep: Path | None,
             echo_record: bool) -> bool:
    result = run_scene(scene, sets, keep)
    text = result.to_json()
    if json_path:
        _write_atomic(json_path, text)
    verdict = "PASS" if result.passed else "FAIL"
    for key, err in result.relative_error.items():
        limit = result.target.get(key)
        bound = f" (target ±{limit:.3%})" if limit is not None else ""
        click.echo(f"{scene}: {key} relative error {err:+.3%}{bound} -> {verdict}")
    if echo_record and not json_path:
        click.echo(text)
    return bool(result.passed)


@click.command("verify", cls=StatusCommand)
@click.argument("scene", type=click.Choice(sorted(SCENES)), required=False)
@click.option("--all", "run_all", is_flag=True, help="Every scene, one after another "
              "(what make verify runs); with --json DIR each record goes to DIR/SCENE.json.")
@click.option("--set", "sets", multiple=True, metavar="KEY=VALUE",
              help="Override a scene parameter, e.g. --set dp=0.003 --set drag=Gidaspow.")
@click.option("--json", "json_path", type=click.Path(path_type=Path),
              help="Write the result record here (atomically); a folder with --all.")
@click.option("--keep", type=click.Path(file_okay=False, path_type=Path),
              help="Build the case in this folder and leave it for inspection.")
def verify_command(scene: str | None, run_all: bool, sets: tuple[str, ...],
                   json_path: Path | None, keep: Path | None) -> None:
    """Run a small coupled scene and judge it against analytic physics.

    Exit status: 0 target met (every scene with --all), 2 bad input, 3 a target missed
    or the run failed.

    Example: stirtank verify settling --set dp=0.003 --json out.json;
    stirtank verify --all --json records
    """
    if run_all == (scene is not None):
        raise BadInput("give a SCENE or --all, one of them; allowed scenes: "
                       + ", ".join(sorted(SCENES)))
    if run_all and (sets or keep):
        raise BadInput("--set and --keep take one scene; drop them with --all")
    if scene is not None:
        if not _run_one(scene, _parse_sets(sets), json_path, keep, echo_record=True):
            raise Failed(f"{scene}: target missed")
        return
    missed = [name for name in SCENES
              if not _run_one(name, {}, json_path / f"{name}.json" if json_path else None,
                              None, echo_record=False)]
    if missed:
        raise Failed(f"target missed: {', '.join(missed)}")
