"""ERT layout: thesis defaults, case-file construction, and clear errors."""

from __future__ import annotations

import numpy as np
import pytest

from stirtank_orchestrator.ert import ErtLayout


def test_default_is_the_thesis_layout_numbered_from_the_top():
    lay = ErtLayout.default()
    assert lay.plane_heights == (0.045, 0.090, 0.135, 0.180)
    np.testing.assert_allclose(lay.planes_top_down, [0.180, 0.135, 0.090, 0.045])
    np.testing.assert_allclose(lay.slab_bounds[0], [0.180 - 0.0127, 0.180 + 0.0127])
    np.testing.assert_allclose(lay.ring_edges, np.arange(7) * 0.1255 / 6)


def test_from_mapping_reads_case_keys():
    lay = ErtLayout.from_mapping(
        {"planes": [0.18, 0.05], "slab_thickness": 0.02, "rings": 4,
         "ring_spacing": "equal-area", "tank_diameter": 0.3, "liquid_height": 0.3}
    )
    assert lay.plane_heights == (0.05, 0.18) and lay.n_rings == 4
    assert lay.tank_radius == 0.15
    np.testing.assert_allclose(lay.ring_edges, 0.15 * np.sqrt(np.arange(5) / 4))


@pytest.mark.parametrize(
    "kw, msg",
    [
        ({"n_rings": 1}, "n_rings"),
        ({"ring_spacing": "log"}, "ring_spacing"),
        ({"plane_heights": (0.1,)}, "at least 2"),
        ({"plane_heights": (0.1, 0.05)}, "increasing"),
        ({"plane_heights": (0.005, 0.1)}, "leaves the liquid"),
        ({"plane_heights": (0.1, 0.11)}, "overlap"),
        ({"tank_radius": -1.0}, "tank_radius"),
        ({"slab_thickness": float("nan")}, "slab_thickness"),
    ],
)
def test_bad_layouts_name_the_field(kw, msg):
    with pytest.raises(ValueError, match=msg):
        ErtLayout(**kw)


def test_unknown_keys_are_rejected():
    with pytest.raises(ValueError, match="unknown ERT layout keys"):
        ErtLayout.from_mapping({"plane": [0.1, 0.2]})


def test_mismatched_layouts_are_reported_field_by_field():
    with pytest.raises(ValueError, match="n_rings: 6 != 5"):
        ErtLayout.default().check_same(ErtLayout(n_rings=5))
