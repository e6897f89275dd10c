"""The oriented-box bounds the robot-robot distance searches cull with, against coal's
exact box distances on random boxes: the separating-axis test never calls boxes apart
that are nearer, and the projection gap never exceeds the distance."""

import coal
import numpy as np

from weldop.collision.pair import obb_apart, obb_gap


def random_rotations(rng, n):
    q, _ = np.linalg.qr(rng.normal(size=(n, 3, 3)))
    return q * np.sign(np.linalg.det(q))[:, None, None]  # proper rotations


def test_oriented_box_bounds_against_exact_distances():
    rng = np.random.default_rng(3)
    n = 3000
    ca, cb = rng.uniform(-0.4, 0.4, (n, 3)), rng.uniform(-0.4, 0.4, (n, 3))
    ra, rb = random_rotations(rng, n), random_rotations(rng, n)
    ra[:300] = rb[:300] = np.eye(3)  # parallel boxes: the edge axes vanish
    ha, hb = rng.uniform(0.01, 0.3, (n, 3)), rng.uniform(0.01, 0.3, (n, 3))
    req = coal.DistanceRequest()
    exact = np.array([coal.distance(coal.Box(*(2 * ha[k])), coal.Transform3s(ra[k], ca[k]),
                                    coal.Box(*(2 * hb[k])), coal.Transform3s(rb[k], cb[k]), req,
                                    coal.DistanceResult()) for k in range(n)])
    gap = obb_gap(ca, ra, ha, cb, rb, hb)
    assert np.all(gap <= np.maximum(exact, 0.0) + 1e-9)
    apart = exact > 0
    assert 0.2 < apart.mean() < 0.8  # both cases occur
    assert np.all(gap[~apart] == 0.0)
    assert np.median(gap[apart] / exact[apart]) > 0.5  # a useful bound, not just zero
    # the test is exact for touching/penetrating boxes: never "apart" when they overlap
    assert not np.any(obb_apart(ca, ra, ha, cb, rb, hb) & ~apart)
