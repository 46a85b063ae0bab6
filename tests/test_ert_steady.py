"""Steady-state detection: fitted drift over a sliding window."""

from __future__ import annotations

import numpy as np
import pytest

from stirtank_orchestrator.ert.steady import detect_steady_state


def test_ramp_then_plateau_starts_steady_where_drift_vanishes():
    t = np.arange(100) * 0.1
    si = np.minimum(t / 5.0, 1.0)  # ramps until t = 5 s (frame 50), then constant
    di = 0.5 * si
    ss = detect_steady_state(t, {"SI": si, "DI": di}, n_window=30, drift_tol=0.02)
    assert ss.steady
    # a window whose ramp part is k frames long drifts by ~ k·0.02·(fit factor); the first
    # passing window starts just before frame 50, and everything after is averaged
    assert 45 <= ss.start <= 50 and ss.stop == 100
    assert ss.mean["SI"] == pytest.approx(si[ss.start:].mean())
    assert ss.std["SI"] == pytest.approx(si[ss.start:].std(ddof=1))


def test_noisy_plateau_reports_sample_std_as_error_bar():
    rng = np.random.default_rng(0)
    t = np.arange(60) * 0.05
    si = 0.9 + 0.01 * rng.standard_normal(60)
    ss = detect_steady_state(t, {"SI": si, "DI": si - 0.2}, n_window=30, drift_tol=0.02)
    assert ss.steady and ss.start == 0 and ss.n_frames == 60
    assert ss.std["DI"] == pytest.approx(np.std(si, ddof=1))


def test_steadily_drifting_record_is_not_steady():
    t = np.arange(40) * 0.1
    ss = detect_steady_state(t, {"SI": 0.01 * t, "DI": 0 * t}, n_window=30, drift_tol=0.02)
    assert not ss.steady and ss.start == 10 and ss.n_frames == 30
    assert ss.drift["SI"] == pytest.approx(0.01 * 2.9)


def test_too_short_record_is_never_steady():
    t = np.arange(10.0)
    ss = detect_steady_state(t, {"SI": np.ones(10)}, n_window=30)
    assert not ss.steady and ss.n_frames == 10


def test_bad_inputs():
    with pytest.raises(ValueError, match="empty"):
        detect_steady_state([], {"SI": []})
    with pytest.raises(ValueError, match="increasing"):
        detect_steady_state([0, 0], {"SI": [1, 1]})
    with pytest.raises(ValueError, match="shape"):
        detect_steady_state([0, 1], {"SI": [1]})
