"""All inverse-kinematics solutions of a TCP pose for an ABB-style arm.

Analytic: axis 1 from the wrist centre (front or back), axes 2 and 3 from the
triangle shoulder-elbow-wrist (elbow up or down), the wrist from the X-Y-X Euler
angles of the remaining rotation (flip or no flip), then every +-360 deg turn of
any axis that stays within the limits. Each solution is checked with Pinocchio
FK (and refined by a Newton step if needed) before it is returned, so a model
that the analytic form does not describe can never give a wrong joint.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from weldop.cell.model import WeldJoint
from weldop.geometry import rotation_error
from weldop.kinematics.confdata import cfx, quadrant
from weldop.kinematics.robot import Robot, fk_flange

TWO_PI = 2.0 * math.pi
SINGULAR = 1e-6  # |sin q5| or the wrist's distance to axis 1 (m) below this: no solution
POS_TOL = 1e-6  # m
ROT_TOL = 1e-6  # rad


@dataclass(frozen=True)
class IKSolution:
    q: np.ndarray  # rad, ABB convention
    conf: tuple[int, int, int, int]  # [cf1, cf4, cf6, cfx]


def _wrap(a: float) -> float:
    """Angle in (-pi, pi]."""
    a = math.fmod(a + math.pi, TWO_PI)
    if a <= 0.0:
        a += TWO_PI
    return a - math.pi


def _turns(a: float, lo: float, hi: float, tol: float = 1e-9) -> list[float]:
    """All a + k*360 deg within [lo, hi]."""
    k_min = math.ceil((lo - tol - a) / TWO_PI)
    k_max = math.floor((hi + tol - a) / TWO_PI)
    return [a + k * TWO_PI for k in range(k_min, k_max + 1)]


def _base_solutions(robot: Robot, flange: np.ndarray) -> list[tuple[float, ...]]:
    """Up to 8 solutions (rad, each angle in (-pi, pi]) of a flange pose in the base frame."""
    arm = robot.arm
    rot = flange[:3, :3]
    w = flange[:3, 3] + rot @ arm.wrist_in_flange
    rho = math.hypot(w[0], w[1])
    if rho < SINGULAR:
        return []
    l3, phi, c2 = arm.l3, arm.phi, arm.c2
    s = w[2] - arm.c1
    r_zero = arm.flange_zero[:3, :3]
    m_fixed = rot @ r_zero.T
    out = []
    heading = math.atan2(w[1], w[0])
    for q1, r in ((heading, rho - arm.a1), (_wrap(heading + math.pi), -rho - arm.a1)):
        k = (r * r + s * s - c2 * c2 - l3 * l3) / (2.0 * c2 * l3)
        if abs(k) > 1.0 + 1e-12:
            continue
        k = max(-1.0, min(1.0, k))
        g0 = math.asin(k)
        gammas = [g0] if abs(abs(k) - 1.0) < 1e-12 else [g0, math.pi - g0]
        c1_, s1_ = math.cos(q1), math.sin(q1)
        for gamma in gammas:
            q3 = _wrap(phi - gamma)
            a = c2 + l3 * k
            b = l3 * math.cos(gamma)
            q2 = math.atan2(a * r - b * s, b * r + a * s)
            # remaining wrist rotation M = Ry(q2+q3)^T Rz(q1)^T R R0^T = Rx(q4) Ry(q5) Rx(q6)
            t = q2 + q3
            ct, st = math.cos(t), math.sin(t)
            rz_t = np.array([[c1_, s1_, 0.0], [-s1_, c1_, 0.0], [0.0, 0.0, 1.0]])
            ry_t = np.array([[ct, 0.0, -st], [0.0, 1.0, 0.0], [st, 0.0, ct]])
            m = ry_t @ rz_t @ m_fixed
            c5 = max(-1.0, min(1.0, m[0, 0]))
            q5 = math.acos(c5)
            if math.sin(q5) < SINGULAR:
                continue
            q4 = math.atan2(m[1, 0], -m[2, 0])
            q6 = math.atan2(m[0, 1], m[0, 2])
            out.append((q1, q2, q3, q4, q5, q6))
            out.append((q1, q2, q3, _wrap(q4 + math.pi), -q5, _wrap(q6 + math.pi)))
    return out


def _check_and_refine(robot: Robot, q: np.ndarray, flange: np.ndarray) -> np.ndarray | None:
    """Pinocchio FK check of an analytic solution; two Newton steps if it is off; None if still off."""
    import pinocchio as pin

    for _ in range(3):
        f = fk_flange(robot, q)
        dp = float(np.linalg.norm(f[:3, 3] - flange[:3, 3]))
        dr = rotation_error(f[:3, :3], flange[:3, :3])
        if dp <= POS_TOL * 1e-3 and dr <= ROT_TOL * 1e-3:
            return q
        err = pin.log6(pin.SE3(f[:3, :3], f[:3, 3]).actInv(pin.SE3(flange[:3, :3], flange[:3, 3]))).vector
        jac = pin.computeFrameJacobian(robot.model, robot.data, q, robot.flange_id, pin.ReferenceFrame.LOCAL)
        q = q + np.linalg.lstsq(jac, err, rcond=None)[0]
    f = fk_flange(robot, q)
    ok = np.linalg.norm(f[:3, 3] - flange[:3, 3]) <= POS_TOL and rotation_error(f[:3, :3], flange[:3, :3]) <= ROT_TOL
    return q if ok else None


def ik_all(robot: Robot, tcp_world: np.ndarray) -> list[IKSolution]:
    """Every joint solution within the limits that puts the TCP at ``tcp_world`` (4x4, m, world).

    Includes the +-360 deg turns of every axis the limits allow (axes 4 and 6 on an
    IRB 2400). Sorted by joint values for determinism. Singular and unreachable poses
    give an empty list.
    """
    flange = robot.base_inv @ tcp_world @ robot.tcp_inv
    lo, hi = robot.lower.tolist(), robot.upper.tolist()
    out: list[IKSolution] = []
    seen: set[tuple[int, ...]] = set()
    for base in _base_solutions(robot, flange):
        key = tuple(round(v * 1e6) for v in base)
        if key in seen:  # the elbow or wrist branches coincide on a boundary
            continue
        seen.add(key)
        options = [_turns(a, lo[i], hi[i]) for i, a in enumerate(base)]
        if not all(options):
            continue
        first = np.array([o[0] for o in options])
        q0 = _check_and_refine(robot, first, flange)
        if q0 is None:
            continue
        shift = (q0 - first).tolist()  # Newton refinement, normally exactly 0
        x = cfx(robot.arm, q0)
        for combo in itertools.product(*options):
            q = np.clip(np.array(combo) + shift, robot.lower, robot.upper)
            out.append(IKSolution(q, (quadrant(q[0]), quadrant(q[3]), quadrant(q[5]), x)))
    out.sort(key=lambda s: tuple(s.q))
    return out


def unreachable_reason(robot: Robot, tcp_world: np.ndarray) -> str:
    """Why ``ik_all`` has no solution for a pose: beyond the arm's reach (or at a wrist
    singularity), or every solution outside the joint limits."""
    flange = robot.base_inv @ tcp_world @ robot.tcp_inv
    if not _base_solutions(robot, flange):
        return "out of the arm's reach (or at a wrist singularity)"
    return "every IK solution is outside the joint limits"


def tcp_orientation(normal: np.ndarray, tong_pose: int, tong_x: np.ndarray | None = None) -> np.ndarray:
    """TCP rotation (3x3, workpiece frame) for a weld joint and a tong pose (1 or -1).

    Tool z points into the part (against the surface normal). For pose 1 the tool x
    axis is ``tong_x`` if given, else the workpiece -z projected onto the weld plane
    (tong body hanging down), or +x when the normal is vertical. Pose -1 is pose 1
    turned 180 deg about the approach axis.
    """
    z = -np.asarray(normal, dtype=float)
    z = z / np.linalg.norm(z)
    if tong_x is not None:
        ref = np.asarray(tong_x, dtype=float)
    elif abs(z[2]) < 0.9:
        ref = np.array([0.0, 0.0, -1.0])
    else:
        ref = np.array([1.0, 0.0, 0.0])
    x = ref - (ref @ z) * z
    x /= np.linalg.norm(x)
    if tong_pose == -1:
        x = -x
    y = np.cross(z, x)
    return np.column_stack([x, y, z])


def weld_tcp_pose(joint: WeldJoint, tong_pose: int, offset: float = 0.0) -> np.ndarray:
    """TCP pose (4x4, workpiece frame) at a weld joint, ``offset`` m back along the normal
    (the approach/retract point for offset > 0)."""
    return weld_tcp_poses(joint, tong_pose, [offset])[0]


def weld_tcp_poses(joint: WeldJoint, tong_pose: int, offsets) -> list[np.ndarray]:
    """``weld_tcp_pose`` at each of ``offsets`` (m) along the normal: the orientation,
    the same along the line, computed once."""
    rot = tcp_orientation(joint.normal, tong_pose, joint.tong_x)
    out = []
    for offset in offsets:
        t = np.eye(4)
        t[:3, :3] = rot
        t[:3, 3] = joint.position + offset * joint.normal
        out.append(t)
    return out
