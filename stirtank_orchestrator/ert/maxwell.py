"""Conductivity <-> solid volume fraction for non-conductive particles (thesis Eq. 28)."""

from __future__ import annotations

import numpy as np


def fraction_from_conductivity(sigma_mc: np.ndarray, sigma_liquid: float) -> np.ndarray:
    """Eq. 28: X = (2σ_liq - 2σ_mc) / (σ_mc + 2σ_liq)."""
    _check_sigma(sigma_liquid)
    s = np.asarray(sigma_mc, dtype=float)
    return (2.0 * sigma_liquid - 2.0 * s) / (s + 2.0 * sigma_liquid)


def conductivity_from_fraction(X: np.ndarray, sigma_liquid: float) -> np.ndarray:
    """Inverse of Eq. 28: σ_mc = 2σ_liq (1 - X) / (2 + X), for X in [0, 1]."""
    _check_sigma(sigma_liquid)
    x = np.asarray(X, dtype=float)
    if not np.isfinite(x).all() or (x < 0).any() or (x > 1).any():
        raise ValueError(
            f"volume fraction X must be finite and in [0, 1] (got range "
            f"[{np.nanmin(x):.3g}, {np.nanmax(x):.3g}])"
        )
    return 2.0 * sigma_liquid * (1.0 - x) / (2.0 + x)


def _check_sigma(sigma_liquid: float) -> None:
    if not (np.isfinite(sigma_liquid) and sigma_liquid > 0):
        raise ValueError(f"sigma_liquid must be finite and > 0 (got {sigma_liquid!r})")
