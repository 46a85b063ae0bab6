"""How sure is a time-averaged index? The end of the transient, and a confidence interval
that knows the frames are correlated.

Why: SI and DI swing slowly from frame to frame (DI's spread is ~0.1 in a suspended tank),
so the frames of an averaging window are far from independent, and s/sqrt(n) would claim a
precision the run does not have. Two standard tools of steady-state simulation output
analysis:

- **MSER** (marginal standard error rule, White 1997; MSER-5 with batches of 5 frames,
  White, Cobb & Spratt 2000): the truncation d that minimises the standard error of the
  mean of what is left, sum((y_i - mean)^2) / (n - d)^2, searched over the first half of
  the series. A transient that biases the start raises the statistic until it is cut off.
- **The integrated autocorrelation time** tau = 1 + 2 sum rho_k, by Geyer's (1992) initial
  monotone sequence: the sums of adjacent pairs of autocorrelations are positive and
  decreasing for a stationary series, so the sum stops at the first pair that is not, and
  each pair is capped by the one before. The mean's 95 % half-width is then
  t_{0.975, n_eff - 1} s / sqrt(n_eff) with n_eff = n / tau.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass

import numpy as np
from scipy import stats

MSER_BATCH = 5
CONFIDENCE = 0.95


def mser_truncation(y: Sequence[float], batch: int = MSER_BATCH) -> int:
    """The MSER-``batch`` truncation point: how many leading frames to drop (a multiple of
    ``batch``; 0 for a series too short to judge)."""
    x = np.asarray(y, dtype=float)
    if batch < 1:
        raise ValueError(f"batch must be >= 1 (got {batch})")
    nb = x.size // batch
    if nb < 4:
        return 0
    means = x[: nb * batch].reshape(nb, batch).mean(axis=1)
    best, best_d = np.inf, 0
    for d in range(nb // 2 + 1):
        rest = means[d:]
        stat = float(((rest - rest.mean()) ** 2).sum()) / rest.size**2
        if stat < best:
            best, best_d = stat, d
    return best_d * batch


def autocorrelation_time(y: Sequence[float]) -> float:
    """The integrated autocorrelation time tau (>= 1, in frames) by Geyer's initial
    monotone sequence; 1 for uncorrelated frames, inf for a constant series."""
    x = np.asarray(y, dtype=float)
    n = x.size
    if n < 4:
        return 1.0
    if np.ptp(x) == 0:
        return float("inf")
    d = x - x.mean()
    var = float(d @ d) / n
    f = np.fft.rfft(d, 2 * n)
    acf = np.fft.irfft(f * np.conj(f))[:n] / (n * var)
    tau = -1.0  # tau = -1 + 2 sum_m (rho_2m + rho_2m+1): the pair m = 0 holds rho_0 = 1
    last = np.inf
    lags = 0
    for m in range(n // 2):
        pair = float(acf[2 * m] + acf[2 * m + 1])
        if pair <= 0:
            break
        last = min(last, pair)
        tau += 2 * last
        lags = 2 * m + 2
    # each autocovariance is measured about the sample mean, which takes Var(mean) =
    # c_0 tau / n off it: the 2 lags + 1 terms summed lose (2 lags + 1) tau / n
    shrink = 1 - (2 * lags + 1) / n
    return max(tau / shrink if shrink > 0.5 else 2 * tau, 1.0)


@dataclass(frozen=True)
class MeanEstimate:
    mean: float
    half_width: float  # of the CONFIDENCE interval of the mean
    tau: float  # integrated autocorrelation time [frames]
    n_frames: int
    n_eff: float
    confidence: float = CONFIDENCE

    def to_mapping(self) -> dict[str, float]:
        return asdict(self)


def mean_with_half_width(y: Sequence[float], confidence: float = CONFIDENCE) -> MeanEstimate:
    """The mean of ``y`` and its confidence half-width, accounting for autocorrelation."""
    x = np.asarray(y, dtype=float)
    n = x.size
    if n < 2 or not np.isfinite(x).all():
        return MeanEstimate(float(x.mean()) if n else float("nan"), float("inf"), 1.0, n,
                            float(n), confidence)
    tau = autocorrelation_time(x)
    if not np.isfinite(tau):  # a constant series: its mean is exact
        return MeanEstimate(float(x[0]), 0.0, 1.0, n, float(n), confidence)
    s = float(x.std(ddof=1))
    n_eff = max(n / tau, 2.0)
    t = float(stats.t.ppf(0.5 + confidence / 2, n_eff - 1))
    return MeanEstimate(float(x.mean()), t * s / np.sqrt(n_eff), tau, n, n_eff, confidence)
