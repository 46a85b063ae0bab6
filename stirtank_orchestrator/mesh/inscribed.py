"""How close the CFD mesh's faceted tank wall comes to the axis.

Why: LIGGGHTS' ``zcylinder`` wall is the exact circle, but the mesh's wall is flat faces
whose corners lie on it, so between corners the liquid ends up to R (1 - cos(dθ/2))
inside the circle: 0.38 mm on the thesis coarse mesh, 1.08 mm (more than a 2 mm bead's
radius) on the 36 mm presets with 12 mm cells. A bead resting on the exact circle
could have its centre in no cell, lost to the coupling; the DEM's cylinder is the
mesh's inscribed one instead (the same idea as the DEM hub polygons inscribed in theirs).
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

#: a face is part of the tube (not the bottom) when its normal is within 60 deg of radial
SIDE_NORMAL_Z = 0.5


def _list_body(path: Path) -> list[str]:
    """The lines of an ASCII polyMesh list (``N`` then ``(`` ... ``)``), header skipped.

    Why not foamlib: its generic parser takes minutes on a snappy ``faces`` file (mixed
    face sizes); these lists are one item per line.
    """
    lines = path.read_text().splitlines()
    if any(re.match(r"\s*format\s+binary\s*;", ln) for ln in lines[:20]):
        raise ValueError(f"{path}: binary polyMesh; the case writer's meshes are ASCII "
                         "(controlDict writeFormat ascii)")
    for i, ln in enumerate(lines):
        if ln.strip().isdigit() and i + 1 < len(lines) and lines[i + 1].strip() == "(":
            n = int(ln)
            return lines[i + 2:i + 2 + n]
    raise ValueError(f"{path}: no list found")


def _segment_min_radius(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Least distance from the z axis along each segment a-b (their xy projections)."""
    d = b - a
    dd = np.einsum("ij,ij->i", d, d)
    t = np.clip(-np.einsum("ij,ij->i", a, d) / np.where(dd > 0, dd, 1.0), 0.0, 1.0)
    return np.hypot(*(a + t[:, None] * d).T)


def inscribed_radius(case: Path, patch: str) -> float:
    """Least distance [m] from the z axis over the side faces of ``patch`` (polyMesh).

    The distance is convex over a flat face and the axis runs through none, so its
    least value lies on an edge.
    """
    from foamlib import FoamFile

    mesh = case / "constant" / "polyMesh"
    boundary = dict(FoamFile(mesh / "boundary")[None])
    if patch not in boundary:
        raise ValueError(f"{mesh / 'boundary'}: no patch {patch!r} (has {sorted(boundary)})")
    start, n = int(boundary[patch]["startFace"]), int(boundary[patch]["nFaces"])
    points = np.array([ln.strip()[1:-1].split() for ln in _list_body(mesh / "points")],
                      dtype=float)
    faces = [[int(v) for v in ln[ln.index("(") + 1:ln.rindex(")")].split()]
             for ln in _list_body(mesh / "faces")[start:start + n]]
    least = np.inf
    for size in sorted({len(f) for f in faces}):
        ids = np.array([f for f in faces if len(f) == size], dtype=np.int64)
        corners = points[ids]  # (m, size, 3)
        normal = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
        normal /= np.linalg.norm(normal, axis=1)[:, None]
        side = corners[np.abs(normal[:, 2]) < SIDE_NORMAL_Z][..., :2]
        for k in range(size):
            if len(side):
                least = min(least, float(_segment_min_radius(
                    side[:, k], side[:, (k + 1) % size]).min()))
    if not np.isfinite(least):
        raise ValueError(f"{mesh}: patch {patch!r} has no side faces")
    return least
