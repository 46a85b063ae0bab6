"""The case's OpenFOAM mesh and fields as arrays, for writing them as VTK.

Why our own reader: the package reads its own ASCII cases only (the generator writes
``format ascii``), and a tetrahedral polyMesh turns into VTK cells directly: each cell's
four faces hold its four points. A decomposed run keeps its fields per processor; each
processor's ``cellProcAddressing`` maps its cells back to the whole mesh's.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from stirtank_orchestrator.ert.readers import read_foam_field
from stirtank_orchestrator.exit_status import BadInput

_HEADER = re.compile(r"FoamFile\s*\{.*?\}", re.S)


def _body(path: Path) -> str:
    text = re.sub(r"/\*.*?\*/", " ", path.read_text(), flags=re.S)
    text = re.sub(r"//[^\n]*", " ", text)
    text = _HEADER.sub(" ", text, count=1)
    if re.search(r"format\s+binary", path.read_text()[:2000]):
        raise BadInput(f"{path}: a binary polyMesh; export reads ASCII (writeFormat ascii)")
    return text


def _list(path: Path) -> tuple[int, str]:
    """(count, the text inside the outer parentheses) of an OpenFOAM list file."""
    text = _body(path)
    m = re.search(r"(\d+)\s*\(", text)
    if not m:
        raise BadInput(f"{path}: not an OpenFOAM list")
    return int(m.group(1)), text[m.end():text.rindex(")")]


def read_points(path: Path) -> np.ndarray:
    n, inner = _list(path)
    pts = np.array(inner.replace("(", " ").replace(")", " ").split(), dtype=float)
    return pts.reshape(n, 3)


def read_labels(path: Path) -> np.ndarray:
    n, inner = _list(path)
    return np.array(inner.split()[:n], dtype=np.int64)


def read_triangles(path: Path) -> np.ndarray:
    """The faces of a tetrahedral mesh, (F, 3); BadInput if any face is not a triangle."""
    n, inner = _list(path)
    sizes = re.findall(r"(\d+)\s*\(", inner)
    if len(sizes) != n or any(s != "3" for s in sizes):
        raise BadInput(f"{path}: faces that are not triangles; export writes tetrahedral "
                       "meshes (gmsh); open the case's .foam file in ParaView instead")
    body = re.sub(r"\d+\s*\(", " ", inner).replace(")", " ")
    return np.array(body.split(), dtype=np.int64).reshape(n, 3)


@dataclass(frozen=True)
class TetMesh:
    points: np.ndarray  # (P, 3)
    tets: np.ndarray  # (C, 4), VTK order (positive volume)

    @property
    def centres(self) -> np.ndarray:
        return self.points[self.tets].mean(axis=1)


def read_tet_mesh(case: Path) -> TetMesh:
    """The whole (undecomposed) mesh of ``case`` as tetrahedra."""
    mesh = case / "constant" / "polyMesh"
    points = read_points(mesh / "points")
    faces = read_triangles(mesh / "faces")
    owner, neighbour = read_labels(mesh / "owner"), read_labels(mesh / "neighbour")
    n_cells = int(owner.max()) + 1
    # a cell's points are those of its faces, owned or not (a cell may own none: owner is
    # the lower cell number of a face's two); the order is made right-handed below
    cell_points: list[set[int]] = [set() for _ in range(n_cells)]
    for f, (o, tri) in enumerate(zip(owner, faces, strict=True)):
        cell_points[o].update(tri.tolist())
        if f < len(neighbour):
            cell_points[neighbour[f]].update(tri.tolist())
    tets = np.empty((n_cells, 4), dtype=np.int64)
    for c, pts in enumerate(cell_points):
        if len(pts) != 4:
            raise BadInput(f"{mesh}: cell {c} has {len(pts)} points, not a tetrahedron; "
                           "open the case's .foam file in ParaView instead")
        tets[c] = sorted(pts)
    a, b, c_, d = (points[tets[:, i]] for i in range(4))
    flip = np.einsum("ij,ij->i", np.cross(b - a, c_ - a), d - a) < 0
    tets[flip, 1], tets[flip, 2] = tets[flip, 2].copy(), tets[flip, 1].copy()
    return TetMesh(points, tets)


def field_times(case: Path) -> list[str]:
    """The written times (folder names) with fields, of the case or of its processors."""
    folders = sorted(case.glob("processor*")) or [case]
    names = []
    for d in folders[0].iterdir():
        try:
            t = float(d.name)
        except ValueError:
            continue
        if t > 0 and d.is_dir() and (d / "U").is_file():
            names.append(d.name)
    return sorted(names, key=float)


def read_field(case: Path, time: str, name: str, n_cells: int) -> np.ndarray | None:
    """Field ``name`` at ``time`` on the whole mesh (from the processors when decomposed);
    None where the time has no such field."""
    procs = sorted(case.glob("processor*"), key=lambda p: int(p.name[9:]))
    if not procs:
        path = case / time / name
        return read_foam_field(path, n_cells) if path.is_file() else None
    out: np.ndarray | None = None
    for proc in procs:
        path = proc / time / name
        if not path.is_file():
            return None
        cells = read_labels(proc / "constant" / "polyMesh" / "cellProcAddressing")
        part = read_foam_field(path, len(cells))
        if out is None:
            out = np.zeros((n_cells, *part.shape[1:]))
        out[cells] = part
    return out
