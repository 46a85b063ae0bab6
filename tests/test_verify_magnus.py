"""Scene magnus: thesis Eq. 24 vs the own-spin form in shear, and the spin torque."""

import math

import pytest

from stirtank_orchestrator.verify import magnus

pytestmark = [pytest.mark.solver]


def test_magnus_forms_and_spin_torque():
    r = magnus.run(magnus.DEFAULTS)
    m, e = r.measured, r.relative_error
    # non-spinning particle in shear with Saffman on: own-spin form gives exactly zero,
    # the thesis form a force against Saffman's (thesis section 5.2.2)
    assert m["ownSpin_p1_magnus_along_saffman"] == 0.0
    assert m["thesis_p1_magnus_along_saffman"] < -1.0
    # the spinning particle: both forms against their formulas
    assert abs(e["thesis_p2_magnus_z"]) <= magnus.TARGET
    assert abs(e["ownSpin_p2_magnus_z"]) <= magnus.TARGET
    # Rubinow-Keller by hand: pi/8 d^3 rho omega x (v - u), omega = (0, 30, 0),
    # u = (20 * 0.014, 0, 0): z component = -pi/8 d^3 rho * 30 * (-0.28)
    hand = math.pi / 8 * 0.002**3 * 998.2 * 30 * 0.28
    assert m["ownSpin_p2_magnus_z"] == pytest.approx(hand, rel=1e-9)
    # spin torque pi mu d^3 (0.5 curl u - omega): p2 spins at 30 in curl 20 -> -20
    assert m["thesis_p2_torque_y"] == pytest.approx(math.pi * 0.001003 * 8e-9 * (10 - 30),
                                                    rel=1e-9)
    assert m["thesis_p2_spin_omega_y"] == pytest.approx(30.0, rel=1e-9)
    # the torque reaches LIGGGHTS: a free bead spins up towards G/2 = 10 1/s with
    # tau = rho_p d^2 / (60 mu) = 0.166 s; after 0.099 s: 10 (1 - e^-0.596) = 4.49
    assert r.reference["spin_up_omega_y"] == pytest.approx(4.49, abs=0.01)
    assert abs(r.relative_error["spin_up_omega_y"]) <= magnus.SPIN_UP_TARGET
    assert r.passed
