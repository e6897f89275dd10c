"""Rendezvous of a station of 2-4 robots that cannot deadlock.

Every pair of robots whose units conflict gets its own rendezvous (``WaitSyncTask`` of
those two tasks), chosen by the pair's dynamic programme (``interlock.schedule_syncs``):
between two of a pair's rendezvous its two robots run blocks of units that never come
closer than the margin, so each pair is safe at any timing whatever the other robots
do. A robot runs its rendezvous in program order, several at one step in the order they
were chosen. With three or more robots the pairs' rendezvous could wait for each other
in a circle (a deadlock): a rendezvous of x and y is only allowed where neither robot's
next rendezvous leads, through the others already chosen, back to the other robot's
earlier ones (``allowed_meets``), so the rendezvous graph stays acyclic and the station
runs them in one order (``meet_order``). A pair whose programme finds no allowed
rendezvous is chosen first on the next try, then every order of the pairs is tried.

A meet is ``(x, step of x, y, step of y)`` with x < y: both robots start the move into
their step together (the number of steps: at the end of the program).
"""

from __future__ import annotations

import heapq
import itertools
from collections.abc import Callable

import numpy as np

Meet = tuple[int, int, int, int]
NEVER = np.iinfo(np.int64).max


def robot_sequences(meets: list[Meet], robots: int) -> list[list[int]]:
    """Per robot, the indices of its meets in the order it runs them: by its step, then
    by the meets' order in ``meets`` (the order they were chosen in)."""
    seqs: list[list[tuple[int, int]]] = [[] for _ in range(robots)]
    for k, (x, kx, y, ky) in enumerate(meets):
        seqs[x].append((kx, k))
        seqs[y].append((ky, k))
    return [[k for _, k in sorted(s)] for s in seqs]


def meet_order(meets: list[Meet], robots: int) -> list[int] | None:
    """An order of all meets that runs every robot's in its own order (the earliest
    chosen first where several may go), or None when they wait for each other in a
    circle (a deadlock)."""
    succ: list[list[int]] = [[] for _ in meets]
    indeg = [0] * len(meets)
    for seq in robot_sequences(meets, robots):
        for a, b in zip(seq, seq[1:]):
            succ[a].append(b)
            indeg[b] += 1
    ready = [k for k in range(len(meets)) if indeg[k] == 0]
    heapq.heapify(ready)
    out = []
    while ready:
        k = heapq.heappop(ready)
        out.append(k)
        for b in succ[k]:
            indeg[b] -= 1
            if indeg[b] == 0:
                heapq.heappush(ready, b)
    return out if len(out) == len(meets) else None


def earliest_reached(meets: list[Meet], robots: int, order: list[int]) -> np.ndarray:
    """(meets, robots): the position in robot r's sequence of the first of r's meets that
    must wait for meet k (k itself if r is in it; NEVER if none does)."""
    seqs = robot_sequences(meets, robots)
    pos = [{k: i for i, k in enumerate(seq)} for seq in seqs]
    nxt = [{a: b for a, b in zip(seq, seq[1:])} for seq in seqs]
    out = np.full((len(meets), robots), NEVER, dtype=np.int64)
    for k in reversed(order):
        x, _, y, _ = meets[k]
        for p in (x, y):
            if k in nxt[p]:
                out[k] = np.minimum(out[k], out[nxt[p][k]])
        for p in (x, y):
            out[k, p] = pos[p][k]
    return out


def allowed_meets(meets: list[Meet], robots: int, order: list[int], x: int, y: int,
                  steps_x: list[int], steps_y: list[int]) -> np.ndarray:
    """(len(steps_x), len(steps_y)) bool: a new meet of x at ``steps_x[i]`` and y at
    ``steps_y[j]`` (run after their meets already at those steps) closes no circle with
    ``meets``: neither x's next meet after it must wait for y's meets before it, nor the
    other way round."""
    seqs = robot_sequences(meets, robots)
    reach = earliest_reached(meets, robots, order)

    def side(me: int, other: int, at: list[int]) -> tuple[np.ndarray, np.ndarray]:
        mine = np.array([meets[k][1] if meets[k][0] == me else meets[k][3] for k in seqs[me]], dtype=np.int64)
        before = np.searchsorted(mine, np.asarray(at, dtype=np.int64), side="right")  # my meets run before it
        first = np.array([reach[seqs[me][c], other] if c < len(seqs[me]) else NEVER for c in before],
                         dtype=np.int64)  # where my next meet's wait reaches the other's sequence
        return before, first

    before_x, first_x = side(x, y, steps_x)
    before_y, first_y = side(y, x, steps_y)
    return (before_y[None, :] <= first_x[:, None]) & (before_x[:, None] <= first_y[None, :])


PairSchedule = Callable[[int, int, np.ndarray, list[np.ndarray]], list[tuple[int, int]] | None]


def choose_meets(pairs: list[tuple[int, int]], robots: int, bounds: list[list[int]],
                 schedule: PairSchedule, unit_times: Callable[[list[Meet]], list[np.ndarray]]
                 ) -> tuple[list[Meet] | None, tuple[int, int] | None]:
    """Every pair's rendezvous, pair after pair, each allowed only where it closes no
    circle with the pairs' before it: ``schedule(x, y, allowed, times)`` gives a pair's
    rendezvous as (unit of x, unit of y) (None if there are none), ``times`` the units'
    times with the waits of the meets so far (``unit_times(meets in run order)``). The
    pairs go in the given order; a pair that finds no allowed rendezvous goes first on
    the next try, and then every other order is tried (at most 6 pairs: 720 orders).
    Returns (the meets in run order, None) or (None, the pair that found none: alone
    when it was chosen first, else the last to fail)."""
    tried: set[tuple] = set()
    order: tuple | None = tuple(pairs)
    failed = None
    others = itertools.permutations(pairs)
    while order is not None:
        if order not in tried:
            tried.add(order)
            meets, failed = _meets_in_order(order, robots, bounds, schedule, unit_times)
            if failed is None:
                return meets, None
            if failed == order[0]:  # no rendezvous keep this pair apart even alone
                return None, failed
            first = (failed, *(p for p in order if p != failed))  # try it first next
            if first not in tried:
                order = first
                continue
        order = next(others, None)
    return None, failed


def _meets_in_order(pairs, robots, bounds, schedule, unit_times):
    """(meets in run order, None), or (None, the first pair that found no allowed rendezvous)."""
    meets: list[Meet] = []
    for x, y in pairs:
        order = meet_order(meets, robots)
        assert order is not None  # every meet was allowed
        allowed = allowed_meets(meets, robots, order, x, y, bounds[x], bounds[y])
        syncs = schedule(x, y, allowed, unit_times([meets[k] for k in order]))
        if syncs is None:
            return None, (x, y)
        meets += [(x, bounds[x][i], y, bounds[y][j]) for i, j in syncs]
    order = meet_order(meets, robots)
    assert order is not None
    return [meets[k] for k in order], None
