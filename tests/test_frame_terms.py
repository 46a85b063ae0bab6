"""The coupling's terms in an MRF zone, against fields known exactly.

In an MRF zone the solver's U is the absolute velocity of a flow held steady in the
rotating frame and its fluxes are relative, phi = eps_f (U - Omega x r).S. Two terms the
beads and the continuity equation need then differ from their lab-frame form
(``couplingFields.H``, ``voidfractionFrameRate.H``):

- the material derivative the virtual mass reads, DU/Dt = dU/dt|rot + Omega x U +
  ((U - Omega x r).grad) U;
- continuity, d(eps)/dt|lab + (Omega x r).grad(eps) + div(phi) = 0, and with it the
  conservative momentum equation's -U (Omega x r).grad(eps).

The scenes: a closed box of 6^3 cubes, every cell in one MRF zone turning about z through
the box's axis, its walls at rest, water, no gravity, beads frozen (no integrator).
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from stirtank_orchestrator.ert.readers import foam_time_dirs, read_foam_field
from stirtank_orchestrator.liggghts.scripts import write_box_script
from stirtank_orchestrator.openfoam.dictionaries import (
    BOX_FACES,
    Patch,
    box_block_mesh,
    write_dict,
)
from stirtank_orchestrator.runner.local import run_solver, run_tool
from stirtank_orchestrator.verify.common import (
    SceneParameters,
    write_common_dicts,
    write_flow_fields,
)
from stirtank_orchestrator.verify.saffman import column, read_force_log

N = 6  # cells per side
H = 0.01  # cell edge [m]
LO = (-N * H / 2, -N * H / 2, 0.0)
HI = (N * H / 2, N * H / 2, N * H)
OMEGA = np.array([0.0, 0.0, 2.0])  # rad/s about +z through (0, 0, 0)
CVM = 0.5  # a fixed coefficient: the virtual mass force is then Cvm V rho_f (DU/Dt - dv/dt)
PARAMS = SceneParameters(cell_size=H, g=0.0, dt_cfd=1e-3, dt_dem=2e-5)


def cell_centres() -> np.ndarray:
    """Cell centres in blockMesh's order (x fastest, z slowest)."""
    k, j, i = np.meshgrid(range(N), range(N), range(N), indexing="ij")
    idx = np.stack([i.ravel(), j.ravel(), k.ravel()], axis=1)
    return np.asarray(LO) + (idx + 0.5) * H


def _write_u(case: Path, u: np.ndarray) -> None:
    path = case / "0" / "U"
    rows = "\n".join(f"({float(a)!r} {float(b)!r} {float(c)!r})" for a, b, c in u)
    path.write_text(path.read_text().replace(
        "internalField   uniform (0 0 0);",
        f"internalField   nonuniform List<vector> {len(u)}\n(\n{rows}\n);"))


def run_mrf_box(case: Path, *, u0: np.ndarray, beads: list[tuple[float, float, float]],
                steps: int, force_models: str = "", coeffs: str = "") -> None:
    """Write and run the MRF box: every cell in the zone ``rotor``, the walls at rest, the
    beads frozen where they are set."""
    p = replace(PARAMS, end_time=steps * PARAMS.dt_cfd)
    patches = [Patch("walls", "wall", "type noSlip;", "type zeroGradient;",
                     " ".join(BOX_FACES.values()))]
    box_block_mesh(case, LO, HI, (N, N, N), patches)
    mesh_dict = case / "system" / "blockMeshDict"
    mesh_dict.write_text(mesh_dict.read_text().replace(
        "hex (0 1 2 3 4 5 6 7) (", "hex (0 1 2 3 4 5 6 7) rotor ("))
    write_common_dicts(case, p, write_every=10**9, force_models=force_models,
                       extra_coupling=f"forceLog {len(beads)};\n" + coeffs)
    write_dict(case, "constant/MRFProperties", zone_name="MRF1", cell_zone="rotor",
               non_rotating_patches="walls", origin="0 0 0",
               axis="0 0 1", omega=float(OMEGA[2]))
    write_flow_fields(case, {"walls": "type noSlip;"}, {"walls": "type zeroGradient;"})
    _write_u(case, u0)
    lines = [f"create_atoms 1 single {float(x)!r} {float(y)!r} {float(z)!r} units box"
             for x, y, z in beads]
    lines.append(f"set group all diameter {p.dp!r} density {p.rho_p!r}")
    lines.append("velocity all set 0 0 0 units box")
    write_box_script(case / "in.liggghts", LO, HI, periodic="", dem_time_step=p.dt_dem,
                     particles="\n".join(lines), contact=p.contact, gravity=(0, 0, 0),
                     dump_every=p.dem_steps * 10, integrate=False)
    run_tool(case, ["blockMesh"])
    run_solver(case, p.n_procs)


def final_u(case: Path) -> np.ndarray:
    return read_foam_field(foam_time_dirs(case, "U")[-1] / "U", n_cells=N**3)


def interior(centres: np.ndarray, layers: int) -> np.ndarray:
    """Cells at least ``layers`` cells from every wall."""
    lo = np.asarray(LO) + layers * H
    hi = np.asarray(HI) - layers * H
    return np.all((centres > lo) & (centres < hi), axis=1)


@pytest.mark.slow
@pytest.mark.solver
def test_virtual_mass_reads_the_lab_frame_material_derivative_in_an_mrf_zone(tmp_path):
    # U = Omega x r + W is steady in the rotating frame: its relative velocity is the
    # uniform W, so DU/Dt = Omega x U + (W.grad) U = Omega x (Omega x r) + 2 Omega x W.
    # The lab-frame (U.grad) U alone gives Omega x (Omega x r) + Omega x W: Omega x W short.
    # U is linear, so on these cubes Gauss gradients are exact in every cell not touching
    # a wall, and a bead at a cell centre sees the exact value there: round-off only
    w = np.array([0.05, 0.0, 0.02])
    c = cell_centres()
    u0 = np.cross(OMEGA, c) + w
    beads = [tuple(x) for x in c[interior(c, 1)][::5]]
    case = tmp_path / "dudt"
    run_mrf_box(case, u0=u0, beads=beads, steps=1, force_models="virtualMass",
                coeffs=f"virtualMassCoeffs {{ Cvm {CVM!r}; }}\n")
    names, rows = read_force_log(case)
    vp = math.pi * PARAMS.dp**3 / 6
    missing = np.cross(OMEGA, w)  # what the lab-frame form leaves out
    centripetal = np.cross(OMEGA, np.cross(OMEGA, beads[0]))
    assert np.linalg.norm(missing) > 0.5 * np.linalg.norm(centripetal)
    for n, x in enumerate(beads, start=1):
        dudt = np.cross(OMEGA, np.cross(OMEGA, x)) + 2 * np.cross(OMEGA, w)
        got = column(names, rows, n, "virtualMass") / (CVM * vp * PARAMS.rho_f)
        # |DU/Dt| ~ 0.2 m/s^2 here; the force log prints 17 significant digits
        np.testing.assert_allclose(got, dudt, rtol=0, atol=1e-9)


@pytest.mark.slow
@pytest.mark.solver
def test_beads_at_rest_in_a_turning_zone_leave_liquid_at_rest_at_rest(tmp_path):
    # Liquid at rest in the lab and beads frozen in a lopsided cluster: nothing moves, and
    # nothing should. The lab's d(eps)/dt is zero, the relative flux -eps_f (Omega x r).S
    # has divergence -(Omega x r).grad(eps), and without the frame rate continuity makes
    # that a volume source that sets the liquid moving
    c = cell_centres()
    cluster = c[interior(c, 1) & (c[:, 0] > 0) & (c[:, 1] > 0)]
    beads = [tuple(x + d) for x in cluster
             for d in ((-0.002, -0.002, 0.0), (0.002, 0.002, 0.0), (0.002, -0.002, 0.002))]
    case = tmp_path / "static"
    steps = 10
    run_mrf_box(case, u0=np.zeros((N**3, 3)), beads=beads, steps=steps)
    u = final_u(case)
    eps = read_foam_field(foam_time_dirs(case, "voidfraction")[-1] / "voidfraction",
                          n_cells=N**3)
    # the source the lab-frame form would make: |(Omega x r).grad eps| ~ Omega r d(eps)/h,
    # which moves the liquid by about that times h within a step
    assert 1 - eps.min() > 0.01  # the cluster's void fraction dips by over 1 %
    spurious = float(OMEGA[2]) * (N * H / 2) * (1 - eps.min())
    # the pressure solve's tolerance (1e-8 on the residual) bounds what is left
    assert float(np.abs(u).max()) < 1e-4 * spurious
