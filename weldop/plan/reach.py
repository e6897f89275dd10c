"""Which robot reaches which weld joint, and how: the planner's reach, which ``weldop
check`` reports as it is.

A candidate is a (tong pose, IK solution at the weld) whose straight approach out to
the approach point can be followed continuously in joint space (IK at <= 5 mm steps,
no joint moving more than 5 degrees between two steps: a continuous joint path is one
configuration whatever quadrant axes 1, 4 and 6 pass through) and whose whole arm and
tool keep the clearance margin to the part and the fixtures at the weld and along the
approach (only the electrode may come closer to the part; it must not touch it).
Where a robot has no candidate in a pose, ``PoseReach.reason`` says why.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from weldop.cell.model import Cell, WeldJoint
from weldop.collision.arm import ArmCollision, clearance
from weldop.collision.motion import MotionCheck, check_motion
from weldop.kinematics import IKSolution, Robot, ik_all
from weldop.kinematics.ik import unreachable_reason, weld_tcp_poses


@dataclass(frozen=True)
class ReachOptions:
    linear_step: float = 0.005  # m, IK sample spacing along the approach
    max_joint_step: float = math.radians(5.0)  # rad, a larger jump between samples breaks the path


@dataclass(frozen=True)
class Candidate:
    tong_pose: int
    weld: IKSolution
    approach_q: np.ndarray  # also the retract solution (same point), joint-continuous with weld
    margin: float  # rad, smallest joint-limit margin at the weld
    approach_path: tuple[np.ndarray, ...] = ()  # weld -> approach joint samples (the tracked line)
    clearance: float = math.inf  # m, smallest whole-arm clearance at the weld and along the approach


@dataclass(frozen=True)
class PoseReach:
    task: str
    tong_pose: int
    solutions: tuple[IKSolution, ...]  # every IK solution at the weld point
    candidates: tuple[Candidate, ...]  # those that pass the approach and collision checks
    reason: str  # why there is no candidate ("" when there is one)

    @property
    def reachable(self) -> bool:
        return bool(self.candidates)


def allowed_poses(joint: WeldJoint) -> tuple[int, ...]:
    """Tong poses a joint may be welded in: pose 0 means either."""
    return (1, -1) if joint.pose == 0 else (joint.pose,)


def limit_margin(robot: Robot, q: np.ndarray) -> tuple[float, int]:
    """Smallest distance (rad) of any joint to its limit, and that joint's index."""
    margins = np.minimum(q - robot.lower, robot.upper - q)
    i = int(np.argmin(margins))
    return float(margins[i]), i


def _track(layers: list[np.ndarray], start: IKSolution, max_step: float) -> tuple[list[np.ndarray], int]:
    """Follow ``start`` through the sampled IK layers (each layer's solutions as rows of
    joint values, rad) by joint continuity: the nearest solution of each layer, if no
    joint moves more than ``max_step``. Returns the joint path and the number of layers
    followed (== len(layers) when complete)."""
    path = [start.q]
    for k, qs in enumerate(layers):
        if not len(qs):
            return path, k
        steps = np.max(np.abs(qs - path[-1]), axis=1)
        best = int(np.argmin(steps))
        if steps[best] > max_step:
            return path, k
        path.append(qs[best])
    return path, len(layers)


def _geometry_key(q: np.ndarray) -> tuple:
    """Configurations that differ by full turns of axes 4 and 6 place the arm identically."""
    w = np.array(q, dtype=float)
    w[[3, 5]] = np.mod(w[[3, 5]] + math.pi, 2.0 * math.pi)
    return tuple(np.round(w, 9))


def joint_reach(cell: Cell, robot: Robot, arm: ArmCollision, joint: WeldJoint,
                options: ReachOptions = ReachOptions()) -> list[PoseReach]:
    """Per allowed tong pose: the candidates of ``robot`` at ``joint``, or why none."""
    wobj = cell.workpiece.pose
    d = cell.process.approach_distance
    margin = cell.process.clearance_margin
    n = max(1, math.ceil(d / options.linear_step))
    out = []
    for tong in allowed_poses(joint):
        # samples from the weld point out to the approach point (the retract path)
        poses = [wobj @ p for p in weld_tcp_poses(joint, tong, [d * k / n for k in range(n + 1)])]
        layers = [ik_all(robot, p) for p in poses]
        layer_qs = [np.array([s.q for s in sols]) for sols in layers[1:]]
        cands: list[Candidate] = []
        reason, furthest, worst = "", -1, None
        seen: dict[tuple, object] = {}
        for w in layers[0]:
            path, done = _track(layer_qs, w, options.max_joint_step)
            if done < n:
                furthest = max(furthest, done)
                continue
            key = _geometry_key(w.q) + _geometry_key(path[-1])
            if key not in seen:  # approach -> weld (the weld included), and the approach point itself,
                # where the air moves start and end with no allowance for the electrode
                res = check_motion(arm, path[::-1], margin, tip_contact_allowed=True)
                at_approach = clearance(arm, path[-1])
                if at_approach.distance < res.worst.distance:  # the motion's own start is part of it
                    res = MotionCheck(res.ok and at_approach.distance >= margin, at_approach, res.samples)
                seen[key] = res
            res = seen[key]
            if not res.ok:
                if worst is None or res.worst.distance > worst.distance:
                    worst = res.worst  # the least bad candidate explains the refusal
                continue
            cands.append(Candidate(tong, w, path[-1], limit_margin(robot, w.q)[0], tuple(path), res.worst.distance))
        if not cands:
            if not layers[0]:
                reason = f"no IK solution at the weld point: {unreachable_reason(robot, poses[0])}"
            elif not layers[-1]:
                reason = f"no IK solution at the approach point {d * 1000:.0f} mm out: " \
                         f"{unreachable_reason(robot, poses[-1])}"
            elif worst is None:
                reason = f"the straight approach breaks at {d * max(furthest, 0) / n * 1000:.0f} mm out of " \
                         f"{d * 1000:.0f} mm (no IK solution within {math.degrees(options.max_joint_step):.0f} deg " \
                         "of the last step: a singularity or a joint limit on the line)"
            else:
                what = f"{worst.robot_part} touches the part" if worst.distance <= 0 and \
                    worst.obstacle == "workpiece" else worst.text()
                reason = f"at the weld or along the straight approach, {what} (margin {margin * 1000:.0f} mm)"
        out.append(PoseReach(robot.task, tong, tuple(layers[0]), tuple(cands), reason))
    return out
