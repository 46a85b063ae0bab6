"""Per-bead state follows its particle across ranks (np 1 = np 2): Basset's history, and
the last step's velocity that virtual mass reads for dv/dt (a LIGGGHTS per-atom property
that moves with the atom); Basset's history goes away when the bead leaves."""

from dataclasses import replace

import numpy as np
import pytest

from stirtank_orchestrator.liggghts.scripts import single_particles, write_box_script
from stirtank_orchestrator.openfoam.dictionaries import BOX_FACES, Patch, box_block_mesh
from stirtank_orchestrator.runner.local import run_solver, run_tool
from stirtank_orchestrator.verify.common import (
    SceneParameters,
    write_common_dicts,
    write_flow_fields,
)
from stirtank_orchestrator.verify.saffman import read_force_log

pytestmark = [pytest.mark.solver]

P = SceneParameters(cell_size=0.01, end_time=0.2)
CELLS = (3, 3, 6)


def _settle(case, n_procs, forces="pressureGradient Basset", column="Bassetz"):
    p = replace(P, n_procs=n_procs)
    hi = tuple(n * p.cell_size for n in CELLS)
    walls = [Patch("walls", "wall", "type noSlip;", "type zeroGradient;",
                   " ".join(BOX_FACES.values()))]
    box_block_mesh(case, (0.0, 0.0, 0.0), hi, CELLS, walls)
    write_common_dicts(case, p, write_every=10**9, force_models=forces,
                       extra_coupling="forceLog 1;\n")
    write_flow_fields(case, {"walls": "type noSlip;"}, {"walls": "type zeroGradient;"})
    write_box_script(case / "in.liggghts", (0.0, 0.0, 0.0), hi, periodic="",
                     dem_time_step=p.dt_dem,
                     particles=single_particles([(0.015, 0.015, 0.055)], p.dp, p.rho_p),
                     contact=p.contact, gravity=(0, 0, -p.g), dump_every=10**6)
    run_tool(case, ["blockMesh"])
    run_solver(case, n_procs)
    names, rows = read_force_log(case)
    i, z = names.index(column), names.index("z")
    return rows[:, z], rows[:, i]


def test_basset_history_is_the_same_on_one_and_two_ranks(tmp_path):
    z1, f1 = _settle(tmp_path / "np1", 1)
    z2, f2 = _settle(tmp_path / "np2", 2)
    # the bead starts in the upper rank's half (z > 3 cm) and ends in the lower one
    assert z1[0] > 0.035 and z1[-1] < 0.025
    assert len(f1) == len(f2) == 200
    # the force is real (settling from rest: it peaks near 1.5e-5 N) and the same on both
    assert np.abs(f1).max() > 5e-6
    assert np.abs(f1 - f2).max() <= 1e-5 * np.abs(f1).max()


def test_virtual_mass_acceleration_is_the_same_on_one_and_two_ranks(tmp_path):
    """The bead crosses from the upper rank's half to the lower one while it speeds up:
    its dv/dt (from the velocity a coupling step ago) must not restart there."""
    vm = {"forces": "pressureGradient virtualMass", "column": "virtualMassz"}
    z1, f1 = _settle(tmp_path / "np1", 1, **vm)
    z2, f2 = _settle(tmp_path / "np2", 2, **vm)
    assert z1[0] > 0.035 and z1[-1] < 0.025
    assert len(f1) == len(f2) == 200
    # C_m rho_f V_p dv/dt at the start of the fall (dv/dt ~ g/2 for glass in water):
    # ~1e-5 N, nonzero on every step after the first
    assert np.abs(f1).max() > 2e-6
    assert np.all(np.abs(f2[1:]) > 0)
    # the same force on both (round-off of the two-rank sums aside)
    assert np.abs(f1 - f2).max() <= 1e-5 * np.abs(f1).max()


def test_basset_history_dropped_when_the_particle_leaves(tmp_path):
    # the bead falls out through an open bottom: LIGGGHTS deletes it, its history goes
    p = replace(P, end_time=0.4)
    hi = tuple(n * p.cell_size for n in CELLS)
    patches = [Patch("walls", "wall", "type noSlip;", "type zeroGradient;",
                     " ".join(BOX_FACES.values()))]
    box_block_mesh(tmp_path, (0.0, 0.0, 0.0), hi, CELLS, patches)
    write_common_dicts(tmp_path, p, write_every=100, force_models="pressureGradient Basset",
                       checks={"max_lost_particles": 1})
    write_flow_fields(tmp_path, {"walls": "type noSlip;"}, {"walls": "type zeroGradient;"})
    particles = (single_particles([(0.015, 0.015, 0.055)], p.dp, p.rho_p)
                 + "\nunfix wallzlo\nthermo_modify lost ignore")
    write_box_script(tmp_path / "in.liggghts", (0.0, 0.0, 0.0), hi, periodic="",
                     dem_time_step=p.dt_dem, particles=particles, contact=p.contact,
                     gravity=(0, 0, -p.g), dump_every=10**6)
    run_tool(tmp_path, ["blockMesh"])
    run_solver(tmp_path, 1)
    counts = {f.name: int(f.read_text().splitlines()[1])
              for f in (tmp_path / "DEM" / "restart").glob("basset.*")}
    assert counts["basset.0.1"] == 1
    assert counts["basset.0.4"] == 0
