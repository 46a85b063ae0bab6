"""The parametric tank: OCC volume = the analytic liquid volume; the coarse gmsh mesh is
the thesis's 45,238-cell mesh within 10 % and passes checkMesh; the DEM walls lie on it."""

import shutil

import numpy as np
import pytest

from stirtank_orchestrator.case_model import from_preset, plan
from stirtank_orchestrator.geometry.stl import read_ascii_stl, write_ascii_stl
from stirtank_orchestrator.mesh.polymesh import parse_check_mesh

THESIS_COARSE_CELLS = 45_238
CELL_TOLERANCE = 0.10  # the 10 %


def test_stl_writer_round_trips_triangles(tmp_path):
    tri = np.array([[[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 0, 1], [1, 0, 1], [0, 1, 1]]],
                   dtype=float)
    back = read_ascii_stl(write_ascii_stl(tmp_path / "a.stl", "a", tri))
    assert np.allclose(back, tri)
    assert (tmp_path / "a.stl").read_text().startswith("solid a\n")


def test_stl_writer_refuses_degenerate_triangles(tmp_path):
    with pytest.raises(ValueError, match="degenerate"):
        write_ascii_stl(tmp_path / "a.stl", "a", np.zeros((1, 3, 3)))


def test_parse_check_mesh_reads_failures():
    text = "\n    cells:            10\n ***Error in face pyramids\n\nFailed 1 mesh checks.\n"
    check = parse_check_mesh(text)
    assert not check.ok and check.failed_checks == 1 and check.cells == 10


@pytest.fixture(scope="module")
def thesis_case(tmp_path_factory):
    if shutil.which("gmshToFoam") is None:
        pytest.fail("OpenFOAM (gmshToFoam) is missing: run `make toolchain`")
    from stirtank_orchestrator.case.writer import write_case

    case = tmp_path_factory.mktemp("thesis") / "t"
    spec = from_preset("thesis-550rpm")
    return case, spec, write_case(case, spec)


def test_occ_liquid_volume_matches_the_analytic_volume(thesis_case):
    import json

    case, spec, _ = thesis_case
    mesh = json.loads((case / ".stirtank" / "mesh.json").read_text())
    assert mesh["liquid_volume_occ"] == pytest.approx(plan(spec).liquid_volume, rel=1e-4)


def test_coarse_mesh_is_the_thesis_mesh_within_10pct_and_checkmesh_passes(thesis_case):
    _, _, written = thesis_case
    assert written.mesh.ok and written.mesh.failed_checks == 0
    assert abs(written.mesh.cells / THESIS_COARSE_CELLS - 1) < CELL_TOLERANCE
    assert set(written.mesh.cell_zones) == {"rotor", "stator"}
    assert written.mesh.cell_zones["rotor"] > 0


def test_patches_are_walls_and_the_free_surface_is_symmetry(thesis_case):
    from foamlib import FoamFile

    case, _, _ = thesis_case
    types = {name: d["type"] for name, d in FoamFile(case / "constant/polyMesh/boundary")[None]}
    assert types == {"tank": "wall", "baffles": "wall", "shaft": "wall", "impeller": "wall",
                     "top": "symmetry"}


def _to_local(points, angle):
    """Points turned by -angle about z."""
    c, s = np.cos(angle), np.sin(angle)
    return points @ np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]]).T


def test_dem_walls_are_coarse_and_lie_on_the_tank_solids(thesis_case):
    """The DEM's mesh walls: baffles 4 x 12 triangles, impeller hub 24 x 4 + blades 4 x 12 +
    an open shaft 24 x 2 x 3 (3 bands: smallest angle >= 1 deg), 336 in all, a tenth or
    less of the CFD boundary's wall faces (5,281); every vertex on a solid of the tank; the
    chords sag at most
    0.047 d_p (hub, r = 11 mm) and 0.021 d_p (shaft, r = 5 mm) inside the round surfaces."""
    import json
    import math

    from stirtank_orchestrator.geometry.tank import TankGeometry

    case, spec, _ = thesis_case
    geo = TankGeometry.from_spec(spec)
    d_p, h = spec.particles.diameter, spec.tank.liquid_height
    assert sorted(p.name for p in (case / "meshes").iterdir()) == ["baffles.stl",
                                                                  "impeller.stl", "walls.json"]
    baffles = read_ascii_stl(case / "meshes" / "baffles.stl")
    imp = read_ascii_stl(case / "meshes" / "impeller.stl")
    assert (len(baffles), len(imp)) == (48, 96 + 48 + 144)
    from foamlib import FoamFile

    cfd = sum(d["nFaces"] for _, d in FoamFile(case / "constant/polyMesh/boundary")[None]
              if d["type"] == "wall")
    assert len(baffles) + len(imp) == 336 <= cfd / 10

    # baffles: each vertex is a corner of its box, z = 0 or H (the primitives close them)
    pts = baffles.reshape(-1, 3)
    corners = 0
    for k in range(4):
        local = _to_local(pts, 2 * math.pi * (k + 0.5) / 4)
        corners += (np.isclose(np.abs(local[:, 1]), 0.5 * spec.baffles.thickness, atol=1e-12)
                    & (np.isclose(local[:, 0], geo.baffle_inner)
                       | np.isclose(local[:, 0], geo.baffle_outer))
                    & (np.isclose(local[:, 2], 0.0) | np.isclose(local[:, 2], h)))
    assert np.all(corners == 1)  # on exactly one baffle
    bf = spec.baffles  # the numbers of the case file, not the geometry record's
    assert (geo.baffle_inner, geo.baffle_outer) == pytest.approx(
        (0.1255 - bf.wall_gap - bf.width, 0.1255 - bf.wall_gap), rel=1e-12)

    pts = imp.reshape(-1, 3)
    r, z = np.hypot(pts[:, 0], pts[:, 1]), pts[:, 2]
    hub_z = (geo.clearance - 0.5 * geo.hub_height, geo.hub_top)
    on_hub = ((np.isclose(r, 0.011) | np.isclose(r, 0.0))
              & (np.isclose(z, hub_z[0]) | np.isclose(z, hub_z[1])))
    on_shaft = np.isclose(r, 0.005) & (z > hub_z[1] - 1e-12) & (z < h + 1e-12)
    on_blade = np.zeros(len(pts), bool)
    b = geo.blade
    for k in range(4):
        local = _to_local(pts, 2 * math.pi * k / 4) - [0.0, 0.0, geo.clearance]
        c, s = math.cos(b.tilt), math.sin(b.tilt)
        y, zz = c * local[:, 1] + s * local[:, 2], -s * local[:, 1] + c * local[:, 2]
        on_blade |= ((np.isclose(local[:, 0], b.root) | np.isclose(local[:, 0], b.tip))
                     & np.isclose(np.abs(y), 0.5 * b.thickness)
                     & np.isclose(np.abs(zz), 0.5 * b.width))
    assert np.all(on_hub | on_shaft | on_blade)
    assert (on_shaft.sum(), on_blade.sum()) == (144 * 3, 48 * 3)
    assert r.max() < spec.mrf.radius
    # chord sag: the largest gap between an edge's midpoint and its round surface
    mids = 0.5 * (imp + np.roll(imp, 1, axis=1)).reshape(-1, 3)
    rm, zm = np.hypot(mids[:, 0], mids[:, 1]), mids[:, 2]
    side = (rm > 0.0105) & (rm < 0.011 + 1e-12) & (zm > hub_z[0]) & (zm < hub_z[1])
    assert (0.011 - rm[side].max()) == pytest.approx(0, abs=1e-12)
    assert (0.011 - rm[side].min()) / d_p == pytest.approx(0.011 * (1 - math.cos(
        math.pi / 24)) / d_p, rel=1e-6) == pytest.approx(0.0470, abs=1e-4)
    shaft = (rm > 0.0045) & (rm < 0.005 + 1e-12) & (zm > hub_z[1] + 1e-6)
    assert (0.005 - rm[shaft].min()) / d_p == pytest.approx(0.0214, abs=1e-4)

    script = (case / "in.liggghts").read_text()
    # the tube: the cylinder inscribed in the mesh's faceted wall (chords <= 0.2 d_p in)
    tube = json.loads((case / "meshes" / "walls.json").read_text())["tube_radius"]
    assert f"primitive type 1 zcylinder {tube!r} 0.0 0.0\n" in script
    assert 0.0 < spec.tank.radius - tube < 0.2 * d_p
    assert "primitive type 1 zplane 0.0\n" in script
    assert f"primitive type 1 zplane {h!r}\n" in script
    assert "meshes baffles impeller" in script and "tank.stl" not in script


def test_thesis_case_files_carry_the_thesis_numbers(thesis_case):
    """Done-when: omega 57.60 rad/s in MRFProperties, dt_DEM 2e-5 s, dt_CFD 1e-3 s and
    62,904 +- 2 % particles planned, read back from the written files."""
    import math
    import re

    from foamlib import FoamFile

    case, _, _ = thesis_case
    omega = FoamFile(case / "constant/MRFProperties")["MRF1"]["omega"]
    assert omega == pytest.approx(2 * math.pi * 550 / 60, abs=1e-6)
    assert round(omega, 2) == 57.60
    assert FoamFile(case / "constant/couplingProperties")["demTimeStep"] == 2e-5
    assert FoamFile(case / "system/controlDict")["deltaT"] == 1e-3
    coupling = (case / "constant" / "couplingProperties").read_text()
    n = sum(int(c) for c in re.findall(r"^\s+count\s+(\d+);", coupling, re.M))
    assert abs(n / 62_904 - 1) < 0.02
