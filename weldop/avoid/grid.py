"""The paper's 3-D grid model of the workpiece.

The part's triangles over cubes of the grid pitch (5 mm): a cube is an obstacle when
its centre projects inside a triangle and lies within the obstacle threshold (6 mm)
of the triangle's plane. Built per triangle over the cubes of its bounding box
(a compiled kernel: ``grid_kernels``). Everything here is in the workpiece frame, metres.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import trimesh

from weldop.avoid.grid_kernels import mark_triangles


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
    tris = np.array(mesh.triangles, dtype=float, order="C").reshape(-1, 3, 3)  # writeable: the one signature
    mark_triangles(tris, np.ascontiguousarray(origin, dtype=float), float(pitch), float(threshold), ON_EDGE, occ)
    return Grid(origin, pitch, occ)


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
