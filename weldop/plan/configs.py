"""Which IK solution to program at every target.

The candidates of every weld joint come from ``weldop.plan.reach``. Along a fixed
order, the cheapest chain of candidates is a shortest path over the layered graph of
candidates (Viterbi), with the jerk-limited rest-to-rest joint-move time as the cost
(what Ruckig will time); air moves found infeasible are infinite edges, so the chain
goes around them.
"""

from __future__ import annotations

import numpy as np

from weldop.kinematics import Robot
from weldop.plan.jerk import rest_to_rest_time
from weldop.plan.reach import Candidate

__all__ = ["Candidate", "choose_configurations", "ptp_time"]


def ptp_time(robot: Robot, qa: np.ndarray, qb: np.ndarray) -> float:
    """Synchronous joint move time estimate (s): the slowest axis at its speed limit."""
    return float(np.max(np.abs(qb - qa) / robot.velocity))


def choose_configurations(robot: Robot, home: np.ndarray, layers: list[list[Candidate]],
                          blocked: frozenset = frozenset()) -> list[Candidate] | None:
    """Cheapest chain home -> one candidate per joint (in order) -> home (Viterbi).

    Cost: time of the air move between retract and next approach plus the approach
    and retract moves; ties go to the lower candidate index (deterministic).
    ``blocked`` holds air moves known to be infeasible as (leg, i, j): leg k runs from
    candidate i of layer k-1 to candidate j of layer k, with -1 for home (leg 0 starts
    at home, leg len(layers) ends there). None when every chain uses a blocked move.
    """
    if not layers:
        return []

    def times(qa: np.ndarray, qb: np.ndarray) -> np.ndarray:  # (k x 6), (m x 6) -> k x m seconds
        return rest_to_rest_time(qb[None, :, :] - qa[:, None, :], robot.velocity, robot.spec.accel_limits,
                                 robot.spec.jerk_limits)

    def move(qa: np.ndarray, qb: np.ndarray, leg: int) -> np.ndarray:
        t = times(qa, qb)
        for lg, i, j in blocked:
            if lg == leg:
                t[max(i, 0), max(j, 0)] = np.inf  # home (-1) is the single row or column
        return t

    app = [np.array([c.approach_q for c in layer]) for layer in layers]
    inner = [2.0 * np.diag(times(q, np.array([c.weld.q for c in layer]))) for q, layer in zip(app, layers)]
    home_q = np.asarray(home, dtype=float)[None, :]
    cost = move(home_q, app[0], 0)[0] + inner[0]
    back: list[np.ndarray] = []
    for leg, (qa, qb, extra) in enumerate(zip(app, app[1:], inner[1:]), start=1):
        total = cost[:, None] + move(qa, qb, leg)
        arg = np.argmin(total, axis=0)
        back.append(arg)
        cost = total[arg, np.arange(len(qb))] + extra
    cost = cost + move(app[-1], home_q, len(layers))[:, 0]
    idx = int(np.argmin(cost))
    if not np.isfinite(cost[idx]):
        return None
    chosen = [idx]
    for arg in reversed(back):
        idx = int(arg[idx])
        chosen.append(idx)
    chosen.reverse()
    return [layer[i] for layer, i in zip(layers, chosen)]
