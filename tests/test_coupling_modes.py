"""The one-cell linear model of the coupling sequence (``physics.coupling_modes``): why the
explicit virtual mass grows in dense, stiff cells and the implicit form does not.

Checks from the definitions: the mixture's momentum is a neutral mode (an eigenvalue 1);
with the drag gone (tau -> infinity) the explicit form's increments obey a_n+1 = -r1 (a_n -
b_n), b_n+1 = r2 (a_n - b_n) (r1 = m_a / liquid mass, r2 = m_a / m), whose eigenvalues are 0
and -(r1 + r2): |lambda| = Cvm (alpha / (1 - alpha) + rho_f / rho_p) by hand.
"""

from __future__ import annotations

import numpy as np
import pytest

from stirtank_orchestrator.physics.coupling_modes import (
    RHO_F,
    RHO_P,
    growth_table,
    spectral_radius,
    step_matrix,
)

TAUS = [1e-4, 3e-4, 1e-3, 3e-3, 6e-3, 2e-2, 5e-2]  # drag times: the blades to a lone bead
ALPHAS = [0.01, 0.05, 0.2, 0.4, 0.6, 0.7]  # solid fractions up to the 0.3 void bound


@pytest.mark.parametrize("form", ["none", "explicit", "implicit"])
def test_the_mixture_momentum_is_a_neutral_mode(form):
    for tau in TAUS:
        for alpha in ALPHAS:
            eig = np.linalg.eigvals(step_matrix(tau, alpha, 0.5, form))
            assert np.min(np.abs(eig - 1.0)) < 1e-9


@pytest.mark.parametrize(("alpha", "cvm"), [(0.7, 1.05), (0.6, 0.5), (0.4, 1.05), (0.2, 0.5)])
def test_without_drag_the_explicit_growth_is_the_hand_value(alpha, cvm):
    by_hand = cvm * (alpha / (1 - alpha) + RHO_F / RHO_P)
    assert spectral_radius(1e6, alpha, cvm, "explicit") == pytest.approx(
        max(by_hand, 1.0), rel=1e-6)


def test_the_explicit_form_grows_in_dense_stiff_cells_and_not_in_dilute_ones():
    # Cvm 0.5: dense cells with a drag time below the step (a turbulent correction)
    assert spectral_radius(3e-4, 0.6, 0.5, "explicit") > 1.05
    assert spectral_radius(3e-4, 0.4, 0.5, "explicit") > 1.01
    # Odar and Hamilton's upper Cvm 1.05: dense cells grow at every drag time
    assert np.all(growth_table("explicit", 1.05, TAUS, [0.4, 0.6, 0.7]) > 1.09)
    # the suspension itself (a few % solid) is stable in either form
    assert np.all(growth_table("explicit", 1.05, TAUS, [0.01, 0.05]) < 1 + 1e-9)


@pytest.mark.parametrize("cvm", [0.5, 1.05])
def test_the_implicit_form_and_no_virtual_mass_never_grow(cvm):
    assert np.all(growth_table("implicit", cvm, TAUS, ALPHAS) < 1 + 1e-9)
    assert np.all(growth_table("none", cvm, TAUS, ALPHAS) < 1 + 1e-9)


@pytest.mark.parametrize("ratio", [0.5, 1.5, 2.5, 4.0])
def test_explicit_drag_in_a_dilute_cell_is_the_hand_euler_factor(ratio):
    """A lone bead in a liquid too heavy to move: the held drag moves v by dt/tau of
    the slip, so the slip is multiplied by 1 - dt/tau each step (the implicit fix's
    factor exp(-dt/tau) never exceeds 1)."""
    tau = 1e-3 / ratio
    assert spectral_radius(tau, 1e-9, 0.5, "none", drag="explicit") == pytest.approx(
        max(1.0, abs(1.0 - ratio)), rel=1e-6)
    assert spectral_radius(tau, 1e-9, 0.5, "none") == pytest.approx(1.0, abs=1e-9)


@pytest.mark.parametrize("form", ["none", "explicit", "implicit"])
def test_the_mixture_momentum_stays_neutral_with_the_explicit_drag(form):
    for tau in TAUS:
        eig = np.linalg.eigvals(step_matrix(tau, 0.7, 0.5, form, 5e-4, drag="explicit"))
        assert np.min(np.abs(eig - 1.0)) < 1e-9


def test_table8_2d_interval_holds_the_implicit_form_at_the_preflights_dense_response():
    """2D (explicit drag for Magnus) couples every 5e-4 s: on the implicit virtual mass
    at the 0.3 void bound the model is stable at the pre-flight's dense response time of
    the thesis tank (0.51 ms: Syamlal-O'Brien, 3 m/s tip speed) and grows only for beads
    slipping faster (0.3 ms); the explicit form grows at every drag time there."""
    assert spectral_radius(5.1e-4, 0.7, 0.5, "implicit", 5e-4, drag="explicit") < 1 + 1e-9
    assert spectral_radius(3e-4, 0.7, 0.5, "implicit", 5e-4, drag="explicit") > 1.2
    assert spectral_radius(3e-4, 0.7, 0.5, "implicit", 2.5e-4, drag="explicit") < 1 + 1e-9
    assert all(spectral_radius(t, 0.7, 0.5, "explicit", 5e-4, drag="explicit") > 1.1
               for t in TAUS)
