"""Held-Karp dynamic programme: the exact optimum of a small Problem (n <= 13), the
oracle that tests and benchmarks compare the sequencers against."""

from __future__ import annotations

import numpy as np

from weldop.sequence.problem import Problem

MAX_NODES = 13


def held_karp(problem: Problem) -> tuple[list[int], float]:
    """Optimal order and its cost. Closed tours start at node 0 (any rotation is equal)."""
    n = problem.n
    if n > MAX_NODES:
        raise ValueError(f"held_karp is for n <= {MAX_NODES}, got {n}")
    if n == 0:
        return [], 0.0
    c = np.asarray(problem.cost, dtype=float)
    full = (1 << n) - 1
    dp = np.full((1 << n, n), np.inf)
    parent = np.full((1 << n, n), -1, dtype=np.int64)
    if problem.closed:
        dp[1, 0] = 0.0
    else:
        for j in range(n):
            dp[1 << j, j] = problem.start_cost[j]
    masks = sorted(range(1, 1 << n), key=lambda m: bin(m).count("1"))
    for mask in masks:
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
    closing = c[:, 0] if problem.closed else problem.end_cost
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
