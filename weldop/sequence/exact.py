"""Held-Karp dynamic programme: the exact optimum of a small Problem (n <= 13), the
oracle that tests and benchmarks compare the sequencers against."""

from __future__ import annotations

import numpy as np

from weldop.sequence.problem import Problem

MAX_NODES = 13


def _table(problem: Problem) -> tuple[np.ndarray, np.ndarray]:
    """Held-Karp table: dp[mask, j] = cheapest path from the start (node 0 for a closed tour,
    the fixed start otherwise) through exactly ``mask``, ending at j; and each entry's parent."""
    n = problem.n
    c = np.asarray(problem.cost, dtype=float)
    dp = np.full((1 << n, n), np.inf)
    parent = np.full((1 << n, n), -1, dtype=np.int64)
    if problem.closed:
        dp[1, 0] = 0.0
    else:
        for j in range(n):
            dp[1 << j, j] = problem.start_cost[j]
    for mask in sorted(range(1, 1 << n), key=lambda m: bin(m).count("1")):
        row = dp[mask]
        if not np.isfinite(row).any():
            continue
        for j in range(n):
            if mask >> j & 1:
                continue
            cand = row + c[:, j]
            i = int(np.argmin(cand))
            nm = mask | (1 << j)
            if cand[i] < dp[nm, j]:
                dp[nm, j] = cand[i]
                parent[nm, j] = i
    return dp, parent


def held_karp(problem: Problem) -> tuple[list[int], float]:
    """Optimal order and its cost. Closed tours start at node 0 (any rotation is equal)."""
    n = problem.n
    if n > MAX_NODES:
        raise ValueError(f"held_karp is for n <= {MAX_NODES}, got {n}")
    if n == 0:
        return [], 0.0
    dp, parent = _table(problem)
    full = (1 << n) - 1
    closing = np.asarray(problem.cost, dtype=float)[:, 0] if problem.closed else problem.end_cost
    total = dp[full] + closing
    last = int(np.argmin(total))
    best = float(total[last])
    order = []
    mask, j = full, last
    while j >= 0:
        order.append(j)
        pj = int(parent[mask, j])
        mask ^= 1 << j
        j = pj
    order.reverse()
    return order, best


def subset_path_costs(problem: Problem) -> np.ndarray:
    """For every subset (bit mask) of the nodes, the cost of the best open path from the
    fixed start through exactly those nodes to the fixed end (one Held-Karp table serves
    all masks); entry 0 is the empty path start -> end (taken as 0)."""
    n = problem.n
    if n > MAX_NODES + 1:
        raise ValueError(f"subset_path_costs is for n <= {MAX_NODES + 1}, got {n}")
    dp, _ = _table(problem)
    out = np.min(dp + problem.end_cost[None, :], axis=1)
    out[0] = 0.0
    return out


def two_robot_minmax(p1: Problem, p2: Problem, allowed1: np.ndarray | None = None,
                     allowed2: np.ndarray | None = None) -> tuple[float, int]:
    """Exact two-robot min-max: the smallest max(T1(S), T2(complement of S)) over all
    subsets S of the n joints, and that S as a bit mask. p1 and p2 order the same n joints
    for robot 1 and robot 2; ``allowed`` masks rule out joints a robot cannot weld."""
    n = p1.n
    t1, t2 = subset_path_costs(p1), subset_path_costs(p2)
    full = (1 << n) - 1
    masks = np.arange(1 << n)
    if allowed1 is not None:
        t1 = np.where((masks & ~int(allowed1)) == 0, t1, np.inf)
    if allowed2 is not None:
        t2 = np.where((masks & ~int(allowed2)) == 0, t2, np.inf)
    worst = np.maximum(t1, t2[full ^ masks])
    best = int(np.argmin(worst))
    return float(worst[best]), best


def minmax_assignment(problems: list[Problem], allowed: list[int] | None = None) -> float:
    """Exact min-max over any number of robots: the smallest max over robots of their
    best paths, over every assignment of the n joints (all problems order the same n
    joints; ``allowed`` bit masks rule out joints a robot cannot weld). Robot by robot,
    F(M) = min over submasks S of M of max(F_before(M without S), T_robot(S)): 3^n steps
    per robot, for oracles on small cells."""
    n = problems[0].n
    full = (1 << n) - 1
    masks = np.arange(1 << n)
    tables = []
    for k, p in enumerate(problems):
        t = subset_path_costs(p)
        if allowed is not None:
            t = np.where((masks & ~int(allowed[k])) == 0, t, np.inf)
        tables.append(t)
    best = tables[0].copy()
    for t in tables[1:]:
        nxt = np.full(1 << n, np.inf)
        for m in range(1 << n):
            sub = m
            while True:  # every submask of m for this robot, the rest for those before
                v = max(best[m ^ sub], t[sub])
                if v < nxt[m]:
                    nxt[m] = v
                if sub == 0:
                    break
                sub = (sub - 1) & m
        best = nxt
    return float(best[full])
