"""Implicit virtual mass (``models.virtual_mass_form = "implicit"``): each bead moves with
its added mass, (m + m_a) dv/dt = K (U - v) + F + m_a DU/Dt + m g + C, and the liquid
takes the added mass's dU/dt on its diagonal (``cloud/addedMassCoupling.H``).

Why: on the thesis tank the explicit form (dv/dt and DU/Dt lagged one coupling step)
diverged once a turbulent drag correction made the drag stiff (Brucato in 25 steps,
Pinelli in 482). The solver scenes here check that the implicit form is the same physics:
the accelerating-duct bead of ``stirtank verify virtual-mass`` against its ODE, and one
bead settling from rest against (m + m_a) dv/dt = (m - m_f) g - K v, then resting on the
floor, where the liquid must push it with its buoyancy alone.
"""

from __future__ import annotations

import math
import re
from dataclasses import replace

import numpy as np
import pytest
from scene_reuse import clear_results

from stirtank_orchestrator.case.openfoam_files import model_coeffs
from stirtank_orchestrator.case.preflight import preflight
from stirtank_orchestrator.case_model import from_preset
from stirtank_orchestrator.ert.readers import foam_time_dirs, read_foam_field
from stirtank_orchestrator.liggghts.scripts import packed_particles, write_box_script
from stirtank_orchestrator.openfoam.dictionaries import BOX_FACES, Patch, box_block_mesh
from stirtank_orchestrator.physics.references import settling_history
from stirtank_orchestrator.runner.local import run_solver, run_tool
from stirtank_orchestrator.verify import settling, virtual_mass
from stirtank_orchestrator.verify.basset import read_force_log
from stirtank_orchestrator.verify.common import (
    SceneParameters,
    write_common_dicts,
    write_flow_fields,
)
from stirtank_orchestrator.verify.saffman import column

CVM = 0.5  # a fixed coefficient, so the reference ODE is linear in the added mass


def _models(spec, **update):
    return spec.model_copy(update={"models": spec.models.model_copy(update=update)})


def test_only_the_implicit_form_writes_its_switch_and_turbulent_drag_needs_it():
    spec = from_preset("thesis-550rpm")
    assert spec.models.virtual_mass and spec.models.virtual_mass_form == "explicit"
    assert "virtualMassCoeffs" not in model_coeffs(spec)  # the thesis's own form
    implicit = _models(spec, virtual_mass_form="implicit")
    text = model_coeffs(implicit)
    assert "implicit        true;" in text
    assert f"particleDensity     {spec.particles.density!r};" in text
    assert "virtualMassCoeffs" not in model_coeffs(_models(implicit, virtual_mass=False))

    def refusals(s):
        return [i for i in preflight(s, need_solver=False)[0]
                if i.path == "models.virtual_mass_form"]

    assert not refusals(spec)
    stiff = _models(spec, turbulent_drag="Pinelli")
    refused = refusals(stiff)
    assert refused and "'implicit'" in refused[0].allowed
    assert not refusals(_models(stiff, virtual_mass_form="implicit"))
    assert not refusals(_models(stiff, virtual_mass=False))


def _implicit(case, *, cvm: float | None, rho_p: float, force_models: str | None = None,
              end_time: float | None = None) -> None:
    """Switch a laid-out scene to the implicit form and drop its earlier results."""
    clear_results(case)
    coupling = case / "constant" / "couplingProperties"
    text = coupling.read_text()
    if force_models is not None:
        text = re.sub(r"forceModels\s*\([^)]*\);", f"forceModels ({force_models});", text)
    fixed = "" if cvm is None else f" Cvm {cvm!r};"
    text += f"\nvirtualMassCoeffs {{ implicit true;{fixed} }}\nparticleDensity {rho_p!r};\n"
    if "forceLog" not in text:
        text += "forceLog 1;\n"
    coupling.write_text(text)
    if end_time is not None:
        control = case / "system" / "controlDict"
        control.write_text(re.sub(r"endTime\s+[^;]+;", f"endTime         {end_time!r};",
                                  control.read_text()))


@pytest.mark.slow
@pytest.mark.solver
def test_in_an_accelerating_liquid_the_implicit_form_follows_the_virtual_mass_ode(tmp_path):
    case = tmp_path / "duct"
    params = virtual_mass.DEFAULTS
    explicit = virtual_mass.run(params, keep=case)
    p = params.validated()
    _implicit(case, cvm=None, rho_p=p.rho_p)
    run_solver(case)
    names, rows = read_force_log(case)
    v = float(column(names, rows, 1, "v")[0])
    ode = explicit.reference["final_velocity"]
    no_vm = explicit.reference["final_velocity_without_vm"]
    # the scene's own target (2 %) against the same ODE, and far nearer to it than to the
    # ODE without virtual mass (their gap is 9 % of the velocity here)
    assert abs(no_vm - ode) > 0.05 * abs(ode)
    assert v == pytest.approx(ode, rel=virtual_mass.TARGET)
    assert abs(v - ode) < 0.25 * abs(v - no_vm)
    # both forms are first order in the coupling step about the same ODE
    assert v == pytest.approx(explicit.measured["final_velocity"], rel=virtual_mass.TARGET)


@pytest.mark.slow
@pytest.mark.solver
# 0.49, 0.5 and 0.53 landed into a lasting hop when the rest force came from the last step
# alone (addedMassCoupling.H); every coefficient must come to rest
@pytest.mark.parametrize("cvm", [CVM, 0.49, 0.53, 0.6])
def test_a_bead_settles_from_rest_with_its_added_mass_and_rests_on_the_floor_at_buoyancy(
        tmp_path, cvm):
    case = tmp_path / "settling"
    params = replace(settling.DEFAULTS, implicit_particle_drag=True)
    laid = settling.run(params, keep=case)
    p = params.validated()
    # long enough to land (the rest of the drop at terminal speed), bounce out and lie
    # still for 0.1 s
    drop = laid.measured["final_height"] / laid.reference["terminal_velocity"]
    end = round(laid.parameters["end_time"] + drop + 0.4, 3)
    _implicit(case, cvm=cvm, rho_p=p.rho_p, force_models="pressureGradient virtualMass",
              end_time=end)
    run_solver(case)
    rows = np.loadtxt(case / "postProcessing" / "particleForces.dat", comments="#")
    t, z, vz = rows[:, 0], rows[:, 4], -rows[:, 10]
    eps = laid.voidfraction["seen_by_particle"]
    vp = math.pi * p.dp**3 / 6

    # the fall: the added-mass ODE (m + Cvm m_f), the same terminal speed as without it.
    # The solver runs the DEM before its first exchange, so the bead falls freely for one
    # coupling step (v = g dt at the first log): both ODEs start from that state
    falling = t <= 0.25
    first = (float(t[0]), float(vz[0]))
    assert first[1] == pytest.approx(p.g * p.dt_cfd, rel=1e-6)
    ode = settling_history(p.drag, eps, p.dp, p.rho_p, p.rho_f, p.mu, t[falling], p.g,
                           cvm=cvm, start=first)
    no_vm = settling_history(p.drag, eps, p.dp, p.rho_p, p.rho_f, p.mu, t[falling], p.g,
                             start=first)
    early = (t[falling] >= 0.005) & (t[falling] <= 0.05)
    # the added mass slows the start by 9-15 % here (measured: the solver within 0.25 % of
    # the ODE); the bead's own wake in its cell (V_p / V_cell = 5e-4) and the nonlinear
    # drag taken at the slip of the step's start (dt / 2 tau ~ 1 %, times d ln K / d ln w
    # ~ 0.5) allow 0.5 %
    gap = np.abs(no_vm[early] - ode[early]) / ode[early]
    assert gap.min() > 0.08
    np.testing.assert_allclose(vz[falling][early], ode[early], rtol=0.005)
    assert np.all(np.abs(vz[falling][early] - ode[early]) < 0.1 * np.abs(
        vz[falling][early] - no_vm[early]))
    u_t = laid.reference["terminal_velocity"]
    terminal = (t > 0.2) & (t < 0.3)
    assert float(np.mean(vz[terminal])) == pytest.approx(u_t, rel=0.01)

    # on the floor: at rest, the liquid's force on the bead is its buoyancy alone; a form
    # that gave the added mass the bead's weight but not the floor's push would report
    # s X - (1 - s) m g = -2.2e-5 N instead of +4.1e-5 N
    coupling = np.loadtxt(case / "postProcessing" / "coupling.dat", comments="#")
    assert z[-1] < p.dp  # it landed
    resting = (t >= t[-1] - 0.1)
    assert np.all(np.abs(vz[resting]) < 1e-4)
    buoyancy = p.rho_f * vp * p.g
    fz = coupling[coupling[:, 0] >= t[-1] - 0.1, 8]
    np.testing.assert_allclose(fz, buoyancy, rtol=1e-3)


def _bed_at_rest(case, p, *, implicit: bool) -> tuple[np.ndarray, float]:
    """A closed box of still water over a bed of frozen beads (at rest, as on a floor), in
    model A with the pressure gradient and the virtual mass; the final kinematic pressure
    of each horizontal layer of cells and the bed's solid volume back."""
    cells = (3, 3, 6)
    h = p.cell_size
    hi = tuple(n * h for n in cells)
    patches = [Patch("walls", "wall", "type noSlip;", "type zeroGradient;",
                     " ".join(BOX_FACES.values()))]
    box_block_mesh(case, (0.0, 0.0, 0.0), hi, cells, patches)
    coeffs = (f"virtualMassCoeffs {{ implicit true; Cvm {CVM!r}; }}\n"
              f"particleDensity {p.rho_p!r};\n" if implicit
              else f"virtualMassCoeffs {{ Cvm {CVM!r}; }}\n")
    write_common_dicts(case, p, write_every=10**9, force_models="pressureGradient virtualMass",
                       extra_coupling=coeffs)
    write_flow_fields(case, {"walls": "type noSlip;"}, {"walls": "type zeroGradient;"})
    top = 2 * h - p.dp  # the bed fills the two lowest layers of cells
    particles = packed_particles((p.dp / 2,) * 2 + (p.dp / 2,),
                                 (hi[0] - p.dp / 2, hi[1] - p.dp / 2, top), p.dp, p.rho_p,
                                 p.particles)
    write_box_script(case / "in.liggghts", (0.0, 0.0, 0.0), hi, periodic="",
                     dem_time_step=p.dt_dem, particles=particles, contact=p.contact,
                     gravity=(0, 0, -p.g), dump_every=p.dem_steps * 10, integrate=False)
    run_tool(case, ["blockMesh"])
    run_solver(case)
    last = foam_time_dirs(case, "p")[-1]
    pressure = read_foam_field(last / "p", n_cells=int(np.prod(cells)))
    layers = pressure.reshape(cells[2], -1).mean(axis=1)
    return layers, p.particles * math.pi * p.dp**3 / 6


@pytest.mark.slow
@pytest.mark.solver
@pytest.mark.parametrize("implicit", [False, True], ids=["explicit", "implicit"])
def test_a_bed_at_rest_in_still_liquid_gives_the_liquid_no_body_force(tmp_path, implicit):
    # Model A: the liquid carries its share of the pressure gradient itself (-eps grad p)
    # and reacts to every other force on the beads. On beads at rest in still liquid the
    # only force is that pressure gradient (their buoyancy), so the liquid gets nothing and
    # stays hydrostatic: p (the head removed) is the same at the floor and at the top.
    # A liquid pushed by a force F per unit area would carry it on its floor as a
    # pressure step F / rho; the reaction once given to the implicit form, (1 - s) times
    # the buoyancy per bead (s = m / (m + m_a)), makes that 17 % of the bed's buoyant
    # weight per unit area
    p = replace(SceneParameters(cell_size=0.01, end_time=0.02), particles=400)
    layers, solid = _bed_at_rest(tmp_path / "bed", p, implicit=implicit)
    area = (3 * p.cell_size) ** 2
    buoyant = solid * p.g / area  # the bed's buoyant weight per area, over rho_f [m2/s2]
    step = float(layers[0] - layers[-1])
    m, ma = p.rho_p, CVM * p.rho_f  # per unit volume
    assert (1 - m / (m + ma)) * buoyant > 0.1 * buoyant  # what the old reaction made
    # the explicit form leaves round-off; the implicit one's first step takes a bead seen
    # for the first time to weigh m g on the liquid (its rest force is not known yet), and
    # the flow that kick leaves in the box moves the layers' pressure by up to 0.08 % of
    # the buoyant weight (measured); 1 % keeps that apart from the old reaction's 17 %
    assert abs(step) < 0.01 * buoyant
