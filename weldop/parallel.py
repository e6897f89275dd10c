"""Independent jobs side by side on a two-core machine: one helper process per plan.

A job is a module-level function ``fn(state, *args)`` over plain (picklable) arguments;
``state`` is the planning state of the process that runs it. The helper process holds
its own copy of the state: inherited when it is forked (Linux), built again from plain
data by a module-level ``build(*args)`` when it is spawned (macOS, Windows, or
``WELDOP_START=spawn``). The states agree because building them is deterministic, and
whatever a job caches in one process is only a memo, so the results are the same bytes
in one process (``WELDOP_JOBS=1``), forked or spawned. Results come back pickled.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import signal
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor

_STATE: object = None  # this process's state, for the jobs the helper runs


def worker_signals() -> None:
    """The worker leaves Ctrl-C and SIGTERM to the parent, which cleans up and ends it."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGTERM})


def _init(build: Callable | None, args: tuple) -> None:
    global _STATE
    worker_signals()
    if build is not None:  # spawned: build the state here (a fork inherited the parent's)
        try:
            _STATE = build(*args)
        except BaseException as exc:  # raised again by the first job (the parent reports its own first)
            _STATE = exc


def _run(fn: Callable, args: tuple):
    if isinstance(_STATE, BaseException):
        raise _STATE
    return fn(_STATE, *args)


def start_method() -> str | None:
    """"fork", "spawn", "forkserver", or None for one process (WELDOP_JOBS=1)."""
    if os.environ.get("WELDOP_JOBS") == "1":
        return None
    methods = mp.get_all_start_methods()
    wanted = os.environ.get("WELDOP_START")
    if wanted in methods:
        return wanted
    return "fork" if "fork" in methods and os.name == "posix" and os.uname().sysname == "Linux" else "spawn"


class Helper:
    """One helper process for a plan. ``Helper(build, args)`` starts a spawned helper at
    once (it builds its state with ``build(*args)`` while this process builds its own);
    ``ready(state)`` gives this process's state, and forks the helper then (it inherits
    it). ``side_by_side(fn, argsets)`` runs fn(state, *argsets[0]) in the helper and the
    others here."""

    def __init__(self, build: Callable, args: tuple, wanted: bool = True) -> None:
        self.state = None
        self.pool = None
        self.method = start_method() if wanted else None  # not wanted: every job here
        if self.method not in (None, "fork"):
            self._start((build, args))

    def _start(self, initargs: tuple) -> None:
        # SIGTERM waits while the helper is started: raised inside fork's hooks it would be lost
        signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGTERM})
        try:
            self.pool = ProcessPoolExecutor(1, mp_context=mp.get_context(self.method), initializer=_init,
                                            initargs=initargs)
            self.pool.submit(int, 0)  # start the process now, not at the first job
        finally:
            signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGTERM})

    def ready(self, state) -> None:
        global _STATE
        self.state = state
        if self.method == "fork" and self.pool is None:
            _STATE = state  # what the forked helper inherits
            self._start((None, ()))

    def side_by_side(self, fn: Callable, argsets: list[tuple]) -> list:
        if self.pool is None or len(argsets) < 2:
            return [fn(self.state, *a) for a in argsets]
        first = self.pool.submit(_run, fn, argsets[0])
        try:
            rest = [fn(self.state, *a) for a in argsets[1:]]
        except Exception:  # the first job's error comes first, as in one process
            first.result()
            raise
        return [first.result()] + rest

    def close(self) -> None:
        global _STATE
        if self.pool is not None:
            self.pool.shutdown(wait=True, cancel_futures=True)
            self.pool = None
        _STATE = None

    def __enter__(self) -> Helper:
        return self

    def __exit__(self, kind, value, tb) -> None:
        if kind is not None and self.pool is not None:  # an error or a signal: the helper's work is not needed
            for proc in list(getattr(self.pool, "_processes", {}).values()):
                proc.terminate()
        self.close()


def _identity(state):
    return state


def side_by_side(fn: Callable, argsets: list[tuple], state=None, build: Callable | None = None,
                 args: tuple = ()) -> list:
    """One batch of jobs side by side with a helper made for it (``Helper``); without
    ``build`` a spawned helper gets ``state`` itself, pickled."""
    with Helper(build or _identity, args if build is not None else (state,)) as helper:
        helper.ready(state)
        return helper.side_by_side(fn, argsets)
