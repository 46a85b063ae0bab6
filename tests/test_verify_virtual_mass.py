"""Scene virtual-mass: virtual mass + pressure gradient in a uniformly accelerating fluid."""

import pytest

from stirtank_orchestrator.physics import forces as phys
from stirtank_orchestrator.verify import virtual_mass

pytestmark = [pytest.mark.solver]


def test_virtual_mass_coefficient_limits():
    # Eq. 21: Cvm = 0.5 at Ac = 0 (potential flow), 1.05 as Ac -> infinity
    assert phys.virtual_mass_coefficient(0.0, 1.0, 0.002) == pytest.approx(0.5)
    assert phys.virtual_mass_coefficient(1.0, 0.0, 0.002) == pytest.approx(1.05)


def test_released_bead_follows_the_ode_and_not_the_one_without_virtual_mass():
    r = virtual_mass.run(virtual_mass.DEFAULTS)
    assert abs(r.relative_error["final_velocity"]) <= virtual_mass.TARGET
    # without virtual mass the ODE is ~9 % slower: the solver must be far from it
    assert abs(r.measured["error_vs_no_vm_ode"]) > 4 * virtual_mass.TARGET
    # early on, drag is small: dv/dt -> a (1 + Cvm) rho / (rho_p + Cvm rho) with Cvm = 0.5
    assert r.reference["final_velocity"] > 0.5 * 1.5 * 998.2 / (2500 + 0.5 * 998.2) * 0.15
    assert r.passed
