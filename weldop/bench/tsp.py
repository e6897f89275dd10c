"""``weldop bench tsp``: the paper's comparison on TSPLIB instances.

Every algorithm runs ``runs`` times per instance with the seeds ``seed + run`` (the
same seeds for every algorithm). Prints, per instance and algorithm, the best, mean
and standard deviation of the gap to the optimum and the mean seconds per run;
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
from weldop.sequence import ALGORITHMS, Problem, solve
from weldop.sequence.tsplib import bundled, read_tsplib

PAPER_INSTANCES = ("eil51", "berlin52", "st70", "eil76")
DEFAULT_INSTANCES = PAPER_INSTANCES + ("kroA100",)


def warm_up(algorithms: list[str]) -> None:
    rng = np.random.default_rng(0)
    xy = rng.random((8, 2))
    p = Problem(np.sqrt(((xy[:, None] - xy[None]) ** 2).sum(-1)))
    for a in algorithms:
        solve(p, a, 6, 3, 0)


def run(instances: list[str], algorithms: list[str], runs: int, population: int, iterations: int, seed: int,
        optimum: float | None = None, json_out: str | None = None, plot_out: str | None = None,
        progress=lambda msg: None) -> str:
    unknown = [a for a in algorithms if a not in ALGORITHMS]
    if unknown:
        raise InputError("--algorithms", "", f"expected names from {', '.join(ALGORITHMS)}, got {', '.join(unknown)}")
    paths = [Path(i) if Path(i).suffix else bundled(i) for i in instances]
    insts = [read_tsplib(p) for p in paths]
    for inst in insts:
        if optimum is None and inst.optimum is None:
            raise InputError(str(inst.path), "COMMENT", "expected 'optimal tour length N' in a comment, or --optimum")
    warm_up(algorithms)
    records = []
    for inst in insts:
        opt = optimum if optimum is not None else inst.optimum
        problem = Problem(inst.cost)
        for alg in algorithms:
            for r in range(runs):
                t0 = time.perf_counter()
                res = solve(problem, alg, population, iterations, seed + r)
                dt = time.perf_counter() - t0
                records.append({
                    "instance": inst.name, "algorithm": alg, "run": r, "seed": seed + r,
                    "length": res.cost, "gap_pct": 100.0 * (res.cost - opt) / opt, "seconds": dt,
                    "optimum": opt, "curve": [float(v) for v in res.curve],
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
    lines = [f"TSPLIB comparison: population {population}, {iterations} iterations, {runs} runs per cell",
             f"{'instance':<10} {'algorithm':<9} {'best gap %':>10} {'mean gap %':>10} {'std gap %':>9} "
             f"{'mean s/run':>10} {'median s/run':>12}"]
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
        lines.append(f"{inst:<10} {alg:<9} {min(gaps):>10.2f} {statistics.mean(gaps):>10.2f} {std:>9.2f} "
                     f"{statistics.mean(secs):>10.3f} {statistics.median(secs):>12.3f}")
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
        opt = next(r["optimum"] for r in records if r["instance"] == inst)
        for alg in algorithms:
            curves = np.array([r["curve"] for r in records if r["instance"] == inst and r["algorithm"] == alg])
            ax.plot(np.arange(1, curves.shape[1] + 1), curves.mean(axis=0), label=alg, linewidth=1.6)
        ax.axhline(opt, color="black", linestyle="--", linewidth=1.0, label=f"optimum {opt:g}")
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
