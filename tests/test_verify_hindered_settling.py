"""Scene hindered-settling: the real coupled binary, thousands of beads, target 5 %."""

import pytest

from stirtank_orchestrator.verify import hindered_settling

pytestmark = [pytest.mark.slow, pytest.mark.solver]


@pytest.mark.parametrize("eps", ["0.9", "0.8"])
def test_suspension_settles_at_richardson_zaki_velocity_within_5pct(eps):
    result = hindered_settling.run(
        hindered_settling.DEFAULTS.with_overrides({"voidfraction": eps})
    )
    assert abs(result.relative_error["settling_velocity"]) <= hindered_settling.TARGET
    # hindered: clearly slower than a lone particle, by about eps^n
    ratio = result.measured["settling_velocity"] / result.reference["terminal_velocity"]
    assert ratio == pytest.approx(float(eps) ** result.reference["richardson_zaki_exponent"],
                                  rel=hindered_settling.TARGET)
    assert ratio < 0.8
