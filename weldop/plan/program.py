"""A robot's program as steps: home, then per joint approach / weld / retract with the
air moves between them routed around the part and the fixtures (via and transition
points), every target given an IK solution, and every motion checked whole-arm.

Air moves are MoveJ between the route's points; a MoveJ whose swept arm comes closer
than the margin is split halfway along the straight TCP line and both halves checked
again (down to 50 mm), then the route is tried with the gun body's clearance; if it
still collides the plan fails naming the joints and the links.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from weldop.avoid.route import AvoidContext, air_path, wide_context
from weldop.cell.model import Cell
from weldop.collision.arm import ArmCollision
from weldop.collision.motion import check_motion
from weldop.errors import InputError
from weldop.geometry import inverse, matrix_to_quat, quat_to_matrix
from weldop.kinematics import Robot, confdata, fk_tcp, ik_all, weld_tcp_pose
from weldop.plan.configs import Candidate, ptp_time
from weldop.plan.model import Step

SPLIT_STEP = 0.05  # m, shortest MoveJ split in two when its swept arm comes too close


@dataclass
class Raw:
    kind: str
    target: str
    joint_id: int | None
    pose: np.ndarray  # workpiece frame
    q: np.ndarray
    move: str
    speed: str
    zone: str
    dwell: float = 0.0
    tong: int | None = None
    reversal: bool = False
    clearance: float = math.inf


def slerp(r0: np.ndarray, r1: np.ndarray, t: float) -> np.ndarray:
    q0, q1 = matrix_to_quat(r0), matrix_to_quat(r1)
    dot = float(q0 @ q1)
    if dot < 0.0:
        q1, dot = -q1, -dot
    if dot > 0.9995:
        q = q0 + t * (q1 - q0)
    else:
        th = math.acos(dot)
        q = (math.sin((1 - t) * th) * q0 + math.sin(t * th) * q1) / math.sin(th)
    return quat_to_matrix(q / np.linalg.norm(q))


def nearest_solution(robot: Robot, pose_world: np.ndarray, q_prev: np.ndarray) -> np.ndarray | None:
    sols = ik_all(robot, pose_world)
    if not sols:
        return None
    return min(sols, key=lambda s: ptp_time(robot, q_prev, s.q)).q


def home_pose(cell: Cell, robot: Robot) -> np.ndarray:
    return inverse(cell.workpiece.pose) @ fk_tcp(robot, robot.spec.home)


def _tag(joint_id: int | None) -> str:
    return "H" if joint_id is None else f"{joint_id:03d}"


def route_points(ctx: AvoidContext, a: Raw, b: Raw, seed: int | None):
    """The TCP route from a to b (workpiece frame): (points, kinds, method)."""
    return air_path(ctx, a.pose[:3, 3], b.pose[:3, 3], seed, route_label(a, b))


def air_move(cell: Cell, robot: Robot, ac: ArmCollision, ctx: AvoidContext, a: Raw, b: Raw, seed: int,
             tong_change: bool) -> list[Raw]:
    """Via/transition targets between a and b (not including them), with checked motions."""
    air = route_points(ctx, a, b, seed)
    margin = cell.process.clearance_margin
    wobj = cell.workpiece.pose

    def build(points, kinds):
        out, q = [], a.q
        total = [np.linalg.norm(points[0] - a.pose[:3, 3])] if points else []
        for p0, p1 in zip(points[:-1], points[1:]):
            total.append(total[-1] + np.linalg.norm(p1 - p0))
        full = (total[-1] + np.linalg.norm(b.pose[:3, 3] - points[-1])) if points else 1.0
        for k, (p, kind) in enumerate(zip(points, kinds)):
            pose = np.eye(4)
            pose[:3, :3] = slerp(a.pose[:3, :3], b.pose[:3, :3], total[k] / max(full, 1e-9))
            pose[:3, 3] = p
            qn = nearest_solution(robot, wobj @ pose, q)
            if qn is None:
                return None
            out.append(Raw(kind, "", None, pose, qn, "joint", "air", "air", reversal=kind == "transition" and tong_change))
            q = qn
        return out

    built: list[Raw] = []
    for attempt in ("route", "wide"):
        if attempt == "wide":  # keep the fixtures at the gun body's clearance, not only the electrode's
            try:
                air = route_points(wide_context(ctx), a, b, seed)
            except InputError:
                break
        vias = build(list(air.points), list(air.kinds))
        if vias is None:
            continue
        built = vias
        checked = _split_failing(cell, robot, ac, a, vias, b, margin)
        if checked is not None:
            return _named(checked, a, b)
    worst = _worst(ac, a, built, b)
    raise InputError(str(cell.path), f"{robot.spec.key}",
                     f"{robot.task}: the air move {route_label(a, b)} collides: {worst.robot_part} comes "
                     f"{worst.distance * 1000:.1f} mm from {worst.obstacle} (margin {margin * 1000:.0f} mm)")


def _named(vias: list[Raw], a: Raw, b: Raw) -> list[Raw]:
    for k, r in enumerate(vias):
        r.target = f"p{'T' if r.kind == 'transition' else 'V'}{_tag(a.joint_id)}_{_tag(b.joint_id)}_{k + 1}"
    return vias


def _split_failing(cell: Cell, robot: Robot, ac: ArmCollision, a: Raw, vias: list[Raw], b: Raw,
                   margin: float) -> list[Raw] | None:
    """Check every MoveJ of the chain a -> vias -> b; a move whose swept arm comes closer
    than the margin gets a via point halfway along the straight TCP line (orientation
    interpolated), and both halves are checked again, down to SPLIT_STEP. Only the
    failing moves are split, so the program keeps few via points. None if a piece of
    SPLIT_STEP still collides or has no IK solution near its neighbours."""
    wobj = cell.workpiece.pose

    def pieces(r0: Raw, r1: Raw, depth: int) -> list[Raw] | None:
        res = check_motion(ac, [r0.q, r1.q], margin)
        if res.ok:
            r1.clearance = min(r1.clearance, res.worst.distance)
            return [r1]
        if np.linalg.norm(r1.pose[:3, 3] - r0.pose[:3, 3]) < SPLIT_STEP or depth > 8:
            return None
        pose = np.eye(4)
        pose[:3, :3] = slerp(r0.pose[:3, :3], r1.pose[:3, :3], 0.5)
        pose[:3, 3] = 0.5 * (r0.pose[:3, 3] + r1.pose[:3, 3])
        qm = nearest_solution(robot, wobj @ pose, r0.q)
        if qm is None:
            return None
        mid = Raw("via", "", None, pose, qm, "joint", "air", "air")
        first = pieces(r0, mid, depth + 1)
        second = pieces(mid, r1, depth + 1) if first is not None else None
        return None if second is None else first + second

    out: list[Raw] = []
    for r0, r1 in zip([a] + vias, vias + [b]):
        part = pieces(r0, r1, 0)
        if part is None:
            return None
        out += part
    return out[:-1]


def route_label(a: Raw, b: Raw) -> str:
    def name(r):
        return "home" if r.joint_id is None else f"joint {r.joint_id}"
    return f"from {name(a)} to {name(b)}"


def _worst(ac: ArmCollision, a: Raw, vias: list[Raw], b: Raw):
    chain = [a] + vias + [b]
    worst = None
    for r0, r1 in zip(chain[:-1], chain[1:]):
        res = check_motion(ac, [r0.q, r1.q], -math.inf)
        if worst is None or res.worst.distance < worst.distance:
            worst = res.worst
    return worst


def linear_move(cell: Cell, robot: Robot, ac: ArmCollision, a: Raw, b: Raw) -> None:
    """Check the straight approach or retract move a -> b (MoveL) whole-arm, tracking the
    configuration along the line at <= 5 mm; only the tool tip may come closer to the
    part than the margin (it must not touch it); records the clearance on b."""
    wobj = cell.workpiece.pose
    n = max(1, math.ceil(np.linalg.norm(b.pose[:3, 3] - a.pose[:3, 3]) / 0.005))
    qs, q = [a.q], a.q
    for k in range(1, n + 1):
        pose = a.pose.copy()
        pose[:3, 3] = a.pose[:3, 3] + (b.pose[:3, 3] - a.pose[:3, 3]) * k / n
        q = b.q if k == n else nearest_solution(robot, wobj @ pose, q)
        qs.append(q)
    res = check_motion(ac, qs, cell.process.clearance_margin, tip_contact_allowed=True)
    if not res.ok:
        raise InputError(str(cell.path), robot.spec.key,
                         f"{robot.task}: the {b.kind} move at joint {b.joint_id} collides: {res.worst.robot_part} "
                         f"comes {res.worst.distance * 1000:.1f} mm from {res.worst.obstacle}")
    b.clearance = min(b.clearance, res.worst.distance)


def build_program(cell: Cell, robot: Robot, ac: ArmCollision, ctx: AvoidContext, order: list[int],
                  chosen: list[Candidate], seed: int) -> list[Raw]:
    d = cell.process.approach_distance
    home = Raw("home", "pHome", None, home_pose(cell, robot), robot.spec.home, "abs_joint", "air", "fine")
    home.clearance = check_motion(ac, [robot.spec.home, robot.spec.home], -math.inf).worst.distance
    out = [home]
    prev = home
    prev_tong = None
    for jid, cand in zip(order, chosen):
        joint = cell.joint(jid)
        tag = f"{jid:03d}"
        common = dict(joint_id=jid, tong=cand.tong_pose)
        app = Raw("approach", f"pA{tag}", pose=weld_tcp_pose(joint, cand.tong_pose, d), q=cand.approach_q,
                  move="joint", speed="air", zone="approach", **common)
        weld = Raw("weld", f"pW{tag}", pose=weld_tcp_pose(joint, cand.tong_pose), q=cand.weld.q, move="linear",
                   speed="approach", zone="fine", dwell=joint.weld_time_s, **common)
        ret = Raw("retract", f"pR{tag}", pose=app.pose, q=cand.approach_q, move="linear", speed="approach",
                  zone="approach", **common)
        change = prev_tong is not None and prev_tong != cand.tong_pose
        out += air_move(cell, robot, ac, ctx, prev, app, seed_for(seed, prev.joint_id, jid), change)
        out.append(app)
        linear_move(cell, robot, ac, app, weld)
        out.append(weld)
        linear_move(cell, robot, ac, weld, ret)
        out.append(ret)
        prev, prev_tong = ret, cand.tong_pose
    end = Raw("home", "pHome", None, home.pose, robot.spec.home, "abs_joint", "air", "fine")
    out += air_move(cell, robot, ac, ctx, prev, end, seed_for(seed, prev.joint_id, None), False)
    out.append(end)
    return out


def seed_for(seed: int, a: int | None, b: int | None) -> int:
    """The ant colony's seed of one air move: fixed by the plan's seed and the two joints
    (either direction), so a move's route does not depend on where it falls in the order."""
    a, b = sorted((a, b), key=lambda v: -1 if v is None else v)
    return int(np.random.SeedSequence([abs(seed), 0 if a is None else a + 1, 0 if b is None else b + 1]).generate_state(1)[0]
               % (2**31 - 1))


def to_steps(robot: Robot, raws: list[Raw], times: list[tuple[float, float]], lengths: list[float],
             interlocks: dict | None = None) -> list[Step]:
    interlocks = interlocks or {}
    return [
        Step(kind=r.kind, target=r.target, joint_id=r.joint_id, pose=r.pose, q=np.array(r.q), conf=confdata(robot, r.q),
             move=r.move, speed=r.speed, zone=r.zone, t_start=t0, t_end=t1, weld_time=r.dwell, tong_pose=r.tong,
             length=length, clearance=r.clearance, reversal=r.reversal, interlocks=tuple(interlocks.get(k, ())))
        for k, (r, (t0, t1), length) in enumerate(zip(raws, times, lengths))
    ]
