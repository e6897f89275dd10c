"""The paper's 3-D grid model of the workpiece.

The part's triangles over cubes of the grid pitch (5 mm): a cube is an obstacle when
its centre projects inside a triangle and lies within the obstacle threshold (6 mm)
of the triangle's plane. Built per triangle over the cubes of its bounding box
(vectorised), never per cube. Everything here is in the workpiece frame, metres.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import trimesh


@dataclass(frozen=True)
class Grid:
    origin: np.ndarray  # centre of cube (0, 0, 0), m
    pitch: float  # m
    occupied: np.ndarray  # bool (nx, ny, nz)

    def index(self, points: np.ndarray) -> np.ndarray:
        """Integer cube index of each point (k, 3); may lie outside the array."""
        return np.floor((np.asarray(points) - self.origin) / self.pitch + 0.5).astype(np.int64)

    def centre(self, idx: np.ndarray) -> np.ndarray:
        return self.origin + np.asarray(idx, dtype=float) * self.pitch

    def blocked(self, points: np.ndarray) -> np.ndarray:
        """Whether each point falls in an obstacle cube (outside the grid is free)."""
        idx = self.index(np.atleast_2d(points))
        shape = np.array(self.occupied.shape)
        inside = np.all((idx >= 0) & (idx < shape), axis=1)
        out = np.zeros(len(idx), dtype=bool)
        ii = idx[inside]
        out[inside] = self.occupied[ii[:, 0], ii[:, 1], ii[:, 2]]
        return out

    def segment_free(self, a: np.ndarray, b: np.ndarray) -> bool:
        """Whether the straight segment a-b crosses no obstacle cube (sampled at pitch / 2)."""
        return not self.blocked(sample_segment(a, b, self.pitch / 2.0)).any()


def sample_segment(a: np.ndarray, b: np.ndarray, step: float) -> np.ndarray:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    n = max(1, int(np.ceil(np.linalg.norm(b - a) / step)))
    t = np.linspace(0.0, 1.0, n + 1)[:, None]
    return a + t * (b - a)


ON_EDGE = 1e-6  # m: a cube centre this close outside a triangle's edge counts as inside it


def build_grid(mesh: trimesh.Trimesh, pitch: float, threshold: float) -> Grid:
    """Grid of the mesh (workpiece frame, m): cubes of ``pitch`` over the mesh bounds
    grown by ``threshold``, obstacle where the paper's rule says so."""
    lo = mesh.bounds[0] - threshold - pitch
    hi = mesh.bounds[1] + threshold + pitch
    origin = np.floor(lo / pitch) * pitch
    shape = (np.ceil((hi - origin) / pitch).astype(int) + 1)
    occ = np.zeros(shape, dtype=bool)
    tris = np.asarray(mesh.triangles, dtype=float)
    for v0, v1, v2 in tris:
        e1, e2 = v1 - v0, v2 - v0
        normal = np.cross(e1, e2)
        area2 = np.linalg.norm(normal)
        if area2 < 1e-15:
            continue
        normal /= area2
        t_lo = np.minimum(np.minimum(v0, v1), v2) - threshold
        t_hi = np.maximum(np.maximum(v0, v1), v2) + threshold
        i_lo = np.maximum(np.ceil((t_lo - origin) / pitch).astype(int), 0)
        i_hi = np.minimum(np.floor((t_hi - origin) / pitch).astype(int), shape - 1)
        if np.any(i_hi < i_lo):
            continue
        ax = [np.arange(i_lo[k], i_hi[k] + 1) for k in range(3)]
        gi, gj, gk = np.meshgrid(*ax, indexing="ij")
        idx = np.stack([gi.ravel(), gj.ravel(), gk.ravel()], axis=1)
        c = origin + idx * pitch
        rel = c - v0
        dist = rel @ normal
        near = np.abs(dist) < threshold
        if not near.any():
            continue
        idx, rel, dist = idx[near], rel[near], dist[near]
        p = rel - dist[:, None] * normal  # projection onto the plane, relative to v0
        # barycentric coordinates of the projection
        d00, d01, d11 = e1 @ e1, e1 @ e2, e2 @ e2
        d20, d21 = p @ e1, p @ e2
        den = d00 * d11 - d01 * d01
        v = (d11 * d20 - d01 * d21) / den
        w = (d00 * d21 - d01 * d20) / den
        inside = (v >= 0.0) & (w >= 0.0) & (v + w <= 1.0)
        if not inside.all():  # or within ON_EDGE (m) of one of its three sides (segments, not lines)
            out = ~inside
            inside[out] = _side_distance(p[out], e1, e2) <= ON_EDGE
        hit = idx[inside]
        occ[hit[:, 0], hit[:, 1], hit[:, 2]] = True
    return Grid(origin, pitch, occ)


def _side_distance(p: np.ndarray, e1: np.ndarray, e2: np.ndarray) -> np.ndarray:
    """Distance (m) of each point p (k, 3; in the triangle's plane, relative to its first
    corner) to the nearest of the triangle's sides 0-e1, 0-e2 and e1-e2."""
    best = np.full(len(p), np.inf)
    for start, side in ((np.zeros(3), e1), (np.zeros(3), e2), (e1, e2 - e1)):
        rel = p - start
        t = np.clip(rel @ side / (side @ side), 0.0, 1.0)
        best = np.minimum(best, np.linalg.norm(rel - t[:, None] * side, axis=1))
    return best


def ball_offsets(radius_cells: float) -> np.ndarray:
    """The integer offsets (k, 3) within ``radius_cells`` of the origin (the ball that
    ``dilate`` grows by)."""
    r = int(np.ceil(radius_cells))
    ax = np.arange(-r, r + 1)
    g = np.stack(np.meshgrid(ax, ax, ax, indexing="ij"), axis=-1).reshape(-1, 3)
    return g[(g ** 2).sum(axis=1) <= radius_cells ** 2 + 1e-9].astype(np.int64)


def dilate(occupied: np.ndarray, radius_cells: float) -> np.ndarray:
    """Occupied cubes grown by a ball of ``radius_cells`` (Euclidean, in cubes): a cube
    is in the result when some occupied cube is within that distance of it (the same
    cubes as stamping every offset of ``ball_offsets`` around every occupied cube).

    Through the squared distance transform, one axis at a time: the squared distance to
    the nearest occupied cube is the least, over the x offsets, of that within the (y, z)
    plane plus the offset squared, and so on down to the distance along z. Offsets beyond
    the radius and distances above it are left out: whole-array passes of exact integer
    arithmetic (0.035 s on the sample's grid against 0.35 s for stamping the 1863
    offsets of a 7.7-cube ball)."""
    if radius_cells <= 0:
        return occupied.copy()
    occ = np.asarray(occupied, dtype=bool)
    radius_sq = int(np.floor(radius_cells ** 2 + 1e-9))  # integer d2 <= r^2 + 1e-9 exactly when <= this
    far = radius_sq + 1  # every squared distance above the radius is the same here
    r = math.isqrt(radius_sq)  # the largest offset along one axis
    nz = occ.shape[2]
    dt = np.int16 if 2 * max(far, nz) + 2 < 2 ** 15 else np.int64  # sums stay below 2 far + nz
    z = np.arange(nz, dtype=dt)
    below = np.maximum.accumulate(np.where(occ, z, dt(-far)), axis=2)  # nearest occupied at or below z
    above = np.minimum.accumulate(np.where(occ, z, dt(nz + far))[:, :, ::-1], axis=2)[:, :, ::-1]
    d = np.minimum(np.minimum(z - below, above - z), dt(r + 1))
    d *= d
    np.minimum(d, dt(far), out=d)
    for axis in (1, 0):
        n = d.shape[axis]
        out = d.copy()
        for k in range(1, min(r, n - 1) + 1):
            low = tuple(slice(0, n - k) if a == axis else slice(None) for a in range(3))
            high = tuple(slice(k, n) if a == axis else slice(None) for a in range(3))
            np.minimum(out[high], d[low] + dt(k * k), out=out[high])
            np.minimum(out[low], d[high] + dt(k * k), out=out[low])
        d = out
    return d <= radius_sq
