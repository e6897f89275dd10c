"""Whole-arm collision model of one robot: its URDF collision primitives and its tool
against the workpiece mesh, the fixtures (and, given placements, the other robot),
with the coal library bundled with Pinocchio (distance queries, discrete).

Everything is expressed in the robot's base frame, the Pinocchio model's universe.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import coal
import numpy as np
import pinocchio as pin

from weldop.cell.model import Cell, Primitive
from weldop.errors import InputError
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
    workpiece: tuple[int, ...]  # indices (obstacle_names) of the workpiece's pieces (``workpiece_pieces``)
    mounting: tuple = ()  # (base part, obstacle, distance m) closer than the margin: never checked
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


PIECE_FACES = 2048  # a workpiece mesh with more triangles is split into pieces of at most this many


def workpiece_pieces(mesh, most: int | None = None) -> list[np.ndarray]:
    """The workpiece's triangles (indices into ``mesh.faces``) in pieces of at most ``most``,
    split at the median of their centroids along the longest side of each piece's box,
    in order of the split (one piece when the mesh is small). coal's distance to a mesh
    grows about linearly with its triangles (a 0.1 x 0.1 x 0.3 m box 20 mm from an
    82 000-triangle sphere: 0.6 ms, 500 mm away: 1.6 ms); as pieces, each with its own
    box, the whole-arm checks' box bounds leave out the pieces far from a part, and the
    distance to the mesh is the least over its pieces. ``most`` defaults to ``PIECE_FACES``."""
    most = PIECE_FACES if most is None else most
    centroids = np.asarray(mesh.triangles_center)
    out, todo = [], [np.arange(len(centroids))]
    while todo:
        faces = todo.pop(0)
        if len(faces) <= most:
            out.append(faces)
            continue
        pts = centroids[faces]
        axis = int(np.argmax(pts.max(axis=0) - pts.min(axis=0)))
        order = faces[np.argsort(pts[:, axis], kind="stable")]
        half = len(order) // 2
        todo += [np.sort(order[:half]), np.sort(order[half:])]
    return out


def _piece_shape(mesh, faces: np.ndarray) -> object:
    """The BVH of the mesh's triangles ``faces`` (only the vertices they use)."""
    used, tris = np.unique(np.asarray(mesh.faces)[faces], return_inverse=True)
    bvh = coal.BVHModelOBBRSS()
    bvh.beginModel(len(faces), len(used))
    bvh.addVertices(np.asarray(mesh.vertices, dtype=float)[used])
    bvh.addTriangles(tris.reshape(-1, 3).astype(np.int64))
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
    pieces = workpiece_pieces(cell.workpiece.mesh)
    part_pose = base_inv @ cell.workpiece.pose
    obstacles = ([("workpiece", _mesh_shape(cell.workpiece.mesh), part_pose)] if len(pieces) == 1 else
                 [("workpiece", _piece_shape(cell.workpiece.mesh, faces), part_pose) for faces in pieces])
    for f in cell.fixtures:
        if f.primitive is not None:
            obstacles.append((f.name, _shape(f.primitive), base_inv @ f.pose @ f.primitive.pose))
        else:
            obstacles.append((f.name, _mesh_shape(f.mesh), base_inv @ f.pose))
    obstacle_ids = []
    for name, shape, placement in obstacles:
        obj = pin.GeometryObject(f"obstacle:{name}", 0, 0, _se3(placement), shape)
        obstacle_ids.append(gmodel.addGeometryObject(obj))
    names = [o[0] for o in obstacles]
    static = _static_pairs(robot, gmodel, robot_ids, obstacle_ids)
    mounting = []
    pr, po = [], []
    for ri, gid in enumerate(robot_ids):
        for oi, oid in enumerate(obstacle_ids):
            if static.get((ri, oi), np.inf) < cell.process.clearance_margin:  # fixed to the base, mounted on it
                mounting.append((robot_names[ri], names[oi], static[(ri, oi)]))
                continue
            gmodel.addCollisionPair(pin.CollisionPair(gid, oid))
            pr.append(ri)
            po.append(oi)
    for part, obstacle, d in mounting:
        if obstacle == "workpiece":
            raise InputError(str(cell.path), f"{robot.spec.key}.base_frame",
                             f"{robot.task}'s {part}, fixed to its base, is {d * 1000:.1f} mm from the workpiece "
                             f"(margin {cell.process.clearance_margin * 1000:.0f} mm); "
                             "expected the robot clear of the part")
    gdata = pin.GeometryData(gmodel)
    return ArmCollision(robot, gmodel, gdata, robot_names, names, np.array(pr), np.array(po),
                        robot_ids.index(tip) if tip >= 0 else -1, tuple(range(len(pieces))), mounting=tuple(mounting))


def _static_pairs(robot: Robot, gmodel, robot_ids: list[int], obstacle_ids: list[int]) -> dict:
    """Distance (m) of every (robot part, obstacle) pair whose part is fixed to the robot's
    base (no joint moves it), keyed by (index in robot_ids, index in obstacle_ids)."""
    fixed = [ri for ri, gid in enumerate(robot_ids) if gmodel.geometryObjects[gid].parentJoint == 0]
    if not fixed:
        return {}
    probe = pin.GeometryModel()
    for gid in [robot_ids[ri] for ri in fixed] + obstacle_ids:
        probe.addGeometryObject(gmodel.geometryObjects[gid].copy())
    for a in range(len(fixed)):
        for b in range(len(obstacle_ids)):
            probe.addCollisionPair(pin.CollisionPair(a, len(fixed) + b))
    pdata = pin.GeometryData(probe)
    pin.updateGeometryPlacements(robot.model, robot.data, probe, pdata, np.asarray(robot.spec.home, dtype=float))
    out, k = {}, 0
    for ri in fixed:
        for oi in range(len(obstacle_ids)):
            out[(ri, oi)] = float(pin.computeDistance(probe, pdata, k).min_distance)
            k += 1
    return out


@dataclass(frozen=True)
class Clearance:
    distance: float  # m, smallest over the checked pairs (tip-workpiece excluded when allowed)
    robot_part: str
    obstacle: str
    tip_distance: float  # m, tool tip to workpiece (a lower bound where it is known to exceed ``below``)

    def text(self) -> str:
        """"link_4_0 comes 6.0 mm from workpiece", as refusals say it: rounded down to 0.1 mm,
        so that a distance short of the margin never reads as the margin (14.98 mm against
        15 mm is "14.9 mm")."""
        mm = math.floor(self.distance * 10000.0 + 1e-9) / 10.0 + 0.0  # + 0.0: no -0.0
        return f"{self.robot_part} comes {mm:.1f} mm from {self.obstacle}"


def _bounds_data(ac: ArmCollision):
    """Per robot part its bounding sphere (centre in its frame, radius) and per obstacle its
    box in the robot's base frame, for lower bounds of the pair distances (cached)."""
    if "bounds" not in ac.extra:
        parts = []
        for k in range(len(ac.robot_names)):
            geom = ac.gmodel.geometryObjects[k].geometry
            geom.computeLocalAABB()
            parts.append((np.array(geom.aabb_center), float(geom.aabb_radius)))
        boxes = []
        first = len(ac.robot_names)
        for k in range(len(ac.obstacle_names)):
            obj = ac.gmodel.geometryObjects[first + k]
            geom = obj.geometry
            geom.computeLocalAABB()
            lo, hi = np.array(geom.aabb_local.min_), np.array(geom.aabb_local.max_)
            corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
            world = corners @ obj.placement.rotation.T + obj.placement.translation
            boxes.append((world.min(axis=0), world.max(axis=0)))
        centre = [c for c, _ in parts]  # a list: zipped with the placements, no numpy indexing per part
        radius = np.array([r for _, r in parts])
        lo = np.array([b[0] for b in boxes])[ac.pair_obstacle]
        hi = np.array([b[1] for b in boxes])[ac.pair_obstacle]
        tip_mask = (ac.pair_robot == ac.tip) & np.isin(ac.pair_obstacle, ac.workpiece)
        ac.extra["bounds"] = (centre, radius[ac.pair_robot], lo, hi, tip_mask)
    return ac.extra["bounds"]


def _part_lever(ac: ArmCollision) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per robot part the joint that carries it (its frame in ``bounds.sphere_box_gaps``), its
    bounding sphere's centre in that joint's frame and its radius, m (cached)."""
    if "lever" not in ac.extra:
        centre = _bounds_data(ac)[0]
        parent, local, radius = [], [], []
        for k, c in enumerate(centre):
            obj = ac.gmodel.geometryObjects[k]
            parent.append(int(obj.parentJoint))
            local.append(np.array(obj.placement.act(c)))
            radius.append(float(obj.geometry.aabb_radius))  # its local AABB computed by _bounds_data
        ac.extra["lever"] = (np.array(parent, dtype=np.int64), np.array(local), np.array(radius))
    return ac.extra["lever"]


def _sphere_box_gap(c: np.ndarray, lo: np.ndarray, hi: np.ndarray, radius: np.ndarray) -> np.ndarray:
    """Gap (m) between spheres (centres c, (..., 3)) and boxes (lo, hi): at most their distance."""
    return np.linalg.norm(np.maximum(0.0, np.maximum(lo - c, c - hi)), axis=-1) - radius


def _tip_lists(ac: ArmCollision) -> tuple[list[int], list[bool]]:
    """The tool tip's pairs against the workpiece (``tip_pairs``) as a list of pair indices
    and a list of flags per pair (cached): read one element at a time, Python lists are
    quicker than numpy arrays."""
    if "tip_lists" not in ac.extra:
        mask = tip_pairs(ac)
        ac.extra["tip_lists"] = (np.nonzero(mask)[0].tolist(), mask.tolist())
    return ac.extra["tip_lists"]


def tip_pairs(ac: ArmCollision) -> np.ndarray:
    """Per collision pair, whether it is the tool tip against the workpiece (the pair a
    weld may touch)."""
    return _bounds_data(ac)[4]


def pair_bounds(ac: ArmCollision, qs) -> np.ndarray:
    """``clearance_bound``'s lower bounds (m) of every collision pair's distance (part
    sphere to obstacle box) for many configurations at once, (k, pairs): the same numbers
    to rounding (1e-15 m), from the joint frames of every configuration in one compiled
    pass (``bounds.sphere_box_gaps``) instead of a placement update per configuration."""
    from weldop.collision.bounds import sphere_box_gaps

    qs = np.asarray(qs, dtype=float).reshape(-1, ac.robot.model.nq)
    if not (qs.flags.c_contiguous and qs.flags.writeable):  # the one signature the warm-up compiles
        qs = np.array(qs, order="C")
    return sphere_box_gaps(qs, *_gap_arrays(ac))


def _gap_arrays(ac: ArmCollision) -> tuple:
    """``sphere_box_gaps``' arrays after ``qs`` (cached): the chain, the parts' spheres in
    the frames carrying them, per pair its part, its obstacle's box and its radius."""
    if "gap_arrays" not in ac.extra:
        from weldop.collision.bounds import chain_frames

        _, radius, lo, hi, _ = _bounds_data(ac)
        parent, local, _ = _part_lever(ac)
        ac.extra["gap_arrays"] = (*chain_frames(ac.robot.chain[0]), np.ascontiguousarray(parent, dtype=np.int64),
                                  np.ascontiguousarray(local, dtype=float),
                                  np.ascontiguousarray(ac.pair_robot, dtype=np.int64),
                                  np.ascontiguousarray(lo, dtype=float), np.ascontiguousarray(hi, dtype=float),
                                  np.ascontiguousarray(radius, dtype=float))
    return ac.extra["gap_arrays"]


def clearance(ac: ArmCollision, q: np.ndarray, tip_contact_allowed: bool = False,
              below: float = np.inf) -> Clearance:
    """The smallest part-obstacle distance at joints q (exact), computing only the pairs
    whose bound (part sphere to obstacle box) says they may be nearer. With ``below``
    (m), pairs that cannot come under it are not computed: the result is exact if it is
    under ``below`` and otherwise only known to be at least ``below`` (a motion check
    passes its smallest clearance so far)."""
    return clearance_bound(ac, q, tip_contact_allowed, below)[0]


def clearance_bound(ac: ArmCollision, q: np.ndarray, tip_contact_allowed: bool = False,
                    below: float = np.inf, gap: np.ndarray | None = None) -> tuple[Clearance, float]:
    """``clearance``, and a lower bound (m) of the true smallest distance that holds
    whatever ``below`` is: the smaller of the pairs computed and the bounds of those
    that were not (exact where every pair near enough was computed). ``gap``: the
    pairs' bounds at q (``pair_bounds``), where the caller has them."""
    pin.updateGeometryPlacements(ac.robot.model, ac.robot.data, ac.gmodel, ac.gdata, np.asarray(q, dtype=float))
    centre, radius, lo, hi, tip_mask = _bounds_data(ac)
    if gap is None:
        # the robot parts' placements come first in oMg: zip stops at the last part
        c = np.array([placement.act(local) for placement, local in zip(ac.gdata.oMg, centre)])[ac.pair_robot]
        gap = _sphere_box_gap(c, lo, hi, radius)
    tips, is_tip = _tip_lists(ac)
    bound = gap.tolist()  # Python floats: the loop below compares them one by one
    tip_d = min(bound[k] for k in tips) if tips else np.inf
    if tip_contact_allowed and tip_d <= 0.0:  # the tip may touch the part: its distance exactly
        tip_d = _tip_distance(ac, tips, bound)
    best, best_k, lower, passed = np.inf, -1, None, np.inf
    meshes = _mesh_pairs(ac)
    for k in np.argsort(gap, kind="stable").tolist():
        if tip_contact_allowed and is_tip[k]:
            continue
        limit = max(min(best, below), 0.0)
        if bound[k] > limit:  # sorted: no further pair can be nearer (a pair in contact has gap <= 0,
            lower = min(best, bound[k], passed)  # and a penetration deeper than the best so far must be
            break  # found); the pairs left are at least their bound away
        if meshes[k] and limit < np.inf and not _within(ac, k, limit + PASS_SLACK):
            passed = min(passed, limit + PASS_SLACK - COLLIDE_TOLERANCE)  # cannot come under the limit
            continue
        d = pin.computeDistance(ac.gmodel, ac.gdata, k).min_distance
        if is_tip[k]:
            tip_d = d
        if d < best or (d == best and k < best_k):
            best, best_k = d, int(k)
    lower = min(best, passed) if lower is None else lower
    if best_k < 0:  # no pair can come under ``below``: the smallest bound
        k = int(np.argmin(np.where(tip_mask & tip_contact_allowed, np.inf, gap)))
        return Clearance(max(float(gap[k]), below), ac.robot_names[ac.pair_robot[k]],
                         ac.obstacle_names[ac.pair_obstacle[k]], tip_d), lower
    return (Clearance(best, ac.robot_names[ac.pair_robot[best_k]], ac.obstacle_names[ac.pair_obstacle[best_k]],
                      tip_d), lower)


PASS_SLACK = 0.002  # m: a mesh pair is computed only where it may come this much nearer than it must
PASS_FROM = 512  # triangles: meshes with more are tested for collision before their distance is computed
COLLIDE_TOLERANCE = 1e-5  # m: coal's collision with a security margin s says a pair is within s when
# its distance is under s, to 1e-6 m (measured on a million pairs); 10x that is taken


def _mesh_pairs(ac: ArmCollision) -> list[bool]:
    """Per collision pair, whether its obstacle is a mesh of more than ``PASS_FROM``
    triangles (a piece of the workpiece, a mesh fixture): a distance to a smaller one
    costs little more than the collision test (16 us on the sample's 72 triangles)."""
    if "mesh_pairs" not in ac.extra:
        first = len(ac.robot_names)
        geoms = [ac.gmodel.geometryObjects[first + k].geometry for k in range(len(ac.obstacle_names))]
        is_mesh = [isinstance(g, coal.BVHModelBase) and g.num_tris > PASS_FROM for g in geoms]
        ac.extra["mesh_pairs"] = [is_mesh[o] for o in ac.pair_obstacle.tolist()]
    return ac.extra["mesh_pairs"]


def _within(ac: ArmCollision, k: int, distance: float) -> bool:
    """Whether pair k (placed) may be nearer than ``distance`` (m): coal's collision with
    that security margin, which stops at the first pair of triangles that near and leaves
    out every box farther (a distance query to a mesh looks for its nearest triangle)."""
    ac.gdata.collisionRequests[k].security_margin = distance
    return bool(pin.computeCollision(ac.gmodel, ac.gdata, k))


def _tip_distance(ac: ArmCollision, tips: list[int], bound: list[float]) -> float:
    """The tool tip's exact distance (m) to the workpiece: the least over its pieces' pairs,
    nearest bound first, up to the first whose bound cannot come nearer."""
    best = np.inf
    for k in sorted(tips, key=lambda k: (bound[k], k)):
        if bound[k] > best:
            break
        best = min(best, pin.computeDistance(ac.gmodel, ac.gdata, k).min_distance)
    return best


def reach_per_axis(ac: ArmCollision) -> np.ndarray:
    """Per joint (index in q), m per rad: at most how far any point of the arm's parts
    (the tool included) is from that joint's axis, from the joint offsets and each part's
    bounding sphere (cached). A joint move dq then moves no point of the arm more than
    ``|dq| @ reach_per_axis`` (m): the lever of each axis times its turn, summed."""
    if "reach" not in ac.extra:
        model = ac.robot.model
        reach = np.zeros(model.nq)
        for joint, lever, radius in zip(*_part_lever(ac)):
            dist = float(np.linalg.norm(lever) + radius)  # from the origin of the joint that carries the part
            joint = int(joint)
            while joint > 0:  # up the tree: each joint that moves the part
                iq = model.joints[joint].idx_q
                reach[iq] = max(reach[iq], dist)
                dist += float(np.linalg.norm(model.jointPlacements[joint].translation))
                joint = model.parents[joint]
        ac.extra["reach"] = reach
    return ac.extra["reach"]
