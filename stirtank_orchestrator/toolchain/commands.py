"""``stirtank doctor``: the toolchain checks printed, with the fix for each gap."""

from __future__ import annotations

import json
from dataclasses import asdict

import click

from stirtank_orchestrator.exit_status import Failed, StatusCommand
from stirtank_orchestrator.toolchain.checks import OPTIONAL, checks


@click.command("doctor", cls=StatusCommand)
@click.option("--json", "as_json", is_flag=True, help="Print the checks as JSON.")
def doctor_command(as_json: bool) -> None:
    """Report the toolchain: OpenFOAM, headers, LIGGGHTS, MPI, the solver, Slurm, renders.

    Exit status: 0 everything a coupled run needs is there (Slurm and the 3-D renders are
    optional: their gaps are reported, with the fix, but do not fail), 3 a gap.

    Example: stirtank doctor
    """
    found = checks()
    if as_json:
        click.echo(json.dumps([asdict(c) for c in found], indent=2))
    else:
        for c in found:
            mark = "ok " if c.ok else ("optional" if c.name.startswith(OPTIONAL)
                                       else "MISSING")
            line = f"[{mark}] {c.name}: {c.found}"
            click.echo(line if c.ok else f"{line}\n          fix: {c.fix}")
    gaps = [c.name for c in found if not c.ok and not c.name.startswith(OPTIONAL)]
    if gaps:
        raise Failed(f"the toolchain lacks: {', '.join(gaps)} (each fix is above)")
