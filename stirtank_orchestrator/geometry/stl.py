"""ASCII STL writing (LIGGGHTS ``fix mesh/surface`` and snappyHexMesh read it).

Why our own writer: the triangles come straight from the CFD mesh's boundary (so the
particle walls are the fluid walls), and ASCII STL is ten lines of code.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np


def write_ascii_stl(path: Path, name: str, triangles: np.ndarray) -> Path:
    """Write ``triangles`` (n, 3, 3) [m] as solid ``name``; normals from the vertex order."""
    tri = np.asarray(triangles, dtype=float).reshape(-1, 3, 3)
    normals = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    lengths = np.linalg.norm(normals, axis=1)
    if np.any(lengths <= 0):
        raise ValueError(f"{path}: {int(np.sum(lengths <= 0))} degenerate triangle(s)")
    normals /= lengths[:, None]
    lines = [f"solid {name}"]
    for n, (a, b, c) in zip(normals, tri, strict=True):
        lines += [
            f"  facet normal {n[0]:.9e} {n[1]:.9e} {n[2]:.9e}",
            "    outer loop",
            f"      vertex {a[0]:.9e} {a[1]:.9e} {a[2]:.9e}",
            f"      vertex {b[0]:.9e} {b[1]:.9e} {b[2]:.9e}",
            f"      vertex {c[0]:.9e} {c[1]:.9e} {c[2]:.9e}",
            "    endloop",
            "  endfacet",
        ]
    lines.append(f"endsolid {name}")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n")
    return path


def read_ascii_stl(path: Path) -> np.ndarray:
    """(n, 3, 3) triangle vertices of an ASCII STL."""
    verts = [
        [float(v) for v in line.split()[1:4]]
        for line in path.read_text().splitlines()
        if line.strip().startswith("vertex")
    ]
    return np.array(verts).reshape(-1, 3, 3)
