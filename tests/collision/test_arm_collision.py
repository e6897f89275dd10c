"""Whole-arm collision: real URDF primitives and a real mesh through coal."""

import numpy as np
import pytest

from weldop.collision.arm import build_arm_collision, clearance
from weldop.collision.motion import MAX_JOINT_STEP, MAX_TCP_STEP, check_motion, densify
from weldop.kinematics import fk_tcp, ik_all, weld_tcp_pose


@pytest.fixture(scope="module")
def robot2(sample_cell, sample_robots):
    return sample_robots[1], build_arm_collision(sample_cell, sample_robots[1])


def test_home_is_free_and_a_pose_inside_the_part_collides(sample_cell, robot2):
    robot, ac = robot2
    home = clearance(ac, robot.spec.home)
    assert home.distance > 0.2
    # the TCP 100 mm inside the floor panel, tool pointing down: the electrode is in the part
    joint = sample_cell.joint(6)
    target = sample_cell.workpiece.pose @ weld_tcp_pose(joint, 1, -0.1)
    q = ik_all(robot, target)[0].q
    hit = clearance(ac, q)
    assert hit.distance <= 0.0
    assert hit.robot_part.startswith("tool") and hit.obstacle == "workpiece"


def test_link_against_fixture_is_named(sample_cell, robot2):
    robot, ac = robot2
    # swing axis 1 so the arm points at the clamp pillar with the wrist low
    best = None
    for a1 in np.radians(np.arange(-30, 31, 2)):
        c = clearance(ac, np.array([a1, np.radians(40), np.radians(20), 0, np.radians(30), 0]))
        if best is None or c.distance < best.distance:
            best = c
    assert best.distance < 0.0
    assert best.obstacle in {"workpiece", "clamp_pillar", "support_left", "support_right"}


def test_densify_step_bounds(sample_robots):
    robot = sample_robots[0]
    qa, qb = robot.spec.home, robot.spec.home + np.radians([40, 10, -10, 90, 20, 180])
    dense = densify(robot, [qa, qb])
    qs = [qa] + dense
    steps = np.abs(np.diff(np.array(qs), axis=0)).max(axis=1)
    assert steps.max() <= MAX_JOINT_STEP + 1e-12
    tcp = np.array([fk_tcp(robot, q)[:3, 3] for q in qs])
    assert np.linalg.norm(np.diff(tcp, axis=0), axis=1).max() <= MAX_TCP_STEP + 1e-12
    np.testing.assert_allclose(dense[-1], qb)


def test_motion_through_the_part_fails(sample_cell, robot2):
    robot, ac = robot2
    j = sample_cell.joint(7)
    above = ik_all(robot, sample_cell.workpiece.pose @ weld_tcp_pose(j, 1, 0.05))[0]
    deep = sample_cell.workpiece.pose @ weld_tcp_pose(j, 1, -0.08)
    below = [s for s in ik_all(robot, deep) if s.conf == above.conf][0]
    res = check_motion(ac, [above.q, below.q], 0.01)
    assert not res.ok and res.worst.obstacle == "workpiece"


def test_bounded_clearance_equals_every_pair_computed(sample_cell, sample_robots):
    """The sphere-to-box bounds only skip pairs that cannot be the nearest (or under
    ``below``): the result is the all-pairs minimum (coal's GJK agrees to ~1e-6 m)."""
    import pinocchio as pin

    def distances(ac, q):  # every (part, obstacle) pair, as pin computes them all
        pin.computeDistances(ac.robot.model, ac.robot.data, ac.gmodel, ac.gdata, q)
        return np.array([r.min_distance for r in ac.gdata.distanceResults])

    rng = np.random.default_rng(4)
    for robot in sample_robots:
        ac = build_arm_collision(sample_cell, robot)
        tip = (ac.pair_robot == ac.tip) & (ac.pair_obstacle == ac.workpiece)
        for _ in range(300):
            q = rng.uniform(robot.lower, robot.upper)
            d = distances(ac, q)
            for allowed in (False, True):
                dd = np.where(tip, np.inf, d) if allowed else d
                c = clearance(ac, q, allowed)
                assert c.distance == pytest.approx(dd.min(), abs=1e-5)
                if allowed:
                    assert (c.tip_distance <= 0.0) == (d[tip].min() <= 0.0)
                below = float(dd.min()) + rng.uniform(-0.05, 0.05)
                cb = clearance(ac, q, allowed, below)
                if dd.min() < below - 1e-5:
                    assert cb.distance == pytest.approx(dd.min(), abs=1e-5)
                elif dd.min() > below + 1e-5:
                    assert cb.distance >= below
