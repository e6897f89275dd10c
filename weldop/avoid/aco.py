"""Ant-colony local path on the free grid (the paper's parameters).

26-neighbour moves between cube centres; an ant at cube c moves to a free, unvisited
neighbour k with probability proportional to tau(c, k)^alpha * eta_k^beta, where
eta_k = 1 / (distance from k to the goal) (normalised by the current distance, which
leaves the probabilities unchanged and keeps eta^11 finite). After each iteration the
pheromone persists by rho and every ant that reached the goal adds Q / L on its
edges: tau <- rho * tau + sum Q / L (rho = 0.9 read as persistence). alpha = 1,
beta = 11, Q = 5, 50 ants, 50 iterations, tau0 = 0.5. Lengths in grid steps.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

OFFSETS = np.array([(i, j, k) for i in (-1, 0, 1) for j in (-1, 0, 1) for k in (-1, 0, 1) if (i, j, k) != (0, 0, 0)],
                   dtype=np.int64)


@dataclass(frozen=True)
class ACOOptions:
    alpha: float = 1.0
    beta: float = 11.0
    rho: float = 0.9
    q: float = 5.0
    iterations: int = 50
    ants: int = 50
    tau0: float = 0.5
    max_steps_factor: float = 6.0  # an ant gives up after this many times the straight distance in steps


@njit(cache=True, inline="always")
def _pow11(e):
    e2 = e * e
    e4 = e2 * e2
    return e4 * e4 * e2 * e


@njit(cache=True)
def _aco(free, start, goal, offsets, alpha, beta, rho, q, iterations, ants, tau0, max_steps, seed):
    np.random.seed(seed)
    nx, ny, nz = free.shape
    tau = np.full((nx, ny, nz, 26), np.float32(tau0))
    stamp = np.zeros((nx, ny, nz), dtype=np.int64)
    step_len = np.empty(26)
    for k in range(26):
        step_len[k] = np.sqrt(offsets[k, 0] ** 2 + offsets[k, 1] ** 2 + offsets[k, 2] ** 2)
    path = np.empty((max_steps + 1, 3), dtype=np.int64)
    moves = np.empty(max_steps, dtype=np.int64)
    all_moves = np.empty((ants, max_steps), dtype=np.int64)
    all_len = np.zeros(ants)
    all_n = np.zeros(ants, dtype=np.int64)
    all_start = np.empty((ants, 3), dtype=np.int64)
    best = np.empty((max_steps + 1, 3), dtype=np.int64)
    best_n = -1
    best_len = 1e300
    weights = np.empty(26)
    curve = np.empty(iterations)
    tick = 0
    for it in range(iterations):
        for a in range(ants):
            tick += 1
            x, y, z = start[0], start[1], start[2]
            stamp[x, y, z] = tick
            path[0, 0] = x
            path[0, 1] = y
            path[0, 2] = z
            n = 0
            length = 0.0
            reached = False
            while n < max_steps:
                if x == goal[0] and y == goal[1] and z == goal[2]:
                    reached = True
                    break
                d0 = np.sqrt((x - goal[0]) ** 2 + (y - goal[1]) ** 2 + (z - goal[2]) ** 2)
                total = 0.0
                for k in range(26):
                    xx = x + offsets[k, 0]
                    yy = y + offsets[k, 1]
                    zz = z + offsets[k, 2]
                    w = 0.0
                    if 0 <= xx < nx and 0 <= yy < ny and 0 <= zz < nz:
                        if free[xx, yy, zz] and stamp[xx, yy, zz] != tick:
                            d = np.sqrt((xx - goal[0]) ** 2 + (yy - goal[1]) ** 2 + (zz - goal[2]) ** 2)
                            eta = (d0 + 1e-9) / (d + 1e-9) if d > 0 else 1e6
                            t = tau[x, y, z, k]
                            w = (t if alpha == 1.0 else t ** alpha) * (_pow11(eta) if beta == 11.0 else eta ** beta)
                    weights[k] = w
                    total += w
                if total <= 0.0:
                    break
                r = np.random.random() * total
                k = 0
                acc = weights[0]
                while acc < r and k < 25:
                    k += 1
                    acc += weights[k]
                while weights[k] == 0.0 and k > 0:
                    k -= 1
                moves[n] = k
                x += offsets[k, 0]
                y += offsets[k, 1]
                z += offsets[k, 2]
                stamp[x, y, z] = tick
                length += step_len[k]
                n += 1
                path[n, 0] = x
                path[n, 1] = y
                path[n, 2] = z
            if not reached and x == goal[0] and y == goal[1] and z == goal[2]:
                reached = True
            if reached:
                all_n[a] = n
                all_len[a] = length
                all_moves[a, :n] = moves[:n]
                if length < best_len:
                    best_len = length
                    best_n = n
                    best[: n + 1] = path[: n + 1]
            else:
                all_n[a] = -1
        tau *= np.float32(rho)
        for a in range(ants):
            if all_n[a] < 0:
                continue
            x, y, z = start[0], start[1], start[2]
            dep = q / all_len[a]
            for s in range(all_n[a]):
                k = all_moves[a, s]
                tau[x, y, z, k] += np.float32(dep)
                x += offsets[k, 0]
                y += offsets[k, 1]
                z += offsets[k, 2]
        curve[it] = best_len
    return best[: best_n + 1].copy() if best_n >= 0 else np.empty((0, 3), dtype=np.int64), curve


def aco_path(free: np.ndarray, start: np.ndarray, goal: np.ndarray, seed: int,
             options: ACOOptions = ACOOptions()) -> np.ndarray:
    """Best ant path (k, 3) of cube indices from start to goal on ``free``; empty if no ant arrived."""
    dist = float(np.max(np.abs(np.asarray(goal) - np.asarray(start))))
    max_steps = int(max(50, options.max_steps_factor * dist))
    path, _ = _aco(np.ascontiguousarray(free), np.asarray(start, dtype=np.int64), np.asarray(goal, dtype=np.int64),
                   OFFSETS, options.alpha, options.beta, options.rho, options.q, options.iterations, options.ants,
                   options.tau0, max_steps, int(seed))
    return path
