"""From gmsh to an OpenFOAM polyMesh: gmshToFoam, patch types, checkMesh verdict.

gmshToFoam makes every physical surface a plain ``patch``; the tank's walls must be
``wall`` (wall functions, LIGGGHTS walls) and the free surface ``symmetry``. The
boundary file is edited with foamlib (a real OpenFOAM-file parser), not with regexes.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from stirtank_orchestrator.geometry.tank import BOTTOM, TOP
from stirtank_orchestrator.runner.local import run_tool

#: patch -> mesh type; every other patch is a wall
PATCH_TYPES = {TOP: "symmetry"}
#: with an inflow the bottom is the inlet and the free surface the outlet
INFLOW_PATCH_TYPES = {TOP: "patch", BOTTOM: "patch"}


@dataclass(frozen=True)
class MeshCheck:
    """What checkMesh said."""

    ok: bool
    cells: int
    faces: int
    points: int
    max_non_orthogonality: float
    max_skewness: float
    failed_checks: int
    cell_zones: dict[str, int]
    total_volume: float = 0.0  # m3
    cell_zone_volumes: dict[str, float] | None = None  # m3

    def to_dict(self) -> dict[str, object]:
        return dict(self.__dict__)


def gmsh_to_foam(case: Path, msh: Path, inflow: bool = False) -> None:
    """Convert ``msh`` into ``case/constant/polyMesh`` and set wall/symmetry types."""
    run_tool(case, ["gmshToFoam", str(msh.resolve())])
    set_patch_types(case, inflow)


def set_patch_types(case: Path, inflow: bool = False) -> dict[str, str]:
    from foamlib import FoamFile

    boundary = FoamFile(case / "constant" / "polyMesh" / "boundary")
    entries = boundary[None]
    new, types = [], {}
    for name, entry in entries:
        d = dict(entry)
        kind = (INFLOW_PATCH_TYPES if inflow else PATCH_TYPES).get(name, "wall")
        d["type"] = kind
        d.pop("physicalType", None)
        d["inGroups"] = [kind]
        new.append((name, d))
        types[name] = kind
    boundary[None] = new
    return types


def check_mesh(case: Path) -> MeshCheck:
    """Run checkMesh and parse its verdict (raises if checkMesh itself fails)."""
    run_tool(case, ["checkMesh"])
    return parse_check_mesh((case / "log.checkMesh").read_text())


def _number(text: str, pattern: str, default: float = 0.0) -> float:
    m = re.search(pattern, text)
    return float(m.group(1)) if m else default


def parse_check_mesh(text: str) -> MeshCheck:
    zones, volumes = {}, {}
    block = text.split("Checking basic cellZone addressing", 1)
    if len(block) == 2:
        for line in block[1].splitlines()[2:]:
            parts = line.split()
            if len(parts) < 3 or not parts[1].isdigit():
                break
            zones[parts[0]] = int(parts[1])
            if len(parts) > 3:
                volumes[parts[0]] = float(parts[3])
    failed = re.search(r"Failed (\d+) mesh checks", text)
    return MeshCheck(
        ok="\nMesh OK." in text and failed is None,
        cells=int(_number(text, r"\n\s*cells:\s+(\d+)")),
        faces=int(_number(text, r"\n\s*faces:\s+(\d+)")),
        points=int(_number(text, r"\n\s*points:\s+(\d+)")),
        max_non_orthogonality=_number(text, r"Mesh non-orthogonality Max: ([\d.eE+-]+)"),
        max_skewness=_number(text, r"Max skewness = ([\d.eE+-]+)"),
        failed_checks=int(failed.group(1)) if failed else 0,
        cell_zones=zones,
        total_volume=_number(text, r"Total volume = ([\d.eE+-]+?)\.?\s"),
        cell_zone_volumes=volumes,
    )
