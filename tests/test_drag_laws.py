"""The Python drag laws against values worked out by hand from the thesis's Table 2."""

import math

import pytest

from stirtank_orchestrator.physics.drag import drag_coefficient, gidaspow
from stirtank_orchestrator.physics.references import (
    bed_weight_per_area,
    ergun_pressure_gradient,
    minimum_fluidization_velocity,
    richardson_zaki_exponent,
    terminal_velocity,
)

RHO, MU, DP = 998.2, 0.001003, 0.002


def test_di_felice_at_re_31_6_has_chi_3_05_and_hand_value():
    # Re = 10^1.5 puts the exponential at its peak: chi = 3.7 - 0.65 = 3.05
    eps = 0.9
    ur = 10**1.5 * MU / (eps * RHO * DP)
    cd = (0.63 + 4.8 / math.sqrt(10**1.5)) ** 2
    beta_per_solid = 0.75 * RHO * eps / DP * eps ** (1 - 3.05) * cd * ur
    k = drag_coefficient("DiFelice", eps, ur, DP, RHO, MU)
    assert k == pytest.approx(math.pi * DP**3 / 6 * beta_per_solid, rel=1e-12)


def test_gidaspow_dense_branch_is_ergun_per_unit_slip():
    eps, ur = 0.45, 0.01
    beta = (1 - eps) * gidaspow(eps, ur, DP, RHO, MU)
    expected = 150 * (1 - eps) ** 2 / eps * MU / DP**2 + 1.75 * (1 - eps) * RHO / DP * ur
    assert beta == pytest.approx(expected, rel=1e-12)


def test_stokes_limit_of_di_felice_is_3_pi_mu_d_for_a_lone_particle():
    k = drag_coefficient("DiFelice", 1.0, 1e-20, DP, RHO, MU)
    # Cd = 24/Re at vanishing Re gives 3 pi mu d (Di Felice's 4.8^2 = 23.04)
    assert k == pytest.approx(23.04 / 24 * 3 * math.pi * MU * DP, rel=1e-6)


def test_terminal_velocity_balances_buoyant_weight():
    for law in ("DiFelice", "Gidaspow", "SyamlalOBrien"):
        w = terminal_velocity(law, 1.0, DP, 2500, RHO, MU)
        drag = drag_coefficient(law, 1.0, w, DP, RHO, MU) * w
        assert drag == pytest.approx((2500 - RHO) * math.pi * DP**3 / 6 * 9.81, rel=1e-10)
        assert 0.2 < w < 0.3  # 2 mm glass in water settles at about a quarter metre a second


def test_minimum_fluidization_equates_ergun_with_bed_weight():
    eps = 0.42
    u = minimum_fluidization_velocity(eps, DP, 2500, RHO, MU)
    assert ergun_pressure_gradient(u, eps, DP, RHO, MU) == pytest.approx(
        (1 - eps) * (2500 - RHO) * 9.81, rel=1e-9)


def test_bed_weight_per_area_by_hand():
    n, area = 1000, 1e-3
    assert bed_weight_per_area(n, DP, 2500, RHO, area) == pytest.approx(
        n * 4.18879e-9 * 1501.8 * 9.81 / area, rel=1e-5)


def test_richardson_zaki_exponent_limits():
    assert richardson_zaki_exponent(1e-6) == pytest.approx(4.7, abs=1e-3)
    assert richardson_zaki_exponent(1e6) == pytest.approx(0.41 / 0.175, rel=0.01)


def test_unknown_drag_law_names_the_valid_ones():
    with pytest.raises(ValueError, match="DiFelice"):
        drag_coefficient("Stokes", 1.0, 0.1, DP, RHO, MU)
