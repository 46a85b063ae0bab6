"""The ``stirtank`` command: one entry point, one sub-command per concern.

Each sub-command lives beside the code it drives; this file only wires them together.
"""

from __future__ import annotations

import click

from stirtank_orchestrator import __version__
from stirtank_orchestrator.case.command import (
    check_command,
    init_command,
    mesh_command,
    run_command,
)
from stirtank_orchestrator.ert.post import post_command
from stirtank_orchestrator.report.command import report_command
from stirtank_orchestrator.stability.command import stability_command
from stirtank_orchestrator.sweep.command import status_command, sweep_command
from stirtank_orchestrator.toolchain import doctor_command
from stirtank_orchestrator.verify.command import verify_command


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="stirtank")
def main() -> None:
    """Open CFD-DEM for solid-liquid stirred tanks (OpenFOAM v1912 + LIGGGHTS 3.8).

    Example: stirtank doctor
    """


main.add_command(post_command)
main.add_command(verify_command)
main.add_command(doctor_command)
main.add_command(init_command)
main.add_command(mesh_command)
main.add_command(check_command)
main.add_command(run_command)
main.add_command(sweep_command)
main.add_command(status_command)
main.add_command(report_command)
main.add_command(stability_command)

if __name__ == "__main__":  # pragma: no cover
    main()
