"""Mixing indexes of the thesis (Table 6, Eqs. 29-36) and its relative error (Eq. 67).

All ring-based functions take X with shape (P, R): rows are planes, columns rings (any row
order; the indexes do not depend on it). Element-based ones take (P, K) tomogram pixels.
Means are plain (unweighted) means, as in the thesis (§3.3: area weighting "did not
significantly influence" the indexes); ``ring_weights`` opts into area-weighted plane means
for the Hosseini index only.

When no solid is seen at all (mean X = 0) the dispersion-type indexes are undefined and
returned as NaN; SI is then 0.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

INDEX_NAMES = ("SI", "DI", "MI_axial", "MI_radial", "MI_overall", "hosseini")


def _as_matrix(
    X: np.ndarray, name: str = "X", what: str = "(P planes, R rings)", allow_negative: bool = False
) -> np.ndarray:
    a = np.asarray(X, dtype=float)
    if a.ndim != 2:
        raise ValueError(f"{name} must be a 2-D array {what} (got shape {a.shape})")
    if a.shape[0] < 2 or a.shape[1] < 2:
        raise ValueError(f"{name} needs at least 2 planes and 2 columns {what} (got {a.shape})")
    if not np.isfinite(a).all():
        raise ValueError(f"{name} contains {int((~np.isfinite(a)).sum())} NaN/inf value(s)")
    if not allow_negative and (a < 0).any():
        raise ValueError(
            f"{name} must be >= 0 (min {a.min():.3g}); tomograms may pass allow_negative=True"
        )
    return a


def _check_xt(X_t: float) -> float:
    xt = float(X_t)
    if not (math.isfinite(xt) and 0.0 < xt < 1.0):
        raise ValueError(f"X_t (true solid volume fraction) must be in (0, 1) (got {X_t!r})")
    return xt


def _rsd_overall(a: np.ndarray) -> float:  # a already validated
    m = a.mean()
    if m == 0:
        return math.nan
    return float(np.sqrt(((a - m) ** 2).sum() / (a.size - 1)) / m)


def suspension_index(X: np.ndarray, X_t: float) -> float:
    """Eq. 35: mean of all X_{R,P} over X_t (1 = complete suspension, 0 = none seen)."""
    return float(_as_matrix(X).mean() / _check_xt(X_t))


def harrison_overall(X: np.ndarray) -> float:
    """Eq. 32: relative standard deviation of all X_{R,P} (sample, RP - 1)."""
    return _rsd_overall(_as_matrix(X, allow_negative=True))


def dispersion_index(X: np.ndarray) -> float:
    """Eq. 36: 1 - Eq. 32 (1 = perfect dispersion; negative when very poor)."""
    return 1.0 - harrison_overall(X)


def harrison_axial(X: np.ndarray) -> float:
    """Eq. 30: per ring, std over planes about that ring's mean; summed, / (mean · R)."""
    a = _as_matrix(X, allow_negative=True)
    m = a.mean()
    if m == 0:
        return math.nan
    p = a.shape[0]
    sd = np.sqrt(((a - a.mean(axis=0, keepdims=True)) ** 2).sum(axis=0) / (p - 1))
    return float(sd.sum() / (m * a.shape[1]))


def harrison_radial(X: np.ndarray) -> float:
    """Eq. 31: per plane, std over rings about that plane's mean; summed, / (mean · P)."""
    a = _as_matrix(X, allow_negative=True)
    m = a.mean()
    if m == 0:
        return math.nan
    r = a.shape[1]
    sd = np.sqrt(((a - a.mean(axis=1, keepdims=True)) ** 2).sum(axis=1) / (r - 1))
    return float(sd.sum() / (m * a.shape[0]))


def hosseini(X: np.ndarray, ring_weights: Sequence[float] | None = None) -> float:
    """Eq. 29 on plane means X_P: 1 - RSD over planes (sample, P - 1)."""
    a = _as_matrix(X, allow_negative=True)
    if ring_weights is None:
        xp = a.mean(axis=1)
    else:
        w = np.asarray(ring_weights, dtype=float)
        if w.shape != (a.shape[1],) or (w < 0).any() or w.sum() <= 0:
            raise ValueError(f"ring_weights must be {a.shape[1]} values >= 0 with a positive sum")
        xp = a @ (w / w.sum())
    m = xp.mean()
    if m == 0:
        return math.nan
    return float(1.0 - np.sqrt(((xp - m) ** 2).sum() / (len(xp) - 1)) / m)


def williams(XK: np.ndarray) -> float:
    """Eq. 33: Eq. 31 over tomogram elements K of each plane instead of rings."""
    return harrison_radial(_as_matrix(XK, "XK", "(P planes, K elements)", True))


def carletti(XK: np.ndarray) -> float:
    """Eq. 34: Eq. 32 over all tomogram elements of all planes."""
    return harrison_overall(_as_matrix(XK, "XK", "(P planes, K elements)", True))


def mixing_indexes(
    X: np.ndarray,
    X_t: float,
    *,
    ring_weights: Sequence[float] | None = None,
    allow_negative: bool = False,
) -> dict[str, float]:
    """All ring-based indexes of one X[P, R]: SI, DI, MI_axial, MI_radial, MI_overall, hosseini
    (plus ``mean``, the mean X_{R,P}). Negative X is an error unless ``allow_negative`` (LBP
    tomograms undershoot)."""
    a = _as_matrix(X, allow_negative=allow_negative)
    xt = _check_xt(X_t)
    return {
        "SI": float(a.mean() / xt),
        "DI": dispersion_index(a),
        "MI_axial": harrison_axial(a),
        "MI_radial": harrison_radial(a),
        "MI_overall": harrison_overall(a),
        "hosseini": hosseini(a, ring_weights),
        "mean": float(a.mean()),
    }


def element_indexes(XK: np.ndarray, X_t: float) -> dict[str, float]:
    """Element-based indexes of tomogram pixels XK[P, K]: williams (Eq. 33), carletti
    (Eq. 34), and SI / hosseini on the element means."""
    a = _as_matrix(XK, "XK", "(P planes, K elements)", allow_negative=True)
    xt = _check_xt(X_t)
    return {
        "SI": float(a.mean() / xt),
        "williams": williams(a),
        "carletti": carletti(a),
        "hosseini": hosseini(a),
    }


def relative_error(SI: float, DI: float, SI_exp: float, DI_exp: float) -> float:
    """Eq. 67, in percent: mean of the signed SI and DI errors relative to experiment."""
    for name, v in (("SI_exp", SI_exp), ("DI_exp", DI_exp)):
        if not math.isfinite(v) or v == 0:
            raise ValueError(f"{name} must be finite and non-zero (got {v!r})")
    return 50.0 * ((SI_exp - SI) / SI_exp + (DI_exp - DI) / DI_exp)


def relative_error_axial(SI: float, MI_axial: float, SI_exp: float, MI_axial_exp: float) -> float:
    """§5.1 axial-only variant: Eq. 67 with DI replaced by the complement 1 - MI_z (Eq. 30)."""
    return relative_error(SI, 1.0 - MI_axial, SI_exp, 1.0 - MI_axial_exp)


def relative_error_radial(
    SI: float, MI_radial: float, SI_exp: float, MI_radial_exp: float
) -> float:
    """§5.1 radial-only variant: Eq. 67 with DI replaced by the complement 1 - MI_r (Eq. 31)."""
    return relative_error(SI, 1.0 - MI_radial, SI_exp, 1.0 - MI_radial_exp)


def time_averaged_indexes(
    X_frames: np.ndarray,
    X_t: float,
    *,
    times: Sequence[float] | None = None,
    ring_weights: Sequence[float] | None = None,
    allow_negative: bool = False,
) -> dict[str, object]:
    """Both time-averaging orders of the thesis over frames X_frames[F, P, R].

    ``index_of_mean``: indexes of the time-averaged X (Fig. 14 style).
    ``mean_of_indexes`` / ``std_of_indexes``: mean and sample std (F - 1) of per-frame
    indexes (the thesis's choice for Fig. 7 and Table 9; std = its error bars).
    """
    f = np.asarray(X_frames, dtype=float)
    if f.ndim != 3 or f.shape[0] == 0:
        raise ValueError(f"X_frames must have shape (F >= 1, P, R) (got {f.shape})")
    kw = {"ring_weights": ring_weights, "allow_negative": allow_negative}
    per = [mixing_indexes(x, X_t, **kw) for x in f]
    keys = list(per[0])
    arr = {k: np.array([p[k] for p in per]) for k in keys}
    n = f.shape[0]
    # A frame whose rings are all empty (before insertion) has no DI, Harrison or Hosseini
    # value: such frames are left out of that index's mean, and n_defined says how many stay
    defined = {k: v[np.isfinite(v)] for k, v in arr.items()}
    mean = {k: float(v.mean()) if v.size else float("nan") for k, v in defined.items()}
    std = {k: float(v.std(ddof=1)) if v.size > 1 else 0.0 for k, v in defined.items()}
    if times is not None:
        t = np.asarray(times, dtype=float)
        if t.shape != (n,):
            raise ValueError(f"times must have shape ({n},) to match X_frames (got {t.shape})")
        window: tuple[float, float] = (float(t[0]), float(t[-1]))
    else:
        window = (0.0, float(n - 1))
    return {
        "index_of_mean": mixing_indexes(f.mean(axis=0), X_t, **kw),
        "mean_of_indexes": mean,
        "std_of_indexes": std,
        "per_frame": {k: v for k, v in arr.items()},
        "n_frames": n,
        "n_defined": {k: int(v.size) for k, v in defined.items()},
        "window": window,
    }


def reproduce_table(rows: Mapping[str, Mapping[str, float]], SI_exp: float, DI_exp: float):
    """Eq. 67 for each row {name: {"SI": .., "DI": ..}}; returns {name: percent}."""
    return {k: relative_error(v["SI"], v["DI"], SI_exp, DI_exp) for k, v in rows.items()}
