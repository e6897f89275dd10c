"""``weldop bench mesh``'s finer meshes are the same surface."""

import numpy as np
import trimesh

from weldop.bench.mesh import split_mesh


def test_a_split_mesh_is_the_same_surface(sample_cell):
    mesh = sample_cell.workpiece.mesh
    fine = split_mesh(mesh, 2)
    assert len(fine.faces) == 16 * len(mesh.faces)
    assert abs(fine.area - mesh.area) < 1e-12 * mesh.area
    assert np.allclose(fine.bounds, mesh.bounds, atol=1e-15)
    _, dist, _ = trimesh.proximity.closest_point(mesh, fine.vertices)
    assert dist.max() < 1e-11  # every new vertex on the part's surface (m, to rounding)
    assert split_mesh(mesh, 0).faces.shape == mesh.faces.shape
