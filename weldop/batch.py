"""``weldop plan-many``: many cells, or many seeds of a cell, planned side by side.

One task per (cell, seed), each writing its own output folder exactly as ``weldop
plan`` would (staged, then moved into place); on Dask distributed when it is
installed (the ``dist`` extra: a ``LocalCluster`` of one single-threaded worker
process per core, or the scheduler given), else on a local process pool with the
same outputs. A task that fails reports its one-line error in the table and never
stops the others. Each task plans in one process (``WELDOP_JOBS=1``): the parallelism
is across the tasks.
"""

from __future__ import annotations

import csv
import io
import os
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from weldop.errors import InputError

SUMMARY = "summary.csv"
COLUMNS = ("cell", "seed", "status", "makespan_s", "interlocks", "wall_s", "best", "out", "error")
MAX_TASKS = 10_000


@dataclass(frozen=True)
class Task:
    cell: str  # the cell file
    name: str  # the cell's folder name in the output
    seed: int | None  # None: the cell's own seed
    out: str  # this task's output folder
    postprocessor: str | None
    pictures: bool
    force: bool


@dataclass(frozen=True)
class Outcome:
    task: Task
    seed: int  # the seed planned with
    status: str  # "planned" or "failed"
    makespan: float | None  # s
    interlocks: int | None
    wall: float  # s
    error: str = ""


def run_task(task: Task) -> Outcome:
    """Plan one task (a module-level function of plain data: any worker process runs it)."""
    from weldop.run import plan_to_folder

    os.environ["WELDOP_JOBS"] = "1"  # no helper process inside a worker (Dask's are daemonic)
    start = time.perf_counter()
    try:
        plan = plan_to_folder(task.cell, task.out, seed=task.seed, postprocessor=task.postprocessor,
                              force=task.force, pictures=task.pictures)
    except Exception as exc:  # bad input, or a failure of weldop itself: this task's row says so, the others plan
        error = str(exc) if isinstance(exc, InputError) else \
            f"{task.cell}: internal error: {type(exc).__name__}: {exc}"[:500]
        return Outcome(task, task.seed if task.seed is not None else -1, "failed", None, None,
                       time.perf_counter() - start, error)
    return Outcome(task, plan.seed, "planned", plan.makespan, len(plan.interlocks), time.perf_counter() - start)


def parse_seeds(text: str | None) -> list[int] | None:
    """``1-8`` or ``1,3,5`` (or both: ``1-3,7``) -> the seeds in order; None: the cells' own."""
    if text is None:
        return None
    seeds: list[int] = []
    for part in text.split(","):
        lo, sep, hi = part.strip().partition("-")
        try:
            a, b = int(lo), int(hi) if sep else int(lo)
        except ValueError:
            raise InputError("--seeds", "--seeds", f"expected seeds such as 1-8 or 1,3,5, got {text!r}") from None
        if a < 0 or b < a:
            raise InputError("--seeds", "--seeds", f"expected non-negative seeds, low-high, got {part.strip()!r}")
        seeds += [s for s in range(a, b + 1) if s not in seeds]
    return seeds


def cell_name(path: Path) -> str:
    """A cell's folder in the output: its folder's name for ``.../NAME/cell.yaml``, else the file's stem."""
    return path.resolve().parent.name if path.stem == "cell" else path.stem


def make_tasks(cells: list[str], out: Path, seeds: list[int] | None, postprocessor: str | None, pictures: bool,
               force: bool) -> list[Task]:
    names: dict[str, str] = {}
    tasks = []
    for cell in cells:
        path = Path(cell)  # a missing or broken cell fails as its own task, in the table
        name = cell_name(path)
        if name in names:
            raise InputError(cell, "", f"expected cells with different names: {names[name]} also plans into "
                             f"{out / name}")
        names[name] = cell
        for seed in seeds or [None]:
            folder = out / name if seed is None else out / name / f"seed_{seed}"
            tasks.append(Task(cell, name, seed, str(folder), postprocessor, pictures, force))
    if len(tasks) > MAX_TASKS:
        raise InputError("--seeds", "--seeds", f"{len(tasks)} tasks (limit {MAX_TASKS}); expected fewer")
    from weldop.output import check_target

    for t in tasks:
        check_target(Path(t.out), force)  # refuse before any work
    return tasks


def run_local(tasks: list[Task], workers: int, done: Callable[[Outcome], None]) -> list[Outcome]:
    """The tasks on a local process pool (forked on Linux, spawned elsewhere)."""
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor, as_completed

    from weldop.parallel import start_method

    method = start_method() or "spawn"
    with ProcessPoolExecutor(workers, mp_context=mp.get_context(method)) as pool:
        futures = {pool.submit(run_task, t): t for t in tasks}
        for f in as_completed(futures):
            done(f.result())
        return [f.result() for f in futures]


def run_dask(tasks: list[Task], workers: int, scheduler: str | None, done: Callable[[Outcome], None]) -> list[Outcome]:
    """The tasks on Dask distributed: ``scheduler``'s cluster, or a local one of ``workers``
    single-threaded processes. The cell files and the output folder must be where the
    workers see them (one machine, or a shared file system)."""
    from distributed import Client, LocalCluster, as_completed

    cluster = None
    if scheduler is None:
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None)
    try:
        with Client(scheduler or cluster) as client:
            futures = client.map(run_task, tasks, pure=False)
            for f in as_completed(futures):
                done(f.result())
            return [f.result() for f in futures]
    finally:
        if cluster is not None:
            cluster.close()


def choose_best(outcomes: list[Outcome]) -> dict[str, Outcome]:
    """Per cell the planned seed of the shortest makespan (as summary.csv shows it, to the
    microsecond; the lowest seed on a tie)."""
    best: dict[str, Outcome] = {}
    for o in outcomes:
        if o.status != "planned":
            continue
        b = best.get(o.task.name)
        if b is None or (round(o.makespan, 6), o.seed) < (round(b.makespan, 6), b.seed):
            best[o.task.name] = o
    return best


def summary_text(outcomes: list[Outcome], best: dict[str, Outcome] | None) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(COLUMNS)
    for o in outcomes:
        is_best = "" if best is None else ("yes" if best.get(o.task.name) is o else "no")
        w.writerow([o.task.cell, o.seed if o.seed >= 0 else "", o.status,
                    "" if o.makespan is None else f"{o.makespan:.6f}", "" if o.interlocks is None else o.interlocks,
                    f"{o.wall:.1f}", is_best, o.task.out if not (best and is_best == "no") else "", o.error])
    return buf.getvalue()


def plan_many(cells: list[str], out: str | Path, *, seeds: str | None = None, best: bool = False,
              scheduler: str | None = None, workers: int | None = None, postprocessor: str | None = None,
              pictures: bool = True, force: bool = False, engine: str = "auto",
              progress: Callable[[str], None] | None = None) -> list[Outcome]:
    """Plan every (cell, seed) and write ``out/summary.csv``; with ``best``, every seed's
    folder but the best one's is removed. ``engine``: "dask", "local" or "auto" (Dask if
    installed, else local)."""
    import importlib.util
    import shutil

    out = Path(out)
    if best and seeds is None:
        raise InputError("--best", "--best", "expected --seeds with --best (the best of several seeds per cell)")
    tasks = make_tasks(cells, out, parse_seeds(seeds), postprocessor, pictures, force)
    workers = max(1, min(len(tasks), workers or os.cpu_count() or 1))
    have_dask = importlib.util.find_spec("distributed") is not None
    if engine == "dask" or scheduler is not None:
        if not have_dask:
            raise InputError("--scheduler", "--scheduler", "expected Dask distributed (pip install 'weldop[dist]')")
        engine = "dask"
    elif engine == "auto":
        engine = "dask" if have_dask else "local"
    count = [0]

    def done(o: Outcome) -> None:
        count[0] += 1
        if progress is not None:
            plural = "" if o.interlocks == 1 else "s"
            what = (f"makespan {o.makespan:.3f} s, {o.interlocks} interlock{plural}" if o.status == "planned"
                    else f"failed: {o.error}")
            progress(f"[{count[0]}/{len(tasks)}] {o.task.name} seed {o.seed if o.seed >= 0 else '?'}: {what} "
                     f"({o.wall:.1f} s)")

    out.mkdir(parents=True, exist_ok=True)
    outcomes = run_dask(tasks, workers, scheduler, done) if engine == "dask" else run_local(tasks, workers, done)
    chosen = choose_best(outcomes) if best else None
    if chosen is not None:
        for o in outcomes:
            if o.status == "planned" and chosen.get(o.task.name) is not o:
                shutil.rmtree(o.task.out)
    tmp = out / f".{SUMMARY}.tmp"
    tmp.write_text(summary_text(outcomes, chosen), encoding="utf-8")
    os.replace(tmp, out / SUMMARY)
    return outcomes
