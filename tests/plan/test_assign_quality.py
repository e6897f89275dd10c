"""The assignment's local search against the exact min-max (subset DP) on synthetic
two-robot cells and on parts of the bundled three- and four-robot stations, small
enough for the oracle."""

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


def station_case(tmp_path, joint_ids, name="underbody_triple_irb2400"):
    """(the planner's paper-model makespan, the exact min-max over every assignment, the
    assignment) for a bundled station with only ``joint_ids`` (all either-pose)."""
    import yaml

    from conftest import ROOT
    from weldop.cell import load_cell
    from weldop.kinematics import load_robot
    from weldop.plan.assign import assign_joints
    from weldop.plan.costs import cost_problem, joint_times
    from weldop.plan.options import planner_options
    from weldop.plan.pipeline import RobotTimes, prepare
    from weldop.sequence import Problem
    from weldop.sequence.exact import minmax_assignment

    src = ROOT / "cells" / name
    doc = yaml.safe_load((src / "cell.yaml").read_text())
    for r in doc["robots"]:
        r["urdf"] = str((src / r["urdf"]).resolve())
    doc["workpiece"]["mesh"] = str(src / "part.stl")
    doc["weld_joints"] = [j for j in doc["weld_joints"] if j["id"] in joint_ids]
    (tmp_path / "cell.yaml").write_text(yaml.safe_dump(doc, sort_keys=False))
    cell = load_cell(tmp_path / "cell.yaml")
    robots = [load_robot(r) for r in cell.robots]
    env = prepare(cell, robots, 1, planner_options(cell.process.advanced))
    cands, ids = env.candidates, [j.id for j in cell.joints]

    def full_problem(robot):  # each joint's own time on its incoming edges
        const = joint_times(cell, robot, ids, cands, "paper")
        p = cost_problem(cell, robot, env.ctx, ids, {}, cands, "paper")
        return Problem(p.cost + const[None, :], p.start_cost + const, p.end_cost)

    robot_time = RobotTimes(cell, robots, cands, env.ctx, 1, "paper")
    assignment, _ = assign_joints(cell, [r.task for r in robots], cands, robot_time, robot_time.estimate)
    ours = max(robot_time(t, js) for t, js in assignment.items())
    allowed = [sum(1 << k for k, j in enumerate(ids) if cands[(r.task, j)]) for r in robots]
    return ours, minmax_assignment([full_problem(r) for r in robots], allowed), assignment


@pytest.mark.parametrize("name,joint_ids", [
    ("underbody_triple_irb2400", (3, 4, 7, 8, 9, 10, 13, 14, 15, 17)),
    ("underbody_triple_irb2400", (1, 2, 5, 6, 8, 11, 13, 14, 16, 18)),
    ("floor_quad_irb2400", (2, 4, 7, 8, 10, 11, 14, 15, 16, 20))])
def test_station_assignment_against_the_exact_min_max(tmp_path, name, joint_ids):
    """Three and four robots: the min-max balancing against every assignment (a subset DP)."""
    ours, exact, assignment = station_case(tmp_path, joint_ids, name)
    assert all(assignment.values())  # every robot welds
    assert ours >= exact - 1e-9  # the oracle bounds every assignment
    assert ours <= exact * 1.02, (ours, exact, assignment)
