"""Scene fluidized-bed: the real coupled binary, a few thousand beads, target 2 %."""

import pytest

from stirtank_orchestrator.verify import fluidized_bed

pytestmark = [pytest.mark.slow, pytest.mark.solver]


def test_fluidized_bed_pressure_drop_carries_its_buoyant_weight_within_2pct():
    result = fluidized_bed.run(fluidized_bed.DEFAULTS)
    assert abs(result.relative_error["pressure_drop"]) <= fluidized_bed.TARGET
    # it really is fluidized: the bed expanded beyond a packed bed's void fraction
    assert result.voidfraction["bed_mean"] > 0.5


def test_fixed_bed_below_umf_follows_ergun_within_2pct():
    result = fluidized_bed.run(
        fluidized_bed.DEFAULTS.with_overrides({"u_over_umf": "0.5", "drag": "Gidaspow"})
    )
    assert abs(result.relative_error["pressure_drop"]) <= fluidized_bed.TARGET
    # a packed bed: far below the fluidized weight, at a packed void fraction
    assert result.measured["pressure_drop"] < 0.6 * result.reference["bed_weight_per_area"]
    assert 0.35 < result.voidfraction["bed_mean"] < 0.5
