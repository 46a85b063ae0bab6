"""The turbulent drag correction (``models.turbulent_drag = "Brucato"``): the drag law's K
times 1 + K_B (d_p/lambda)^3, lambda = (nu^3/epsilon)^(1/4) the Kolmogorov length in the
bead's cell (Brucato et al. 1998).

Why: in the stirred tank the beads are 10-50 Kolmogorov lengths across (epsilon ~0.1-1
m2/s3 where they are), and the RANS flow resolves none of the eddies that slow their
settling; the thesis's laws are measured in still liquid.

The solver scene is the ``settling`` verification column (one 2 mm bead, quiescent water,
Di Felice, the centre void fraction) with a dissipation rate prescribed uniform and held
fixed, so the bead's terminal slip has a closed form: (rho_p - rho_f) g V_p = F K_0(w) w.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scene_reuse import clear_results
from scipy.optimize import brentq

from stirtank_orchestrator.case.openfoam_files import model_coeffs
from stirtank_orchestrator.case.preflight import preflight
from stirtank_orchestrator.case_model import SpecError, from_preset, loads
from stirtank_orchestrator.openfoam.dictionaries import write_field
from stirtank_orchestrator.physics.drag import (
    brucato_factor,
    drag_coefficient,
    pinelli_factor,
)
from stirtank_orchestrator.runner.local import run_solver
from stirtank_orchestrator.verify import settling

EPSILON = 0.5  # m2/s3: the solids-weighted mean in the thesis run's suspension
K_B = 8.76e-5  # Khopkar et al. (2006)


def test_the_factor_is_one_plus_k_times_the_cubed_ratio_to_the_kolmogorov_length():
    nu, dp = 1.0e-6, 2.0e-3
    lam = (nu**3 / EPSILON) ** 0.25  # 3.76e-5 m
    assert lam == pytest.approx(3.7606e-5, rel=1e-4)
    assert brucato_factor(dp, nu, EPSILON, K_B) == pytest.approx(
        1 + K_B * (dp / lam) ** 3, rel=1e-12)
    assert brucato_factor(dp, nu, 0.0, K_B) == 1.0  # no turbulence, the law's own drag
    # the drag grows as epsilon^(3/4): a 16 times larger dissipation, 8 times the excess
    assert (brucato_factor(dp, nu, 16 * EPSILON, K_B) - 1) == pytest.approx(
        8 * (brucato_factor(dp, nu, EPSILON, K_B) - 1), rel=1e-12)


def test_pinelli_is_bounded_and_near_one_for_beads_no_larger_than_the_eddies():
    nu, dp = 1.0e-6, 2.0e-3
    lam = (nu**3 / EPSILON) ** 0.25
    by_hand = (0.4 * math.tanh(16 * lam / dp - 1) + 0.6) ** -2
    assert pinelli_factor(dp, nu, EPSILON) == pytest.approx(by_hand, rel=1e-12)
    assert 7.0 < by_hand < 8.0  # d/lambda = 53: most of the way to the bound
    # the bound (0.6 - 0.4 tanh 1)^-2 = 11.46 however fine the eddies
    bound = (0.6 - 0.4 * math.tanh(1.0)) ** -2
    assert pinelli_factor(dp, nu, 1e12) == pytest.approx(bound, rel=1e-3)  # 16 lambda/d 2.5e-4
    assert pinelli_factor(dp, nu, 1e12) < bound
    # a bead as small as the eddies (16 lambda/d = 16): the law's own drag to 1e-9
    assert pinelli_factor(lam, nu, EPSILON) == pytest.approx(
        (0.4 * math.tanh(15.0) + 0.6) ** -2, rel=1e-12)
    assert pinelli_factor(lam, nu, EPSILON) == pytest.approx(1.0, abs=1e-9)
    assert pinelli_factor(dp, nu, 0.0) == 1.0


def test_only_a_case_with_the_correction_writes_it_and_a_laminar_one_is_refused():
    spec = from_preset("thesis-550rpm")
    assert "turbulentDrag" not in model_coeffs(spec)  # the thesis's own drag
    on = spec.model_copy(update={"models": spec.models.model_copy(
        update={"turbulent_drag": "Brucato", "brucato_k": K_B})})
    text = model_coeffs(on)
    assert "turbulentDrag       Brucato;" in text and "K               8.76e-05;" in text
    pinelli = on.model_copy(update={"models": on.models.model_copy(
        update={"turbulent_drag": "Pinelli"})})
    text = model_coeffs(pinelli)
    assert "turbulentDrag       Pinelli;" in text and "Coeffs" not in text  # no coefficient
    laminar = on.model_copy(update={"models": on.models.model_copy(
        update={"turbulence": "laminar"})})
    refused = [i for i in preflight(laminar, need_solver=False)[0]
               if i.path == "models.turbulent_drag"]
    assert refused and "laminar" in refused[0].allowed


#: correction -> (its couplingProperties lines, its factor at EPSILON by hand)
CORRECTIONS = {
    "Brucato": (f"turbulentDrag Brucato;\nBrucatoCoeffs {{ K {K_B!r}; }}\n", 14.04),
    "Pinelli": ("turbulentDrag Pinelli;\n", 7.78),
}


def _factor(name: str, dp: float, nu: float) -> float:
    if name == "Brucato":
        return brucato_factor(dp, nu, EPSILON, K_B)
    return pinelli_factor(dp, nu, EPSILON)


@pytest.mark.slow
@pytest.mark.solver
@pytest.mark.parametrize("correction", sorted(CORRECTIONS))
def test_a_settling_bead_in_prescribed_turbulence_slips_at_the_corrected_terminal_speed(
        tmp_path, correction):
    case = tmp_path / "settling"
    params = settling.DEFAULTS
    settling.run(params, keep=case)  # lays the column out (the law's own drag)
    p = params.validated()
    clear_results(case)
    coupling = case / "constant" / "couplingProperties"
    lines, by_hand = CORRECTIONS[correction]
    coupling.write_text(coupling.read_text() + "\n" + lines + "forceLog 1;\n")
    write_field(case, "epsilon", "volScalarField", "[0 2 -3 0 0 0 0]", repr(EPSILON),
                {"walls": "type zeroGradient;"})

    run_solver(case)
    log = (case / "log.stirtankDemFoam").read_text()
    assert f"Selecting turbulent drag correction {correction}" in log
    assert "held fixed" in log  # laminar liquid: the prescribed epsilon
    rows = np.loadtxt(case / "postProcessing" / "particleForces.dat", comments="#")
    t, uf, v, drag = rows[:, 0], rows[:, 5:8], rows[:, 8:11], rows[:, 23:26]
    eps = 1.0 - math.pi * p.dp**3 / 6 / params.cell_size**3  # the bead alone in its cell
    factor = _factor(correction, p.dp, p.nu)
    assert factor == pytest.approx(by_hand, abs=0.01)  # lambda 37.7 um: d/lambda 53
    # every step: the law's K at the step's slip, times the factor. The log holds 12
    # significant digits: uf - v from two rounded velocities, so 1e-9 relative as in
    # tests/test_model_library.py (1e-18 N where all are ~0)
    slip = np.linalg.norm(uf - v, axis=1)
    k = np.array([factor * drag_coefficient(p.drag, eps, s, p.dp, p.rho_f, p.mu)
                  for s in slip])
    np.testing.assert_allclose(drag, k[:, None] * (uf - v), rtol=1e-9, atol=1e-18)

    # terminal motion: weight less buoyancy = F K_0(w) w; the bead's own reaction on its
    # cell's liquid leaves ~V_p / V_cell = 5e-4 of its weight (2e-3 allowed, as there)
    weight = (p.rho_p - p.rho_f) * math.pi * p.dp**3 / 6 * p.g
    w = brentq(lambda u: factor * drag_coefficient(p.drag, eps, u, p.dp, p.rho_f, p.mu) * u
               - weight, 1e-9, 10.0, xtol=1e-14)
    w_still = brentq(lambda u: drag_coefficient(p.drag, eps, u, p.dp, p.rho_f, p.mu) * u
                     - weight, 1e-9, 10.0, xtol=1e-14)
    assert w < 0.5 * w_still  # the correction matters at this dissipation
    terminal = t >= t[-1] - 0.1
    assert terminal.sum() >= 50
    measured = float(np.mean(uf[terminal, 2] - v[terminal, 2]))
    assert measured == pytest.approx(w, rel=2e-3)


@pytest.mark.parametrize(("value", "k"), [
    (None, 8.76e-5),  # the default: Khopkar et al. (2006)
    ('"Khopkar2006"', 8.76e-5),
    ('"Brucato1998"', 8.76e-4),  # Brucato et al.'s own fit, ten times larger
    ("3e-4", 3e-4),
])
def test_brucato_coefficient_is_named_by_its_source_or_given_as_a_number(value, k):
    line = "" if value is None else f"brucato_k = {value}\n"
    spec = loads(f'[models]\nturbulent_drag = "Brucato"\n{line}')
    assert spec.models.brucato_k_value == k
    assert f"K               {k!r};" in model_coeffs(spec)


@pytest.mark.parametrize("value", ['"Brucato"', "0.5", "-1e-5"])
def test_a_brucato_coefficient_out_of_range_or_unknown_is_refused_by_name(value):
    with pytest.raises(SpecError) as err:
        loads(f'[models]\nturbulent_drag = "Brucato"\nbrucato_k = {value}\n')
    text = str(err.value)
    assert "models.brucato_k" in text and "Brucato1998" in text
