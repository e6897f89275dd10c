"""The exact min-max over any number of robots against brute force: every assignment of
the joints to the robots, every order of each robot's joints."""

import itertools

import numpy as np
import pytest

from weldop.sequence import Problem
from weldop.sequence.exact import minmax_assignment, two_robot_minmax


def brute(problems, allowed):
    n = problems[0].n
    best = np.inf
    for owners in itertools.product(range(len(problems)), repeat=n):
        if any(not allowed[r] >> k & 1 for k, r in enumerate(owners)):
            continue
        worst = 0.0
        for r, p in enumerate(problems):
            nodes = [k for k in range(n) if owners[k] == r]
            if nodes:
                worst = max(worst, min(p.length(list(o)) for o in itertools.permutations(nodes)))
        best = min(best, worst)
    return best


@pytest.mark.parametrize("robots", [2, 3, 4])
def test_minmax_assignment_matches_brute_force(robots):
    rng = np.random.default_rng(robots)
    n = 6
    xy = rng.random((n, 2))
    c = np.sqrt(((xy[:, None] - xy[None]) ** 2).sum(-1))
    problems = []
    for h in rng.uniform(-1, 2, (robots, 2)):
        d = np.linalg.norm(xy - h, axis=1)
        problems.append(Problem(c, d, d))
    allowed = [int(m) | (1 << r) for r, m in enumerate(rng.integers(0, 1 << n, robots))]  # some joints ruled out
    allowed[0] |= (1 << n) - 1  # robot 1 reaches every joint: an assignment exists
    assert minmax_assignment(problems, allowed) == pytest.approx(brute(problems, allowed))
    if robots == 2:
        assert minmax_assignment(problems, allowed) == pytest.approx(two_robot_minmax(*problems, *allowed)[0])
