"""Sequencing: order a robot's weld joints (closed tours for TSPLIB, open paths for robots).

Every algorithm takes a ``Problem`` and a seed and returns a ``Result``; ``ALGORITHMS``
maps the names the CLI and the cell file use to them. The planner's default is
``gcpso-ls``.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np

from weldop.sequence.problem import Problem, nearest_neighbour


def _gcpso(problem, population, iterations, seed, local_search, kicks_per_node=None):
    from weldop.sequence.gcpso import GCPSOOptions, optimise

    options = GCPSOOptions(population=population, iterations=iterations, local_search=local_search)
    if kicks_per_node is not None:
        options = dataclasses.replace(options, polish=dataclasses.replace(options.polish,
                                                                          kicks_per_node=kicks_per_node))
    return optimise(problem, options, seed)


def _pso_family(kind):
    def run(problem, population, iterations, seed):
        from weldop.sequence import baselines as B

        if kind == "ga":
            return B.ga(problem, B.GAOptions(population=population, iterations=iterations), seed)
        opts = {"pso": {}, "gpso": {"crossover": 0.7, "mutation": 0.05}, "cpso": {"chaotic_search": True}}[kind]
        return B.pso(problem, B.PSOOptions(population=population, iterations=iterations, **opts), seed, kind)

    return run


ALGORITHMS: dict[str, Callable] = {
    "gcpso": lambda p, pop, it, seed: _gcpso(p, pop, it, seed, False),
    "gcpso-ls": lambda p, pop, it, seed, kicks_per_node=None: _gcpso(p, pop, it, seed, True, kicks_per_node),
    "pso": _pso_family("pso"),
    "ga": _pso_family("ga"),
    "gpso": _pso_family("gpso"),
    "cpso": _pso_family("cpso"),
}


def solve(problem: Problem, algorithm: str = "gcpso-ls", population: int = 100, iterations: int = 500, seed=0,
          exact_up_to: int = 0, kicks_per_node: float | None = None):
    """Run a named sequencer on a Problem; returns its Result (order, cost, curve). A
    problem of at most ``exact_up_to`` nodes is solved exactly instead (Held-Karp: the
    optimum, in less time than a swarm needs on so few nodes). ``kicks_per_node`` sets
    gcpso-ls's final iterated local search (None: its default)."""
    if problem.n <= exact_up_to:
        from weldop.sequence.exact import held_karp
        from weldop.sequence.gcpso import Result

        order, cost = held_karp(problem)
        return Result(order, cost, np.full(1, cost), "held-karp")
    if kicks_per_node is not None and algorithm == "gcpso-ls":
        return ALGORITHMS[algorithm](problem, population, iterations, seed, kicks_per_node)
    return ALGORITHMS[algorithm](problem, population, iterations, seed)


__all__ = ["ALGORITHMS", "Problem", "nearest_neighbour", "solve"]
