"""The parametric tank: OCC volume = the analytic liquid volume; the coarse gmsh mesh is
the thesis's 45,238-cell mesh within 10 % and passes checkMesh; STL walls match it."""

import shutil

import numpy as np
import pytest

from stirtank_orchestrator.geometry.stl import read_ascii_stl, write_ascii_stl
from stirtank_orchestrator.mesh.foam_mesh import parse_check_mesh
from stirtank_orchestrator.spec import from_preset, plan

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


def test_stl_walls_lie_on_the_tank(thesis_case):
    case, spec, _ = thesis_case
    tank = read_ascii_stl(case / "meshes" / "tank.stl").reshape(-1, 3)
    r = np.hypot(tank[:, 0], tank[:, 1])
    on_wall = np.isclose(r, spec.tank.radius, rtol=1e-6) | np.isclose(tank[:, 2], 0.0)
    assert on_wall.all()
    imp = read_ascii_stl(case / "meshes" / "impeller.stl").reshape(-1, 3)
    assert np.hypot(imp[:, 0], imp[:, 1]).max() < spec.mrf.radius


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
    n = int(re.search(r"nparticles (\d+) ", (case / "in.liggghts").read_text()).group(1))
    assert abs(n / 62_904 - 1) < 0.02
