"""The end of the transient (MSER-5) and the mean's 95 % half-width with correlated frames
(``ert.uncertainty``), judged on series whose mean and correlation are known by
construction: AR(1), x_i = phi x_(i-1) + e_i, has rho_k = phi^k and integrated
autocorrelation time tau = (1 + phi) / (1 - phi)."""

from __future__ import annotations

import numpy as np
import pytest

from stirtank_orchestrator.ert.uncertainty import (
    autocorrelation_time,
    mean_with_half_width,
    mser_truncation,
)

MEAN, SIGMA = 0.7, 0.05  # an index's level and frame-to-frame spread
N_SERIES = 1000


def ar1(rng: np.random.Generator, n: int, phi: float) -> np.ndarray:
    """A stationary AR(1) series of unit variance (its first value from the stationary law)."""
    e = rng.standard_normal(n)
    x = np.empty(n)
    x[0] = e[0]
    scale = np.sqrt(1 - phi**2)
    for i in range(1, n):
        x[i] = phi * x[i - 1] + scale * e[i]
    return x


@pytest.mark.parametrize(("n", "phi"), [(200, 0.5), (400, 0.8)])
def test_the_95_percent_interval_covers_the_true_mean_of_ar1_series_93_to_97_percent(n, phi):
    # n / tau = 67 and 44 effective frames: a run of 10-20 s of frames every 0.05 s. With
    # 1000 series the binomial spread of a true 95 % coverage is 0.7 %: 93-97 % is 3 sigma
    rng = np.random.default_rng(20261223)
    covered = 0
    for _ in range(N_SERIES):
        est = mean_with_half_width(MEAN + SIGMA * ar1(rng, n, phi))
        covered += abs(est.mean - MEAN) <= est.half_width
    assert 0.93 <= covered / N_SERIES <= 0.97


def test_the_autocorrelation_time_is_that_of_the_process():
    rng = np.random.default_rng(7)
    # 20,000 frames: the estimate's own spread is ~sqrt(2 M / n) ~ 5 % at phi = 0.8
    assert autocorrelation_time(rng.standard_normal(20000)) == pytest.approx(1.0, abs=0.1)
    assert autocorrelation_time(ar1(rng, 20000, 0.8)) == pytest.approx(9.0, rel=0.15)


def test_a_constant_series_has_an_exact_mean_and_a_short_one_an_unbounded_interval():
    est = mean_with_half_width(np.full(50, 0.3))
    assert est.mean == pytest.approx(0.3) and est.half_width == 0.0
    assert mean_with_half_width([0.5]).half_width == float("inf")


def test_correlated_frames_widen_the_interval_by_the_root_of_tau():
    # same spread, tau 9 against 1: the naive s / sqrt(n) would be sqrt(9) = 3 times short
    rng = np.random.default_rng(3)
    white = mean_with_half_width(ar1(rng, 20000, 0.0))
    slow = mean_with_half_width(ar1(rng, 20000, 0.8))
    assert slow.half_width / white.half_width == pytest.approx(3.0, rel=0.15)
    assert slow.n_eff == pytest.approx(20000 / 9, rel=0.15)


def test_mser_cuts_a_decaying_start_until_its_bias_is_below_the_means_half_width():
    rng = np.random.default_rng(11)
    n, decay = 200, 15.0  # frames; the start's bias falls by e every 15 frames
    frames = np.arange(n)
    bias = -0.5 * np.exp(-frames / decay)
    cut_ok = uncut_ok = 0
    kept = []
    for _ in range(200):
        noise = SIGMA * ar1(rng, n, 0.5)
        y = MEAN + bias + noise
        d = mser_truncation(y)
        # MSER minimises the mean's error, so what it leaves must bias the mean by less
        # than the mean's own 95 % half-width; keeping every frame (bias 0.037) would not
        half_width = mean_with_half_width(y[d:]).half_width
        cut_ok += abs(bias[d:].mean()) < half_width
        uncut_ok += abs(bias.mean()) < half_width
        kept.append(mser_truncation(MEAN + noise))
    assert cut_ok >= 0.95 * 200
    assert uncut_ok <= 0.1 * 200
    # a series with no transient keeps most of its frames: MSER cuts none in half of them
    assert np.median(kept) == 0
