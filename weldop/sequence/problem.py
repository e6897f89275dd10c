"""The one cost interface of every sequencer.

A ``Problem`` orders n nodes. ``cost[i, j]`` is the cost from node i to node j (any
extra cost between consecutive joints, a pose change or a detour, goes into it).
With ``start_cost`` and ``end_cost`` it is an open path from a fixed start (the
robot's home) through every node to a fixed end; without them, a closed tour (TSPLIB).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Problem:
    cost: np.ndarray  # (n, n)
    start_cost: np.ndarray | None = None  # (n,), fixed start -> node
    end_cost: np.ndarray | None = None  # (n,), node -> fixed end

    @property
    def n(self) -> int:
        return int(self.cost.shape[0])

    @property
    def closed(self) -> bool:
        return self.start_cost is None

    def length(self, order) -> float:
        """Cost of visiting the nodes in ``order`` (a permutation of range(n))."""
        o = np.asarray(order, dtype=np.intp)
        if len(o) == 0:
            return 0.0
        inner = float(self.cost[o[:-1], o[1:]].sum())
        if self.closed:
            return inner + float(self.cost[o[-1], o[0]])
        return inner + float(self.start_cost[o[0]]) + float(self.end_cost[o[-1]])


def nearest_neighbour(problem: Problem, first: int = 0) -> list[int]:
    """Greedy order: from the start (or node ``first`` of a closed tour) always to the
    cheapest unvisited node. Ties go to the lower index, so it is deterministic."""
    n = problem.n
    if n == 0:
        return []
    visited = np.zeros(n, dtype=bool)
    if problem.closed:
        cur = first
    else:
        cur = int(np.argmin(problem.start_cost))
    order = [cur]
    visited[cur] = True
    for _ in range(n - 1):
        row = np.where(visited, np.inf, problem.cost[cur])
        cur = int(np.argmin(row))
        order.append(cur)
        visited[cur] = True
    return order
