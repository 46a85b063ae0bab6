"""The ``stirtank`` command: one entry point, one sub-command per concern.

Each sub-command lives beside the code it drives; this file only wires them together.
"""

from __future__ import annotations

import click

from stirtank_orchestrator import __version__
from stirtank_orchestrator.bench.commands import bench_command
from stirtank_orchestrator.ert.commands import post_command
from stirtank_orchestrator.exit_status import StatusGroup, help_text
from stirtank_orchestrator.export.commands import export_command
from stirtank_orchestrator.launch.commands import (
    check_command,
    init_command,
    mesh_command,
    run_command,
)
from stirtank_orchestrator.report.commands import report_command, validate_command
from stirtank_orchestrator.stability.commands import stability_command
from stirtank_orchestrator.studies.commands import study_command
from stirtank_orchestrator.sweep.commands import status_command, sweep_command
from stirtank_orchestrator.toolchain.commands import doctor_command
from stirtank_orchestrator.verify.commands import verify_command


@click.group(cls=StatusGroup, context_settings={"help_option_names": ["-h", "--help"]},
             epilog=help_text())
@click.version_option(__version__, prog_name="stirtank")
def main() -> None:
    """Open CFD-DEM for solid-liquid stirred tanks (OpenFOAM v1912 + LIGGGHTS 3.8).

    A case is one TOML file: init writes it, run meshes and runs it, post computes the
    mixing indexes, report draws them with the error against run time; sweep runs many.

    Example: stirtank init --preset demo d && stirtank run d && stirtank post d &&
    stirtank report d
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
main.add_command(validate_command)
main.add_command(stability_command)
main.add_command(export_command)
main.add_command(study_command)
main.add_command(bench_command)

if __name__ == "__main__":  # pragma: no cover
    main()
