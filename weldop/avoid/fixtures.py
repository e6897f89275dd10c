"""Fixture geometry for the paper's transition points: the edges where two faces meet."""

from __future__ import annotations

import numpy as np

from weldop.cell.model import Fixture


def fixture_edges(fixture: Fixture) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Edges where two faces of the fixture meet (world): (p0, p1, outward direction),
    the outward direction bisecting the two faces' normals. Boxes: 12 edges; cylinders:
    the rims as 24-gons; meshes: edges whose faces meet at more than 30 degrees."""
    t = fixture.pose
    out = []
    if fixture.primitive is not None and fixture.primitive.kind == "box":
        h = np.asarray(fixture.primitive.size) / 2.0
        for axis in range(3):
            a, b = [k for k in range(3) if k != axis]
            for sa in (-1, 1):
                for sb in (-1, 1):
                    p0 = np.zeros(3)
                    p0[a], p0[b] = sa * h[a], sb * h[b]
                    p1 = p0.copy()
                    p0[axis], p1[axis] = -h[axis], h[axis]
                    n = np.zeros(3)
                    n[a], n[b] = sa, sb
                    out.append((p0, p1, n / np.linalg.norm(n)))
    elif fixture.primitive is not None:
        r, half = fixture.primitive.radius, fixture.primitive.length / 2.0
        ang = np.linspace(0.0, 2 * np.pi, 25)
        for z in (-half, half):
            for a0, a1 in zip(ang[:-1], ang[1:]):
                p0 = np.array([r * np.cos(a0), r * np.sin(a0), z])
                p1 = np.array([r * np.cos(a1), r * np.sin(a1), z])
                mid = (a0 + a1) / 2.0
                n = np.array([np.cos(mid), np.sin(mid), np.sign(z)])
                out.append((p0, p1, n / np.linalg.norm(n)))
    else:
        mesh = fixture.mesh
        angles = mesh.face_adjacency_angles
        for (fa, fb), (i, j), ang in zip(mesh.face_adjacency, mesh.face_adjacency_edges, angles):
            if ang > np.radians(30.0):
                n = mesh.face_normals[fa] + mesh.face_normals[fb]
                out.append((mesh.vertices[i].copy(), mesh.vertices[j].copy(), n / np.linalg.norm(n)))
        t = fixture.pose
    rot, pos = t[:3, :3], t[:3, 3]
    return [(rot @ p0 + pos, rot @ p1 + pos, rot @ n) for p0, p1, n in out]
