"""Tetrahedral mesh of the liquid with gmsh: MSH 2.2 ASCII for gmshToFoam.

The LIGGGHTS walls are not the CFD boundary's triangles (thousands: LIGGGHTS' mesh fixes
cost time per triangle): ``case.liggghts_script.write_walls`` writes coarse analytic ones for either
mesher.

Size control: a bulk size away from the impeller and a finer size near impeller and
shaft (distance + threshold fields). ``LEVELS`` holds the bulk sizes calibrated to the
thesis's three meshes (45,238 / 263,507 / 467,528 cells).
"""

from __future__ import annotations

import signal
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from stirtank_orchestrator.case_model.model import CaseSpec
from stirtank_orchestrator.exit_status import RunFailed
from stirtank_orchestrator.geometry.occ import build
from stirtank_orchestrator.geometry.tank import IMPELLER, ROTOR, SHAFT, STATOR, TankGeometry
from stirtank_orchestrator.runner.signals import STOP_SIGNALS

#: bulk cell size / tank diameter for each level, calibrated on the thesis tank (gmsh 4.15,
#: one thread): 0.0142 m -> 45,697 cells, 0.0076 m -> 262,510, 0.0062 m -> 470,488
LEVELS = {"coarse": 0.0142 / 0.251, "medium": 0.0076 / 0.251, "fine": 0.0062 / 0.251}
#: near the impeller the cells are this fraction of the bulk size
IMPELLER_REFINEMENT = 0.4


@dataclass(frozen=True)
class GmshMesh:
    msh: Path
    n_tets: int
    liquid_volume: float  # m3 (OCC)
    bulk_size: float  # m
    seconds: float


def bulk_size(spec: CaseSpec) -> float:
    """The bulk cell edge [m] for the spec's level or explicit size."""
    n = spec.numerics
    if n.mesh_size is not None:
        return n.mesh_size
    return LEVELS[n.mesh_level or "coarse"] * spec.tank.diameter


def start_gmsh(gmsh: Any) -> None:
    """``gmsh.initialize``, keeping this process's stop-signal handlers.

    Why: gmsh's library installs C handlers of its own for SIGTERM (and its Python module
    resets SIGINT), unseen by Python's ``signal.getsignal``. A scheduler's SIGTERM while a
    case is meshed then killed ``stirtank run`` outright instead of interrupting it with a
    record. Setting the saved handlers again puts Python's back at the C level."""
    saved = {s: signal.getsignal(s) for s in STOP_SIGNALS}
    gmsh.initialize(["-noenv"], readConfigFiles=False, interruptible=False)
    try:
        for s, handler in saved.items():
            if handler is not None:
                signal.signal(s, handler)
    except ValueError:  # not the main thread: no handlers of ours to keep
        pass


def generate(spec: CaseSpec, out_dir: Path, threads: int = 1) -> GmshMesh:
    """Mesh the liquid into ``out_dir/mesh.msh``."""
    import gmsh  # the wheel pulls GL libraries: only when meshing

    t0 = time.perf_counter()
    geo = TankGeometry.from_spec(spec)
    h = bulk_size(spec)
    out_dir.mkdir(parents=True, exist_ok=True)
    start_gmsh(gmsh)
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
        if ROTOR not in model.volumes and geo.stirred:
            raise RunFailed("gmsh: the MRF zone produced no rotor volume")
        if STATOR not in model.volumes:
            raise RunFailed("gmsh: no stator volume")
    finally:
        gmsh.finalize()
    return GmshMesh(msh, n_tets, model.liquid_volume, h, time.perf_counter() - t0)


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

