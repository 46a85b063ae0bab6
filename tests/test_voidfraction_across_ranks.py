"""The divided void fraction of a bead cut by the ranks' boundary, from its definition.

A 3 x 3 x 6 box of 1 cm cells split at z = 3 cm into two ranks; two 2 mm beads at rest,
no gravity, in still water:
- A, centred 0.3 r above the plane (held by the upper rank);
- B, centred 0.8 r below it (held by the lower rank).

On one rank, each bead crosses one face plane and gives the spherical cap beyond it to
the cell across: h^2 (3 r - h) / (4 r^3) of its volume for a cap of height h, 0.28175
(h = 0.7 r) and 0.028 (h = 0.2 r).

On two ranks, a bead within its radius of a processor face is cut into the 19 points
of the 3-per-diameter lattice inside the sphere: layers of 5, 9 and 5 points at
z = -2/3, 0 and +2/3 r. The rank across gets each point beyond the face, so A puts 5/19
of its volume below the plane (its lowest layer) and B none above (its top layer lies
0.13 r below).

Tolerance: the beads feel no force, so they stay where they are to far below 1e-9 m
over the 2 coupling steps; the fields are written with 17 digits, so 1e-6 of a bead's
volume is a bound, not a fit.
"""

from dataclasses import replace
from math import pi

import pytest

from stirtank_orchestrator.ert.readers import foam_time_dirs, read_foam_field
from stirtank_orchestrator.liggghts.scripts import single_particles, write_box_script
from stirtank_orchestrator.openfoam.dictionaries import BOX_FACES, Patch, box_block_mesh
from stirtank_orchestrator.runner.local import run_solver, run_tool
from stirtank_orchestrator.verify.common import (
    SceneParameters,
    write_common_dicts,
    write_flow_fields,
)

pytestmark = [pytest.mark.solver]

P = SceneParameters(cell_size=0.01, end_time=0.002, g=0.0, void_fraction_model="divided")
CELLS = (3, 3, 6)
R = P.dp / 2
PLANE = 0.03
A = (0.015, 0.015, PLANE + 0.3 * R)
B = (0.005, 0.005, PLANE - 0.8 * R)


def _cell(i: int, j: int, k: int) -> int:
    """blockMesh's cell order: x fastest, then y, then z."""
    return i + CELLS[0] * (j + CELLS[1] * k)


def _cap(h: float) -> float:
    """The cap of height h beyond a plane, as a fraction of the sphere."""
    return h * h * (3 * R - h) / (4 * R**3)


def _solid_fractions(case, n_procs):
    """Each cell's solid volume in bead volumes, after 2 coupling steps on n_procs."""
    p = replace(P, n_procs=n_procs)
    hi = tuple(n * p.cell_size for n in CELLS)
    walls = [Patch("walls", "wall", "type noSlip;", "type zeroGradient;",
                   " ".join(BOX_FACES.values()))]
    box_block_mesh(case, (0.0, 0.0, 0.0), hi, CELLS, walls)
    write_common_dicts(case, p, write_every=2, force_models="")
    write_flow_fields(case, {"walls": "type noSlip;"}, {"walls": "type zeroGradient;"})
    write_box_script(case / "in.liggghts", (0.0, 0.0, 0.0), hi, periodic="",
                     dem_time_step=p.dt_dem, particles=single_particles([A, B], p.dp, p.rho_p),
                     contact=p.contact, gravity=(0, 0, 0), dump_every=10**6)
    run_tool(case, ["blockMesh"])
    run_solver(case, n_procs)
    if n_procs > 1:
        run_tool(case, ["reconstructPar", "-latestTime", "-fields", "(voidfraction)"])
    eps = read_foam_field(foam_time_dirs(case, "voidfraction")[-1] / "voidfraction")
    volume = p.cell_size**3
    return (1 - eps) * volume / (pi / 6 * p.dp**3)


def test_one_rank_gives_each_cap_to_the_cell_across(tmp_path):
    s = _solid_fractions(tmp_path, 1)
    assert s[_cell(1, 1, 2)] == pytest.approx(_cap(0.7 * R), abs=1e-6)
    assert s[_cell(1, 1, 3)] == pytest.approx(1 - _cap(0.7 * R), abs=1e-6)
    assert s[_cell(0, 0, 3)] == pytest.approx(_cap(0.2 * R), abs=1e-6)
    assert s[_cell(0, 0, 2)] == pytest.approx(1 - _cap(0.2 * R), abs=1e-6)
    assert s.sum() == pytest.approx(2, abs=1e-6)


def test_two_ranks_hand_the_lattice_points_beyond_the_plane_to_the_rank_across(tmp_path):
    s = _solid_fractions(tmp_path, 2)
    assert s[_cell(1, 1, 2)] == pytest.approx(5 / 19, abs=1e-6)
    assert s[_cell(1, 1, 3)] == pytest.approx(14 / 19, abs=1e-6)
    assert s[_cell(0, 0, 2)] == pytest.approx(1, abs=1e-6)
    assert s[_cell(0, 0, 3)] == pytest.approx(0, abs=1e-6)
    # nothing counted twice, nothing lost
    assert s.sum() == pytest.approx(2, abs=1e-6)
