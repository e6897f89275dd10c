"""Reachability report of a cell: for every weld joint, robot and allowed tong pose,
the usable configurations (the planner's reach: IK, a joint-continuous straight
approach, whole-arm clearance), the best joint-limit margin, the TCP's clearance to
the fixtures, and why a robot cannot weld a joint in a pose.

What an engineer runs first on a new cell, before planning anything.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from weldop.cell.model import Cell, WeldJoint
from weldop.collision.arm import ArmCollision, build_arm_collision
from weldop.collision.points import nearest_fixture
from weldop.plan.options import planner_options
from weldop.kinematics import Robot
from weldop.plan.reach import PoseReach, joint_reach, limit_margin


@dataclass(frozen=True)
class JointReport:
    joint: WeldJoint
    fixture_clearance: float  # m, TCP at the joint to the nearest fixture (inf without fixtures)
    nearest_fixture: str
    poses: tuple[PoseReach, ...]

    @property
    def reachable(self) -> bool:
        return any(p.reachable for p in self.poses)


def check_cell(cell: Cell, robots: list[Robot], arms: list[ArmCollision] | None = None) -> list[JointReport]:
    """The planner's own reach (``weldop.plan.reach.joint_reach``, with the cell's options) of every joint."""
    options = planner_options(cell.process.advanced).reach
    arms = arms or [build_arm_collision(cell, robot) for robot in robots]
    wobj = cell.workpiece.pose
    reports = []
    for joint in cell.joints:
        world_point = (wobj @ np.append(joint.position, 1.0))[:3]
        clearance, nearest = nearest_fixture(cell.fixtures, world_point)
        poses = [p for robot, ac in zip(robots, arms) for p in joint_reach(cell, robot, ac, joint, options)]
        reports.append(JointReport(joint, clearance, nearest, tuple(poses)))
    return reports


def format_report(cell: Cell, robots: list[Robot], reports: list[JointReport],
                  arms: list[ArmCollision] | None = None) -> str:
    """The report as text; ``arms`` (as given to ``check_cell``) give the mounting contacts."""
    lines = [f"cell {cell.name}: {len(cell.joints)} weld joints, robots {', '.join(r.task for r in cell.robots)}"]
    arms = arms or [build_arm_collision(cell, robot) for robot in robots]
    for robot, ac in zip(robots, arms):
        for part, obstacle, d in ac.mounting:
            lines.append(f"{robot.task}: {part} (fixed to the base) is {d * 1000:.1f} mm from {obstacle}: "
                         "mounting contact, not checked in motions")
    safety = cell.process.safety_distance
    for rep in reports:
        j = rep.joint
        x, y, z = (j.position * 1000.0).tolist()
        if math.isinf(rep.fixture_clearance):
            fix = "no fixtures"
        else:
            state = "clear" if rep.fixture_clearance >= safety else "TOO CLOSE"
            fix = f"fixtures {state} ({rep.fixture_clearance * 1000:.1f} mm to {rep.nearest_fixture})"
        name = f" ({j.label})" if j.label else ""
        lines.append(f"joint {j.id:>3}{name}  pose {j.pose:>2}  at [{x:.1f}, {y:.1f}, {z:.1f}] mm  {fix}")
        if j.normal_from_mesh:
            n = ", ".join(f"{v:.3f}" for v in j.normal)
            lines.append(f"    normal [{n}] from the part mesh (the list gives no direction): check its side")
        for p in rep.poses:
            head = f"    {p.task} pose {p.tong_pose:>2}: "
            if not p.reachable:
                lines.append(head + f"unreachable: {p.reason}")
                continue
            robot = next(r for r in robots if r.task == p.task)
            margin, axis = max(limit_margin(robot, c.weld.q) for c in p.candidates)
            confs = sorted({c.weld.conf for c in p.candidates})
            conf_text = " ".join("[" + ",".join(str(c) for c in conf) + "]" for conf in confs)
            clear = max(c.clearance for c in p.candidates)
            lines.append(
                head + f"{len(p.candidates)} of {len(p.solutions)} configurations usable, limit margin "
                f"{math.degrees(margin):.1f} deg (axis {axis + 1}), arm clearance {clear * 1000:.1f} mm"
            )
            lines.append("        confdata " + conf_text)
    from_mesh = [r.joint.id for r in reports if r.joint.normal_from_mesh]
    if from_mesh:
        lines.append(f"normals of {len(from_mesh)} joints taken from the part mesh (the weld-point list gives none): "
                     + " ".join(str(i) for i in from_mesh))
    bad = [r.joint.id for r in reports if not r.reachable]
    if bad:
        lines.append(f"UNREACHABLE by any robot in an allowed pose: {', '.join(str(b) for b in bad)}")
    else:
        lines.append(f"all {len(reports)} joints reachable")
    return "\n".join(lines)
