"""Which IK solution to program at every target.

Per weld joint, the candidates are every (tong pose, weld solution) whose approach
point is reachable in the same configuration and whose linear approach move stays in
that configuration without a jump (checked by IK at <= 5 mm steps). Along a fixed
order, the cheapest chain of candidates is then a shortest path over the layered
graph of candidates (Viterbi), with the jerk-limited rest-to-rest joint-move time as
the cost (what Ruckig will time).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from weldop.cell.model import Cell, WeldJoint
from weldop.check import allowed_poses, limit_margin
from weldop.kinematics import IKSolution, Robot, ik_all, weld_tcp_pose
from weldop.plan.jerk import rest_to_rest_time

LINEAR_STEP = 0.005  # m, IK check spacing along linear moves
MAX_JOINT_STEP = math.radians(5.0)  # rad, a larger jump between checks is a configuration flip


@dataclass(frozen=True)
class Candidate:
    tong_pose: int
    weld: IKSolution
    approach_q: np.ndarray  # also the retract solution (same point), same confdata as weld
    margin: float  # rad, smallest joint-limit margin at the weld


def ptp_time(robot: Robot, qa: np.ndarray, qb: np.ndarray) -> float:
    """Synchronous joint move time estimate (s): the slowest axis at its speed limit."""
    return float(np.max(np.abs(qb - qa) / robot.velocity))


def _track(robot: Robot, layers: list[list[IKSolution]], start: IKSolution) -> np.ndarray | None:
    """Follow ``start`` through sampled IK layers in the same configuration; the last q or None."""
    q = start.q
    for sols in layers:
        best, best_step = None, math.inf
        for s in sols:
            if s.conf != start.conf:
                continue
            step = float(np.max(np.abs(s.q - q)))
            if step < best_step:
                best, best_step = s.q, step
        if best is None or best_step > MAX_JOINT_STEP:
            return None
        q = best
    return q


def joint_candidates(cell: Cell, robot: Robot, joint: WeldJoint) -> list[Candidate]:
    wobj = cell.workpiece.pose
    d = cell.process.approach_distance
    n = max(1, math.ceil(d / LINEAR_STEP))
    out = []
    for tong in allowed_poses(joint):
        # samples from the weld point out to the approach point (the retract path reversed)
        layers = [ik_all(robot, wobj @ weld_tcp_pose(joint, tong, d * k / n)) for k in range(n + 1)]
        for w in layers[0]:
            q_app = _track(robot, layers[1:], w)
            if q_app is not None:
                out.append(Candidate(tong, w, q_app, limit_margin(robot, w.q)[0]))
    return out


def choose_configurations(robot: Robot, home: np.ndarray, layers: list[list[Candidate]]) -> list[Candidate]:
    """Cheapest chain home -> one candidate per joint (in order) -> home (Viterbi).

    Cost: time of the air move between retract and next approach plus the approach
    and retract moves; ties go to the lower candidate index (deterministic).
    """
    if not layers:
        return []

    def move(qa: np.ndarray, qb: np.ndarray) -> np.ndarray:  # (k x 6), (m x 6) -> k x m seconds
        return rest_to_rest_time(qb[None, :, :] - qa[:, None, :], robot.velocity, robot.spec.accel_limits,
                                 robot.spec.jerk_limits)

    app = [np.array([c.approach_q for c in layer]) for layer in layers]
    inner = [2.0 * np.diag(move(q, np.array([c.weld.q for c in layer]))) for q, layer in zip(app, layers)]
    home_q = np.asarray(home, dtype=float)[None, :]
    cost = move(home_q, app[0])[0] + inner[0]
    back: list[np.ndarray] = []
    for qa, qb, extra in zip(app, app[1:], inner[1:]):
        trans = move(qa, qb)
        total = cost[:, None] + trans
        arg = np.argmin(total, axis=0)
        back.append(arg)
        cost = total[arg, np.arange(len(qb))] + extra
    cost = cost + move(app[-1], home_q)[:, 0]
    idx = int(np.argmin(cost))
    chosen = [idx]
    for arg in reversed(back):
        idx = int(arg[idx])
        chosen.append(idx)
    chosen.reverse()
    return [layer[i] for layer, i in zip(layers, chosen)]
