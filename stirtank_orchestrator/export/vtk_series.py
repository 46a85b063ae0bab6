"""``stirtank export CASE``: the beads and the liquid as VTK series that ParaView opens.

What it writes into ``CASE/export/`` (or ``--out``):

- ``particles_NNNN.vtu`` per LIGGGHTS dump with beads in it: the beads as points, with
  ``id``, ``velocity``, ``omega``, ``radius`` and, where the dump holds it,
  ``fluid_force`` (the liquid's force on the bead, N); ``particles.pvd`` lists them with
  their times;
- ``fluid_NNNN.vtu`` per written fluid time: the tetrahedral mesh with ``voidfraction``,
  ``U``, ``p`` and the ERT ``plane`` (1 = top, 0 outside every slab) and ``ring`` (1 =
  centre) of each cell centre; ``fluid.pvd`` lists them;
- ``CASE/<case name>.foam`` (in the case folder itself, as ``paraFoam -touch`` makes it):
  an empty file that makes ParaView's OpenFOAM reader open the case (every field, the
  patches, the decomposed times); the reader takes the case from the file's folder.

Why VTU with a PVD collection: each frame has its own bead positions, which a single
XDMF grid with one geometry cannot hold; ParaView and pyvista read PVD series directly.
"""

from __future__ import annotations

import shutil
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

from stirtank_orchestrator.ert.layout import ErtLayout
from stirtank_orchestrator.ert.readers import find_dumps, read_liggghts_dump
from stirtank_orchestrator.exit_status import BadInput
from stirtank_orchestrator.export.foam_mesh import field_times, read_field, read_tet_mesh

FLUID_FIELDS = ("voidfraction", "U", "p")


def _pvd(path: Path, entries: list[tuple[float, str]]) -> None:
    rows = "\n".join(f'    <DataSet timestep="{t!r}" part="0" file={quoteattr(name)}/>'
                     for t, name in entries)
    path.write_text('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n'
                    f"  <Collection>\n{rows}\n  </Collection>\n</VTKFile>\n")


def write_particles(case: Path, out: Path, dem_dt: float) -> list[tuple[float, str]]:
    import meshio

    entries = []
    for i, path in enumerate(find_dumps(str(case / "DEM" / "post" / "dump*.liggghts"))):
        for frame in read_liggghts_dump(path):
            n = frame.n
            if n == 0:  # written before the first bead was in: nothing to show
                continue
            data: dict[str, np.ndarray] = {}
            for name, value in (("id", frame.ids), ("velocity", frame.velocities),
                                ("omega", frame.omega), ("fluid_force", frame.forces)):
                if value is not None:
                    data[name] = np.asarray(value)
            if frame.diameters is not None:
                data["radius"] = 0.5 * frame.diameters
            name = f"particles_{i:04d}.vtu"
            meshio.write(out / name, meshio.Mesh(
                frame.positions, [("vertex", np.arange(n, dtype=np.int64).reshape(-1, 1))],
                point_data=data), binary=True)
            entries.append((frame.timestep * dem_dt, name))
    _pvd(out / "particles.pvd", entries)
    return entries


def ert_ids(centres: np.ndarray, layout: ErtLayout) -> tuple[np.ndarray, np.ndarray]:
    """(plane, ring) of points: plane 1 the top slab, 0 outside every slab; ring 1 the
    centre, up to n_rings at the wall."""
    r = np.hypot(centres[:, 0], centres[:, 1])
    ring = np.clip(np.searchsorted(layout.ring_edges, r, side="right"), 1, layout.n_rings)
    plane = np.zeros(len(centres), dtype=np.int64)
    for k, (low, high) in enumerate(layout.slab_bounds):
        plane[(centres[:, 2] >= low) & (centres[:, 2] <= high)] = k + 1
    return plane, ring.astype(np.int64)


def write_fluid(case: Path, out: Path, layout: ErtLayout) -> list[tuple[float, str]]:
    import meshio

    times = field_times(case)
    if not times:
        return []
    mesh = read_tet_mesh(case)
    plane, ring = ert_ids(mesh.centres, layout)
    n_cells = len(mesh.tets)
    entries = []
    for i, t in enumerate(times):
        data = {"plane": [plane], "ring": [ring]}
        for field in FLUID_FIELDS:
            values = read_field(case, t, field, n_cells)
            if values is not None:
                data[field] = [values]
        name = f"fluid_{i:04d}.vtu"
        meshio.write(out / name, meshio.Mesh(mesh.points, [("tetra", mesh.tets)],
                                             cell_data=data), binary=True)
        entries.append((float(t), name))
    _pvd(out / "fluid.pvd", entries)
    return entries


def export_case(case: Path, out: Path, overwrite: bool = False) -> dict[str, int]:
    """Write the series (see the module's docstring); returns what was written."""
    from stirtank_orchestrator.ert.post import read_case

    if out.exists() and any(out.iterdir()):
        if not overwrite:
            raise BadInput(f"{out} holds an earlier export; hint: --overwrite replaces it, "
                           "or --out another folder")
        shutil.rmtree(out)
    run = read_case(case)
    if run.dem_dt is None:
        raise BadInput(f"{case}: no DEM step known (no case file or plan.json); the dumps' "
                       "times need it")
    staging = out.with_name(f".{out.name}.tmp")
    shutil.rmtree(staging, ignore_errors=True)
    staging.mkdir(parents=True)
    try:
        beads = write_particles(case, staging, run.dem_dt)
        fluid = write_fluid(case, staging, run.layout)
        staging.replace(out) if not out.exists() else _move_into(staging, out)
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    foam = case / f"{case.resolve().name}.foam"
    if not foam.exists():
        foam.write_text("")
    return {"particle_frames": len(beads), "fluid_times": len(fluid), "foam": str(foam)}


def _move_into(staging: Path, out: Path) -> None:
    for item in staging.iterdir():
        item.replace(out / item.name)
