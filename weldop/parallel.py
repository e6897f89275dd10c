"""Independent jobs side by side on a two-core machine (a forked worker process)."""

from __future__ import annotations

import multiprocessing as mp
import os
import signal
from collections.abc import Callable

_JOB: Callable | None = None


def _run_job(index: int):
    return _JOB(index)


def _worker_signals() -> None:
    """The worker leaves Ctrl-C and SIGTERM to the parent, which cleans up and ends it."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGTERM})


def side_by_side(job: Callable[[int], object], n: int) -> list:
    """``[job(0), ..., job(n - 1)]``, job(0) in a forked worker process while this one does
    the others (e.g. the two robots' sequencing and programs are independent: on two
    cores the stage takes the longer robot's time, not the sum). The results are the
    same as in one process; where fork is not available (or WELDOP_JOBS=1), it is one
    process. Results come back pickled."""
    global _JOB
    if n < 2 or os.environ.get("WELDOP_JOBS") == "1" or "fork" not in mp.get_all_start_methods():
        return [job(i) for i in range(n)]
    _JOB = job
    try:
        # SIGTERM waits while the worker is forked: raised inside fork's hooks it would be lost
        signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGTERM})
        try:
            pool = mp.get_context("fork").Pool(1, initializer=_worker_signals)
        finally:
            signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGTERM})
        with pool:
            first = pool.apply_async(_run_job, (0,))
            rest = [job(i) for i in range(1, n)]
            return [first.get()] + rest
    finally:
        _JOB = None
