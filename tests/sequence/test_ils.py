"""Neighbour-list local search and ILS against brute force and the exact optimum; the
Held-Karp bound against known optima; random instances; the TSP benchmark's CLI."""

import numpy as np
import pytest

from weldop.cli import main
from weldop.errors import InputError
from weldop.sequence import Problem, solve
from weldop.sequence import ils
from weldop.sequence.bound import held_karp_bound
from weldop.sequence.exact import held_karp
from weldop.sequence.gcpso import draw_kicks, improve, search_space
from weldop.sequence.tsplib import best_known_tour, bundled, random_uniform, read_tour, read_tsplib


def euclidean(rng, n):
    xy = rng.random((n, 2)) * 1000
    return np.sqrt(((xy[:, None] - xy[None]) ** 2).sum(-1))


def two_opt_gains(t, c):
    """Every 2-opt move's change of length (brute force over all pairs of tour edges)."""
    n = len(t)
    out = []
    for i in range(n):
        for j in range(i + 2, n):
            a, b, d, e = t[i], t[(i + 1) % n], t[j], t[(j + 1) % n]
            if e == a:
                continue
            out.append(c[a, d] + c[b, e] - c[a, b] - c[d, e])
    return np.array(out)


def relocation_gains(t, c):
    """Every move of one node to between two other neighbours (brute force)."""
    n = len(t)
    out = []
    for i in range(n):
        p, x, nx = t[i - 1], t[i], t[(i + 1) % n]
        removed = c[p, x] + c[x, nx] - c[p, nx]
        for k in range(n):
            a, b = t[k], t[(k + 1) % n]
            if x in (a, b):
                continue
            out.append(c[a, x] + c[x, b] - c[a, b] - removed)
    return np.array(out)


def test_local_optimum_leaves_no_improving_two_opt_or_relocation():
    rng = np.random.default_rng(2)
    for n in (5, 9, 17, 40):
        c = euclidean(rng, n)
        t = rng.permutation(n).astype(np.int64)
        length = ils.local_optimum(t, c, ils.neighbour_lists(c, n - 1))
        assert sorted(t.tolist()) == list(range(n))
        assert length == pytest.approx(ils.tour_length(t, c))
        assert two_opt_gains(t, c).min() > -1e-9
        assert relocation_gains(t, c).min() > -1e-9


def test_iterated_local_search_keeps_a_permutation_and_never_gets_longer():
    rng = np.random.default_rng(4)
    for n in (8, 12, 60, 200):
        c = euclidean(rng, n)
        t = rng.permutation(n).astype(np.int64)
        neigh = ils.neighbour_lists(c, 8)
        start = ils.local_optimum(t.copy(), c, neigh)
        kicks = draw_kicks(rng, n, ils.ILSOptions(kicks_per_node=20, segment=30))
        length = ils.iterated_local_search(t, c, neigh, *kicks, ils.tolerance(c))
        assert sorted(t.tolist()) == list(range(n))
        assert length == pytest.approx(ils.tour_length(t, c))
        assert length <= start + 1e-9


@pytest.mark.parametrize("closed", [True, False])
def test_polished_order_is_the_exact_optimum_on_small_problems(closed):
    rng = np.random.default_rng(6)
    for trial in range(8):
        n = int(rng.integers(8, 13))
        c = euclidean(rng, n)
        p = Problem(c) if closed else Problem(c, 100 + rng.random(n) * 300, rng.random(n) * 300)
        order, cost = improve(p, rng.permutation(n), search_space(p, 8), draw_kicks(rng, n + 2, ils.ILSOptions()))
        assert cost == pytest.approx(p.length(order))
        assert cost == pytest.approx(held_karp(p)[1], rel=1e-12), (n, trial)


def test_open_path_takes_the_cheaper_direction_of_asymmetric_costs():
    # the search sees 0-1-2 and 2-1-0 alike (costs averaged); only 0 -> 1 -> 2 is cheap
    c = np.array([[0, 1, 100], [10, 0, 1], [100, 10, 0]], dtype=float)
    p = Problem(c, np.zeros(3), np.zeros(3))
    order, cost = improve(p, np.array([2, 1, 0]))
    assert order.tolist() == [0, 1, 2] and cost == 2.0


def test_large_float_costs_with_ties_terminate():
    # a 3 x 4 grid at spacings of ~1e6: equal-cost 2-opt moves round to "gains" of
    # ~2e-10 and undid each other for ever under an absolute tolerance of 1e-10
    xy = np.array([(i * 1155417.33, j * 429743.65) for i in range(3) for j in range(4)])
    c = np.sqrt(((xy[:, None] - xy[None]) ** 2).sum(-1))
    order, cost = improve(Problem(c), np.array([1, 7, 6, 10, 11, 3, 4, 5, 8, 0, 9, 2]))
    assert sorted(order.tolist()) == list(range(12)) and cost <= Problem(c).length([1, 7, 6, 10, 11, 3, 4, 5,
                                                                                      8, 0, 9, 2])


def test_empty_and_tiny_problems():
    assert ils.tour_length(np.zeros(0, dtype=np.int64), np.zeros((0, 0))) == 0.0
    for n in (1, 2, 3):
        c = np.ones((n, n)) - np.eye(n)
        order, cost = improve(Problem(c, np.ones(n), np.ones(n)), np.arange(n))
        assert sorted(order.tolist()) == list(range(n)) and cost == 2.0 + (n - 1)


def test_gcpso_ls_solves_kroa100_to_the_optimum():
    inst = read_tsplib(bundled("kroA100"))
    res = solve(Problem(inst.cost), "gcpso-ls", 20, 40, seed=1)
    assert res.cost == inst.optimum == 21282


def test_held_karp_bound_is_below_and_near_the_optimum():
    for name in ("eil51", "berlin52", "st70", "kroA100"):
        inst = read_tsplib(bundled(name))
        bound = held_karp_bound(inst.cost, inst.optimum * 1.05)
        assert 0.98 * inst.optimum <= bound <= inst.optimum, name
    rng = np.random.default_rng(9)
    for _ in range(40):
        c = euclidean(rng, int(rng.integers(4, 12)))
        _, opt = held_karp(Problem(c))
        assert held_karp_bound(c, 1.2 * opt) <= opt


def test_pr1002_is_bundled_with_its_optimum():
    inst = read_tsplib(bundled("pr1002"))
    assert inst.cost.shape == (1002, 1002) and inst.optimum == 259045
    assert inst.cost[0, 1] == 1254  # (1150, 4000) - (1050, 2750): sqrt(100^2 + 1250^2) = 1253.99


def test_random_instances_are_reproducible_euc_2d():
    a, b = random_uniform(50, 3), random_uniform(50, 3)
    assert np.array_equal(a.cost, b.cost) and not np.array_equal(a.cost, random_uniform(50, 4).cost)
    assert np.array_equal(a.cost, a.cost.T) and np.all(a.cost == np.round(a.cost)) and a.optimum is None


def test_bench_tsp_random_reports_the_gap_to_the_bound(capsys):
    assert main(["bench", "tsp", "--random", "60", "--algorithms", "gcpso-ls", "--runs", "2", "--quiet"]) == 0
    out = capsys.readouterr().out
    row = next(line for line in out.splitlines() if line.startswith("rand60-s1"))
    fields = row.split()
    assert fields[1] == "gcpso-ls" and fields[2:4] == ["HK", "bound"]
    best, mean = float(fields[5]), float(fields[6])
    assert 0.0 <= best <= mean < 3.0  # at or above the bound, and near it


def test_the_bundled_best_known_tour_of_rand1000_is_as_long_as_it_says_and_2_opt_optimal():
    import re

    inst = random_uniform(1000, 1)
    tour = best_known_tour(inst)
    text = bundled("rand1000-s1").with_suffix(".tour").read_text()
    stated = float(re.search(r"length (\d+)", text).group(1))
    xy = np.random.default_rng([1000, 1]).integers(0, 1_000_000, size=(1000, 2)).astype(float)
    nxt = np.roll(tour, -1)
    edge = np.floor(np.hypot(*(xy[tour] - xy[nxt]).T) + 0.5)  # EUC_2D from the coordinates, not the matrix
    assert edge.sum() == stated == Problem(inst.cost).length(tour)
    # no 2-opt move shortens it: edges (i, i+1) and (j, j+1) replaced by (i, j) and (i+1, j+1)
    c = inst.cost
    gain = edge[:, None] + edge[None, :] - c[tour[:, None], tour[None, :]] - c[nxt[:, None], nxt[None, :]]
    k = np.arange(1000)
    same_or_next = np.abs(k[:, None] - k[None, :]) % 999 <= 1  # one edge, or two sharing a node
    assert np.where(same_or_next, -np.inf, gain).max() <= 0.0
    assert best_known_tour(random_uniform(60, 1)) is None


def test_a_tour_file_missing_a_node_is_refused(tmp_path):
    p = tmp_path / "t.tour"
    p.write_text("NAME : t\nTYPE : TOUR\nDIMENSION : 4\nTOUR_SECTION\n1\n2\n2\n4\n-1\nEOF\n")
    with pytest.raises(InputError, match="each of the 4 nodes once"):
        read_tour(p, 4)
    p.write_text("TOUR_SECTION\n3 1\n4 2\n-1\n")
    assert read_tour(p, 4).tolist() == [2, 0, 3, 1]
    p.write_text("TOUR_SECTION\n3 1\nfour 2\n-1\n")
    with pytest.raises(InputError, match="expected node numbers, got 'four'"):
        read_tour(p, 4)


def test_bench_tsp_refuses_a_silly_random_size(capsys):
    assert main(["bench", "tsp", "--random", "3"]) == 2
    assert "--random" in capsys.readouterr().err
