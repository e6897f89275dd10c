"""The assignment's local search against the exact two-robot min-max (subset DP) on
synthetic cells small enough for the oracle."""

import pytest

from weldop.bench.cells import quality_case, write_synthetic_cell


@pytest.mark.parametrize("joints,seed", [(10, 3), (12, 1)])
def test_assignment_reaches_the_exact_optimum_under_the_pose_rule(tmp_path, joints, seed):
    ours, exact, pose_exact = quality_case(write_synthetic_cell(tmp_path, joints, seed), seed)
    # the oracle is a lower bound of what any rule-respecting assignment can do
    assert pose_exact >= exact - 1e-9
    assert ours >= pose_exact - 1e-9
    assert ours <= pose_exact * 1.005


def test_a_single_robot_takes_every_joint_it_reaches(sample_cell, sample_robots):
    """assign_joints with one robot: every joint it reaches, by the reach rule, no balancing."""
    from weldop.collision.arm import build_arm_collision
    from weldop.plan.assign import assign_joints
    from weldop.plan.pipeline import candidates_of, reach

    robot = sample_robots[1]
    cands = candidates_of(reach(sample_cell, [robot], [build_arm_collision(sample_cell, robot)]))
    reached = sorted(j.id for j in sample_cell.joints if cands[(robot.task, j.id)])
    out, trace = assign_joints(sample_cell, [robot.task], cands, lambda task, ids: float(len(ids)))
    assert sorted(out[robot.task]) == reached and len(reached) >= 18
    assert all(rec["to"] == robot.task for rec in trace if "to" in rec)
    assert {rec["rule"] for rec in trace if "joint" in rec} <= {"only this robot reaches it"}
