"""``weldop bench tsp``: the paper's comparison on TSPLIB instances, and on random ones.

Every algorithm runs ``runs`` times per instance with the seeds ``seed + run`` (the
same seeds for every algorithm). Prints, per instance and algorithm, the best, mean
and standard deviation of the gap to the reference and the mean and median seconds
per run. The reference is the optimum where the file gives it (``--optimum``
otherwise); for a generated random instance (``--random N``, whose optimum nobody
knows) it is the Held-Karp lower bound, which lies at or below the optimum, so the
gap printed is at least the true gap (on random uniform instances about 0.7 % more);
where a best-known tour of it is bundled (``rand1000-s1``), the mean gap to that tour's
length, at least the optimum, is printed too: at most the true gap, which lies between;
``--json`` keeps one record per run with its convergence curve, ``--plot`` draws the
mean convergence curves (the paper's Fig. 2). Compilation of the kernels happens in a
warm-up run before any timing.
"""

from __future__ import annotations

import json
import statistics
import time
from pathlib import Path

import numpy as np

from weldop.errors import InputError
from weldop.sequence import ALGORITHMS, Problem, nearest_neighbour, solve
from weldop.sequence.bound import held_karp_bound
from weldop.sequence.gcpso import improve
from weldop.sequence.tsplib import Instance, best_known_tour, bundled, random_uniform, read_tsplib


def warm_up(algorithms: list[str]) -> None:
    rng = np.random.default_rng(0)
    xy = rng.random((8, 2))
    p = Problem(np.sqrt(((xy[:, None] - xy[None]) ** 2).sum(-1)))
    for a in algorithms:
        solve(p, a, 6, 3, 0)


def reference(inst: Instance, optimum: float | None) -> tuple[float, str]:
    """(length the gaps are measured against, what it is)."""
    if optimum is not None:
        return optimum, "optimum"
    if inst.optimum is not None:
        return inst.optimum, "optimum"
    problem = Problem(inst.cost)
    _, upper = improve(problem, nearest_neighbour(problem))
    return held_karp_bound(inst.cost, upper), "HK bound"


def run(instances: list[str], algorithms: list[str], runs: int, population: int, iterations: int, seed: int,
        optimum: float | None = None, json_out: str | None = None, plot_out: str | None = None,
        progress=lambda msg: None, random_sizes: list[int] = ()) -> str:
    unknown = [a for a in algorithms if a not in ALGORITHMS]
    if unknown:
        raise InputError("--algorithms", "", f"expected names from {', '.join(ALGORITHMS)}, got {', '.join(unknown)}")
    bad = [n for n in random_sizes if not 5 <= n <= 5000]
    if bad:
        raise InputError("--random", "", f"expected numbers of nodes from 5 to 5000 (a full cost matrix), got {bad[0]}")
    paths = [Path(i) if Path(i).suffix else bundled(i) for i in instances]
    insts = [read_tsplib(p) for p in paths] + [random_uniform(n, seed) for n in random_sizes]
    for inst in insts:
        if optimum is None and inst.optimum is None and inst.path is not None:
            raise InputError(str(inst.path), "COMMENT", "expected 'optimal tour length N' in a comment, or --optimum")
    warm_up(algorithms)
    records = []
    for inst in insts:
        opt, kind = reference(inst, optimum if inst.path is not None else None)
        problem = Problem(inst.cost)
        tour = best_known_tour(inst)
        known = None if tour is None else problem.length(tour)
        for alg in algorithms:
            for r in range(runs):
                t0 = time.perf_counter()
                res = solve(problem, alg, population, iterations, seed + r)
                dt = time.perf_counter() - t0
                records.append({
                    "instance": inst.name, "algorithm": alg, "run": r, "seed": seed + r,
                    "length": res.cost, "gap_pct": 100.0 * (res.cost - opt) / opt, "seconds": dt,
                    "reference": opt, "reference_kind": kind, "best_known": known,
                    "best_known_gap_pct": None if known is None else 100.0 * (res.cost - known) / known,
                    "curve": [float(v) for v in res.curve],
                })
            progress(f"{inst.name} {alg}: {runs} runs")
    table = format_table(records, population, iterations, runs)
    if json_out:
        Path(json_out).write_text(json.dumps({"population": population, "iterations": iterations, "runs": runs,
                                              "seed": seed, "records": records}) + "\n")
    if plot_out:
        plot_convergence(records, plot_out)
    return table


def format_table(records: list[dict], population: int, iterations: int, runs: int) -> str:
    lines = [f"TSP comparison: population {population}, {iterations} iterations, {runs} runs per cell; gaps to the "
             "reference (the optimum, or the Held-Karp lower bound: at least the true gap); known gap: the mean gap "
             "to a bundled best-known tour (at most the true gap)",
             f"{'instance':<14} {'algorithm':<9} {'reference':>18} {'best gap %':>10} {'mean gap %':>10} "
             f"{'std gap %':>9} {'known gap %':>11} {'mean s/run':>10} {'median s/run':>12}"]
    keys = []
    for r in records:
        k = (r["instance"], r["algorithm"])
        if k not in keys:
            keys.append(k)
    for inst, alg in keys:
        rs = [r for r in records if r["instance"] == inst and r["algorithm"] == alg]
        gaps = [r["gap_pct"] for r in rs]
        secs = [r["seconds"] for r in rs]
        std = statistics.pstdev(gaps) if len(gaps) > 1 else 0.0
        ref = f"{rs[0]['reference_kind']} {rs[0]['reference']:.0f}"
        known = "-" if rs[0].get("best_known") is None else \
            f"{statistics.mean(r['best_known_gap_pct'] for r in rs):.2f}"
        lines.append(f"{inst:<14} {alg:<9} {ref:>18} {min(gaps):>10.2f} {statistics.mean(gaps):>10.2f} {std:>9.2f} "
                     f"{known:>11} {statistics.mean(secs):>10.3f} {statistics.median(secs):>12.3f}")
    return "\n".join(lines)


def plot_convergence(records: list[dict], out: str) -> None:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise InputError("--plot", "", "matplotlib is not installed: pip install 'weldop[plots]'") from None
    instances = list(dict.fromkeys(r["instance"] for r in records))
    algorithms = list(dict.fromkeys(r["algorithm"] for r in records))
    cols = min(2, len(instances))
    rows = (len(instances) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(6.5 * cols, 4.2 * rows), squeeze=False)
    for ax, inst in zip(axes.flat, instances):
        opt, kind = next((r["reference"], r["reference_kind"]) for r in records if r["instance"] == inst)
        for alg in algorithms:
            curves = np.array([r["curve"] for r in records if r["instance"] == inst and r["algorithm"] == alg])
            ax.plot(np.arange(1, curves.shape[1] + 1), curves.mean(axis=0), label=alg, linewidth=1.6)
        ax.axhline(opt, color="black", linestyle="--", linewidth=1.0, label=f"{kind} {opt:g}")
        ax.set_title(f"{inst}: mean best tour length")
        ax.set_xlabel("iteration")
        ax.set_ylabel("tour length")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    for ax in list(axes.flat)[len(instances):]:
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
