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
    return densify_tcp(robot, qs)[0]


def densify_tcp(robot, qs: list[np.ndarray]) -> tuple[list[np.ndarray], np.ndarray]:
    """``densify``'s configurations, and the world TCP (k + 1, 3), m, of ``qs[0]`` and of
    each of them, which the TCP steps were measured on (for callers that test the TCP
    too, without a second FK pass)."""
    out, tcp = [], []
    for i, (qa, qb) in enumerate(zip(qs[:-1], qs[1:])):
        qa, qb = np.asarray(qa, dtype=float), np.asarray(qb, dtype=float)
        n = max(1, math.ceil(float(np.max(np.abs(qb - qa))) / MAX_JOINT_STEP))
        while True:
            ts = np.linspace(0.0, 1.0, n + 1)[1:]
            seg = qa + ts[:, None] * (qb - qa)  # the same numbers as qa + t * (qb - qa), one row per t
            pts = tcp_points(robot, np.vstack([qa, seg]))
            longest = float(longest_step(pts))
            if longest <= MAX_TCP_STEP or n > 4096:
                break
            # halving the steps i times splits each TCP chord into 2^i whose lengths sum to at
            # least its own: the halvings whose longest chord must still be over the step are
            # skipped (the samples are those of halving one at a time)
            for _ in range(max(1, math.ceil(math.log2(longest / MAX_TCP_STEP / (1.0 + 1e-9))))):
                n *= 2
                if n > 4096:
                    break
        out += list(seg)
        tcp.append(pts if i == 0 else pts[1:])
    if not tcp:
        return out, tcp_points(robot, qs[:1])
    return out, np.vstack(tcp)


@dataclass(frozen=True)
class MotionCheck:
    ok: bool
    worst: Clearance  # the smallest clearance over the motion
    samples: int


def check_motion(ac: ArmCollision, qs: list[np.ndarray], margin: float,
                 tip_contact_allowed: bool = False) -> MotionCheck:
    """Check a motion through the configurations ``qs`` (joint interpolation between them)."""
    worst = None
    dense = densify(ac.robot, qs)
    if not dense:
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
    dense = densify(ac.robot, qs) if dense is None else dense
    n = len(dense)
    if n == 0:
        return True
    order = _bisection_order(n)
    samples, reach = np.array(dense), reach_per_axis(ac)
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
