"""The meshers behind ``numerics.mesher``, one interface: build the polyMesh of a case.

Why a registry: the case writer, the pre-flight (which OpenFOAM tools a mesher needs) and
the cost estimate (how many cells it makes) each chose between the meshers in their own
if-chain. A mesher is now one entry here: its tools, its ``build`` and its cell count.
``build(case, spec, source)`` writes ``case/constant/polyMesh`` (``case`` is the staging
folder, ``source`` the user's case folder, for paths the case file gives relative to it)
and returns what the mesher reports (``.stirtank/mesh.json``).
"""

from __future__ import annotations

import math
import re
import shutil
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from stirtank_orchestrator.case_model import CaseSpec
from stirtank_orchestrator.exit_status import BadInput, RunFailed
from stirtank_orchestrator.geometry.tank import TankGeometry, patch_names

MESH_DIR = "meshes"


@dataclass(frozen=True)
class Mesher:
    name: str
    tools: tuple[str, ...]  # the OpenFOAM tools it runs (besides checkMesh, decomposePar)
    build: Callable[[Path, CaseSpec, Path], dict[str, object]]
    #: the cells it makes, before meshing (None: the estimate's gmsh fit)
    cells: Callable[[CaseSpec, Path], int] | None = None


def _gmsh(case: Path, spec: CaseSpec, source: Path) -> dict[str, object]:
    from stirtank_orchestrator.mesh.gmsh_tet import bulk_size, generate
    from stirtank_orchestrator.mesh.polymesh import gmsh_to_foam

    try:
        result = generate(spec, case / MESH_DIR)
    except RunFailed as err:
        if "gmsh: Exception(" not in str(err):  # a crash or a stop, not the geometry
            raise
        key = "numerics.mesh_size" if spec.numerics.mesh_size is not None else \
            "numerics.mesh_level"
        size = bulk_size(spec)
        raise BadInput(f"{key}: gmsh cannot mesh this tank with {size:.4g} m cells ({err}); "
                       f"allowed: smaller cells; hint: mesh_size = "
                       f"{math.floor(800 * size) / 1000:g}") from None
    gmsh_to_foam(case, result.msh, inflow=spec.tank.inflow > 0)
    result.msh.unlink()  # the polyMesh holds it now
    return {"mesher": "gmsh", "tets": result.n_tets, "bulk_size": result.bulk_size,
            "liquid_volume_occ": result.liquid_volume, "seconds": result.seconds}


def _snappy(case: Path, spec: CaseSpec, source: Path) -> dict[str, object]:
    from stirtank_orchestrator.mesh.snappy import snappy_mesh

    return snappy_mesh(case, spec)


def polymesh_source(spec: CaseSpec, source: Path) -> Path:
    """The user's polyMesh folder (``numerics.polymesh``, relative to the case folder)."""
    given = spec.numerics.polymesh
    if not given:
        raise BadInput("numerics.polymesh: mesher = \"polymesh\" needs the folder of a "
                       "polyMesh; hint: polymesh = \"../mesh/constant/polyMesh\"")
    path = Path(given) if Path(given).is_absolute() else source / given
    missing = [f for f in ("points", "faces", "owner", "neighbour", "boundary")
               if not (path / f).is_file()]
    if missing:
        raise BadInput(f"numerics.polymesh = {given!r}: {path} lacks {', '.join(missing)}; "
                       "allowed: an OpenFOAM constant/polyMesh folder")
    return path


def _needed_names(spec: CaseSpec) -> tuple[list[str], list[str]]:
    geo = TankGeometry.from_spec(spec)
    return patch_names(geo), (["rotor"] if geo.stirred else [])


def _polymesh(case: Path, spec: CaseSpec, source: Path) -> dict[str, object]:
    """The user's own polyMesh, copied in; its patches and zones must be the tank's."""
    path = polymesh_source(spec, source)
    boundary = (path / "boundary").read_text()
    zones = (path / "cellZones").read_text() if (path / "cellZones").is_file() else ""
    patches, cell_zones = _needed_names(spec)
    lacks = [p for p in patches if not re.search(rf"(?<![\w.]){re.escape(p)}\s*\{{", boundary)]
    lacks += [f"cellZone {z}" for z in cell_zones if z not in zones]
    if lacks:
        raise BadInput(f"numerics.polymesh = {spec.numerics.polymesh!r}: the mesh lacks "
                       f"{', '.join(lacks)}; allowed: a mesh with the tank's patches "
                       f"({', '.join(patches)}) and, stirred, the MRF cellZone rotor")
    target = case / "constant" / "polyMesh"
    shutil.rmtree(target, ignore_errors=True)
    shutil.copytree(path, target)
    return {"mesher": "polymesh", "from": str(path.resolve())}


def _polymesh_cells(spec: CaseSpec, source: Path) -> int:
    """nCells from the owner file's header note (OpenFOAM writes it there)."""
    text = (polymesh_source(spec, source) / "owner").read_text()[:2000]
    m = re.search(r"nCells:\s*(\d+)", text)
    if not m:
        raise BadInput(f"numerics.polymesh = {spec.numerics.polymesh!r}: its owner file "
                       "has no nCells note; hint: write the mesh with OpenFOAM")
    return int(m.group(1))


MESHERS: dict[str, Mesher] = {
    "gmsh": Mesher("gmsh", ("gmshToFoam",), _gmsh),
    "snappy": Mesher("snappy", ("blockMesh", "surfaceFeatureExtract", "snappyHexMesh",
                                "createPatch"), _snappy),
    "polymesh": Mesher("polymesh", (), _polymesh, _polymesh_cells),
}


def mesher(spec: CaseSpec) -> Mesher:
    return MESHERS[spec.numerics.mesher]
