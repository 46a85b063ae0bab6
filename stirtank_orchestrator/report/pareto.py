"""Pareto front of (cost, error): the runs no other run beats on both at once."""

from __future__ import annotations

import math
from collections.abc import Sequence


def pareto_front(costs: Sequence[float], errors: Sequence[float]) -> list[int]:
    """Indexes of the non-dominated points, cheapest first; both axes are minimised.

    Point i is dominated when some j has cost_j <= cost_i and error_j <= error_i with at
    least one strict. Points with a non-finite cost or error are never on the front. Equal
    points are all kept (neither dominates the other).
    """
    if len(costs) != len(errors):
        raise ValueError(f"costs has {len(costs)} values, errors {len(errors)}; need the same")
    ok = [i for i in range(len(costs)) if math.isfinite(costs[i]) and math.isfinite(errors[i])]
    front = []
    for i in ok:
        ci, ei = costs[i], errors[i]
        dominated = any(
            costs[j] <= ci and errors[j] <= ei and (costs[j] < ci or errors[j] < ei) for j in ok
        )
        if not dominated:
            front.append(i)
    return sorted(front, key=lambda i: (costs[i], errors[i], i))
