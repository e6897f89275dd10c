"""The cost of visiting one weld joint after another (s): what the sequencer orders by
and the assignment balances.

Two models (``process.time_model``):

- ``paper``: the paper's objective, air-path length / TCP speed, plus the reversal time
  where the move needs a transition point and the two joints' tong poses differ; a
  joint's own time is its weld time plus approach and retract at the approach speed.
- ``ruckig`` (default): the time the programmed motion takes, as the final timing
  measures it for a straight move. A routed leg is costed as if the robot stopped at
  every route point (the final timing passes them without stopping, so this is an upper
  bound there): the sum over its pieces of the jerk-limited rest-to-rest time of the
  joint move (closed form, exact against Ruckig) or, if longer, the time the TCP needs at
  its speed limit (peak about TCP_PEAK_RATIO x the mean on an S-curve profile). The joint
  move of each piece is the leg's joint move split in proportion to the pieces' lengths,
  and between two joints the cheapest pair of their IK candidates counts (the layered
  graph chooses the configurations along the final order).

Air paths are the ant colony's (``exact``, once known for a pair) or the quick grid
estimate.
"""

from __future__ import annotations

import numpy as np

from weldop.avoid.route import AirPath, AvoidContext, air_path, point_key
from weldop.cell.model import Cell
from weldop.kinematics import Robot
from weldop.plan.configs import Candidate
from weldop.plan.jerk import rest_to_rest_time
from weldop.plan.kernels import quickest_pairs
from weldop.plan.program import home_pose
from weldop.sequence import Problem

TCP_PEAK_RATIO = 1.5


def approach_point(cell: Cell, joint_id: int) -> np.ndarray:
    """Approach point of a joint (workpiece frame, m), as the routes see it."""
    j = cell.joint(joint_id)
    return j.position + cell.process.approach_distance * j.normal


def piece_lengths(air: AirPath, start: np.ndarray, end: np.ndarray) -> np.ndarray:
    """Lengths (m) of the route's straight pieces start -> points -> end."""
    pts = np.array([start, *air.points, end])
    if air.method == "none":  # no path known: the estimate's prohibitive length, one piece
        return np.array([air.length])
    return np.linalg.norm(np.diff(pts, axis=0), axis=1)


def ruckig_leg(robot: Robot, qa: np.ndarray, qb: np.ndarray, pieces: np.ndarray, tcp_speed: float) -> float:
    """Estimated time (s) of an air move routed through ``pieces`` (m) from any of the
    configurations ``qa`` (k x 6, rad) to any of ``qb`` (m x 6): the cheapest pair."""
    dq = qb[None, :, :] - qa[:, None, :]
    total = float(pieces.sum())
    fractions = pieces / total if total > 0 else np.full(len(pieces), 1.0 / len(pieces))
    v, a, j = robot.velocity, robot.spec.accel_limits, robot.spec.jerk_limits
    t = np.zeros(dq.shape[:2])
    for f, length in zip(fractions, pieces):
        t += np.maximum(rest_to_rest_time(dq * f, v, a, j), TCP_PEAK_RATIO * length / tcp_speed)
    return float(t.min())


def joint_times(cell: Cell, robot: Robot, joint_ids: list[int], candidates: dict | None, model: str) -> np.ndarray:
    """Each joint's own time (s): weld time plus the approach and the retract move."""
    proc = cell.process
    d = proc.approach_distance
    out = []
    for jid in joint_ids:
        t = cell.joint(jid).weld_time_s
        if model == "paper":
            t += 2 * d / proc.approach_speed
        else:
            cands = candidates[(robot.task, jid)]
            move = min(max(float(rest_to_rest_time(c.weld.q - c.approach_q, robot.velocity, robot.spec.accel_limits,
                                                   robot.spec.jerk_limits)), TCP_PEAK_RATIO * d / proc.approach_speed)
                       for c in cands)
            t += 2 * move
        out.append(t)
    return np.array(out)


def cost_problem(cell: Cell, robot: Robot, ctx: AvoidContext, joint_ids: list[int], exact: dict,
                 candidates: dict[tuple[str, int], list[Candidate]] | None = None,
                 model: str | None = None, memo: dict | None = None, measured: dict | None = None) -> Problem:
    """Travel cost (s) between the joints, from home to each and from each back home, in
    ``model`` (default: the cell's ``process.time_model``; ``ruckig`` needs the candidates).
    ``memo`` keeps leg times between calls for the same robot (keyed by the two joints
    and the route's length, so an ant-colony route replaces the quick estimate's).
    ``measured`` holds the times (s) programmed air moves took, by joint pair (None:
    home): a leg costs at least that, both ways (the move back is the same joint path)."""
    model = model or cell.process.time_model
    proc = cell.process
    v, rev = proc.tcp_speed, proc.reversal_time_s
    pts = [approach_point(cell, j) for j in joint_ids]
    home_p = home_pose(cell, robot)[:3, 3]
    home_q = np.asarray(robot.spec.home, dtype=float)[None, :]
    qs = {}
    if model == "ruckig":
        qs = {j: np.array([c.approach_q for c in candidates[(robot.task, j)]]) for j in joint_ids}
    n = len(joint_ids)
    cost = np.zeros((n, n))

    memo = {} if memo is None else memo

    pt_keys = {None: point_key(home_p), **{j: point_key(p) for j, p in zip(joint_ids, pts)}}

    def leg(a, b, pa, pb):
        air = exact.get((a, b))
        if air is None and (b, a) in exact:  # the route found the other way, walked a -> b
            rev = exact[(b, a)]
            air = AirPath(rev.points[::-1], rev.kinds[::-1], rev.length, rev.method)
        if air is None:
            air = air_path(ctx, pa, pb, None, keys=(pt_keys[a], pt_keys[b]))
        key = (model, a, b, air.method, round(air.length, 9))
        if key not in memo:
            memo[key] = leg_time(a, b, pa, pb, air)
        return memo[key]

    def leg_time(a, b, pa, pb, air):
        if model == "paper":
            t = air.length / v
            if air.method == "transition" and a is not None and b is not None:
                pose_a, pose_b = cell.joint(a).pose, cell.joint(b).pose
                if pose_a != 0 and pose_b != 0 and pose_a != pose_b:
                    t += rev
            return t
        qa = home_q if a is None else qs[a]
        qb = home_q if b is None else qs[b]
        return ruckig_leg(robot, qa, qb, piece_lengths(air, pa, pb), v)

    # the legs with no route found yet either way: the quick route of b -> a is that of
    # a -> b reversed (the same method and length), so one air_path gives both memo keys
    quick = {}
    for i, a in enumerate(joint_ids):
        for k in range(i + 1, n):
            b = joint_ids[k]
            if (a, b) not in exact and (b, a) not in exact:  # asked in air_path's own order: nothing reversed
                ka, kb = pt_keys[a], pt_keys[b]
                air = air_path(ctx, pts[i], pts[k], None, keys=(ka, kb)) if ka <= kb else \
                    air_path(ctx, pts[k], pts[i], None, keys=(kb, ka))
                length = round(air.length, 9)
                quick[(i, k)] = (air.method, (model, a, b, air.method, length), (model, b, a, air.method, length))
    if model == "ruckig" and n > 1:
        _straight_legs(robot, pts, [qs[j] for j in joint_ids], quick, memo, v)
    for i, a in enumerate(joint_ids):
        for k in range(i + 1, n):
            b = joint_ids[k]
            if (i, k) in quick:
                _, there, back = quick[(i, k)]
                cost[i, k] = memo[there] if there in memo else leg(a, b, pts[i], pts[k])
                cost[k, i] = memo[back] if back in memo else leg(b, a, pts[k], pts[i])
            else:
                cost[i, k], cost[k, i] = leg(a, b, pts[i], pts[k]), leg(b, a, pts[k], pts[i])
    start = np.array([leg(None, b, home_p, pts[k]) for k, b in enumerate(joint_ids)])
    end = np.array([leg(a, None, pts[i], home_p) for i, a in enumerate(joint_ids)])
    if measured:
        apply_measured(joint_ids, cost, start, end, measured)
    return Problem(cost, start, end)


def apply_measured(joint_ids: list[int], cost: np.ndarray, start: np.ndarray, end: np.ndarray,
                   measured: dict) -> None:
    """Raise the legs of ``measured`` ((a, b) -> s, None: home) to at least their time,
    in both directions (in place; the order of the items does not matter)."""
    index = {j: i for i, j in enumerate(joint_ids)}
    for (a, b), t in measured.items():
        i, k = index.get(a), index.get(b)
        if a is None or b is None:  # home -> joint or joint -> home: the start and the end leg
            m = k if a is None else i
            if m is not None:
                start[m], end[m] = max(start[m], t), max(end[m], t)
        elif i is not None and k is not None:
            cost[i, k], cost[k, i] = max(cost[i, k], t), max(cost[k, i], t)


def _straight_legs(robot: Robot, pts: list[np.ndarray], qs: list[np.ndarray], quick: dict, memo: dict,
                   tcp_speed: float) -> None:
    """``ruckig_leg`` of every straight joint-to-joint leg of ``quick`` ((i, k), i < k ->
    (the quick route's method, the memo keys of i -> k and k -> i)) not yet in ``memo``,
    one row of the matrix at a time (numpy over the other joints and all candidate
    pairs): the cost matrix of a few hundred joints is otherwise seconds of Python calls.
    A leg and its way back are one time (the same route reversed, the same |joint
    moves|, the same floats), so each row times only the joints after it and fills both
    directions. ``qs``: each joint's candidates' approach configurations (rad)."""
    width = max(len(q) for q in qs)
    # candidates padded to one width by repeating the first (the minimum is unchanged)
    big_q = np.array([np.vstack([q, np.repeat(q[:1], width - len(q), axis=0)]) for q in qs])
    p = np.array(pts)
    v, a, jerk = robot.velocity, robot.spec.accel_limits, robot.spec.jerk_limits
    rows: dict[int, list] = {}
    for (i, k), (method, key, back) in quick.items():
        if method in ("straight", "direct") and (key not in memo or back not in memo):
            rows.setdefault(i, []).append((k, key, back))
    for i, row in rows.items():
        ks = [k for k, _, _ in row]
        keys = [(key, back) for _, key, back in row]
        length = np.linalg.norm(p[ks] - p[i], axis=1)
        ks = np.array(ks, dtype=np.int64)
        # the kernel shortlists each joint's quickest candidate pairs (its cube root is not
        # numpy's to the last bit); numpy's closed form then times just those, as before
        near = np.argwhere(quickest_pairs(big_q, i, ks, v, a, jerk))
        dq = big_q[ks[near[:, 0]], near[:, 2]] - big_q[i, near[:, 1]]
        best = np.full(len(ks), np.inf)
        np.minimum.at(best, near[:, 0], rest_to_rest_time(dq, v, a, jerk))
        t = np.maximum(best, TCP_PEAK_RATIO * length / tcp_speed)
        for (key, back), time in zip(keys, t.tolist()):
            memo[key] = memo[back] = time
