"""Write OpenFOAM dictionaries and fields from ``case_templates/``.

Only what a scene uses is written: a single-phase scene gets no ``couplingProperties``
(and therefore no LIGGGHTS), a laminar scene no turbulence coefficients.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from stirtank_orchestrator.templates import CASE_TEMPLATES, render

FOAM_CLASS = {
    "controlDict": "dictionary",
    "fvSchemes": "dictionary",
    "fvSolution": "dictionary",
    "blockMeshDict": "dictionary",
    "decomposeParDict": "dictionary",
    "transportProperties": "dictionary",
    "turbulenceProperties": "dictionary",
    "couplingProperties": "dictionary",
    "MRFProperties": "dictionary",
    "g": "uniformDimensionedVectorField",
}


def write_dict(case: Path, rel: str, **values: object) -> Path:
    """Render ``case_templates/<rel>`` into ``case/<rel>``."""
    name = Path(rel).name
    text = render(
        CASE_TEMPLATES / rel, foam_class=FOAM_CLASS[name], foam_object=name, **values
    )
    out = case / rel
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text)
    return out


def render_to(case: Path, rel: str, template: str, **values: object) -> Path:
    """Render ``case_templates/<template>`` into ``case/<rel>`` (a template whose name is not
    the file's: the tank's ``fvSchemes.tank``, the snappy path's ``blockMeshDict.snappy``)."""
    name = Path(rel).name
    text = render(CASE_TEMPLATES / template, foam_class=FOAM_CLASS.get(name, "dictionary"),
                  foam_object=name, **values)
    out = case / rel
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text)
    return out


@dataclass(frozen=True)
class Patch:
    """A boundary patch: its name, mesh type, and its U and p conditions (OpenFOAM syntax)."""

    name: str
    mesh_type: str  # patch | wall | cyclic | symmetry ...
    u: str
    p: str
    faces: str = ""  # blockMesh faces for box meshes
    extra: str = ""  # extra blockMesh keywords (neighbourPatch ...)


def write_field(
    case: Path,
    name: str,
    foam_class: str,
    dimensions: str,
    internal: str,
    boundary: Mapping[str, str],
) -> Path:
    """Write ``0/<name>`` with one boundary entry per patch."""
    body = "\n".join(f"    {patch}\n    {{\n        {bc}\n    }}" for patch, bc in boundary.items())
    text = render(
        CASE_TEMPLATES / "0" / "field",
        foam_class=foam_class,
        foam_object=name,
        dimensions=dimensions,
        internal=internal,
        boundary=body,
    )
    out = case / "0" / name
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(text)
    return out


def box_block_mesh(
    case: Path,
    lo: Sequence[float],
    hi: Sequence[float],
    cells: Sequence[int],
    patches: Sequence[Patch],
) -> Path:
    """blockMeshDict of one box; ``Patch.faces`` lists its faces by the vertex numbering
    ``x0y0z0=0, x1y0z0=1, x1y1z0=2, x0y1z0=3`` and ``+4`` on the top."""
    body = "\n".join(
        f"    {p.name}\n    {{\n        type {p.mesh_type};\n{p.extra}"
        f"        faces ({p.faces});\n    }}"
        for p in patches
    )
    return write_dict(
        case,
        "system/blockMeshDict",
        x0=lo[0], y0=lo[1], z0=lo[2], x1=hi[0], y1=hi[1], z1=hi[2],
        nx=cells[0], ny=cells[1], nz=cells[2],
        patches=body,
    )


# The six faces of the box, outward normals
BOX_FACES = {
    "xmin": "(0 4 7 3)",
    "xmax": "(1 2 6 5)",
    "ymin": "(0 1 5 4)",
    "ymax": "(3 7 6 2)",
    "zmin": "(0 3 2 1)",
    "zmax": "(4 5 6 7)",
}
