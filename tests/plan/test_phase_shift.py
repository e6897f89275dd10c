"""Cyclic shifts of a robot's order (``cyclic_shifts``) against brute force: every shift's
whole tour cost computed from the cost matrix, the cheapest returned in order."""

import numpy as np
import pytest

from weldop.plan.pipeline import cyclic_shifts
from weldop.sequence import Problem


def tour_cost(problem: Problem, x: list[int]) -> float:
    return float(problem.start_cost[x[0]] + sum(problem.cost[a, b] for a, b in zip(x[:-1], x[1:]))
                 + problem.end_cost[x[-1]])


@pytest.mark.parametrize("seed", range(6))
def test_cyclic_shifts_are_the_cheapest_rotations_by_brute_force(seed):
    rng = np.random.default_rng(seed)
    n = 9
    cost = rng.uniform(0.2, 2.0, (n, n))  # asymmetric, as measured air moves may be
    problem = Problem(cost, rng.uniform(0.5, 3.0, n), rng.uniform(0.5, 3.0, n))
    ids = [10 + 3 * k for k in range(n)]  # joint ids, not matrix rows
    pos = {j: k for k, j in enumerate(ids)}
    order = [ids[k] for k in rng.permutation(n)]
    rotations = [order[k:] + order[:k] for k in range(1, n)]
    costs = [tour_cost(problem, [pos[j] for j in r]) for r in rotations]
    expected = [rotations[k] for k in sorted(range(n - 1), key=lambda k: (costs[k], k))[:3]]
    assert cyclic_shifts(problem, pos, order, 3) == expected
    assert cyclic_shifts(problem, pos, order, 100) == [rotations[k] for k in sorted(range(n - 1),
                                                                                    key=lambda k: (costs[k], k))]
    assert cyclic_shifts(problem, pos, order, 0) == [] and cyclic_shifts(problem, pos, order[:1], 3) == []
