"""``plan_cell``: the pipeline from a loaded cell to a checked, timed Plan.

Stages: reach (every IK candidate of every joint, with a clean linear approach) ->
assign -> order -> configuration choice -> targets and times. Each stage is a function
of its own module; this one only wires them and reports progress.
"""

from __future__ import annotations

import hashlib
from typing import Callable

import numpy as np

from weldop import __version__
from weldop.cell.model import Cell
from weldop.errors import InputError
from weldop.geometry import inverse
from weldop.kinematics import Robot, confdata, fk_tcp, weld_tcp_pose
from weldop.plan.assign import assign_by_margin
from weldop.plan.configs import Candidate, choose_configurations, joint_candidates
from weldop.plan.model import Plan, RobotPlan, Step
from weldop.plan.timing import paper_step_times, tcp_lengths
from weldop.sequence import Problem, solve

Progress = Callable[[str], None]


def input_hash(cell: Cell) -> str:
    """sha256 of the cell file and the contents of every file it names (not their paths),
    so moving a cell folder does not change the programs."""
    h = hashlib.sha256()
    files = [cell.path] + [r.urdf for r in cell.robots] + [cell.workpiece.mesh_path]
    files += [f.mesh_path for f in cell.fixtures if f.mesh_path is not None]
    for f in files:
        data = f.read_bytes()
        h.update(len(data).to_bytes(8, "little"))
        h.update(data)
    return h.hexdigest()


def reach(cell: Cell, robots: list[Robot]) -> dict[tuple[str, int], list[Candidate]]:
    return {(r.task, j.id): joint_candidates(cell, r, j) for r in robots for j in cell.joints}


def order_joints(cell: Cell, robot: Robot, joint_ids: list[int], rng: np.random.Generator) -> tuple[list[int], np.ndarray]:
    """Order of the joints by the cell's sequencer (default gcpso-ls) on the paper's cost:
    TCP distance between approach points, from and back to the home TCP.
    Returns the order and the sequencer's convergence curve (best cost per iteration)."""
    if not joint_ids:
        return [], np.zeros(0)
    wobj = cell.workpiece.pose
    d = cell.process.approach_distance
    pts = np.array([(wobj @ np.append(cell.joint(j).position + d * cell.joint(j).normal, 1.0))[:3]
                    for j in joint_ids])
    home = fk_tcp(robot, robot.spec.home)[:3, 3]
    dist = np.linalg.norm(pts[:, None, :] - pts[None, :, :], axis=2)
    to_home = np.linalg.norm(pts - home, axis=1)
    proc = cell.process
    res = solve(Problem(dist, to_home, to_home), proc.sequencer, proc.sequencer_population,
                proc.sequencer_iterations, rng)
    return [joint_ids[i] for i in res.order], res.curve


def build_steps(cell: Cell, robot: Robot, order: list[int], chosen: list[Candidate]) -> list[Step]:
    """Program steps home -> (approach, weld, retract) per joint -> home, timed by the paper's model."""
    wobj_inv = inverse(cell.workpiece.pose)
    d = cell.process.approach_distance
    home_q = robot.spec.home
    home_pose = wobj_inv @ fk_tcp(robot, home_q)
    raw = [dict(kind="home", target="pHome", joint_id=None, pose=home_pose, q=home_q, move="abs_joint",
                speed="air", zone="fine", dwell=0.0, tong=None)]
    for jid, cand in zip(order, chosen):
        joint = cell.joint(jid)
        tag = f"{jid:03d}"
        app = weld_tcp_pose(joint, cand.tong_pose, d)
        weld = weld_tcp_pose(joint, cand.tong_pose)
        common = dict(joint_id=jid, tong=cand.tong_pose)
        raw.append(dict(kind="approach", target=f"pA{tag}", pose=app, q=cand.approach_q, move="joint",
                        speed="air", zone="approach", dwell=0.0, **common))
        raw.append(dict(kind="weld", target=f"pW{tag}", pose=weld, q=cand.weld.q, move="linear",
                        speed="approach", zone="fine", dwell=joint.weld_time_s, **common))
        raw.append(dict(kind="retract", target=f"pR{tag}", pose=app, q=cand.approach_q, move="linear",
                        speed="approach", zone="approach", dwell=0.0, **common))
    raw.append(dict(raw[0]))
    lengths = tcp_lengths(np.array([r["pose"][:3, 3] for r in raw]))
    times = paper_step_times(lengths, [r["dwell"] for r in raw], [False] * len(raw),
                             cell.process.tcp_speed, cell.process.reversal_time_s)
    return [
        Step(kind=r["kind"], target=r["target"], joint_id=r["joint_id"], pose=r["pose"], q=np.array(r["q"]),
             conf=confdata(robot, r["q"]), move=r["move"], speed=r["speed"], zone=r["zone"],
             t_start=t0, t_end=t1, weld_time=r["dwell"], tong_pose=r["tong"], length=length)
        for r, (t0, t1), length in zip(raw, times, lengths)
    ]


def plan_cell(cell: Cell, robots: list[Robot], *, seed: int | None = None,
              progress: Progress = lambda msg: None) -> Plan:
    seed = cell.seed if seed is None else seed
    for r in robots:
        if np.any(r.spec.home < r.lower - 1e-9) or np.any(r.spec.home > r.upper + 1e-9):
            raise InputError(str(cell.path), f"{r.spec.key}.home_deg", "expected home joint values within the joint limits")
    progress(f"reach: IK candidates of {len(cell.joints)} joints x {len(robots)} robots")
    candidates = reach(cell, robots)
    unreached = [j for j in cell.joints if not any(candidates[(r.task, j.id)] for r in robots)]
    if unreached:
        ids = ", ".join(str(j.id) for j in unreached)
        raise InputError(str(cell.path), unreached[0].key if len(unreached) == 1 else "weld_joints",
                         f"no robot reaches weld joint(s) {ids} in an allowed pose with a straight approach "
                         "(run weldop check for details)")
    progress("assign: each joint to the robot that reaches it with the largest limit margin")
    assignment = assign_by_margin(cell, [r.task for r in robots], candidates)
    plans = []
    for index, robot in enumerate(robots):
        progress(f"sequence {robot.task}: {len(assignment[robot.task])} joints, {cell.process.sequencer}")
        rng = np.random.default_rng([seed, index])
        order, curve = order_joints(cell, robot, assignment[robot.task], rng)
        chosen = choose_configurations(robot, robot.spec.home, [candidates[(robot.task, j)] for j in order])
        steps = build_steps(cell, robot, order, chosen)
        weld_total = float(sum(s.weld_time for s in steps))
        length = float(sum(s.length for s in steps))
        paper = length / cell.process.tcp_speed + weld_total
        plans.append(RobotPlan(robot, tuple(order), tuple(steps), length, steps[-1].t_end, paper, weld_total,
                               curve=curve))
    return Plan(cell, seed, tuple(plans), "paper", input_hash(cell), (),
                (f"weldop {__version__}: times from the paper's model (length / TCP speed + weld + reversal), "
                 "until jerk-limited timing lands",))
