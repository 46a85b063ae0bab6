"""``stirtank export CASE``: the command around export/vtk_series.py."""

from __future__ import annotations

from pathlib import Path

import click

from stirtank_orchestrator.exit_status import StatusCommand


@click.command("export", cls=StatusCommand)
@click.argument("case_dir", type=click.Path(exists=True, file_okay=False, path_type=Path))
@click.option("--out", type=click.Path(file_okay=False, path_type=Path), default=None,
              help="Folder for the series [CASE/export].")
@click.option("--overwrite", is_flag=True, help="Replace an earlier export in --out.")
def export_command(case_dir: Path, out: Path | None, overwrite: bool) -> None:
    """Write the beads (every dump) and the liquid (every written time) as VTK series
    for ParaView: particles.pvd and fluid.pvd in --out, and CASE/<name>.foam for
    ParaView's own OpenFOAM reader.

    Beads: id, velocity, omega, radius and the liquid's force on each (fluid_force, N)
    where the dump holds it. Liquid: voidfraction, U, p and each cell's ERT plane and
    ring. Written whole or not at all.

    Exit status: 0 written, 2 refused (an earlier export without --overwrite, a mesh
    that is not tetrahedral, no DEM step), nothing written.

    Example: stirtank export runs/550rpm; paraview runs/550rpm/export/particles.pvd
    """
    from stirtank_orchestrator.export.vtk_series import export_case

    target = out if out is not None else case_dir / "export"
    done = export_case(case_dir, target, overwrite)
    click.echo(f"wrote {done['particle_frames']} particle frame(s) and {done['fluid_times']} "
               f"fluid time(s) to {target} (particles.pvd, fluid.pvd); OpenFOAM reader: "
               f"{done['foam']}")
