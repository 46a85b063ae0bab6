"""A bead whose centre lies just outside the fluid, within its radius of a wall, is
held by exactly one cell: the one behind the nearest wall face.

Why: in the thesis tank the DEM blades rotate while the MRF mesh's blades stay put, so
beads cross the frozen blades' 2 mm solid. A centre 9 um inside a blade, over the shared
edge of two long coplanar triangles, was counted lost (two bead-steps in the second segment of
a thesis run): the old test judged the offset from the face centre against
sqrt(area) + r instead of the distance to the face itself.

The scene is the real solver on an L-shaped blockMesh box whose re-entrant wall has
1 mm x 10 mm faces. One bead (d = 1 mm) sits 10 um beyond that wall, over a vertex
shared by four faces: 5.02 mm from each face centre against sqrt(area) + r = 3.66 mm,
so the old test rejected every candidate, though the bead is 10 um from the wall. The
fluid is at rest and there is no gravity, so the bead stays there for every step. At
np 2 the decomposition plane passes through the bead: faces on both ranks are equally
near, and only one may take it.
"""

from __future__ import annotations

import math
import re
import shutil
from pathlib import Path

import numpy as np
import pytest
from foamlib import FoamFieldFile

from stirtank_orchestrator.runner.local import run_solver, run_tool
from stirtank_orchestrator.verify import hindered_settling

pytestmark = [pytest.mark.slow, pytest.mark.solver]

MM = 1e-3
CELL_VOLUME = (1 * MM) * (2 * MM) * (10 * MM)  # every cell of the L-shaped mesh
BEAD_RADIUS = 0.5 * MM
BEAD = (15 * MM, 10 * MM + 1e-5, 10 * MM)  # over the vertex (15, 10, 10) mm, outside
STEPS = 3

# Three blocks: A1 x 0..10, y 0..10; A2 x 10..20, y 0..10; B x 0..10, y 10..20 (mm),
# all z 0..20; the corner x > 10, y > 10 is solid
L_SHAPE = """FoamFile { version 2.0; format ascii; class dictionary; object blockMeshDict; }
scale 0.001;
vertices
(
    (0 0 0) (10 0 0) (20 0 0) (0 10 0) (10 10 0) (20 10 0) (0 20 0) (10 20 0)
    (0 0 20) (10 0 20) (20 0 20) (0 10 20) (10 10 20) (20 10 20) (0 20 20) (10 20 20)
);
blocks
(
    hex (0 1 4 3 8 9 12 11) (10 5 2) simpleGrading (1 1 1)
    hex (1 2 5 4 9 10 13 12) (10 5 2) simpleGrading (1 1 1)
    hex (3 4 7 6 11 12 15 14) (10 5 2) simpleGrading (1 1 1)
);
defaultPatch { name walls; type wall; }
boundary ();
"""

SCRIPT = f"""atom_style      granular
atom_modify     map array
communicate     single vel yes
boundary        f f f
newton          off
units           si
processors      * * *
region          domain block 0.0 0.02 0.0 0.02 0.0 0.02 units box
create_box      1 domain
neighbor        0.0005 bin
neigh_modify    delay 0
fix m1 all property/global youngsModulus peratomtype 10000000.0
fix m2 all property/global poissonsRatio peratomtype 0.25
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.9
fix m4 all property/global coefficientFriction peratomtypepair 1 0.3
pair_style      gran model hertz tangential history
pair_coeff      * *
timestep        2e-05
create_atoms    1 single {BEAD[0]!r} {BEAD[1]!r} {BEAD[2]!r} units box
set             atom 1 diameter {2 * BEAD_RADIUS!r} density 2500.0
fix cfd all couple/cfd couple_every 1 mpi
fix cfd2 all couple/cfd/force
fix integr all nve/sphere
"""


def _bead_beyond_a_wall(tmp_path: Path, n_procs: int) -> Path:
    case = tmp_path / "wall"
    params = hindered_settling.DEFAULTS.with_overrides({"end_time": "0.001"})
    hindered_settling.run(params, keep=case)  # writes a coupled case to start from
    for d in list(case.iterdir()):
        if d.name not in ("system", "constant", "0"):
            shutil.rmtree(d) if d.is_dir() else d.unlink()
    shutil.rmtree(case / "constant" / "polyMesh")
    (case / "system" / "blockMeshDict").write_text(L_SHAPE)
    (case / "in.liggghts").write_text(SCRIPT)
    (case / "DEM" / "post").mkdir(parents=True)
    for name, bc in (("U", "noSlip"), ("p", "zeroGradient")):
        field = case / "0" / name
        text = field.read_text()
        head = text[: text.index("boundaryField")]
        field.write_text(head + f'boundaryField\n{{\n    ".*"\n    {{\n        type {bc};\n'
                         "    }\n}\n")
    control = case / "system" / "controlDict"
    text = control.read_text()
    text = re.sub(r"endTime\s+[^;]+;", f"endTime {STEPS * 1e-3!r};", text, count=1)
    text = re.sub(r"writeInterval\s+[^;]+;", f"writeInterval {STEPS};", text)
    control.write_text(text)
    decompose = case / "system" / "decomposeParDict"
    text = decompose.read_text()
    text = re.sub(r"numberOfSubdomains\s+\d+;", f"numberOfSubdomains {n_procs};", text)
    # split at z = 10 mm, the height of the bead's centre
    text = re.sub(r"n\s+\([^)]*\);", f"n (1 1 {n_procs});", text)
    decompose.write_text(text)
    run_tool(case, ["blockMesh"])
    run_solver(case, n_procs)
    return case


def _solid_fraction(case: Path, time: str) -> np.ndarray:
    solid = []
    for part in sorted(case.glob("processor*")) or [case]:
        eps = np.asarray(FoamFieldFile(part / time / "voidfraction").internal_field)
        if eps.ndim == 0:  # a rank whose cells hold no solid writes "uniform 1"
            note = (part / "constant" / "polyMesh" / "owner").read_text()
            n_cells = int(re.search(r"nCells:\s*(\d+)", note).group(1))
            eps = np.full(n_cells, float(eps))
        solid.append(1 - eps)
    return np.concatenate(solid)


@pytest.mark.parametrize("n_procs", [1, 2])
def test_a_bead_just_beyond_a_wall_is_held_once_by_the_wall_cell(tmp_path, n_procs):
    case = _bead_beyond_a_wall(tmp_path, n_procs)
    lines = (case / "postProcessing" / "coupling.dat").read_text().splitlines()
    rows = np.array([[float(v) for v in ln.split()] for ln in lines if not ln.startswith("#")])
    assert len(rows) == STEPS
    assert (rows[:, 1] == 1).all()  # one bead in the box
    assert (rows[:, 2] == 0).all()  # none lost
    solid = _solid_fraction(case, f"{STEPS * 1e-3:g}")
    assert solid.size == 300
    # the centre model puts the whole bead in one cell: 1 - eps = V_p / V_cell there,
    # zero elsewhere (written with 17 digits: the ratio within 1e-15 relative)
    held = np.flatnonzero(solid > 0)
    assert held.size == 1
    expected = 4 / 3 * math.pi * BEAD_RADIUS**3 / CELL_VOLUME
    assert solid[held[0]] == pytest.approx(expected, rel=1e-12)
