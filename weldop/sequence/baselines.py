"""The paper's comparison algorithms, with its Table 1 parameters, on the same swap
algebra and cost interface as GC-PSO.

- PSO: v <- w (x) v + (c1 r1) (x) (pbest - x) + (c2 r2) (x) (gbest - x), x <- x (+) v,
  c1 = c2 = 1.49445, w linear 0.9 -> 0.4 (coefficients clipped to [0, 1] as keep
  probabilities, as in GC-PSO).
- GPSO: PSO, then per particle order crossover (OX) with gbest with probability
  pc = 0.7 and a swap mutation with probability pm = 0.05.
- CPSO: PSO plus a chaotic local search around gbest every iteration: a logistic map
  z <- 4 z (1 - z) picks the ends of n/5 segment reversals (2-opt moves) tried on gbest;
  improvements are kept and replace the worst particle.
- GA: generation gap GGAP = 0.1: each generation, GGAP x N parents chosen by binary
  tournament make as many offspring (OX with pc = 0.7, else a copy; swap mutation with
  pm = 0.05), which replace the worst GGAP x N individuals.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from weldop.sequence import kernels as K
from weldop.sequence.gcpso import Result, init_swarm, problem_arrays, update_bests
from weldop.sequence.problem import Problem


@dataclass(frozen=True)
class PSOOptions:
    population: int = 100
    iterations: int = 500
    c1: float = 1.49445
    c2: float = 1.49445
    w_start: float = 0.9
    w_end: float = 0.4
    crossover: float = 0.0  # GPSO: pc
    mutation: float = 0.0  # GPSO: pm
    chaotic_search: bool = False  # CPSO


@dataclass(frozen=True)
class GAOptions:
    population: int = 100
    iterations: int = 500
    crossover: float = 0.7
    mutation: float = 0.05
    generation_gap: float = 0.1


def _rng(seed) -> np.random.Generator:
    return seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)


def pso(problem: Problem, options: PSOOptions = PSOOptions(), seed=0, name: str = "pso") -> Result:
    rng = _rng(seed)
    n, P, T = problem.n, options.population, options.iterations
    if n <= 1:
        return Result(list(range(n)), problem.length(list(range(n))), np.zeros(T), name)
    cost, start, end, closed = problem_arrays(problem)
    s = init_swarm(problem, P, rng)
    mark, ti, tj, cur, pos, nvi, nvj = s.scratch
    child = np.zeros(n, dtype=np.int64)
    used = np.zeros(n, dtype=np.bool_)
    curve = np.empty(T)
    z = 0.1 + 0.8 * rng.random(2)  # chaotic state (CPSO), away from the map's fixed points
    for it in range(T):
        w = options.w_start + (options.w_end - options.w_start) * it / max(1, T - 1)
        c1 = np.minimum(1.0, options.c1 * rng.random(P))
        c2 = np.minimum(1.0, options.c2 * rng.random(P))
        u = rng.random((P, 3, n))
        gbest = s.best
        for p in range(P):
            K.move_toward(s.xs, p, s.vi, s.vj, s.vlen, w, c1[p], c2[p], s.pbest[p], gbest, u[p],
                          mark, ti, tj, cur, pos, nvi, nvj)
        if options.crossover > 0.0 or options.mutation > 0.0:
            cross = rng.random(P) < options.crossover
            cuts = np.sort(rng.integers(0, n + 1, size=(P, 2)), axis=1)
            mut = rng.random(P) < options.mutation
            swaps = rng.integers(0, n, size=(P, 2))
            for p in range(P):
                if cross[p]:
                    K.order_crossover(s.xs[p], gbest, cuts[p, 0], cuts[p, 1], child, used)
                    s.xs[p] = child
                if mut[p]:
                    i, j = swaps[p]
                    s.xs[p, i], s.xs[p, j] = s.xs[p, j], s.xs[p, i]
        s.f = K.population_cost(s.xs, cost, start, end, closed)
        update_bests(s)
        if options.chaotic_search:
            cand = s.best.copy()
            cand_f = s.best_f
            for _ in range(max(1, n // 5)):
                z = 4.0 * z * (1.0 - z)
                i, j = sorted((int(z[0] * n) % n, int(z[1] * n) % n))
                if i == j:
                    continue
                trial = cand.copy()
                trial[i:j + 1] = trial[i:j + 1][::-1]
                tf = K.path_cost(trial, cost, start, end, closed)
                if tf < cand_f:
                    cand, cand_f = trial, tf
            if cand_f < s.best_f:
                worst = int(np.argmax(s.f))
                s.xs[worst] = cand
                s.f[worst] = cand_f
                update_bests(s)
        curve[it] = s.best_f
    order = [int(v) for v in s.best]
    return Result(order, problem.length(order), curve, name)


def gpso(problem: Problem, options: PSOOptions = PSOOptions(crossover=0.7, mutation=0.05), seed=0) -> Result:
    return pso(problem, options, seed, "gpso")


def cpso(problem: Problem, options: PSOOptions = PSOOptions(chaotic_search=True), seed=0) -> Result:
    return pso(problem, options, seed, "cpso")


def ga(problem: Problem, options: GAOptions = GAOptions(), seed=0) -> Result:
    rng = _rng(seed)
    n, P, T = problem.n, options.population, options.iterations
    if n <= 1:
        return Result(list(range(n)), problem.length(list(range(n))), np.zeros(T), "ga")
    cost, start, end, closed = problem_arrays(problem)
    pop = np.array([rng.permutation(n) for _ in range(P)], dtype=np.int64)
    f = K.population_cost(pop, cost, start, end, closed)
    n_off = max(2, int(round(options.generation_gap * P)))
    child = np.zeros(n, dtype=np.int64)
    used = np.zeros(n, dtype=np.bool_)
    curve = np.empty(T)
    for it in range(T):
        a = rng.integers(0, P, size=(n_off, 2))
        parents = np.where(f[a[:, 0]] <= f[a[:, 1]], a[:, 0], a[:, 1])
        offspring = pop[parents].copy()
        for k in range(0, n_off - 1, 2):
            if rng.random() < options.crossover:
                p1, p2 = offspring[k].copy(), offspring[k + 1].copy()
                lo, hi = np.sort(rng.integers(0, n + 1, size=2))
                K.order_crossover(p1, p2, lo, hi, child, used)
                offspring[k] = child
                K.order_crossover(p2, p1, lo, hi, child, used)
                offspring[k + 1] = child
        for k in range(n_off):
            if rng.random() < options.mutation:
                i, j = rng.integers(0, n, size=2)
                offspring[k, i], offspring[k, j] = offspring[k, j], offspring[k, i]
        off_f = K.population_cost(offspring, cost, start, end, closed)
        worst = np.argsort(f, kind="stable")[-n_off:]
        pop[worst] = offspring
        f[worst] = off_f
        curve[it] = f.min()
    best = int(np.argmin(f))
    order = [int(v) for v in pop[best]]
    return Result(order, problem.length(order), curve, "ga")
