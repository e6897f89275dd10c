"""Whole-arm checks of motions at a fine step: at most 1 degree of any joint and 5 mm
of TCP travel between two checked configurations (discrete distance queries: a
continuous check would miss nothing between samples, but python-fcl's crashes on
primitive-vs-mesh and coal's is not used)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from weldop.collision.arm import ArmCollision, Clearance, clearance_bound, pair_bounds, reach_per_axis, tip_pairs
from weldop.geometry import longest_step
from weldop.kinematics import tcp_points

MAX_JOINT_STEP = math.radians(1.0)
MAX_TCP_STEP = 0.005
BOUNDS_FROM = 16  # samples from which check_motion bounds them all at once (fewer: the batch's fixed cost is more)
BATCH_AFTER = 3  # distance queries motion_clear makes before it bounds all its samples at once
PROVEN_SLACK = 1e-6  # m kept below a lower bound before its neighbours count as proven (distance rounding)


def densify(robot, qs: list[np.ndarray]) -> list[np.ndarray]:
    """Joint-interpolated configurations through ``qs`` (first excluded) so that no joint moves
    more than 1 degree and the TCP no more than 5 mm between consecutive ones."""
    return list(densify_tcp(robot, qs)[0])


def densify_tcp(robot, qs: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """``densify``'s configurations (k, dof), and the world TCP (k + 1, 3), m, of ``qs[0]``
    and of each of them, which the TCP steps were measured on (for callers that test the
    TCP too, without a second FK pass).

    Each piece qa -> qb gets n = ceil(largest joint move / 1 degree) samples qa + t (qb -
    qa), t = ``np.linspace(0, 1, n + 1)[1:]``; where a TCP chord of the piece (from qa's
    TCP on) is over 5 mm, n is doubled until none would be (``_more_samples``). On a path
    of several pieces, the pieces not yet sampled finely enough are sampled and measured
    together, in one FK pass (``_piece_samples``: the samples and chords of one piece at a
    time, to the bit), not a pass per piece: 0.2 against 1.1 ms for 14 pieces of 4 mrad."""
    qa, qb = np.array(qs[:-1], dtype=float), np.array(qs[1:], dtype=float)
    if len(qa) == 0:
        return np.zeros((0, len(qs[0]) if len(qs) else 0)), tcp_points(robot, qs[:1])
    delta = qb - qa
    counts = np.maximum(1, np.ceil(np.max(np.abs(delta), axis=1) / MAX_JOINT_STEP)).astype(np.int64)
    if len(qa) == 1:  # one piece: without the batch's bookkeeping (half the time)
        n = int(counts[0])
        while True:
            t = np.arange(1, n + 1) * (1.0 / n)
            t[-1] = 1.0
            samples = qa[0] + t[:, None] * delta[0]
            pts = tcp_points(robot, np.vstack([qa[:1], samples]))
            longest = float(longest_step(pts))
            if longest <= MAX_TCP_STEP or n > 4096:
                return samples, pts
            n = _more_samples(n, longest)
    start_tcp = tcp_points(robot, qa)
    rows: list = [None] * len(qa)  # per piece its samples and their TCP
    todo = np.arange(len(qa))
    while len(todo):
        n = counts[todo]
        samples = _piece_samples(qa[todo], delta[todo], n)
        pts = tcp_points(robot, samples)
        first = np.cumsum(n) - n  # each piece's first sample
        chord = np.empty(len(pts))  # squared TCP chord ending at each sample, from qa's TCP for a first one
        steps = pts[1:] - pts[:-1]
        chord[1:] = np.add.reduce(steps * steps, axis=1)
        steps = pts[first] - start_tcp[todo]
        chord[first] = np.add.reduce(steps * steps, axis=1)
        longest = np.sqrt(np.maximum.reduceat(chord, first)).tolist()
        again = []
        for j, piece in enumerate(todo.tolist()):
            if longest[j] <= MAX_TCP_STEP or counts[piece] > 4096:
                rows[piece] = (samples[first[j]:first[j] + n[j]], pts[first[j]:first[j] + n[j]])
            else:
                counts[piece] = _more_samples(int(counts[piece]), longest[j])
                again.append(piece)
        todo = np.array(again, dtype=np.int64)
    return np.concatenate([r[0] for r in rows]), np.vstack([start_tcp[:1]] + [r[1] for r in rows])


def _more_samples(n: int, longest: float) -> int:
    """The samples of a piece whose longest TCP chord at n samples is ``longest`` (m, over
    the 5 mm step): n doubled, and again for each halving whose longest chord must still
    be over the step (halving the steps i times splits each chord into 2^i whose lengths
    sum to at least its own), so the samples are those of halving one at a time; past
    4096 no more."""
    for _ in range(max(1, math.ceil(math.log2(longest / MAX_TCP_STEP / (1.0 + 1e-9))))):
        n *= 2
        if n > 4096:
            break
    return n


def _piece_samples(qa: np.ndarray, delta: np.ndarray, counts: np.ndarray) -> np.ndarray:
    """The samples qa + t delta of every piece (rows of qa, delta; counts n), t =
    ``np.linspace(0, 1, n + 1)[1:]``, piece after piece: linspace's t is k * (1 / n) for
    k < n and 1 at the end, computed here the same way for all pieces at once."""
    piece = np.repeat(np.arange(len(counts)), counts)
    ends = np.cumsum(counts)
    k = np.arange(ends[-1]) - np.repeat(ends - counts, counts) + 1
    t = k * np.repeat(1.0 / counts, counts)
    t[ends - 1] = 1.0
    return qa[piece] + t[:, None] * delta[piece]


@dataclass(frozen=True)
class MotionCheck:
    ok: bool
    worst: Clearance  # the smallest clearance over the motion
    samples: int


def check_motion(ac: ArmCollision, qs: list[np.ndarray], margin: float,
                 tip_contact_allowed: bool = False) -> MotionCheck:
    """Check a motion through the configurations ``qs`` (joint interpolation between them)."""
    worst = None
    dense = densify_tcp(ac.robot, qs)[0]
    if len(dense) == 0:
        return MotionCheck(True, None, 0)
    if len(dense) >= BOUNDS_FROM:  # (samples, pairs): which samples can come nearer than the worst so far
        gaps = pair_bounds(ac, dense)
        tip = tip_pairs(ac)
        inner = gaps[:, ~tip] if tip_contact_allowed else gaps
        nearest = inner.min(axis=1) if inner.shape[1] else np.full(len(dense), np.inf)
        tip_clear = gaps[:, tip].min(axis=1) > 0.0 if tip_contact_allowed and tip.any() else np.ones(len(dense), bool)
    else:  # a short motion: each sample bounds its own pairs
        gaps, nearest, tip_clear = [None] * len(dense), np.full(len(dense), -np.inf), np.ones(len(dense), bool)
    for q, gap, near, tip_ok in zip(dense, gaps, nearest, tip_clear):
        if worst is not None and near > max(worst.distance, 0.0) and tip_ok:
            continue  # no pair can be nearer than the worst so far, nor the tip touch: as clearance would find
        c = clearance_bound(ac, q, tip_contact_allowed, np.inf if worst is None else worst.distance, gap)[0]
        if worst is None or c.distance < worst.distance:
            worst = c
        if tip_contact_allowed and c.tip_distance <= 0.0:
            return MotionCheck(False, Clearance(c.tip_distance, ac.robot_names[ac.tip], "workpiece", c.tip_distance),
                               len(dense))
    ok = worst is None or worst.distance >= margin
    return MotionCheck(ok, worst, len(dense))


def clearance_check(ac: ArmCollision, margin: float):
    """The whole-arm check a timed motion is given (``schedule.time_program``'s ``check``):
    for the configurations ``qs`` of a sampled trajectory, the smallest clearance (m) of
    the motion through them (``check_motion``), or None where it comes closer than
    ``margin``."""
    def check(qs: list[np.ndarray]) -> float | None:
        res = check_motion(ac, qs, margin)
        return res.worst.distance if res.ok else None

    return check


_ORDERS: dict[int, list[int]] = {}


def _bisection_order(n: int) -> list[int]:
    """The indices 0..n-1 coarse to fine: with steps s = 2^L (the first power of two >= n),
    then s / 2, ... 1, the indices s - 1, 2 s - 1, ... not listed yet. Index k comes at the
    largest power of two dividing k + 1, so it is the sort by that power (descending),
    then by k (cached per n: motions of one length recur)."""
    order = _ORDERS.get(n)
    if order is None:
        if len(_ORDERS) >= 4096:  # bounded: a long run meets many lengths
            _ORDERS.clear()
        k = np.arange(n, dtype=np.int64)
        low = (k + 1) & -(k + 1)  # the largest power of two dividing k + 1
        order = _ORDERS[n] = np.lexsort((k, -low)).tolist()
    return order


def motion_clear(ac: ArmCollision, qs: list[np.ndarray], margin: float, dense: list | None = None) -> bool:
    """Whether the motion through ``qs`` (joint interpolation; first configuration excluded,
    as in ``check_motion``) keeps the margin everywhere: the same samples as
    ``check_motion``, visited coarse to fine (bisection order) and stopped at the first
    that comes closer, for planners that only need yes or no. A sample whose arm is
    provably the margin away is not queried: a query's lower bound (``clearance_bound``)
    less the most any arm point can move from there (``reach_per_axis``) still keeps it,
    so the answer is that of querying every sample. ``dense``: ``densify(qs)``, where the
    caller has it already."""
    dense = densify_tcp(ac.robot, qs)[0] if dense is None else dense
    n = len(dense)
    if n == 0:
        return True
    order = _bisection_order(n)
    samples, reach = np.asarray(dense), reach_per_axis(ac)
    # once a few queries have not found the motion blocked (most blocked ones are found
    # by the first two), the (samples, pairs) bounds at once: a sample whose every pair's
    # bound is beyond the margin needs no query (``clearance_bound`` would compute no
    # pair and give that bound)
    gaps, queried = None, 0
    proven = np.zeros(n, dtype=bool)  # samples known to keep the margin without a distance query
    for k in order:
        if proven[k]:
            continue
        if gaps is None and queried == BATCH_AFTER and n >= BOUNDS_FROM:
            gaps = pair_bounds(ac, samples)
        lower = -np.inf if gaps is None else float(gaps[k].min())
        if lower <= margin:
            found, lower = clearance_bound(ac, dense[k], below=margin, gap=None if gaps is None else gaps[k])
            queried += 1
            if found.distance < margin:  # exact under ``below``: the same answer as querying every sample
                return False
        # no arm point of a sample within ``room`` (joint lever bound) of this one is nearer than the margin
        room = lower - margin - PROVEN_SLACK
        if room > 0.0:
            proven |= np.abs(samples - samples[k]) @ reach < room
    return True
