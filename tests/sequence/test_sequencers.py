"""Sequencers against the exact Held-Karp oracle; valid permutations; determinism; TSPLIB."""

import itertools

import numpy as np
import pytest

from weldop.sequence import ALGORITHMS, Problem, nearest_neighbour, solve
from weldop.sequence.exact import held_karp
from weldop.sequence.gcpso import improve
from weldop.sequence.tsplib import bundled, read_tsplib


def random_problem(rng, n, closed):
    xy = rng.random((n, 2)) * 1000
    c = np.sqrt(((xy[:, None] - xy[None]) ** 2).sum(-1))
    if closed:
        return Problem(c)
    home = rng.random(2) * 1000
    d = np.linalg.norm(xy - home, axis=1)
    return Problem(c, d, d + rng.random(n) * 50)  # start and end may differ


def brute_force(p):
    n = p.n
    best = min(itertools.permutations(range(n)), key=p.length)
    return p.length(best)


@pytest.mark.parametrize("closed", [True, False])
def test_held_karp_matches_brute_force(closed):
    rng = np.random.default_rng(5)
    for n in (1, 2, 3, 5, 7):
        p = random_problem(rng, n, closed)
        order, cost = held_karp(p)
        assert sorted(order) == list(range(n))
        assert cost == pytest.approx(p.length(order))
        assert cost == pytest.approx(brute_force(p))


@pytest.mark.parametrize("closed", [True, False])
def test_gcpso_ls_reaches_the_optimum_on_small_instances(closed):
    rng = np.random.default_rng(11)
    for trial in range(6):
        n = int(rng.integers(6, 14))
        p = random_problem(rng, n, closed)
        _, opt = held_karp(p)
        res = solve(p, "gcpso-ls", 40, 100, seed=trial)
        assert res.cost == pytest.approx(opt, rel=1e-9), (n, trial)


@pytest.mark.parametrize("algorithm", sorted(ALGORITHMS))
@pytest.mark.parametrize("closed", [True, False])
def test_every_algorithm_returns_a_valid_permutation(algorithm, closed):
    rng = np.random.default_rng(3)
    for n in (1, 2, 3, 9, 30):
        p = random_problem(rng, n, closed)
        res = solve(p, algorithm, 20, 30, seed=4)
        assert sorted(res.order) == list(range(n))
        assert res.cost == pytest.approx(p.length(res.order))
        assert len(res.curve) == 30
        assert np.all(np.diff(res.curve) <= 1e-9)  # best-so-far never gets worse
        if n >= 9:
            _, opt = held_karp(p) if n <= 13 else (None, 0.0)
            assert res.cost >= opt - 1e-9


@pytest.mark.parametrize("algorithm", sorted(ALGORITHMS))
def test_same_seed_same_order(algorithm):
    p = random_problem(np.random.default_rng(8), 25, False)
    a = solve(p, algorithm, 20, 40, seed=9)
    b = solve(p, algorithm, 20, 40, seed=9)
    assert a.order == b.order and np.array_equal(a.curve, b.curve)


def test_local_search_never_worse_and_two_opt_fixes_a_crossing():
    # square 0-1-2-3 visited as 0-2-1-3 crosses itself; 2-opt must uncross it
    xy = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    c = np.sqrt(((xy[:, None] - xy[None]) ** 2).sum(-1))
    p = Problem(c)
    order, cost = improve(p, np.array([0, 2, 1, 3]))
    assert cost == pytest.approx(4.0)
    rng = np.random.default_rng(1)
    for _ in range(20):
        q = random_problem(rng, 20, bool(rng.integers(2)))
        start = rng.permutation(20)
        better, cost = improve(q, start)
        assert sorted(better.tolist()) == list(range(20))
        assert cost <= q.length(start) + 1e-9


def test_nearest_neighbour_open_path():
    c = np.array([[0, 1, 5], [1, 0, 1], [5, 1, 0]], dtype=float)
    p = Problem(c, np.array([3.0, 0.5, 4.0]), np.array([1.0, 1.0, 1.0]))
    assert nearest_neighbour(p) == [1, 0, 2]


def test_tsplib_reader_nint_distances():
    inst = read_tsplib(bundled("eil51"))
    assert inst.name == "eil51" and inst.cost.shape == (51, 51) and inst.optimum == 426
    # nodes 1 (37, 52) and 2 (49, 49): sqrt(144 + 9) = 12.37 -> 12
    assert inst.cost[0, 1] == 12
    assert np.array_equal(inst.cost, inst.cost.T)
    for name, opt in (("berlin52", 7542), ("eil76", 538), ("kroA100", 21282), ("st70", 675)):
        assert read_tsplib(bundled(name)).optimum == opt
