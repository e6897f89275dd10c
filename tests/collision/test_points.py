"""``fixtures_kept`` against the exact distances it stands in for: per point the answer of
``min_fixture_distance(...) >= distance`` for a turned mesh clamp, a box and a cylinder,
points inside, near and far, at distances from 0 to 0.2 m."""

import numpy as np
import trimesh

from weldop.cell.model import Fixture, Primitive
from weldop.collision.points import fixtures_kept, min_fixture_distance


def turned(xyz, yaw_deg):
    pose = trimesh.transformations.rotation_matrix(np.radians(yaw_deg), [0, 0, 1])
    pose[:3, 3] = xyz
    return pose


def test_the_box_cull_gives_the_exact_answer_per_point():
    clamp = trimesh.util.concatenate([trimesh.creation.box(extents=[0.02, 0.12, 0.4]),
                                      trimesh.creation.box(extents=[0.02, 0.04, 0.06],
                                                           transform=trimesh.transformations.translation_matrix(
                                                               [0.0, 0.08, 0.17]))])
    block = Primitive("box", np.eye(4), size=(0.1, 0.2, 0.4))
    post = Primitive("cylinder", np.eye(4), radius=0.05, length=0.6)
    fixtures = [Fixture("clamp", turned([0.2, 0.1, 0.3], 35.0), mesh=clamp),
                Fixture("block", turned([-0.3, 0.0, 0.2], 10.0), block),
                Fixture("post", turned([0.0, -0.4, 0.3], 0.0), post)]
    rng = np.random.default_rng(41)
    pts = rng.uniform([-0.6, -0.7, -0.1], [0.6, 0.5, 0.7], (3000, 3))
    exact = min_fixture_distance(fixtures, pts)
    for distance in (0.0, 0.01, 0.05, 0.2):
        kept = fixtures_kept(fixtures, pts, distance)
        np.testing.assert_array_equal(kept, exact >= distance)
        assert kept.any() and (~kept).any()
