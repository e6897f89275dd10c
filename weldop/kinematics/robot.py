"""A cell robot's kinematic model: Pinocchio for FK, plus the ortho-parallel
parameters that the analytic IK needs, read off the URDF at zero joints.

The analytic IK is only valid for an ABB-style arm (axis 1 vertical, axes 2, 3, 5
parallel and horizontal, a spherical wrist), so ``load_robot`` checks that structure
and refuses any other URDF with a clear message instead of computing wrong joints.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from weldop.cell.model import RobotSpec
from weldop.errors import InputError
from weldop.geometry import inverse

_TOL = 1e-9


@dataclass(frozen=True)
class ArmParameters:
    """Geometry of the ortho-parallel arm at zero joints, in the robot base frame (m).

    shoulder = axis 2 at (a1, 0, c1); elbow = axis 3 at (a1, 0, c1 + c2);
    wrist centre at elbow + (ux, 0, uz); ``flange_zero`` = flange pose at zero joints.
    """

    a1: float
    c1: float
    c2: float
    ux: float
    uz: float
    flange_zero: np.ndarray
    wrist_in_flange: np.ndarray  # wrist centre in the flange frame (constant)

    @property
    def l3(self) -> float:
        return math.hypot(self.ux, self.uz)

    @property
    def phi(self) -> float:
        return math.atan2(self.uz, self.ux)


@dataclass
class Robot:
    """One robot of the cell, ready for kinematics. Joint values in rad, ABB convention."""

    spec: RobotSpec
    model: object  # pinocchio.Model
    data: object  # pinocchio.Data
    flange_id: int
    lower: np.ndarray
    upper: np.ndarray
    velocity: np.ndarray  # rad/s, from the URDF
    arm: ArmParameters
    base_inv: np.ndarray = field(repr=False)
    tcp_inv: np.ndarray = field(repr=False)
    chain: tuple = field(default=(), repr=False)  # ``tcp_points``'s joint placements and axes (``_chain``)

    @property
    def task(self) -> str:
        return self.spec.task

    @cached_property
    def ruckig_limits(self) -> tuple:
        """The axis velocity, acceleration and jerk limits as Ruckig takes them (tuples of
        floats), made once: every Ruckig call asks."""
        return tuple(tuple(map(float, x)) for x in (self.velocity, self.spec.accel_limits, self.spec.jerk_limits))


def load_robot(spec: RobotSpec) -> Robot:
    """Build the Pinocchio model of ``spec.urdf`` and check it suits the analytic IK."""
    import pinocchio as pin

    model = pin.buildModelFromUrdf(str(spec.urdf))
    key = f"{spec.key}.urdf" if spec.key else "urdf"
    revolute = [j for j in model.joints[1:] if j.nq == 1 and j.nv == 1]
    if model.nq != 6 or len(revolute) != 6:
        raise InputError(str(spec.urdf), key, f"expected a 6-axis arm with revolute joints, got nq={model.nq}")
    flange_id = model.getFrameId(spec.flange_frame)
    data = model.createData()
    lower = np.array(model.lowerPositionLimit, dtype=float)
    upper = np.array(model.upperPositionLimit, dtype=float)
    for i, ov in enumerate(spec.limit_overrides):  # the loader checked they lie within the URDF's
        if ov is not None:
            lower[i], upper[i] = ov
    arm = _arm_parameters(pin, model, data, flange_id, spec, key)
    return Robot(
        spec=spec,
        model=model,
        data=data,
        flange_id=flange_id,
        lower=lower,
        upper=upper,
        velocity=np.array(model.velocityLimit, dtype=float),
        arm=arm,
        base_inv=inverse(spec.base),
        tcp_inv=inverse(spec.tool.tcp),
        chain=_chain(model, flange_id),
    )


def _chain(model, flange_id: int) -> tuple:
    """Per joint (parent, index in q, placement rotation and translation, unit axis, the two
    coordinates an axis-aligned joint turns or None), and the
    flange frame's (parent joint, rotation, translation): Pinocchio's kinematic tree read
    out once, for the batch FK of ``tcp_points``."""
    joints = []
    for i in range(1, model.njoints):
        kind = model.joints[i].shortname()
        if kind in ("JointModelRX", "JointModelRY", "JointModelRZ"):
            x = "XYZ".index(kind[-1])
            axis, turned = np.eye(3)[x], ((x + 1) % 3, (x + 2) % 3)  # the two coordinates the joint turns
        else:  # JointModelRevoluteUnaligned (load_robot admits revolute joints only)
            axis, turned = np.array(model.joints[i].extract().axis, dtype=float), None
        placement = model.jointPlacements[i]
        joints.append((int(model.parents[i]), int(model.joints[i].idx_q), np.array(placement.rotation),
                       np.array(placement.translation), axis, turned))
    frame = model.frames[flange_id]
    return tuple(joints), (int(frame.parentJoint), np.array(frame.placement.rotation),
                           np.array(frame.placement.translation))


def _arm_parameters(pin, model, data, flange_id: int, spec: RobotSpec, key: str) -> ArmParameters:
    q0 = np.zeros(model.nq)
    pin.computeJointJacobians(model, data, q0)
    pin.framesForwardKinematics(model, data, q0)
    axes, points = [], []
    for jid in range(1, model.njoints):
        jac = pin.getJointJacobian(model, data, jid, pin.ReferenceFrame.WORLD)
        idx = model.joints[jid].idx_v
        axes.append(np.array(jac[3:, idx]))
        points.append(np.array(data.oMi[jid].translation))
    want = [(0, 0, 1), (0, 1, 0), (0, 1, 0), (1, 0, 0), (0, 1, 0), (1, 0, 0)]
    for i, (a, w) in enumerate(zip(axes, want)):
        if np.linalg.norm(a - np.array(w, dtype=float)) > 1e-6:
            raise InputError(
                str(spec.urdf),
                key,
                f"expected an ABB-style ortho-parallel arm (axis {i + 1} along {w} at zero joints), "
                f"got {np.round(a, 4).tolist()}",
            )
    p1, p2, p3, p4, p5, p6 = points
    # Axis 1 on the base z axis; axes 2, 3 in the x-z plane; lower arm vertical at zero.
    checks = [
        (abs(p1[0]) + abs(p1[1]), "axis 1 on the base z axis"),
        (abs(p2[1]) + abs(p3[1]), "axes 2 and 3 in the base x-z plane"),
        (abs(p3[0] - p2[0]), "the lower arm vertical at zero joints"),
        (abs(p4[1]) + abs(p5[1]) + abs(p6[1]), "the wrist in the base x-z plane"),
        (abs(p4[2] - p5[2]) + abs(p6[2] - p5[2]), "axes 4, 5 and 6 meeting in one wrist centre"),
    ]
    for err, what in checks:
        if err > 1e-6:
            raise InputError(str(spec.urdf), key, f"expected {what} (ABB-style arm with a spherical wrist)")
    wrist = np.array([p5[0], 0.0, p5[2]])
    flange = np.array(data.oMf[flange_id].homogeneous)  # copy: oMf entries are live views
    wrist_in_flange = (inverse(flange) @ np.append(wrist, 1.0))[:3]
    return ArmParameters(
        a1=float(p2[0]),
        c1=float(p2[2]),
        c2=float(p3[2] - p2[2]),
        ux=float(wrist[0] - p3[0]),
        uz=float(wrist[2] - p3[2]),
        flange_zero=flange,
        wrist_in_flange=wrist_in_flange,
    )


def fk_flange(robot: Robot, q: np.ndarray) -> np.ndarray:
    """Flange (tool0) pose in the robot base frame, 4x4, m."""
    import pinocchio as pin

    pin.forwardKinematics(robot.model, robot.data, np.asarray(q, dtype=float))
    return np.array(pin.updateFramePlacement(robot.model, robot.data, robot.flange_id).homogeneous)


def fk_tcp(robot: Robot, q: np.ndarray) -> np.ndarray:
    """TCP pose in world: base_frame . FK(q) . tool_tcp, 4x4, m."""
    return robot.spec.base @ fk_flange(robot, q) @ robot.spec.tool.tcp


def tcp_points(robot: Robot, qs) -> np.ndarray:
    """World TCP positions (k, 3), m, of the configurations ``qs`` (k, 6): ``fk_tcp``'s
    translation for many configurations at once, equal to Pinocchio's to rounding
    (1e-15 m), where a Python loop over the configurations costs most of the time.
    The TCP point is carried from the last joint's frame out to the base (the numba
    kernel ``batch.chain_points``; an axis-aligned joint turns two coordinates); a chain
    with branches, or a flange on another joint than the last, goes through ``fk_tcp``."""
    qs = np.asarray(qs, dtype=float)
    if qs.size == 0:
        return np.zeros((0, 3))
    qs = qs[None] if qs.ndim == 1 else qs
    if qs.ndim != 2 or qs.shape[1] != robot.model.nq:
        raise ValueError(f"expected configurations of {robot.model.nq} joints, got an array of shape {qs.shape}")
    arrays = _chain_arrays(robot)
    if not arrays:
        return np.array([fk_tcp(robot, q)[:3, 3] for q in qs]).reshape(-1, 3)
    from weldop.kinematics.batch import chain_points

    if not (qs.flags.c_contiguous and qs.flags.writeable):  # the one signature the warm-up compiles
        qs = np.array(qs, order="C")
    return chain_points(qs, *arrays)


_CHAIN_ARRAYS: dict = {}  # (id(chain), id(spec)) -> (chain, spec, the kernel's arrays or () for a chain with branches)


def _chain_arrays(robot: Robot) -> tuple:
    """``chain_points``' arrays of the robot's chain, tool and base, made once per chain
    and spec (the entry keeps both, so their ids are not reused while it stands)."""
    key = (id(robot.chain), id(robot.spec))
    entry = _CHAIN_ARRAYS.get(key)
    if entry is None or entry[0] is not robot.chain or entry[1] is not robot.spec:
        joints, (f_parent, f_rot, f_pos) = robot.chain
        arrays = ()
        if f_parent == len(joints) and all(parent == i for i, (parent, *_) in enumerate(joints)):  # serial
            from weldop.kinematics.batch import chain_arrays

            arrays = chain_arrays(joints, f_rot, f_pos, robot.spec.tool.tcp, robot.spec.base)
        entry = _CHAIN_ARRAYS[key] = (robot.chain, robot.spec, arrays)
    return entry[2]


def wrist_centre_in_arm_plane(arm: ArmParameters, q2: float, q3: float) -> tuple[float, float]:
    """Wrist centre (r, s) relative to the shoulder in the plane of axis 1 (m):
    r forward along the arm, s up."""
    t = q2 + q3 - arm.phi
    return arm.c2 * math.sin(q2) + arm.l3 * math.cos(t), arm.c2 * math.cos(q2) - arm.l3 * math.sin(t)
