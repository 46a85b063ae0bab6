"""Eq. 66 between two meshes (``stability.mesh_independence``), from its definition: the
coarser mesh's cell centres take the finest mesh's value at the nearest centre, and the
NRMSD is the RMS difference over the range of the reference values compared."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import cKDTree

from stirtank_orchestrator.stability.mesh_independence import LEVELS, compare_to, level_spec


def _grid(n: int) -> np.ndarray:
    g = (np.arange(n) + 0.5) / n
    return np.stack(np.meshgrid(g, g, g, indexing="ij"), axis=-1).reshape(-1, 3)


def test_a_uniform_offset_gives_offset_over_range():
    ref_c = _grid(12)
    ref_u = np.column_stack([np.zeros(len(ref_c)), np.zeros(len(ref_c)), ref_c[:, 2]])
    # a coarser set of points, each within a fine cell of its own centre
    coarse = _grid(4) + 1e-3
    _, idx = cKDTree(ref_c).query(coarse)
    u = ref_u[idx] + np.array([0.0, 0.0, 0.01])
    out = compare_to(ref_c, ref_u, coarse, u)
    # the range is the compared reference's: the fine values at the coarse centres
    span = ref_u[idx, 2].max() - ref_u[idx, 2].min()
    assert out["nrmsd_Uz"] == pytest.approx(0.01 / span, rel=1e-12)
    # |U| = U_z here (U_z > 0): the same offset
    assert out["nrmsd_U"] == pytest.approx(0.01 / span, rel=1e-12)


def test_identical_fields_differ_by_nothing():
    c = _grid(6)
    u = np.column_stack([np.sin(c[:, 0]), np.cos(c[:, 1]), c[:, 2] ** 2])
    assert compare_to(c, u, c, u) == {"nrmsd_Uz": 0.0, "nrmsd_U": 0.0}


def test_each_level_is_the_thesis_preset_without_beads_solved_steady():
    for level in LEVELS:
        spec = level_spec(level, iterations=50)
        assert spec.numerics.mesh_level == level and spec.numerics.mesh_size is None
        assert spec.particles.count == 0 and spec.schedule.initial_flow == "steady"
        assert spec.impeller.rpm == 550.0
