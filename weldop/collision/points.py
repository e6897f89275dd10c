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
    p = _local(fixture, pts)
    if fixture.primitive is None:  # in the mesh's own frame: the fixture's one mesh keeps its search tree
        import trimesh

        return -trimesh.proximity.signed_distance(fixture.mesh, p)  # trimesh: positive inside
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


def fixtures_kept(fixtures, points: np.ndarray, distance: float) -> np.ndarray:
    """Per world point (k, 3), m: whether it is at least ``distance`` (m) from every fixture,
    as ``min_fixture_distance(fixtures, points) >= distance`` says. A mesh fixture's exact
    distance (trimesh's signed distance: some 20 us a point) is taken only for the points
    its mesh's box, in the fixture's frame, does not already keep that far: outside the
    box a point is at least as far from the mesh inside it (1e-9 m kept for rounding)."""
    pts = np.atleast_2d(np.asarray(points, dtype=float))
    kept = np.ones(len(pts), dtype=bool)
    for fixture in fixtures:
        if fixture.primitive is not None:
            kept &= fixture_distance(fixture, pts) >= distance
            continue
        lo, hi = fixture.mesh.bounds
        local = _local(fixture, pts)
        box = np.linalg.norm(np.maximum(0.0, np.maximum(lo - local, local - hi)), axis=1)
        near = np.nonzero(kept & (box < distance + 1e-9))[0]
        if len(near):
            kept[near] = fixture_distance(fixture, pts[near]) >= distance
    return kept


def nearest_fixture(fixtures, point: np.ndarray) -> tuple[float, str]:
    """The smallest distance (m) from a world point to the fixtures and the nearest one's
    name; (inf, "") without fixtures."""
    if not fixtures:
        return float("inf"), ""
    d = [float(fixture_distance(f, point)[0]) for f in fixtures]
    k = int(np.argmin(d))
    return d[k], fixtures[k].name
