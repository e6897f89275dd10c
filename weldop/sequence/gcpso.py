"""Discrete group-competition PSO (GC-PSO), as the paper defines it, and its memetic
production mode ``gcpso-ls``.

Per iteration t (of T), with the swap algebra of ``weldop.sequence.swaps``:
- every G = 10 iterations (and at the start) the best 20 % of the particles by
  current cost become leaders; every follower is assigned to a leader drawn uniformly
  at random, so group sizes are uneven;
- leader i: v <- w (x) v + |xi| (x) v with xi ~ N(0, sigma^2), sigma^2 = 1 if f_i < f_k
  else exp((f_k - f_i) / |f_i + eps|) for another leader k drawn at random;
- follower i of leader j1: v <- w (x) v + (s1 r1) (x) (x_j1 - x_i) + (s2 r2) (x) (x_j2 - x_i),
  s1 = exp((f_i - f_j1) / (|f_i| + eps)), s2 = exp(f_j2 - f_i), j2 a leader of another
  group drawn at random, r1, r2 ~ U(0, 1);
- x <- x (+) v; w decays exponentially from 0.9 to 0.4: w_t = 0.9 (0.4 / 0.9)^(t / (T - 1));
- pbest of every particle and gbest are kept; the result is gbest.

Readings where the paper is ambiguous (kept on purpose):
- a coefficient times a velocity keeps each swap with that probability, clipped to
  [0, 1] (so exp(...) > 1 means "keep all"); the Gaussian term of a leader is |xi| (x) v;
- "v_j1 - v" in the follower rule is read as positions, x_j1 - x_i (the only difference
  the swap algebra defines); attractors are the positions at the start of the iteration;
- s2 = exp(f_j2 - f_i) is taken literally, unnormalised, as the text gives it;
- initial velocities are uniform random swap sequences of 0 .. n/2 swaps; a velocity is
  capped at n swaps.

``gcpso-ls`` adds local search (2-opt and Or-opt with neighbour lists to a local
optimum, ``ils.local_optimum``) to every leader at each regroup, and an iterated local
search (``ils.iterated_local_search``: ``kicks_per_node`` local double-bridge kicks per
node) to the final gbest: the swarm's moves act as the perturbation of a memetic search
and the kicks as its polish, so a planner gets near-optimal orders from the same swarm
(``weldop bench tsp``: the bundled TSPLIB set and pr1002 within 0.5 %).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from weldop.sequence import ils
from weldop.sequence import kernels as K
from weldop.sequence.problem import Problem


@dataclass(frozen=True)
class GCPSOOptions:
    population: int = 100
    iterations: int = 500
    leader_fraction: float = 0.2
    regroup_every: int = 10  # G
    w_start: float = 0.9
    w_end: float = 0.4
    eps: float = 1e-12
    local_search: bool = False  # gcpso-ls
    ls_particles: int | None = None  # gcpso-ls: best particles improved at a regroup (None: all leaders)
    polish: ils.ILSOptions = ils.ILSOptions()  # gcpso-ls: neighbour lists and the final gbest's kicks


@dataclass(frozen=True)
class Result:
    order: list[int]
    cost: float
    curve: np.ndarray = field(repr=False)  # best cost after each iteration
    algorithm: str = ""


@dataclass
class Swarm:
    """Population state shared by the swap-based optimisers."""

    xs: np.ndarray  # (P, n) permutations
    vi: np.ndarray  # (P, n) velocity swaps, first positions
    vj: np.ndarray
    vlen: np.ndarray  # (P,)
    f: np.ndarray  # (P,) current costs
    pbest: np.ndarray
    pf: np.ndarray
    best: np.ndarray  # gbest
    best_f: float
    scratch: tuple


def problem_arrays(problem: Problem):
    n = problem.n
    start = problem.start_cost if problem.start_cost is not None else np.zeros(n)
    end = problem.end_cost if problem.end_cost is not None else np.zeros(n)
    return (np.ascontiguousarray(problem.cost, dtype=np.float64), np.asarray(start, dtype=np.float64),
            np.asarray(end, dtype=np.float64), problem.closed)


def init_swarm(problem: Problem, population: int, rng: np.random.Generator) -> Swarm:
    n = problem.n
    cost, start, end, closed = problem_arrays(problem)
    xs = np.array([rng.permutation(n) for _ in range(population)], dtype=np.int64)
    vi = np.zeros((population, n), dtype=np.int64)
    vj = np.zeros((population, n), dtype=np.int64)
    vlen = np.zeros(population, dtype=np.int64)
    lengths = rng.integers(0, max(1, n // 2) + 1, size=population).astype(np.int64)
    picks = rng.integers(0, n, size=(population, n, 2)).astype(np.int64)
    K.random_velocities(vi, vj, vlen, lengths, picks)
    f = K.population_cost(xs, cost, start, end, closed)
    g = int(np.argmin(f))
    scratch = (np.zeros((n, n), dtype=np.bool_),) + tuple(np.zeros(n, dtype=np.int64) for _ in range(6))
    return Swarm(xs, vi, vj, vlen, f, xs.copy(), f.copy(), xs[g].copy(), float(f[g]), scratch)


def update_bests(s: Swarm) -> None:
    better = s.f < s.pf
    s.pbest[better] = s.xs[better]
    s.pf[better] = s.f[better]
    g = int(np.argmin(s.pf))
    if s.pf[g] < s.best_f:
        s.best_f = float(s.pf[g])
        s.best = s.pbest[g].copy()


@dataclass(frozen=True)
class SearchSpace:
    """The symmetric closed tour local search works on. An open path from a fixed start
    to a fixed end becomes a closed tour through two extra nodes S = n and E = n + 1
    joined by an edge of cost -M (M larger than any tour, so no improving move breaks
    it), with C[S, j] = start[j] and C[E, j] = end[j] both ways: every tour that keeps
    S-E walks from the start to the end, either way round, at the path's cost - M. Costs
    between nodes are averaged over both directions (the moves reverse paths); each
    node's cheapest neighbours are listed."""

    cost: np.ndarray  # (m, m) symmetric, m = n (closed) or n + 2 (open)
    neighbours: np.ndarray  # (m, K)
    eps: float  # least gain of a move (``ils.tolerance`` of the costs, the -M edge left out)


def search_space(problem: Problem, neighbours: int) -> SearchSpace:
    cost, start, end, closed = problem_arrays(problem)
    inner = 0.5 * (cost + cost.T)
    if closed:
        c = inner
    else:
        n = problem.n
        c = np.zeros((n + 2, n + 2))
        c[:n, :n] = inner
        c[n, :n] = c[:n, n] = start
        c[n + 1, :n] = c[:n, n + 1] = end
    eps = ils.tolerance(np.concatenate([inner.ravel(), start, end]))
    if not closed:
        c[n, n + 1] = c[n + 1, n] = -10.0 * (1.0 + (n + 2) * max(float(np.abs(c).max()), 1.0))
    c = np.ascontiguousarray(c)
    return SearchSpace(c, ils.neighbour_lists(c, neighbours), eps)


def draw_kicks(rng: np.random.Generator, m: int, options: ils.ILSOptions) -> tuple[np.ndarray, ...]:
    """Positions and the two segment lengths of ``options.kicks_per_node`` x m kicks."""
    count = int(round(options.kicks_per_node * m))
    seg = max(1, min(options.segment, (m - 2) // 2))
    return (rng.integers(0, m, count), rng.integers(1, seg + 1, count), rng.integers(1, seg + 1, count))


def improve(problem: Problem, order: np.ndarray, space: SearchSpace | None = None,
            kicks: tuple[np.ndarray, ...] | None = None) -> tuple[np.ndarray, float]:
    """Local optimum of ``order`` (2-opt + Or-opt, neighbour lists), or with ``kicks`` the
    iterated local search's result; returns a new array and its exact cost.

    The search sees costs averaged over both directions; the result is walked whichever
    way is cheaper on the real costs, and ``order`` is kept if the search made it worse
    (on an asymmetric matrix it can)."""
    space = space or search_space(problem, ils.ILSOptions().neighbours)
    n = problem.n
    before = np.asarray(order, dtype=np.int64)
    t = before.copy() if problem.closed else np.concatenate([[n], before, [n + 1]]).astype(np.int64)
    if kicks is None:
        ils.local_optimum(t, space.cost, space.neighbours, space.eps)
    else:
        ils.iterated_local_search(t, space.cost, space.neighbours, *kicks, space.eps)
    head = before[0] if problem.closed else n
    t = np.roll(t, -int(np.flatnonzero(t == head)[0]))
    if problem.closed:
        ways = [t, np.concatenate([t[:1], t[1:][::-1]])]
    else:
        path = t[2:][::-1] if t[1] == n + 1 else t[1:-1]  # S E x_k .. x_1, or S x_1 .. x_k E
        if t[1] != n + 1 and t[-1] != n + 1:  # S-E broken: cannot happen, as it costs M
            path = before
        ways = [path, path[::-1]]
    costs = [problem.length(w) for w in ways]
    k = int(np.argmin(costs))
    old = problem.length(before)
    return (ways[k].copy(), costs[k]) if costs[k] <= old else (before.copy(), old)


def polish(problem: Problem, order: list[int], seed, options: ils.ILSOptions | None = None
           ) -> tuple[list[int], float]:
    """gcpso-ls's final iterated local search alone, from ``order``: the order again after
    a few of the problem's costs changed (the swarm's order stays a good start); never
    worse than ``order``."""
    options = options or GCPSOOptions().polish
    if problem.n <= 1:
        return list(order), problem.length(order)
    space = search_space(problem, options.neighbours)
    rng = np.random.default_rng(seed)
    best, cost = improve(problem, np.asarray(order, dtype=np.int64), space,
                         draw_kicks(rng, space.cost.shape[0], options))
    return best.tolist(), cost


def optimise(problem: Problem, options: GCPSOOptions = GCPSOOptions(), seed: int | np.random.Generator = 0) -> Result:
    """Order the problem's nodes with GC-PSO (``options.local_search``: gcpso-ls)."""
    rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
    n, P, T = problem.n, options.population, options.iterations
    name = "gcpso-ls" if options.local_search else "gcpso"
    if n <= 1:
        order = list(range(n))
        return Result(order, problem.length(order), np.full(T, problem.length(order)), name)
    cost, start, end, closed = problem_arrays(problem)
    s = init_swarm(problem, P, rng)
    space = search_space(problem, options.polish.neighbours) if options.local_search else None
    n_lead = max(2, int(round(options.leader_fraction * P)))
    mark, ti, tj, cur, pos, nvi, nvj = s.scratch
    curve = np.empty(T)
    leaders = np.arange(n_lead)
    group = np.zeros(P, dtype=np.int64)
    is_leader = np.zeros(P, dtype=bool)
    for it in range(T):
        w = options.w_start * (options.w_end / options.w_start) ** (it / max(1, T - 1))
        if it % options.regroup_every == 0:
            leaders = np.argsort(s.f, kind="stable")[:n_lead]
            is_leader[:] = False
            is_leader[leaders] = True
            group = rng.integers(0, n_lead, size=P)  # a leader index for each follower
            group[leaders] = np.arange(n_lead)
            if options.local_search:
                for p in leaders[: options.ls_particles or n_lead]:
                    s.xs[p], s.f[p] = improve(problem, s.xs[p], space)
                update_bests(s)
        attract = np.full((P, 2), -1, dtype=np.int64)
        coeff = np.zeros((P, 2))
        keep_w = np.full(P, w)
        f = s.f
        # leaders: Gaussian self-perturbation, sigma^2 from a competition with another leader
        other = rng.integers(0, n_lead - 1, size=n_lead)
        other = leaders[other + (other >= np.arange(n_lead))]
        fi, fk = f[leaders], f[other]
        sigma2 = np.where(fi < fk, 1.0, np.exp(np.minimum(0.0, (fk - fi) / np.abs(fi + options.eps))))
        xi = rng.normal(0.0, 1.0, size=n_lead) * np.sqrt(sigma2)
        attract[leaders, 0] = leaders
        coeff[leaders, 0] = np.minimum(1.0, np.abs(xi))  # |xi| (x) v: keep_w path handles v itself
        # followers: toward their own leader and a leader of another group
        foll = np.flatnonzero(~is_leader)
        j1 = leaders[group[foll]]
        pick = rng.integers(0, n_lead - 1, size=len(foll))
        j2 = leaders[pick + (pick >= group[foll])]
        r1, r2 = rng.random(len(foll)), rng.random(len(foll))
        ff = f[foll]
        s1 = np.exp(np.minimum(50.0, (ff - f[j1]) / (np.abs(ff) + options.eps)))
        s2 = np.exp(np.minimum(50.0, f[j2] - ff))
        attract[foll, 0] = j1
        attract[foll, 1] = j2
        coeff[foll, 0] = np.minimum(1.0, s1 * r1)
        coeff[foll, 1] = np.minimum(1.0, s2 * r2)
        u = rng.random((P, 3, n))
        _move_gcpso(s, attract, coeff, keep_w, u, is_leader)
        s.f = K.population_cost(s.xs, cost, start, end, closed)
        update_bests(s)
        curve[it] = s.best_f
    best = s.best
    if options.local_search:
        best, best_f = improve(problem, best, space, draw_kicks(rng, space.cost.shape[0], options.polish))
        curve[-1] = min(curve[-1], best_f)
    order = [int(v) for v in best]
    return Result(order, problem.length(order), curve, name)


def _move_gcpso(s: Swarm, attract, coeff, keep_w, u, is_leader) -> None:
    """Leaders: v <- w (x) v + |xi| (x) v; followers: the two-attractor move."""
    mark, ti, tj, cur, pos, nvi, nvj = s.scratch
    lead = np.flatnonzero(is_leader)
    # a leader's second term keeps swaps of its own v: fold it into one keep probability
    # (the union of two independent subsets of v keeps each swap with 1 - (1-w)(1-c))
    keep = keep_w.copy()
    keep[lead] = 1.0 - (1.0 - keep_w[lead]) * (1.0 - coeff[lead, 0])
    att = attract.copy()
    att[lead, 0] = -1
    K.move_particles(s.xs, s.vi, s.vj, s.vlen, att, coeff, keep, u, mark, ti, tj, cur, pos, nvi, nvj)
