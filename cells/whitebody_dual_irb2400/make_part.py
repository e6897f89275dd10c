"""Builds part.stl: a 1.2 m section of a car white-body floor, in mm.

A floor panel with a vertical flange (wall) along each long edge and an outward
lip on top of each wall, the shape spot-welded in the paper's cell. Robot 2's lip
has a gap where the clamp pillar stands. Run ``python make_part.py`` to rebuild;
the output is deterministic (binary STL of concatenated boxes).
"""

from pathlib import Path

import numpy as np
import trimesh

T = 2.0  # sheet thickness, mm


def box(x0, x1, y0, y1, z0, z1):
    ext = [x1 - x0, y1 - y0, z1 - z0]
    centre = [(x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2]
    return trimesh.creation.box(extents=ext, transform=trimesh.transformations.translation_matrix(centre))


def build() -> trimesh.Trimesh:
    parts = [
        box(-600, 600, -300, 300, 0, T),  # floor panel, top face z = 2
        box(-600, 600, 300 - T, 300, T, 150),  # wall on robot 2's side (+y), outer face y = 300
        box(-600, 600, -300, -300 + T, T, 150),  # wall on robot 1's side (-y), outer face y = -300
        box(-600, 130, 300, 360, 150 - T, 150),  # robot 2's lip, left of the pillar gap, top z = 150
        box(220, 600, 300, 360, 150 - T, 150),  # robot 2's lip, right of the pillar gap
        box(-600, 600, -360, -300, 150 - T, 150),  # robot 1's lip
    ]
    mesh = trimesh.util.concatenate(parts)
    mesh.vertices = np.round(mesh.vertices, 6)
    return mesh


if __name__ == "__main__":
    out = Path(__file__).with_name("part.stl")
    build().export(out, file_type="stl")
    print(f"wrote {out}")
