"""Pareto front of (cost, error) on a hand-made set of points."""

from __future__ import annotations

import math

import pytest

from stirtank_orchestrator.report.pareto import pareto_front


def test_front_of_hand_made_points():
    #        A   B   C   D   E   F   G         H (= A)
    costs = [1., 2., 3., 4., 2., 5., math.nan, 1.]
    errs = [10., 5., 5., 1., 8., 1., 0., 10.]
    # C is beaten by B (cheaper, same error), E by B (same cost, lower error), F by D
    # (cheaper, same error); G has no cost; A and H are equal so neither dominates
    assert pareto_front(costs, errs) == [0, 7, 1, 3]


def test_single_point_and_empty_sets():
    assert pareto_front([3.0], [2.0]) == [0]
    assert pareto_front([], []) == []
    assert pareto_front([1.0, 2.0], [math.inf, 1.0]) == [1]


def test_a_point_better_on_both_axes_takes_the_whole_front():
    assert pareto_front([5.0, 1.0, 3.0], [5.0, 0.5, 2.0]) == [1]


def test_mismatched_lengths_are_refused():
    with pytest.raises(ValueError, match="same"):
        pareto_front([1.0, 2.0], [1.0])
