"""The planner's reach: a straight approach is one configuration when it is continuous
in joint space, whatever quadrant axes 1, 4 and 6 pass through; a jump breaks it; and a
robot that cannot weld a joint says why."""

import math

import numpy as np

from conftest import ROOT
from weldop.kinematics import IKSolution
from weldop.plan.reach import _track


def sol(q, conf=(0, 0, 0, 0)):
    return IKSolution(np.radians(q), conf)


def rows(layers):
    """The layers as ``_track`` takes them: each layer's solutions' joint values as rows."""
    return [np.array([s.q for s in layer]) for layer in layers]


def test_tracking_follows_continuity_not_confdata():
    start = sol([1.2, 10, 20, 0, 30, 0], (0, 0, 0, 0))
    layers = [[sol([0.2, 10, 20, 0, 30, 0], (0, 0, 0, 0)), sol([180.2, 10, 20, 0, 30, 0], (2, 0, 0, 0))],
              [sol([-0.8, 10, 20, 0, 30, 0], (-1, -1, 0, 0)), sol([179.2, 10, 20, 0, 30, 0], (1, 0, 0, 0))],
              [sol([-1.8, 10, 20, 0, 30, 0], (-1, -1, 0, 0))]]
    path, done = _track(rows(layers), start, math.radians(5))
    assert done == 3 and abs(np.degrees(path[-1][0]) + 1.8) < 1e-9


def test_tracking_stops_at_a_jump():
    start = sol([0, 10, 20, 0, 30, 0])
    layers = [[sol([1, 10, 20, 0, 30, 0])], [sol([1, 10, 20, 40, 30, -40])]]
    path, done = _track(rows(layers), start, math.radians(5))
    assert done == 1 and len(path) == 2


def test_an_approach_across_axis_1_zero_is_a_candidate():
    """Upright side frame, joint 2, robot 1: axis 1 passes 0 deg on the approach (cf1 0 -> -1)."""
    from weldop.cell import load_cell
    from weldop.collision.arm import build_arm_collision
    from weldop.kinematics import confdata, load_robot
    from weldop.plan.reach import joint_reach

    cell = load_cell(ROOT / "cells" / "sideframe_upright_irb2400" / "cell.yaml")
    robot = load_robot(cell.robots[0])
    cands = [c for p in joint_reach(cell, robot, build_arm_collision(cell, robot), cell.joint(2)) for c in p.candidates]
    crossing = [c for c in cands if confdata(robot, c.weld.q)[0] != confdata(robot, c.approach_q)[0]]
    assert crossing
    for c in crossing:
        steps = np.abs(np.diff(np.array(c.approach_path), axis=0)).max(axis=1)
        assert steps.max() <= math.radians(5) and np.sign(c.weld.q[0]) != np.sign(c.approach_q[0])


def test_reasons_name_what_fails():
    from weldop.cell import load_cell
    from weldop.check import check_cell

    cell = load_cell(ROOT / "cells" / "whitebody_dual_irb2400" / "cell.yaml")
    from weldop.kinematics import load_robot

    robots = [load_robot(s) for s in cell.robots]
    reasons = {p.reason for r in check_cell(cell, robots) for p in r.poses if not p.reachable}
    assert any("out of the arm's reach" in r for r in reasons)
