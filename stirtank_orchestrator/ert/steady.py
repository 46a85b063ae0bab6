"""When have SI and DI stopped drifting?

The test (stated once, used everywhere): slide a window of ``n_window`` consecutive frames
(default 30, the thesis's ERT frame count) from the start of the record. In each window fit a
least-squares line to SI(t) and to DI(t). The window is *steady* when, for both indexes, the
fitted change across the window, |slope| × (t_last - t_first), is at most ``drift_tol``
(default 0.02, in index units: a tenth of the experimental RSD of SI at 550 RPM).
Steady state starts at the first steady window; the averaging window runs from there to the
last frame. The scatter reported is the sample standard deviation over that window (the
thesis's error bars). A record that never passes is reported with ``steady = False`` and its
last ``n_window`` frames.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass

import numpy as np

DEFAULT_WINDOW = 30
DEFAULT_DRIFT_TOL = 0.02


@dataclass(frozen=True)
class SteadyState:
    steady: bool
    start: int  # first frame index of the averaging window
    stop: int  # one past the last frame index
    t_start: float
    t_end: float
    n_frames: int
    drift: dict[str, float]  # fitted change across the first steady (or last) window
    mean: dict[str, float]
    std: dict[str, float]
    n_window: int
    drift_tol: float

    def to_mapping(self) -> dict[str, object]:
        return asdict(self)


def _drift(t: np.ndarray, y: np.ndarray) -> float:
    if len(t) < 2 or not np.isfinite(y).all():
        return float("inf")
    tc = t - t.mean()
    den = float((tc * tc).sum())
    if den == 0:
        return float("inf")
    slope = float((tc * (y - y.mean())).sum() / den)
    return abs(slope) * float(t[-1] - t[0])


def detect_steady_state(
    times: Sequence[float],
    series: dict[str, Sequence[float]],
    *,
    n_window: int = DEFAULT_WINDOW,
    drift_tol: float = DEFAULT_DRIFT_TOL,
) -> SteadyState:
    """Apply the module's test to index series (normally {"SI": ..., "DI": ...})."""
    t = np.asarray(times, dtype=float)
    ys = {k: np.asarray(v, dtype=float) for k, v in series.items()}
    n = t.size
    if n == 0:
        raise ValueError("times is empty; need at least one frame")
    for k, y in ys.items():
        if y.shape != (n,):
            raise ValueError(f"series {k!r} has shape {y.shape}, times has ({n},)")
    if n_window < 2:
        raise ValueError(f"n_window must be >= 2 (got {n_window})")
    if not drift_tol > 0:
        raise ValueError(f"drift_tol must be > 0 (got {drift_tol})")
    if np.any(np.diff(t) <= 0):
        raise ValueError("times must be strictly increasing")
    w = min(n_window, n)
    found = None
    for s in range(0, n - w + 1):
        d = {k: _drift(t[s : s + w], y[s : s + w]) for k, y in ys.items()}
        if n >= n_window and all(v <= drift_tol for v in d.values()):
            found = (s, d)
            break
    if found is None:
        s = n - w
        d = {k: _drift(t[s:], y[s:]) for k, y in ys.items()}
        steady, start = False, s
    else:
        steady, (start, d) = True, found
    sl = slice(start, n)
    cnt = n - start
    return SteadyState(
        steady=steady,
        start=start,
        stop=n,
        t_start=float(t[start]),
        t_end=float(t[-1]),
        n_frames=cnt,
        drift=d,
        mean={k: float(y[sl].mean()) for k, y in ys.items()},
        std={k: float(y[sl].std(ddof=1)) if cnt > 1 else 0.0 for k, y in ys.items()},
        n_window=n_window,
        drift_tol=drift_tol,
    )


def mser_steady_state(times: Sequence[float], series: dict[str, Sequence[float]],
                      *, n_window: int = DEFAULT_WINDOW,
                      drift_tol: float = DEFAULT_DRIFT_TOL) -> SteadyState:
    """The averaging window from the series itself: it starts where MSER-5 ends the
    transient (the later of the indexes' cuts) and runs to the last frame.

    Steady when the cut lies inside MSER's search (the first half) and at least
    ``n_window`` frames are left: a cut at the search's end says the transient may still
    be going on. ``drift`` is the fitted change over the window, as in the drift test."""
    from stirtank_orchestrator.ert.uncertainty import MSER_BATCH, mser_truncation

    t = np.asarray(times, dtype=float)
    ys = {k: np.asarray(v, dtype=float) for k, v in series.items()}
    n = t.size
    if n == 0:
        raise ValueError("times is empty; need at least one frame")
    start = max(mser_truncation(y) for y in ys.values())
    limit = (n // MSER_BATCH) // 2 * MSER_BATCH
    steady = n - start >= n_window and (start < limit or start == 0)
    sl = slice(start, n)
    cnt = n - start
    return SteadyState(
        steady=bool(steady), start=start, stop=n, t_start=float(t[start]),
        t_end=float(t[-1]), n_frames=cnt,
        drift={k: _drift(t[sl], y[sl]) for k, y in ys.items()},
        mean={k: float(y[sl].mean()) for k, y in ys.items()},
        std={k: float(y[sl].std(ddof=1)) if cnt > 1 else 0.0 for k, y in ys.items()},
        n_window=n_window, drift_tol=drift_tol)
