"""Whole-arm collision model of one robot: its URDF collision primitives and its tool
against the workpiece mesh, the fixtures (and, given placements, the other robot),
with the coal library bundled with Pinocchio (distance queries, discrete).

Everything is expressed in the robot's base frame, the Pinocchio model's universe.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import coal
import numpy as np
import pinocchio as pin

from weldop.cell.model import Cell, Primitive
from weldop.kinematics.robot import Robot


@dataclass
class ArmCollision:
    robot: Robot
    gmodel: object
    gdata: object
    robot_names: list[str]
    obstacle_names: list[str]
    pair_robot: np.ndarray  # per collision pair: index into robot_names
    pair_obstacle: np.ndarray  # per collision pair: index into obstacle_names
    tip: int  # index (robot_names) of the tool primitive nearest the TCP
    workpiece: int  # index (obstacle_names) of the workpiece
    extra: dict = field(default_factory=dict)


def _shape(p: Primitive):
    if p.kind == "box":
        return coal.Box(*p.size)
    return coal.Cylinder(p.radius, p.length)


def _mesh_shape(mesh) -> object:
    bvh = coal.BVHModelOBBRSS()
    bvh.beginModel(len(mesh.faces), len(mesh.vertices))
    bvh.addVertices(np.asarray(mesh.vertices, dtype=float))
    bvh.addTriangles(np.asarray(mesh.faces, dtype=np.int64))
    bvh.endModel()
    return bvh


def _se3(t: np.ndarray) -> pin.SE3:
    return pin.SE3(np.array(t[:3, :3]), np.array(t[:3, 3]))


def build_arm_collision(cell: Cell, robot: Robot) -> ArmCollision:
    model = robot.model
    gmodel = pin.buildGeomFromUrdf(model, str(robot.spec.urdf), pin.GeometryType.COLLISION)
    # the tool, attached to the joint that carries the flange frame
    frame = model.frames[robot.flange_id]
    joint_from_flange = frame.placement  # flange in its parent joint's frame
    tip, tip_dist = -1, np.inf
    for k, prim in enumerate(robot.spec.tool.geometry):
        placement = joint_from_flange * _se3(prim.pose)
        obj = pin.GeometryObject(f"tool_{k}", frame.parentJoint, robot.flange_id, placement, _shape(prim))
        gid = gmodel.addGeometryObject(obj)
        d = float(np.linalg.norm(robot.spec.tool.tcp[:3, 3] - prim.pose[:3, 3]))
        if d < tip_dist:
            tip, tip_dist = gid, d
    robot_ids = list(range(gmodel.ngeoms))
    robot_names = [gmodel.geometryObjects[i].name for i in robot_ids]
    base_inv = robot.base_inv
    obstacles = [("workpiece", _mesh_shape(cell.workpiece.mesh), base_inv @ cell.workpiece.pose)]
    for f in cell.fixtures:
        if f.primitive is not None:
            obstacles.append((f.name, _shape(f.primitive), base_inv @ f.pose @ f.primitive.pose))
        else:
            obstacles.append((f.name, _mesh_shape(f.mesh), base_inv @ f.pose))
    obstacle_ids = []
    for name, shape, placement in obstacles:
        obj = pin.GeometryObject(f"obstacle:{name}", 0, 0, _se3(placement), shape)
        obstacle_ids.append(gmodel.addGeometryObject(obj))
    pr, po = [], []
    for ri, gid in enumerate(robot_ids):
        for oi, oid in enumerate(obstacle_ids):
            gmodel.addCollisionPair(pin.CollisionPair(gid, oid))
            pr.append(ri)
            po.append(oi)
    gdata = pin.GeometryData(gmodel)
    return ArmCollision(robot, gmodel, gdata, robot_names, [o[0] for o in obstacles], np.array(pr), np.array(po),
                        robot_ids.index(tip) if tip >= 0 else -1, 0)


def distances(ac: ArmCollision, q: np.ndarray) -> np.ndarray:
    """Distance (m) of every (robot part, obstacle) pair at joints q; <= 0 in contact."""
    pin.computeDistances(ac.robot.model, ac.robot.data, ac.gmodel, ac.gdata, np.asarray(q, dtype=float))
    return np.array([r.min_distance for r in ac.gdata.distanceResults])


@dataclass(frozen=True)
class Clearance:
    distance: float  # m, smallest over the checked pairs (tip-workpiece excluded when allowed)
    robot_part: str
    obstacle: str
    tip_distance: float  # m, tool tip to workpiece


def clearance(ac: ArmCollision, q: np.ndarray, tip_contact_allowed: bool = False) -> Clearance:
    d = distances(ac, q)
    tip_mask = (ac.pair_robot == ac.tip) & (ac.pair_obstacle == ac.workpiece)
    tip_d = float(d[tip_mask].min()) if tip_mask.any() else np.inf
    if tip_contact_allowed:
        d = np.where(tip_mask, np.inf, d)
    k = int(np.argmin(d))
    return Clearance(float(d[k]), ac.robot_names[ac.pair_robot[k]], ac.obstacle_names[ac.pair_obstacle[k]], tip_d)
