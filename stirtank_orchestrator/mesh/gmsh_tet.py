"""Tetrahedral mesh of the liquid with gmsh: MSH 2.2 ASCII for gmshToFoam, plus the wall
surfaces as ASCII STL for LIGGGHTS (the same triangles as the CFD boundary).

Size control: a bulk size away from the impeller and a finer size near impeller and
shaft (distance + threshold fields). ``LEVELS`` holds the bulk sizes calibrated to the
thesis's three meshes (45,238 / 263,507 / 467,528 cells).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from stirtank_orchestrator.geometry.occ import build
from stirtank_orchestrator.geometry.stl import write_ascii_stl
from stirtank_orchestrator.geometry.tank import (
    BAFFLES,
    BOTTOM,
    IMPELLER,
    ROTOR,
    SHAFT,
    STATOR,
    TANK,
    TankGeometry,
)
from stirtank_orchestrator.spec.model import CaseSpec

#: bulk cell size / tank diameter for each level, calibrated on the thesis tank (gmsh 4.15,
#: one thread): 0.0142 m -> 45,697 cells, 0.0076 m -> 262,510, 0.0062 m -> 470,488
LEVELS = {"coarse": 0.0142 / 0.251, "medium": 0.0076 / 0.251, "fine": 0.0062 / 0.251}
#: near the impeller the cells are this fraction of the bulk size
IMPELLER_REFINEMENT = 0.4
#: the LIGGGHTS wall files, by patch names they hold
STL_WALLS = {"tank": (TANK, BOTTOM), "baffles": (BAFFLES,), "impeller": (IMPELLER, SHAFT)}


@dataclass(frozen=True)
class GmshMesh:
    msh: Path
    n_tets: int
    liquid_volume: float  # m3 (OCC)
    bulk_size: float  # m
    stl: dict[str, Path]
    seconds: float


def bulk_size(spec: CaseSpec) -> float:
    """The bulk cell edge [m] for the spec's level or explicit size."""
    n = spec.numerics
    if n.mesh_size is not None:
        return n.mesh_size
    return LEVELS[n.mesh_level or "coarse"] * spec.tank.diameter


def generate(spec: CaseSpec, out_dir: Path, threads: int = 1) -> GmshMesh:
    """Mesh the liquid into ``out_dir/mesh.msh`` and its walls into ``out_dir/*.stl``."""
    import gmsh  # the wheel pulls GL libraries: only when meshing

    t0 = time.perf_counter()
    geo = TankGeometry.from_spec(spec)
    h = bulk_size(spec)
    out_dir.mkdir(parents=True, exist_ok=True)
    gmsh.initialize(["-noenv"], readConfigFiles=False)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.option.setNumber("General.NumThreads", threads)
        gmsh.model.add("stirtank")
        model = build(gmsh, geo)
        for name, tags in model.volumes.items():
            gmsh.model.addPhysicalGroup(3, tags, name=name)
        for name, tags in model.surfaces.items():
            gmsh.model.addPhysicalGroup(2, tags, name=name)
        _size_fields(gmsh, geo, model.surfaces, h)
        gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 0)
        gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 0)
        gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", 0)
        gmsh.option.setNumber("Mesh.Algorithm", 6)
        gmsh.option.setNumber("Mesh.Algorithm3D", 1)
        gmsh.option.setNumber("Mesh.Optimize", 1)
        gmsh.option.setNumber("Mesh.OptimizeNetgen", 1)
        gmsh.option.setNumber("Mesh.MshFileVersion", 2.2)
        gmsh.option.setNumber("Mesh.Binary", 0)
        gmsh.model.mesh.generate(3)
        n_tets = sum(len(t) for t in gmsh.model.mesh.getElementsByType(4)[0:1])
        msh = out_dir / "mesh.msh"
        gmsh.write(str(msh))
        stl = {}
        for file, patches in STL_WALLS.items():
            tags = [s for p in patches for s in model.surfaces.get(p, [])]
            if tags:
                stl[file] = write_ascii_stl(out_dir / f"{file}.stl", file,
                                            _triangles(gmsh, tags))
        if ROTOR not in model.volumes and geo.stirred:
            raise RuntimeError("gmsh: the MRF zone produced no rotor volume")
        if STATOR not in model.volumes:
            raise RuntimeError("gmsh: no stator volume")
    finally:
        gmsh.finalize()
    return GmshMesh(msh, n_tets, model.liquid_volume, h, stl, time.perf_counter() - t0)


def _size_fields(gmsh, geo: TankGeometry, surfaces: dict[str, list[int]], h: float) -> None:
    f = gmsh.model.mesh.field
    near = surfaces.get(IMPELLER, []) + surfaces.get(SHAFT, [])
    if not near:
        gmsh.option.setNumber("Mesh.MeshSizeMin", h)
        gmsh.option.setNumber("Mesh.MeshSizeMax", h)
        return
    dist = f.add("Distance")
    f.setNumbers(dist, "SurfacesList", near)
    f.setNumber(dist, "Sampling", 40)
    thr = f.add("Threshold")
    f.setNumber(thr, "InField", dist)
    f.setNumber(thr, "SizeMin", IMPELLER_REFINEMENT * h)
    f.setNumber(thr, "SizeMax", h)
    f.setNumber(thr, "DistMin", 0.1 * geo.mrf_height)
    f.setNumber(thr, "DistMax", geo.mrf_radius)
    f.setAsBackgroundMesh(thr)
    gmsh.option.setNumber("Mesh.MeshSizeMax", h)


def _triangles(gmsh, surface_tags: list[int]) -> np.ndarray:
    """(n, 3, 3) vertices of the surface mesh on the given surfaces."""
    node_tags, coords, _ = gmsh.model.mesh.getNodes()
    index = np.full(int(node_tags.max()) + 1, -1, dtype=np.int64)
    index[node_tags.astype(np.int64)] = np.arange(len(node_tags))
    xyz = coords.reshape(-1, 3)
    tris = []
    for s in surface_tags:
        _, conn = gmsh.model.mesh.getElementsByType(2, s)
        tris.append(xyz[index[conn.astype(np.int64)]].reshape(-1, 3, 3))
    return np.concatenate(tris)
