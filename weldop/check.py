"""Reachability report of a cell: for every weld joint, robot and allowed tong pose,
the IK configurations, the best joint-limit margin and the TCP's clearance to fixtures.

What an engineer runs first on a new cell, before planning anything.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from weldop.cell.model import Cell, WeldJoint
from weldop.collision.scene import fixture_obstacles, point_distance
from weldop.kinematics import IKSolution, Robot, ik_all, weld_tcp_pose


def allowed_poses(joint: WeldJoint) -> tuple[int, ...]:
    """Tong poses a joint may be welded in: pose 0 means either."""
    return (1, -1) if joint.pose == 0 else (joint.pose,)


def limit_margin(robot: Robot, q: np.ndarray) -> tuple[float, int]:
    """Smallest distance (rad) of any joint to its limit, and that joint's index."""
    margins = np.minimum(q - robot.lower, robot.upper - q)
    i = int(np.argmin(margins))
    return float(margins[i]), i


@dataclass(frozen=True)
class PoseReport:
    task: str
    tong_pose: int
    solutions: tuple[IKSolution, ...]
    margin: float  # rad, best solution's smallest joint-limit margin (nan if unreachable)
    margin_axis: int  # 1-based axis of that margin (0 if unreachable)
    approach_reachable: bool

    @property
    def reachable(self) -> bool:
        return bool(self.solutions) and self.approach_reachable


@dataclass(frozen=True)
class JointReport:
    joint: WeldJoint
    fixture_clearance: float  # m, TCP at the joint to the nearest fixture (inf without fixtures)
    nearest_fixture: str
    poses: tuple[PoseReport, ...]

    @property
    def reachable(self) -> bool:
        return any(p.reachable for p in self.poses)


def check_cell(cell: Cell, robots: list[Robot]) -> list[JointReport]:
    obstacles = fixture_obstacles(cell)
    wobj = cell.workpiece.pose
    reports = []
    for joint in cell.joints:
        world_point = (wobj @ np.append(joint.position, 1.0))[:3]
        clearance, nearest = point_distance(obstacles, world_point) if obstacles else (math.inf, "")
        poses = []
        for robot in robots:
            for tong in allowed_poses(joint):
                sols = ik_all(robot, wobj @ weld_tcp_pose(joint, tong))
                approach = ik_all(robot, wobj @ weld_tcp_pose(joint, tong, cell.process.approach_distance))
                if sols:
                    margin, axis = max(limit_margin(robot, s.q) for s in sols)
                    axis += 1
                else:
                    margin, axis = math.nan, 0
                poses.append(PoseReport(robot.task, tong, tuple(sols), margin, axis, bool(approach)))
        reports.append(JointReport(joint, clearance, nearest, tuple(poses)))
    return reports


def format_report(cell: Cell, reports: list[JointReport]) -> str:
    lines = [f"cell {cell.name}: {len(cell.joints)} weld joints, robots {', '.join(r.task for r in cell.robots)}"]
    safety = cell.process.safety_distance
    for rep in reports:
        j = rep.joint
        x, y, z = (j.position * 1000.0).tolist()
        if math.isinf(rep.fixture_clearance):
            fix = "no fixtures"
        else:
            state = "clear" if rep.fixture_clearance >= safety else "TOO CLOSE"
            fix = f"fixtures {state} ({rep.fixture_clearance * 1000:.1f} mm to {rep.nearest_fixture})"
        lines.append(f"joint {j.id:>3}  pose {j.pose:>2}  at [{x:.1f}, {y:.1f}, {z:.1f}] mm  {fix}")
        for p in rep.poses:
            head = f"    {p.task} pose {p.tong_pose:>2}: "
            if not p.solutions:
                lines.append(head + "unreachable")
                continue
            confs = sorted({s.conf for s in p.solutions})
            conf_text = " ".join("[" + ",".join(str(c) for c in conf) + "]" for conf in confs)
            approach = "" if p.approach_reachable else "  approach point UNREACHABLE"
            lines.append(
                head + f"{len(p.solutions)} configurations, limit margin {math.degrees(p.margin):.1f} deg "
                f"(axis {p.margin_axis}){approach}"
            )
            lines.append("        confdata " + conf_text)
    bad = [r.joint.id for r in reports if not r.reachable]
    if bad:
        lines.append(f"UNREACHABLE by any robot in an allowed pose: {', '.join(str(b) for b in bad)}")
    else:
        lines.append(f"all {len(reports)} joints reachable")
    return "\n".join(lines)
