"""Scene momentum-balance: particle forces = - fluid source, to round-off, every force on."""

import pytest

from stirtank_orchestrator.verify import momentum_balance

pytestmark = [pytest.mark.solver]


def test_particle_sum_equals_minus_fluid_source_in_model_a_and_b():
    r = momentum_balance.run(momentum_balance.DEFAULTS)
    for name in momentum_balance.VARIANTS:
        assert r.measured[f"{name}_steps"] == 50
        # the beads' weight is ~1e-4 N each: the sums are real forces, not zeros
        assert r.measured[f"{name}_max_particle_sum_N"] > 1e-3
        assert r.relative_error[f"{name}_imbalance"] <= 1e-9
        # what the fluid took at U_new differs by the implicit drag's lag: small, not zero
        assert 1e-4 < r.measured[f"{name}_implicit_lag"] < 0.05
    # the check sees a mismatch when there is one: smoothing breaks the exact balance
    assert r.measured["A_smoothed_imbalance"] > 1e-6
    assert r.passed
