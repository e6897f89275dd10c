"""Distances from points to the fixtures (m, world): analytic for boxes and cylinders,
trimesh's signed distance for mesh fixtures; negative inside. Used by the TCP routes,
the free-space mask and ``weldop check``."""

from __future__ import annotations

import numpy as np

from weldop.cell.model import Fixture


def _local(fixture: Fixture, points: np.ndarray) -> np.ndarray:
    inv = fixture.from_world
    return points @ inv[:3, :3].T + inv[:3, 3]


def fixture_distance(fixture: Fixture, points: np.ndarray) -> np.ndarray:
    pts = np.atleast_2d(np.asarray(points, dtype=float))
    if fixture.primitive is None:
        import trimesh

        mesh = fixture.world_mesh()
        return -trimesh.proximity.signed_distance(mesh, pts)  # trimesh: positive inside
    p = _local(fixture, pts)
    prim = fixture.primitive
    if prim.kind == "box":
        q = np.abs(p) - np.asarray(prim.size) / 2.0
        outside = np.linalg.norm(np.maximum(q, 0.0), axis=1)
        inside = np.minimum(np.max(q, axis=1), 0.0)
        return outside + inside
    r = np.hypot(p[:, 0], p[:, 1]) - prim.radius
    h = np.abs(p[:, 2]) - prim.length / 2.0
    q = np.stack([r, h], axis=1)
    return np.linalg.norm(np.maximum(q, 0.0), axis=1) + np.minimum(np.max(q, axis=1), 0.0)


def min_fixture_distance(fixtures, points: np.ndarray) -> np.ndarray:
    pts = np.atleast_2d(points)
    if not fixtures:
        return np.full(len(pts), np.inf)
    return np.min([fixture_distance(f, pts) for f in fixtures], axis=0)


def nearest_fixture(fixtures, point: np.ndarray) -> tuple[float, str]:
    """The smallest distance (m) from a world point to the fixtures and the nearest one's
    name; (inf, "") without fixtures."""
    if not fixtures:
        return float("inf"), ""
    d = [float(fixture_distance(f, point)[0]) for f in fixtures]
    k = int(np.argmin(d))
    return d[k], fixtures[k].name
