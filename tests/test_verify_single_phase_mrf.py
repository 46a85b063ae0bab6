"""Scene single-phase-mrf: stirtankDemFoam without coupling is Debian's pimpleFoam (MRF)."""

from __future__ import annotations

from dataclasses import replace

import pytest

from stirtank_orchestrator.verify import single_phase_mrf as scene


def test_geometry_counts_cells_and_never_splits_the_axis():
    geo = scene.geometry(scene.DEFAULTS)
    assert geo["n_core"] % 2 == 0  # the paddle sits on the face plane x = 0
    assert geo["n_cells"] == 8 * 8 * 20 + 4 * 8 * 6 * 20
    assert geo["paddle_radius"] < geo["zone_radius"] < geo["radius"]
    assert scene._split(1) == (1, 1, 1)
    assert scene._split(2) == (2, 1, 1)
    assert scene._split(4) == (2, 2, 1)
    assert scene._split(6) == (3, 2, 1)


@pytest.mark.slow
@pytest.mark.solver
@pytest.mark.parametrize("n_procs", [1, 2])
def test_matches_pimple_foam(n_procs):
    params = replace(scene.DEFAULTS, n_procs=n_procs)
    result = scene.run(params)
    geo = scene.geometry(params)
    tip = geo["omega"] * geo["paddle_radius"]  # fastest moving wall in the case

    assert result.scene == "single-phase-mrf"
    assert result.parameters["paddle_faces"] == 2 * (geo["n_core"] * 6)  # both sides
    # the paddle really stirs: the peak speed is a good fraction of its tip speed, and no
    # more than the fastest wall allows
    peak = result.measured["peak_speed"]
    assert 0.5 * tip < peak < 1.2 * tip, (peak, tip)
    assert result.measured["max_relative_difference"] <= scene.TARGET
    assert result.passed
