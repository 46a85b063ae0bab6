"""Mixing indexes against values worked out by hand from Table 6 / Eqs. 29-36, 67."""

from __future__ import annotations

import math

import numpy as np
import pytest

from stirtank_orchestrator.indexes import (
    carletti,
    element_indexes,
    mixing_indexes,
    relative_error,
    relative_error_axial,
    relative_error_radial,
    time_averaged_indexes,
    williams,
)

#: Table 9 quotes SI, DI to 3 decimals; Eq. 67 amplifies DI rounding by 1/(2·0.693): ±0.1 %.
TABLE9_TOL_PERCENT = 0.1
EXACT = 1e-12

# P = 2 planes × R = 3 rings; mean 3.5
X_HAND = np.array([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]])


def test_suspension_index_is_mean_over_true_fraction():
    # mean of 0.01 · X_HAND is 0.035; over X_t = 0.02
    assert mixing_indexes(0.01 * X_HAND, 0.02)["SI"] == pytest.approx(1.75, abs=EXACT)


def test_overall_rsd_and_dispersion_index_by_hand():
    # deviations² from 3.5: 6.25 + 2.25 + 0.25 + 0.25 + 2.25 + 6.25 = 17.5; / (RP - 1 = 5)
    rsd = math.sqrt(17.5 / 5) / 3.5
    m = mixing_indexes(X_HAND, 0.02)
    assert m["MI_overall"] == pytest.approx(rsd, abs=EXACT)
    assert m["DI"] == pytest.approx(1 - rsd, abs=EXACT)


def test_harrison_axial_by_hand():
    # every ring has values (v, v + 3): sample std sqrt(4.5) about its mean; 3 rings
    assert mixing_indexes(X_HAND, 0.02)["MI_axial"] == pytest.approx(
        3 * math.sqrt(4.5) / (3.5 * 3), abs=EXACT
    )


def test_harrison_radial_by_hand():
    # every plane is (v, v + 1, v + 2): sample std 1 about its mean; 2 planes
    assert mixing_indexes(X_HAND, 0.02)["MI_radial"] == pytest.approx(2 / (3.5 * 2), abs=EXACT)


def test_hosseini_on_plane_means_by_hand():
    # plane means 2 and 5, mean 3.5, sample std sqrt(4.5)
    assert mixing_indexes(X_HAND, 0.02)["hosseini"] == pytest.approx(
        1 - math.sqrt(4.5) / 3.5, abs=EXACT
    )


def test_hosseini_with_ring_area_weights():
    # weights (1, 0, 1): plane means 2 and 5 again; weights (1, 0, 0): 1 and 4, mean 2.5
    assert mixing_indexes(X_HAND, 0.02, ring_weights=[1, 0, 0])["hosseini"] == pytest.approx(
        1 - math.sqrt(4.5) / 2.5, abs=EXACT
    )


def test_uniform_matrix_is_perfectly_mixed():
    m = mixing_indexes(np.full((4, 6), 0.0216), 0.0216)
    assert m["SI"] == pytest.approx(1.0, abs=EXACT)
    assert m["DI"] == pytest.approx(1.0, abs=EXACT)
    for k in ("MI_axial", "MI_radial", "MI_overall"):
        assert m[k] == pytest.approx(0.0, abs=EXACT)
    assert m["hosseini"] == pytest.approx(1.0, abs=EXACT)


def test_no_solid_seen_gives_si_zero_and_undefined_dispersion():
    m = mixing_indexes(np.zeros((4, 6)), 0.0216)
    assert m["SI"] == 0.0
    assert math.isnan(m["DI"]) and math.isnan(m["MI_axial"]) and math.isnan(m["hosseini"])


def test_element_indexes_williams_and_carletti_by_hand():
    XK = np.array([[0.0, 2.0, 4.0, 6.0], [1.0, 1.0, 1.0, 1.0]])  # mean 2
    # plane 1: mean 3, deviations² 9+1+1+9 = 20 / 3; plane 2: std 0
    assert williams(XK) == pytest.approx(math.sqrt(20 / 3) / (2 * 2), abs=EXACT)
    # all: deviations² from 2: 4+0+4+16 + 4·1 = 28, / (KP - 1 = 7)
    assert carletti(XK) == pytest.approx(math.sqrt(4.0) / 2, abs=EXACT)
    e = element_indexes(XK, 0.5)
    assert e["SI"] == pytest.approx(4.0, abs=EXACT)
    assert e["carletti"] == pytest.approx(1.0, abs=EXACT)


def test_relative_error_base_case_1c_is_68_1_percent():
    assert relative_error(0.571, 0.024, 0.947, 0.693) == pytest.approx(68.1, abs=0.05)


TABLE9 = {
    "1A": (0.466, -0.111, 83.4), "1B": (0.549, -0.165, 82.9), "1C": (0.571, 0.024, 68.1),
    "2A": (0.517, -0.207, 87.6), "2B": (0.481, -0.228, 91.1), "2C": (0.482, -0.109, 82.4),
    "2D": (0.546, -0.043, 74.3), "2E": (0.556, 0.050, 67.1), "3A": (0.632, 0.055, 62.7),
    "3B": (0.551, 0.026, 69.0), "3C": (0.688, 0.084, 57.6), "3D": (0.292, -0.321, 107.7),
    "3E": (0.329, -0.897, 147.3), "3F": (0.558, -0.010, 71.3), "3G": (0.523, -0.011, 73.2),
    "3H": (0.481, -0.094, 81.4), "3I": (0.509, -0.066, 77.9),
}


@pytest.mark.parametrize("case", sorted(TABLE9))
def test_relative_error_reproduces_table9_with_signed_errors(case):
    si, di, err = TABLE9[case]
    assert relative_error(si, di, 0.947, 0.693) == pytest.approx(err, abs=TABLE9_TOL_PERCENT)


def test_table9_in_packaged_data_matches_eq67():
    from stirtank_orchestrator.ert.experiment import experiment_reference, thesis_data

    ref = experiment_reference(550)
    for name, row in thesis_data()["table9"].items():
        got = relative_error(row["SI"], row["DI"], ref["SI"], ref["DI"])
        assert got == pytest.approx(row["relative_error"], abs=TABLE9_TOL_PERCENT), name


def test_axial_and_radial_relative_errors_use_complements():
    # SI exact, complement of MI: sim 0.5 vs exp 0.8 -> DI-like error 37.5 %, halved
    assert relative_error_axial(0.9, 0.5, 0.9, 0.2) == pytest.approx(18.75, abs=EXACT)
    assert relative_error_radial(0.9, 0.5, 0.9, 0.2) == pytest.approx(18.75, abs=EXACT)


def test_time_averaging_orders_differ_as_defined():
    a = 0.01 * np.array([[2.0, 0.0], [0.0, 2.0]])
    b = 0.01 * np.array([[0.0, 2.0], [2.0, 0.0]])
    c = np.full((2, 2), 0.01)
    out = time_averaged_indexes(np.stack([a, b, c, c]), 0.01, times=[1.0, 2.0, 3.0, 4.0])
    # averaged field is uniform -> DI 1; per frame: a, b have mean 1 %, deviations² 4 · 1e-4,
    # RSD sqrt(4/3) -> DI 1 - sqrt(4/3); c has DI 1
    assert out["index_of_mean"]["DI"] == pytest.approx(1.0, abs=EXACT)
    di_a = 1 - math.sqrt(4 / 3)
    per = np.array([di_a, di_a, 1.0, 1.0])
    assert out["mean_of_indexes"]["DI"] == pytest.approx(per.mean(), abs=EXACT)
    assert out["std_of_indexes"]["DI"] == pytest.approx(per.std(ddof=1), abs=EXACT)
    assert out["n_frames"] == 4 and out["window"] == (1.0, 4.0)


@pytest.mark.parametrize("xt", [0.0, -0.1, math.nan, 1.5])
def test_bad_true_fraction_is_rejected_with_its_name(xt):
    with pytest.raises(ValueError, match="X_t"):
        mixing_indexes(X_HAND, xt)


@pytest.mark.parametrize(
    "X, msg",
    [
        (np.ones(6), "2-D"),
        (np.ones((1, 6)), "at least 2"),
        (np.array([[1.0, np.nan], [1.0, 1.0]]), "NaN"),
        (np.array([[1.0, -1.0], [1.0, 1.0]]), ">= 0"),
    ],
)
def test_bad_concentration_matrices_are_rejected(X, msg):
    with pytest.raises(ValueError, match=msg):
        mixing_indexes(X, 0.02)


def test_relative_error_needs_nonzero_experiment():
    with pytest.raises(ValueError, match="DI_exp"):
        relative_error(0.5, 0.5, 0.9, 0.0)


def test_empty_frames_are_left_out_of_the_frame_mean_and_counted():
    """Before insertion every ring is empty: DI is undefined there, not zero."""
    from stirtank_orchestrator.indexes import mixing_indexes, time_averaged_indexes

    rng = np.random.default_rng(7)
    full = [rng.uniform(0.01, 0.03, size=(4, 6)) for _ in range(3)]
    frames = np.stack([np.zeros((4, 6)), *full])
    out = time_averaged_indexes(frames, 0.02)
    expected = np.mean([mixing_indexes(x, 0.02)["DI"] for x in full])
    assert out["mean_of_indexes"]["DI"] == pytest.approx(expected, rel=1e-12)
    assert out["n_defined"]["DI"] == 3 and out["n_defined"]["SI"] == 4
    assert out["n_frames"] == 4
