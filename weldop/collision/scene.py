"""The static obstacles of a cell (workpiece, fixtures) as python-fcl objects.

Distance queries only (discrete); python-fcl's continuous collision crashes on
primitive-vs-mesh and misses hits, so motions are checked at a fine step instead.
"""

from __future__ import annotations

from dataclasses import dataclass

import fcl
import numpy as np
import trimesh

from weldop.cell.model import Cell, Fixture, Primitive


@dataclass
class Obstacle:
    name: str
    obj: fcl.CollisionObject


def _fcl_transform(t: np.ndarray) -> fcl.Transform:
    return fcl.Transform(np.array(t[:3, :3]), np.array(t[:3, 3]))


def primitive_object(p: Primitive, placement: np.ndarray) -> fcl.CollisionObject:
    """fcl object of a primitive placed at ``placement @ p.pose`` (world)."""
    if p.kind == "box":
        geom = fcl.Box(*p.size)
    else:
        geom = fcl.Cylinder(p.radius, p.length)
    return fcl.CollisionObject(geom, _fcl_transform(placement @ p.pose))


def mesh_object(mesh: trimesh.Trimesh, placement: np.ndarray) -> fcl.CollisionObject:
    bvh = fcl.BVHModel()
    bvh.beginModel(len(mesh.vertices), len(mesh.faces))
    bvh.addSubModel(np.asarray(mesh.vertices, dtype=float), np.asarray(mesh.faces, dtype=np.int32))
    bvh.endModel()
    return fcl.CollisionObject(bvh, _fcl_transform(placement))


def fixture_object(f: Fixture) -> fcl.CollisionObject:
    if f.primitive is not None:
        return primitive_object(f.primitive, f.pose)
    return mesh_object(f.mesh, f.pose)


def fixture_obstacles(cell: Cell) -> list[Obstacle]:
    return [Obstacle(f.name, fixture_object(f)) for f in cell.fixtures]


def point_distance(obstacles: list[Obstacle], point: np.ndarray) -> tuple[float, str]:
    """Smallest distance (m) from a world point to the obstacles, and the nearest one's name.

    Negative or zero when the point is inside an obstacle (fcl reports penetration as <= 0).
    """
    probe = fcl.CollisionObject(fcl.Sphere(1e-6), fcl.Transform(np.asarray(point, dtype=float)))
    best, name = float("inf"), ""
    for ob in obstacles:
        res = fcl.DistanceResult()
        d = fcl.distance(probe, ob.obj, fcl.DistanceRequest(), res) + 1e-6
        if d < best:
            best, name = d, ob.name
    return best, name
