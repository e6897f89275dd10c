"""Compile the numba kernels on two cores on the first run (they are cached after it),
where the install did not compile them ahead of time (``weldop.compiled``: no C
compiler at install, ``WELDOP_AOT=0``, or a kernel module edited since); otherwise
``cold`` is False and nothing here runs.

numba compiles each kernel on its first call and caches the machine code on disk
(``cache=True``: beside the module, or numba's per-user cache where that is not
writable, or ``NUMBA_CACHE_DIR``). On a fresh install that is seconds before the first
plan can go on, and the plan's helper process (forked once the plan's state is built)
would compile the same kernels again beside this one. So when some kernel has no cache
yet (``cold``), ``start`` compiles the sequencer's kernels in a process of its own (5.3
s on the 2-core machine) while the plan builds its state and compiles the grid's kernels
and the cost matrices' one itself (``compile_grid``: 3.7 s), waits for that process
(``finish``), and only then forks its helper, which finds every kernel compiled or
cached (numba writes its cache files atomically). The kernels are compiled through small
calls with the types the planner passes, so the cached signatures are the ones the plan
looks up. The coordination's kernels (``compile_late``: the conflict search's and the
rendezvous' dynamic programme) are needed only when the robots are coordinated:
``start_late`` compiles them in a process started after the fork, beside the assignment
and the sequencing. Compiling changes no result: the plan is the same bytes either way.
"""

from __future__ import annotations

import multiprocessing as mp
from pathlib import Path

from weldop.compiled import ahead_of_time


def _kernels() -> list:
    """Every top-level kernel the planner calls, in the order a plan first needs them."""
    return _early_kernels() + _late_kernels()


def _early_kernels() -> list:
    """The kernels compiled before the helper forks: by ``start``'s process, by ``compile_grid``
    and (the part's grid) by the avoidance context's first call."""
    from weldop.avoid import aco, grid_kernels
    from weldop.collision import bounds
    from weldop.kinematics import batch
    from weldop.plan import costs
    from weldop.sequence import ils, kernels

    return [grid_kernels.mark_triangles, batch.chain_points, bounds.sphere_box_gaps, aco.segment_mask_check,
            aco._astar_search, aco._colony, costs.quickest_pairs, kernels.population_cost, kernels.random_velocities,
            kernels.move_particles, ils.iterated_local_search]


def cold(kernels: list | None = None) -> bool:
    """Whether some kernel (default: every one) that numba compiles, not the install, has
    no cache file yet (it would be compiled on its first call)."""
    jitted = [k for k in kernels or _kernels() if not ahead_of_time(k.__module__)]
    try:
        return any(not Path(k._cache._cache_file._index_path).exists() for k in jitted)
    except AttributeError:  # another numba's cache layout: just compile as the plan goes
        return False


def compile_search() -> None:
    """The sequencer's kernels, through a tiny problem."""
    import numpy as np

    from weldop.sequence import Problem, ils, solve

    pts = np.random.default_rng(0).random((12, 2))
    cost = np.linalg.norm(pts[:, None] - pts[None], axis=2)
    ils.compile_bottom_up()
    solve(Problem(cost, cost[0].copy(), cost[0].copy()), "gcpso-ls", 10, 5, np.random.default_rng(0))


def compile_grid() -> None:
    """The part's grid of one triangle and the TCP forward kinematics (the plan's first
    calls have usually compiled them), the whole-arm bounds of many configurations, the
    grid's kernels (routes, detours), through a tiny grid, and the cost matrices' shortlist."""
    import numpy as np

    from weldop.avoid.aco import ACOOptions, aco_path, shortest_grid_path
    from weldop.avoid.grid_kernels import mark_triangles
    from weldop.avoid.route import segment_mask_check
    from weldop.collision.bounds import chain_frames, sphere_box_gaps
    from weldop.kinematics.batch import chain_arrays, chain_points
    from weldop.plan.costs import quickest_pairs

    mark_triangles(np.eye(3)[None].copy(), np.zeros(3), 0.005, 0.006, 1e-6, np.zeros((4, 4, 4), dtype=bool))
    joint = (0, 0, np.eye(3), np.zeros(3), np.eye(3)[2], (0, 1))
    chain_points(np.zeros((1, 1)), *chain_arrays((joint,), np.eye(3), np.zeros(3), np.eye(4), np.eye(4)))
    one, box = np.zeros(1, dtype=np.int64), np.zeros((1, 3))
    sphere_box_gaps(np.zeros((1, 1)), *chain_frames((joint,)), one, box, one, box, box, np.zeros(1))

    free = np.ones((8, 8, 8), dtype=bool)
    start, goal = np.array([1, 1, 1], dtype=np.int64), np.array([6, 6, 6], dtype=np.int64)
    aco_path(free, start, goal, 1, ACOOptions(iterations=1, ants=1))
    shortest_grid_path(free, start, goal)
    segment_mask_check(free, np.zeros(3, dtype=np.int64), np.zeros(3), 0.005, np.zeros(3), np.full(3, 0.01), 0.0025)
    quickest_pairs(np.zeros((2, 2, 6)), 0, np.array([1], dtype=np.int64), np.ones(6), np.ones(6), np.ones(6))


def _late_kernels() -> list:
    """The kernels a plan needs only when it coordinates the robots (the conflict search
    and the rendezvous' dynamic programme)."""
    from weldop.collision import pair_kernels
    from weldop.plan import kernels

    return [pair_kernels.near_chunks, pair_kernels.near_sample_pairs, kernels.rendezvous_dp]


def compile_late() -> None:
    """The coordination's kernels, through one sample pair and a one-unit rendezvous."""
    import numpy as np

    from weldop.collision.pair_kernels import near_chunks, near_sample_pairs
    from weldop.plan.interlock import Conflicts, schedule_syncs

    one, box = np.zeros(1, dtype=np.int64), np.zeros((1, 1, 3))
    rot = np.eye(3)[None, None].copy()
    rows, _ = near_chunks(box, box, box, box, one, one, 0.01)
    near_sample_pairs(rows, 0, 1, one, one + 1, one, one + 1, box, box, box, rot, np.ones((1, 3)), box, box, box, rot,
                      np.ones((1, 3)), 0.01, 0.01)
    conf = Conflicts(np.array([[True]]), np.zeros((2, 1), bool), np.zeros((1, 2), bool), {})
    schedule_syncs(conf, np.array([1.0]), np.array([1.0]))


def compile_kernels() -> None:
    """Every kernel, in one process."""
    compile_search()
    compile_grid()
    compile_late()


def _run(target) -> None:
    from weldop.parallel import worker_signals

    worker_signals()  # Ctrl-C and SIGTERM are the plan's: it ends this process (stop)
    try:
        target()
    except Exception:  # noqa: BLE001 - a failed warm-up only means the plan compiles for itself
        pass


def start():
    """The process compiling the sequencer's kernels when some kernel is not cached yet
    (else None); ``finish`` waits for it. None when planning in one process
    (WELDOP_JOBS=1)."""
    return _start(_early_kernels(), compile_search, "weldop-warmup")


def start_late():
    """The process compiling the coordination's kernels when they are not cached yet
    (else None), started once the helper has forked: the plan needs them only when it
    coordinates the robots, after the assignment and the sequencing, so they compile
    while those run instead of before them (a caller that gets there first compiles for
    itself). ``stop`` ends it."""
    return _start(_late_kernels(), compile_late, "weldop-warmup-late")


def _start(kernels: list, target, name: str):
    """A process running ``target`` when one of ``kernels`` is not cached yet, else None
    (also when planning in one process)."""
    from weldop.parallel import start_method

    method = start_method()
    if method is None or not cold(kernels):
        return None
    proc = mp.get_context(method).Process(target=_run, args=(target,), name=name, daemon=True)
    proc.start()
    return proc


def finish(proc) -> None:
    """Compile the grid's kernels here, then wait for the process (before the helper forks)."""
    if proc is not None:
        compile_grid()
        proc.join()


def stop(proc) -> None:
    """End the process if the plan failed before ``finish`` (its cache files are whole or absent)."""
    if proc is not None and proc.is_alive():
        proc.terminate()
        proc.join()
