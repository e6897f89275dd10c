"""Ant-colony local path on the free grid (the paper's parameters).

26-neighbour moves between cube centres; an ant at cube c moves to a free, unvisited
neighbour k with probability proportional to tau(c, k)^alpha * eta_k^beta, where
eta_k = 1 / (distance from k to the goal) (normalised by the current distance, which
leaves the probabilities unchanged and keeps eta^11 finite). After each iteration the
pheromone persists by rho and every ant that reached the goal adds Q / L on its
edges: tau <- rho * tau + sum Q / L (rho = 0.9 read as persistence). alpha = 1,
beta = 11, Q = 5, 50 ants, 50 iterations, tau0 = 0.5. Lengths in grid steps.
Evaporation is kept as one scale factor for the whole array (tau = scale * stored):
an ant's choice at a cube depends only on the ratios of its neighbours' weights, in
which the common factor cancels, so the colony is the same without touching every
edge of the box each iteration.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from weldop.compiled import kernel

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
    give_up_iterations: int = 10  # the colony stops when no ant has arrived in this many iterations


def step_lengths(offsets: np.ndarray) -> np.ndarray:
    """Length of each neighbour move (cube pitches): 1, sqrt(2) or sqrt(3)."""
    return np.sqrt((offsets * offsets).sum(axis=1).astype(float))


def _aco(attract, start, goal, offsets, alpha, rho, q, iterations, ants, tau0, max_steps, seed, give_up):
    """``attract``: eta^beta per cube (0 where blocked), with a blocked border one cube wide.
    The colony stops after ``give_up`` iterations in which no ant arrived. Returns the
    best path, the best length after each iteration (1e300: none yet, also for the
    iterations not run) and the number of iterations run. The kernel's arrays are made
    here: numba compiles every numpy allocation a kernel makes (each array kind anew),
    1.0 of the kernel's 2.7 s on a fresh machine."""
    cells = attract.size
    rows = min(cells, iterations * ants * max_steps + 1)
    # pheromone per direction of the cubes an arrived ant left, a row each in the order
    # they were first laid on (filled with tau0 then; a cube without a row is tau0 every
    # way): the rows lie together in memory, not one per page of a table of every cube
    # (hundreds of MB at a fine pitch), and the walks, most of whose cubes no arrived ant
    # left, read no row there (the sample's colonies: 0.64x the time of a row per cube
    # stood on, the same paths)
    slot = np.zeros(cells, dtype=np.int32)  # row of a cube's pheromone in tau + 1 (0: none yet)
    tau = np.empty((rows, 26), dtype=np.float32)
    stamp = np.zeros(cells, dtype=np.int32)  # the ant that last stood on a cube (its walk avoids them)
    walk = np.empty((3, max_steps + 1), dtype=np.int64)  # the ant's cubes, its moves, the best path
    ant_moves = np.empty((ants, max_steps), dtype=np.int64)  # each ant's moves,
    ant_n, ant_len = np.zeros(ants, dtype=np.int64), np.zeros(ants)  # their count (-1: not arrived), length
    curve = np.full(iterations, 1e300)
    _, ny, nz = attract.shape
    step_len = step_lengths(offsets)
    step_id = ((offsets[:, 0] * ny + offsets[:, 1]) * nz + offsets[:, 2]).astype(np.int64)
    best_n, ran = _colony(attract.reshape(-1), ny, nz, start, goal, alpha, rho, q, iterations, ants, tau0, max_steps,
                          seed, give_up, step_len, step_id, slot, tau, stamp, walk, ant_moves, ant_n, ant_len,
                          np.zeros(26), curve)
    best = walk[2, :best_n + 1]
    return np.stack([best // (ny * nz), (best // nz) % ny, best % nz], axis=1), curve, ran


@kernel("UniTuple(i8, 2)(f8[::1], i8, i8, i8[::1], i8[::1], f8, f8, f8, i8, i8, f8, i8, i8, i8, f8[::1], "
        "i8[::1], i4[::1], f4[:, ::1], i4[::1], i8[:, ::1], i8[:, ::1], i8[::1], f8[::1], f8[::1], "
        "f8[::1])")
def _colony(flat, ny, nz, start, goal, alpha, rho, q, iterations, ants, tau0, max_steps, seed, give_up, step_len,
            step_id, slot, tau, stamp, walk, all_moves, all_n, all_len, weights, curve):
    """The colony of ``_aco`` in the arrays it made (``flat``: its ``attract`` flattened,
    of shape (., ny, nz)): (moves of the best path, whose cubes are ``walk[2]``, -1 if
    no ant arrived; iterations run). Cubes are addressed by their index in the C-ordered
    array (a neighbour is the index plus a constant per direction): the same walks as
    3-D indexing, with one addition per neighbour instead of three index products."""
    np.random.seed(seed)
    used = 0
    path, moves, best = walk[0], walk[1], walk[2]
    start_id = (start[0] * ny + start[1]) * nz + start[2]
    goal_id = (goal[0] * ny + goal[1]) * nz + goal[2]
    best_n = -1
    best_len = 1e300
    tick = 0
    ran = 0
    scale = 1.0  # tau = scale * stored tau (evaporation applied lazily)
    for it in range(iterations):
        for a in range(ants):
            tick += 1
            tk = np.int32(tick)
            p = start_id
            stamp[p] = tk
            path[0] = p
            n = 0
            length = 0.0
            reached = False
            while n < max_steps:
                if p == goal_id:
                    reached = True
                    break
                r0 = slot[p] - 1
                total = 0.0
                if r0 < 0:  # no arrived ant has left this cube: tau0 every way, no row read
                    t = np.float32(tau0)
                    ta = t if alpha == 1.0 else t ** alpha
                    for k in range(26):
                        nb = p + step_id[k]
                        w = 0.0
                        if stamp[nb] != tk:
                            w = ta * flat[nb]
                        weights[k] = w
                        total += w
                else:
                    row = tau[r0]
                    for k in range(26):
                        nb = p + step_id[k]
                        w = 0.0
                        if stamp[nb] != tk:
                            t = row[k]
                            w = (t if alpha == 1.0 else t ** alpha) * flat[nb]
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
                p += step_id[k]
                stamp[p] = tk
                length += step_len[k]
                n += 1
                path[n] = p
            if not reached and p == goal_id:
                reached = True
            if reached:
                all_n[a] = n
                all_len[a] = length
                for s in range(n):  # element loops, not slice copies: those compile numba's shape-error
                    all_moves[a, s] = moves[s]  # messages (seconds on a fresh machine)
                if length < best_len:
                    best_len = length
                    best_n = n
                    for s in range(n + 1):
                        best[s] = path[s]
            else:
                all_n[a] = -1
        scale *= rho
        for a in range(ants):
            if all_n[a] < 0:
                continue
            p = start_id
            dep = q / all_len[a] / scale
            for s in range(all_n[a]):
                k = all_moves[a, s]
                if slot[p] == 0:
                    slot[p] = used + 1
                    for j in range(26):
                        tau[used, j] = np.float32(tau0)
                    used += 1
                tau[slot[p] - 1, k] += np.float32(dep)
                p += step_id[k]
        curve[it] = best_len
        ran = it + 1
        if best_n < 0 and it + 1 >= give_up:
            break
    return best_n, ran


def aco_path(free: np.ndarray, start: np.ndarray, goal: np.ndarray, seed: int,
             options: ACOOptions = ACOOptions()) -> np.ndarray:
    """Best ant path (k, 3) of cube indices from start to goal on ``free``; empty if no ant
    arrived. On the fine 3-D grid the heuristic's pull is weak far from the goal (the
    neighbours' eta^11 differ by a few per cent 200 cubes away), so behind a wall the
    ants wander their whole step budget and none may arrive: a colony with no arrival in
    ``give_up_iterations`` stops there (the caller takes the A* path) instead of running
    its remaining iterations for nothing."""
    start, goal = np.asarray(start, dtype=np.int64), np.asarray(goal, dtype=np.int64)
    dist = float(np.max(np.abs(goal - start)))
    max_steps = int(max(50, options.max_steps_factor * dist))
    # eta^beta per cube, once: eta = 1 / distance to the goal (the per-step normalisation by
    # the current distance is a common factor of the neighbours' weights and cancels)
    ax = [(np.arange(n, dtype=float) - g) ** 2 for n, g in zip(free.shape, goal)]
    d = np.sqrt(ax[0][:, None, None] + ax[1][None, :, None] + ax[2][None, None, :])
    attract = np.where(free, np.maximum(d, 1e-3) ** -options.beta, 0.0)
    attract = np.pad(attract, 1)  # a blocked border: no bounds checks in the walk
    path, _, _ = _aco(attract, start + 1, goal + 1, OFFSETS, options.alpha, options.rho, options.q,
                      options.iterations, options.ants, options.tau0, max_steps, int(seed),
                      options.give_up_iterations)
    return path - 1 if len(path) else path


def _astar(free, start, goal, offsets):
    """Weighted A* (heuristic x 3) over 26-neighbour moves with Euclidean step costs
    (binary heap): the cube indices (k, 3) of the path, empty if none. The kernel's
    arrays are made here (numba would compile each numpy allocation in it)."""
    size = free.size
    # per cube 0 unseen (g infinite, no parent), 1 open (g and parent set), 2 closed: one
    # byte cleared per cube instead of three full tables
    state = np.zeros(size, dtype=np.uint8)
    g, parent = np.empty(size), np.empty(size, dtype=np.int64)
    heap_f, heap_i = np.empty(size + 16), np.empty(size + 16, dtype=np.int64)
    steps = step_lengths(offsets)
    count = _astar_search(free, start, goal, offsets, state, g, parent, heap_f, heap_i, steps)
    out = np.empty((count, 3), dtype=np.int64)
    ny, nz = free.shape[1], free.shape[2]
    c = (goal[0] * ny + goal[1]) * nz + goal[2]
    for k in range(count - 1, -1, -1):
        out[k] = (c // (ny * nz), (c // nz) % ny, c % nz)
        c = parent[c]
    return out


@kernel("i8(b1[:, :, ::1], i8[::1], i8[::1], i8[:, ::1], u1[::1], f8[::1], i8[::1], f8[::1], i8[::1], "
        "f8[::1])")
def _astar_search(free, start, goal, offsets, state, g, parent, heap_f, heap_i, steps):
    """The search of ``_astar`` in the arrays it made: the path's cube count (0: none),
    its cubes the goal's chain in ``parent``."""
    nx, ny, nz = free.shape
    s_id = (start[0] * ny + start[1]) * nz + start[2]
    goal_id = (goal[0] * ny + goal[1]) * nz + goal[2]
    g[s_id] = 0.0
    parent[s_id] = -1
    state[s_id] = 1
    n = 0
    heap_f[0] = 0.0
    heap_i[0] = s_id
    n = 1
    while n > 0:
        # pop
        cur = heap_i[0]
        n -= 1
        last_f = heap_f[n]
        last_i = heap_i[n]
        pos = 0
        while True:
            c = 2 * pos + 1
            if c >= n:
                break
            if c + 1 < n and heap_f[c + 1] < heap_f[c]:
                c += 1
            if heap_f[c] < last_f:
                heap_f[pos] = heap_f[c]
                heap_i[pos] = heap_i[c]
                pos = c
            else:
                break
        heap_f[pos] = last_f
        heap_i[pos] = last_i
        if state[cur] == 2:
            continue
        state[cur] = 2
        if cur == goal_id:
            break
        x = cur // (ny * nz)
        y = (cur // nz) % ny
        z = cur % nz
        for k in range(26):
            xx = x + offsets[k, 0]
            yy = y + offsets[k, 1]
            zz = z + offsets[k, 2]
            if not (0 <= xx < nx and 0 <= yy < ny and 0 <= zz < nz) or not free[xx, yy, zz]:
                continue
            nid = (xx * ny + yy) * nz + zz
            ng = g[cur] + steps[k]
            if (state[nid] == 0 or (state[nid] == 1 and ng < g[nid])) and n < heap_f.shape[0]:
                g[nid] = ng
                parent[nid] = cur
                state[nid] = 1
                h = np.sqrt((xx - goal[0]) ** 2 + (yy - goal[1]) ** 2 + (zz - goal[2]) ** 2)
                # push
                pos = n
                n += 1
                fval = ng + 3.0 * h  # weighted A*: a quick estimate, shortcut afterwards
                while pos > 0:
                    par = (pos - 1) // 2
                    if heap_f[par] > fval:
                        heap_f[pos] = heap_f[par]
                        heap_i[pos] = heap_i[par]
                        pos = par
                    else:
                        break
                heap_f[pos] = fval
                heap_i[pos] = nid
    if state[goal_id] != 2:
        return 0
    count = 0
    c = goal_id
    while c != -1:
        count += 1
        c = parent[c]
    return count


def shortest_grid_path(free: np.ndarray, start: np.ndarray, goal: np.ndarray) -> np.ndarray:
    """A short 26-neighbour path (weighted A*, deterministic); the planner's quick detour estimate."""
    return _astar(np.ascontiguousarray(free), np.asarray(start, dtype=np.int64), np.asarray(goal, dtype=np.int64),
                  OFFSETS)


@kernel("i8(b1[:, :, :], i8[:], f8[:], f8, f8[:], f8[:], f8)")
def segment_mask_check(free, lo, origin, pitch, a, b, step):
    """Sample the segment a-b every ``step``; return 0 if a sample inside the mask is blocked,
    1 if all samples are inside the mask and free, 2 if all inside ones are free but some lie
    outside the mask (the caller checks those exactly)."""
    d = np.sqrt(((b - a) ** 2).sum())
    n = max(1, int(np.ceil(d / step)))
    nx, ny, nz = free.shape
    outside = False
    for k in range(n + 1):
        t = k / n
        px = a[0] + t * (b[0] - a[0])
        py = a[1] + t * (b[1] - a[1])
        pz = a[2] + t * (b[2] - a[2])
        i = int(np.floor((px - origin[0]) / pitch + 0.5)) - lo[0]
        j = int(np.floor((py - origin[1]) / pitch + 0.5)) - lo[1]
        m = int(np.floor((pz - origin[2]) / pitch + 0.5)) - lo[2]
        if 0 <= i < nx and 0 <= j < ny and 0 <= m < nz:
            if not free[i, j, m]:
                return 0
        else:
            outside = True
    return 2 if outside else 1
