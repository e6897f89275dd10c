"""``weldop bench cells``: synthetic cells for scaling and quality.

A synthetic cell is a flat 1.2 x 0.6 m panel at 700 mm with N spot welds scattered on
its top face, two IRB 2400 facing each other across it, no fixtures. As in the paper's
cell, the tong pose follows the side: pose 1 or 0 (either) on robot 1's half, -1 or 0 on
robot 2's. ``--joints`` sizes are planned end to end (wall time, makespan);
``--quality`` compares, on cells with <= 14 joints, the planner's assignment + sequencing
under the paper's time model with the exact two-robot min-max optimum (subset DP).
"""

from __future__ import annotations

import statistics
import tempfile
import time
from pathlib import Path

import numpy as np
import trimesh
import yaml

from weldop.bench.ik import URDF


def write_synthetic_cell(folder: Path, joints: int, seed: int) -> Path:
    rng = np.random.default_rng(seed)
    folder.mkdir(parents=True, exist_ok=True)
    plate = trimesh.creation.box(extents=[1200, 600, 2],
                                 transform=trimesh.transformations.translation_matrix([0, 0, -1]))
    plate.export(folder / "plate.stl")
    robot = lambda task, y, yaw, tool: {  # noqa: E731
        "task": task, "urdf": str(URDF), "base_frame": {"xyz_mm": [0, y, 0], "rpy_deg": [0, 0, yaw]},
        "tool": {"name": tool, "tcp": {"xyz_mm": [0, 0, 250]}, "mass_kg": 12,
                 "geometry": [{"cylinder": {"radius_mm": 70, "length_mm": 150}, "pose": {"xyz_mm": [0, 0, 75]}},
                              {"box": {"size_mm": [40, 40, 90]}, "pose": {"xyz_mm": [0, 0, 195]}}]},
        "home_deg": [0, -30, 0, 0, 60, 0],
        "accel_limits_deg_s2": [600, 600, 600, 1500, 1500, 2000],
        "jerk_limits_deg_s3": [3000, 3000, 3000, 8000, 8000, 10000],
    }
    # each half of the panel for one robot (the paper's non-overlapping workspaces): |y| >= 60 mm
    ys = rng.uniform(60, 270, joints) * rng.choice([-1, 1], joints)
    pts = np.column_stack([rng.uniform(-550, 550, joints), ys])
    doc = {
        "name": f"synthetic_{joints}_{seed}", "seed": seed,
        "robots": [robot("T_ROB1", -1150, 90, "tGun1"), robot("T_ROB2", 1150, -90, "tGun2")],
        "workpiece": {"mesh": "plate.stl", "pose": {"xyz_mm": [0, 0, 700]}},
        "weld_joints": [{"id": i + 1, "position_mm": [round(float(x), 1), round(float(y), 1), 0.0],
                         "normal": [0, 0, 1], "pose": int(rng.choice([1 if y < 0 else -1, 0]))}
                        for i, (x, y) in enumerate(pts)],
    }
    path = folder / "cell.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path


def run_scaling(sizes: list[int], seed: int, progress=lambda m: None) -> str:
    from weldop.cell import load_cell
    from weldop.errors import InputError
    from weldop.kinematics import load_robot
    from weldop.plan.pipeline import plan_cell

    lines = ["synthetic cells: N joints, wall time of weldop plan's stages (load .. timing), makespans",
             f"{'joints':>6} {'wall s':>8} {'makespan s':>11} {'paper s':>9} {'interlocks':>10}"]
    with tempfile.TemporaryDirectory() as tmp:
        for n in sizes:
            path = write_synthetic_cell(Path(tmp) / f"c{n}", n, seed)
            t0 = time.perf_counter()
            cell = load_cell(path)
            try:
                plan = plan_cell(cell, [load_robot(r) for r in cell.robots], progress=progress)
            except InputError as exc:  # e.g. robots that interlocks cannot keep apart: say so, go on
                lines.append(f"{n:>6} {time.perf_counter() - t0:>8.2f}  no plan: {exc.expected}")
                continue
            lines.append(f"{n:>6} {time.perf_counter() - t0:>8.2f} {plan.makespan:>11.3f} {plan.paper_makespan:>9.3f} "
                         f"{len(plan.interlocks):>10}")
    return "\n".join(lines)


def quality_case(path: Path, seed: int) -> tuple[float, float, float]:
    """(planner's paper-model makespan, exact min-max, exact min-max under the pose rule)."""
    from weldop.cell import load_cell
    from weldop.kinematics import load_robot
    from weldop.plan.assign import assign_joints
    from weldop.plan.costs import cost_problem, joint_times
    from weldop.plan.options import planner_options
    from weldop.plan.pipeline import RobotTimes, prepare
    from weldop.sequence import Problem
    from weldop.sequence.exact import two_robot_minmax

    cell = load_cell(path)
    robots = [load_robot(r) for r in cell.robots]
    env = prepare(cell, robots, seed, planner_options(cell.process.advanced))  # the planner's own stages
    cands, ctx = env.candidates, env.ctx
    ids = [j.id for j in cell.joints]

    def full_problem(robot):  # the same objective with each joint's own time on its incoming edges
        const = joint_times(cell, robot, ids, cands, "paper")
        p = cost_problem(cell, robot, ctx, ids, {}, cands, "paper")
        return Problem(p.cost + const[None, :], p.start_cost + const, p.end_cost)

    probs = {r.task: full_problem(r) for r in robots}
    robot_time = RobotTimes(cell, robots, cands, ctx, seed, "paper")  # what the planner uses
    assignment, _ = assign_joints(cell, [r.task for r in robots], cands, robot_time, robot_time.estimate)
    ours = max(robot_time(t, js) for t, js in assignment.items())
    allowed = [sum(1 << k for k, j in enumerate(ids) if cands[(r.task, j)]) for r in robots]
    exact, _ = two_robot_minmax(probs["T_ROB1"], probs["T_ROB2"], *allowed)
    # the same optimum under the paper's rule that joints of one tong pose share a robot
    pose_ok = []
    for rule in ((1, -1), (-1, 1)):  # pose 1 -> robot 1, pose -1 -> robot 2, or the other way
        a1 = allowed[0] & ~sum(1 << k for k, j in enumerate(ids) if cell.joint(j).pose == rule[1])
        a2 = allowed[1] & ~sum(1 << k for k, j in enumerate(ids) if cell.joint(j).pose == rule[0])
        pose_ok.append(two_robot_minmax(probs["T_ROB1"], probs["T_ROB2"], a1, a2)[0])
    return ours, exact, min(pose_ok)


def run_quality(sizes: list[int], samples: int, seed: int) -> str:
    """Median and max gap (%) of the planner's makespan to the exact optimum among the
    assignments the paper's rules allow (one robot per tong pose, reach), and the median
    gap to the unconstrained exact optimum (what the pose rule itself costs)."""
    lines = ["assignment + sequencing vs the exact two-robot min-max (paper's time model)",
             f"{'joints':>6} {'cells':>5} {'median gap %':>12} {'max gap %':>9} {'median gap, no pose rule %':>27}",
             "(gap to the optimum under the paper's rule that one robot welds each tong pose; last column: to the "
             "optimum without that rule)"]
    with tempfile.TemporaryDirectory() as tmp:
        for n in sizes:
            gaps, free_gaps = [], []
            for k in range(samples):
                path = write_synthetic_cell(Path(tmp) / f"q{n}_{k}", n, seed + k)
                ours, exact, pose_exact = quality_case(path, seed + k)
                gaps.append(100.0 * (ours - pose_exact) / pose_exact)
                free_gaps.append(100.0 * (ours - exact) / exact)
            lines.insert(-1, f"{n:>6} {samples:>5} {statistics.median(gaps):>12.2f} {max(gaps):>9.2f} "
                             f"{statistics.median(free_gaps):>27.2f}")
    return "\n".join(lines)
