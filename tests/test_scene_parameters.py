"""Bad scene input is refused by name, with the allowed range, before anything runs."""

import pytest

from stirtank_orchestrator.verify.common import SceneParameters


@pytest.mark.parametrize(
    ("key", "value", "message"),
    [
        ("dp", "-0.002", "dp = -0.002: must be a finite number > 0"),
        ("drag", "Stokes", "drag = 'Stokes': valid laws"),
        ("dt_dem", "3e-5", "dt_cfd/dt_dem = 33.3333: must be a whole number in \\[10, 1000\\]"),
        ("dt_cfd", "1e-4", "dt_cfd/dt_dem = 5: must be a whole number in \\[10, 1000\\]"),
        ("restitution", "1.5", "restitution = 1.5: allowed \\(0, 1\\]"),
        ("colour", "red", "--set colour: unknown parameter"),
        ("n_procs", "two", "--set n_procs=two: expected a int"),
    ],
)
def test_refusal_names_field_value_and_range(key, value, message):
    with pytest.raises(ValueError, match=message):
        SceneParameters().with_overrides({key: value})


def test_overrides_convert_types():
    p = SceneParameters().with_overrides({"dp": "0.003", "implicit_particle_drag": "yes"})
    assert p.dp == 0.003 and p.implicit_particle_drag is True
    assert p.dem_steps == 50
