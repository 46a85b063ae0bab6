"""Scene basset: the solver's window + tail history force vs the full integral (1 %)."""

import pytest

from stirtank_orchestrator.verify import basset

pytestmark = [pytest.mark.solver]


def test_window_tail_within_1pct_of_direct_quadrature_and_fixed_memory():
    r = basset.run(basset.DEFAULTS)
    assert abs(r.relative_error["ramp_window_tail_vs_direct"]) <= 0.01
    assert abs(r.relative_error["sine_window_tail_vs_direct"]) <= 0.01
    # 19 vectors per particle (f, g_0..g_6, 10 tail integrals, force) at every checkpoint
    assert r.measured["state_values_per_particle"] == 57
    assert r.relative_error["state_size_growth"] == 0
    # the ramp's force grows like sqrt(t): within a few % of 2 c_B a sqrt(t) (the
    # particle's own reaction slows its cell's fluid by ~1.5 %)
    assert abs(r.relative_error["ramp_vs_exact"]) < 0.05
    # stopped at 0.15 s and continued from DEM/restart/basset.0.15: the same force at
    # 0.3 s as the run that never stopped (a lost history would give ~30 % less)
    assert abs(r.relative_error["restart_vs_continuous"]) <= basset.RESTART_TARGET
    assert r.passed
