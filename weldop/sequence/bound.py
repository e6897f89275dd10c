"""Held-Karp lower bound of a closed symmetric tour: the oracle for instances whose
optimum is unknown (``weldop bench tsp --random``).

A 1-tree (a spanning tree of nodes 1 .. n-1 plus node 0's two cheapest edges) costs
no more than any tour; so does it on the costs c_ij + pi_i + pi_j, less 2 sum(pi), for
every pi. Subgradient ascent on pi (Held & Karp 1971; Held, Wolfe & Crowder 1974:
step lambda (U - L) / |g|^2 with g = degree - 2, lambda halved when the bound stalls)
raises the bound towards the optimum. The value returned is the best such 1-tree cost
less 1e-12 of it (a 1-tree that is a tour rounds to within an ulp of the optimum, either
side), so it is a true lower bound however far the ascent got; on random uniform instances it
lies about 0.7 % below the optimum (Johnson & McGeoch), on TSPLIB within 1-2 %.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from weldop.compiled import kernel


@dataclass(frozen=True)
class BoundOptions:
    iterations: int = 2000  # subgradient steps at most
    stall: int = 40  # steps without a better bound before lambda is halved
    lambda_start: float = 2.0
    lambda_end: float = 1e-5  # stop once lambda falls below this


@kernel("f8(f8[:, ::1], f8[::1], i8[::1])")
def one_tree(c, pi, degree):
    """Cost of the cheapest 1-tree on c_ij + pi_i + pi_j (Prim on nodes 1 .. n-1, O(n^2)),
    less 2 sum(pi); ``degree`` receives each node's degree in it."""
    n = c.shape[0]
    inf = np.inf
    key = np.full(n, inf)
    parent = np.full(n, -1, dtype=np.int64)
    used = np.zeros(n, dtype=np.bool_)
    degree[:] = 0
    total = 0.0
    key[1] = 0.0
    for _ in range(n - 1):
        u = -1
        best = inf
        for v in range(1, n):
            if not used[v] and key[v] < best:
                best = key[v]
                u = v
        used[u] = True
        if parent[u] >= 0:
            total += best
            degree[u] += 1
            degree[parent[u]] += 1
        for v in range(1, n):
            if not used[v]:
                w = c[u, v] + pi[u] + pi[v]
                if w < key[v]:
                    key[v] = w
                    parent[v] = u
    first = inf
    second = inf
    a = -1
    b = -1
    for v in range(1, n):
        w = c[0, v] + pi[0] + pi[v]
        if w < first:
            second, b = first, a
            first, a = w, v
        elif w < second:
            second, b = w, v
    total += first + second
    degree[0] = 2
    degree[a] += 1
    degree[b] += 1
    return total - 2.0 * pi.sum()


def held_karp_bound(cost: np.ndarray, upper: float, options: BoundOptions = BoundOptions()) -> float:
    """The best 1-tree bound found (a lower bound of the optimal closed tour of the
    symmetric ``cost``); ``upper`` is a known tour's length (it sizes the steps; with
    fewer than 3 nodes every tour is the same, and it is returned)."""
    c = np.ascontiguousarray(cost, dtype=np.float64)
    n = c.shape[0]
    if n < 3:
        return float(upper)
    pi = np.zeros(n)
    degree = np.zeros(n, dtype=np.int64)
    best = -np.inf
    lam, since = options.lambda_start, 0
    for _ in range(options.iterations):
        value = float(one_tree(c, pi, degree))
        if value > best + 1e-9 * abs(value):
            best, since = value, 0
        else:
            since += 1
            if since >= options.stall:
                lam, since = lam / 2.0, 0
                if lam < options.lambda_end:
                    break
        g = degree - 2.0
        norm = float(g @ g)
        if norm == 0.0:  # the 1-tree is a tour: the bound is the optimum
            break
        pi += lam * (upper - value) / norm * g
    return best - 1e-12 * abs(best)
