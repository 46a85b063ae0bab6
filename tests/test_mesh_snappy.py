"""snappyHexMesh path: the thesis tank meshed coarse passes checkMesh, holds the liquid
volume, its rotor zone is the MRF cylinder less the impeller inside it, and its patches
are named and typed as in the gmsh mesh (the same dictionaries serve both)."""

import math
import re

import numpy as np
import pytest

from stirtank_orchestrator.case_model import from_preset, loads, plan
from stirtank_orchestrator.case_model.derived import internals_volume
from stirtank_orchestrator.case_model.io import dumps
from stirtank_orchestrator.geometry.surfaces import box, cylinder, rim_edges, snappy_surfaces
from stirtank_orchestrator.geometry.tank import TankGeometry

#: the tank wall is a 96-gon: its area is (n / 2 pi) sin(2 pi / n) = 0.9993 of the circle;
#: snapping adds less than that again, so 0.5 % is several times the expected error
VOLUME_TOLERANCE = 0.005
#: hub + blades + shaft are 1.9 % of the zone; 0.5 % of it is half the blades' volume, so
#: a mesh that lost its blades (or a zone snapped a cell off the cylinder) fails
ZONE_TOLERANCE = 0.005


def _volume(tri: np.ndarray) -> float:
    """Enclosed volume by the divergence theorem (positive for outward normals)."""
    return float(np.einsum("ij,ij->i", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])).sum() / 6)


def test_analytic_shells_are_closed_and_face_outward():
    assert _volume(box((0, 0, 0), (1, 2, 3))) == pytest.approx(6.0, rel=1e-12)
    n = 96
    polygon = 0.5 * n * math.sin(2 * math.pi / n)  # area of the unit-circle n-gon
    assert _volume(cylinder(0.5, 1.0, 3.0, n=n)) == pytest.approx(0.25 * polygon * 2.0,
                                                                   rel=1e-12)
    # the side cut in bands along z (the DEM's shaft) encloses the same prism
    banded = cylinder(0.5, 1.0, 3.0, n=24, rings=3)
    assert len(banded) == 24 * (2 * 3 + 2)
    assert _volume(banded) == pytest.approx(0.25 * 12 * math.sin(2 * math.pi / 24) * 2.0,
                                            rel=1e-12)


def test_blade_shells_hold_the_blade_volume_and_rims_close():
    geo = TankGeometry.from_spec(from_preset("thesis-550rpm"))
    b = geo.blade
    blades = snappy_surfaces(geo)["impeller"][-12 * geo.n_blades:]
    assert _volume(blades) == pytest.approx(geo.n_blades * (b.tip - b.root) * b.width
                                            * b.thickness, rel=1e-9)
    points, edges = rim_edges(geo)
    # every rim point starts exactly one edge and ends exactly one: closed loops
    assert np.bincount(edges[:, 0]).max() == 1 and np.bincount(edges[:, 1]).max() == 1
    assert set(np.round(points[:, 2], 9)) == {0.0, round(geo.liquid_height, 9)}


@pytest.fixture(scope="module")
def snappy_case(tmp_path_factory):
    from stirtank_orchestrator.case.writer import write_case

    text = dumps(from_preset("thesis-550rpm")).replace('mesher = "gmsh"', 'mesher = "snappy"')
    spec = loads(text)
    assert spec.numerics.mesher == "snappy"
    case = tmp_path_factory.mktemp("snappy") / "s"
    return case, spec, write_case(case, spec)


def test_snappy_mesh_passes_checkmesh_and_holds_the_liquid(snappy_case):
    _, spec, written = snappy_case
    assert written.mesh.ok and written.mesh.failed_checks == 0
    assert written.mesh.total_volume == pytest.approx(plan(spec).liquid_volume,
                                                      rel=VOLUME_TOLERANCE)


def test_rotor_zone_is_the_mrf_cylinder_less_the_impeller(snappy_case):
    _, spec, written = snappy_case
    geo = TankGeometry.from_spec(spec)
    inside = internals_volume(spec)
    shaft = math.pi * geo.shaft_radius**2 * (geo.mrf_z[1] - geo.hub_top)
    expected = (math.pi * geo.mrf_radius**2 * geo.mrf_height - inside["hub"]
                - inside["blades"] - shaft)
    assert set(written.mesh.cell_zones) == {"rotor"}
    assert written.mesh.cell_zone_volumes["rotor"] == pytest.approx(expected,
                                                                   rel=ZONE_TOLERANCE)


def test_snappy_patches_match_the_gmsh_names_and_types(snappy_case):
    from foamlib import FoamFile

    case, _, _ = snappy_case
    entries = FoamFile(case / "constant/polyMesh/boundary")[None]
    types = {name: d["type"] for name, d in entries}
    assert types == {"tank": "wall", "baffles": "wall", "shaft": "wall", "impeller": "wall",
                     "top": "symmetry"}
    assert all(d["nFaces"] > 0 for _, d in entries)
    mrf = (case / "constant/MRFProperties").read_text()
    assert "cellZone        rotor;" in mrf or "cellZone rotor;" in mrf
    # LIGGGHTS walls: the coarse analytic ones, as for gmsh (tank tube and bottom are
    # primitives in the script): 48 baffle and 288 impeller triangles, vertex for vertex
    from stirtank_orchestrator.geometry.stl import read_ascii_stl
    from stirtank_orchestrator.geometry.surfaces import liggghts_walls

    spec = snappy_case[1]
    walls = liggghts_walls(TankGeometry.from_spec(spec), spec.particles.diameter)
    assert sorted(p.name for p in (case / "meshes").glob("*.stl")) == ["baffles.stl",
                                                                      "impeller.stl"]
    for name, count in (("baffles", 48), ("impeller", 288)):
        got = read_ascii_stl(case / "meshes" / f"{name}.stl")
        assert len(got) == count and np.allclose(got, walls[name], rtol=0, atol=1e-9)
    # the tube is inscribed in the snapped wall: hex faces, chords of up to a cell
    tube = float(re.search(r"zcylinder (\S+) 0.0 0.0", (case / "in.liggghts").read_text())[1])
    assert 0.0 < spec.tank.radius - tube < 0.5 * spec.particles.diameter


def test_openfoam_reads_the_snappy_dictionaries(snappy_case):
    import subprocess

    from stirtank_orchestrator.runner.local import foam_env

    case, _, _ = snappy_case
    for rel in ("system/blockMeshDict", "system/snappyHexMeshDict",
                "system/surfaceFeatureExtractDict", "system/createPatchDict"):
        out = subprocess.run(["foamDictionary", "-case", str(case), str(case / rel),
                              "-keywords"], capture_output=True, text=True, env=foam_env())
        assert out.returncode == 0, f"{rel}: {out.stderr[-500:]}"
    # the rim edges are an edge mesh, not a dictionary: snappyHexMesh says it read them all
    points, edges = rim_edges(TankGeometry.from_spec(snappy_case[1]))
    log = (case / "log.snappyHexMesh").read_text()
    assert f'"rims.eMesh" ({len(points)} points, {len(edges)} edges)' in log
