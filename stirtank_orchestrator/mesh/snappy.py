"""snappyHexMesh path (``numerics.mesher = "snappy"``): a blockMesh box, the tank's analytic
surfaces (``geometry.surfaces``), and a closed MRF cylinder whose inside is the rotor zone.

Why the box ends at z = 0 and z = H: the bottom and the free surface are then flat block
faces (patches ``tank`` and ``top``), the tank tube and the baffles run through them, and
only the curved and thin parts are snapped. Patch names and types are those of the gmsh
path (``tank``, ``baffles``, ``shaft``, ``impeller`` walls, ``top`` symmetry; cell zone
``rotor``), so the same dictionaries and fields serve both meshers.
"""

from __future__ import annotations

import math
import shutil
import time
from pathlib import Path

import numpy as np

from stirtank_orchestrator.case_model.model import CaseSpec
from stirtank_orchestrator.geometry.stl import write_ascii_stl
from stirtank_orchestrator.geometry.surfaces import mrf_cylinder, rim_edges, snappy_surfaces
from stirtank_orchestrator.geometry.tank import (
    BAFFLES,
    BOTTOM,
    IMPELLER,
    ROTOR,
    SHAFT,
    TANK,
    TOP,
    TankGeometry,
)
from stirtank_orchestrator.mesh.gmsh_tet import bulk_size
from stirtank_orchestrator.mesh.polymesh import set_patch_types
from stirtank_orchestrator.openfoam.dictionaries import render_to
from stirtank_orchestrator.runner.local import run_tool

MRF_SURFACE = "mrf"
BOX = "box"  # the box's bottom (and its sides, cut away); merged into the tank wall
RIMS = "rims"  # feature edges where solids meet the bottom and the free surface
#: refinement level (cell = bulk / 2**level) of each surface: the blades are a few mm thin
LEVELS = {TANK: 0, BAFFLES: 2, SHAFT: 1, IMPELLER: 2, MRF_SURFACE: 1}
#: the background box reaches this fraction of the bulk size beyond the tank wall
MARGIN = 1.5


def location_in_mesh(geo: TankGeometry, h: float) -> tuple[float, float, float]:
    """A point in the liquid, outside the MRF zone, between two baffles, off grid lines."""
    inner = geo.baffle_inner if geo.n_baffles else geo.radius
    r = 0.5 * (geo.mrf_radius + inner) if geo.stirred else 0.5 * inner
    return (r + 0.0123 * h, 0.0117 * h, 0.8 * geo.liquid_height + 0.0131 * h)


def _fmt(v: tuple[float, ...]) -> str:
    return " ".join(f"{c:.9g}" for c in v)


def write_dictionaries(case: Path, geo: TankGeometry, h: float) -> list[str]:
    """STL surfaces, blockMeshDict, surfaceFeatureExtractDict, snappyHexMeshDict."""
    surfaces = snappy_surfaces(geo)
    if geo.stirred:
        surfaces[MRF_SURFACE] = mrf_cylinder(geo)
    tri = case / "constant" / "triSurface"
    for name, triangles in surfaces.items():
        write_ascii_stl(tri / f"{name}.stl", name, triangles)
    half = geo.radius + MARGIN * h
    n_xy, _, n_z = _block_cells(geo, h)
    render_to(case, "system/blockMeshDict", "system/blockMeshDict.snappy", x0=f"{-half:.9g}",
              x1=f"{half:.9g}", h=f"{geo.liquid_height:.9g}", n_xy=n_xy, n_z=n_z,
              bottom=BOTTOM if geo.inflow else BOX, bottom_type="patch" if geo.inflow else "wall",
              top=TOP, top_type="patch" if geo.inflow else "symmetry")
    render_to(case, "system/surfaceFeatureExtractDict", "system/surfaceFeatureExtractDict",
              entries="".join(f"{n}.stl\n{{\n    extractionMethod    extractFromSurface;\n"
                              "    includedAngle       150;\n    writeObj            no;\n}\n"
                              for n in surfaces))
    geometry = "\n".join(f"    {n}.stl {{ type triSurfaceMesh; name {n}; }}" for n in surfaces)
    write_edge_mesh(tri / f"{RIMS}.eMesh", *rim_edges(geo))
    features = "\n".join(f'        {{ file "{n}.eMesh"; level {LEVELS[n]}; }}'
                         for n in surfaces)
    features += f'\n        {{ file "{RIMS}.eMesh"; level {LEVELS[TANK]}; }}'
    refine = []
    for n in surfaces:
        lv = LEVELS[n]
        if n == MRF_SURFACE:
            refine.append(f"        {n} {{ level ({lv} {lv}); faceZone {ROTOR}; "
                          f"cellZone {ROTOR}; cellZoneInside inside; }}")
        else:
            refine.append(f"        {n} {{ level ({lv} {lv}); patchInfo {{ type wall; }} }}")
    render_to(case, "system/snappyHexMeshDict", "system/snappyHexMeshDict", geometry=geometry,
              features=features, refinement_surfaces="\n".join(refine),
              location=_fmt(location_in_mesh(geo, h)))
    return list(surfaces)


def write_edge_mesh(path: Path, points: np.ndarray, edges: np.ndarray) -> Path:
    """An OpenFOAM featureEdgeMesh (points, then edges as point pairs)."""
    lines = ["FoamFile", "{", "    version 2.0;", "    format ascii;",
             "    class featureEdgeMesh;", f"    object {path.name};", "}", str(len(points)), "("]
    lines += [f"({_fmt(tuple(p))})" for p in points]
    lines += [")", str(len(edges)), "("]
    lines += [f"({a} {b})" for a, b in edges]
    lines.append(")")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n")
    return path


def snappy_mesh(case: Path, spec: CaseSpec) -> dict[str, object]:
    """Mesh ``case`` with blockMesh + snappyHexMesh; return info (the LIGGGHTS walls are
    ``case.liggghts_script.write_walls``'s, as for gmsh)."""
    t0 = time.perf_counter()
    geo = TankGeometry.from_spec(spec)
    h = bulk_size(spec)
    write_dictionaries(case, geo, h)
    run_tool(case, ["blockMesh"])
    run_tool(case, ["surfaceFeatureExtract"])
    run_tool(case, ["snappyHexMesh", "-overwrite"])
    if not geo.inflow:  # a closed tank: the bottom is tank wall, as in the gmsh mesh
        render_to(case, "system/createPatchDict", "system/createPatchDict", target=TANK,
                  sources=BOX)
        run_tool(case, ["createPatch", "-overwrite"])
    _drop_refinement_history(case)
    set_patch_types(case, geo.inflow)
    shutil.rmtree(case / "constant" / "extendedFeatureEdgeMesh", ignore_errors=True)
    return {"mesher": "snappy", "bulk_size": h, "levels": dict(LEVELS),
            "background_cells": int(np.prod(_block_cells(geo, h))),
            "seconds": time.perf_counter() - t0}


def _block_cells(geo: TankGeometry, h: float) -> tuple[int, int, int]:
    n_xy = math.ceil(2 * (geo.radius + MARGIN * h) / h)  # the box spans the tank +- MARGIN
    return n_xy, n_xy, max(2, math.ceil(geo.liquid_height / h))


def _drop_refinement_history(case: Path) -> None:
    """snappy leaves cellLevel/pointLevel (for dynamic refinement): not part of the mesh."""
    poly = case / "constant" / "polyMesh"
    for name in ("cellLevel", "pointLevel", "level0Edge", "surfaceIndex"):
        (poly / name).unlink(missing_ok=True)
