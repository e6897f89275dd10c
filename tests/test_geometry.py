"""``geometry.longest_step`` against numpy's norm of the differences, to the bit."""

import numpy as np

from weldop.geometry import longest_step


def test_longest_step_is_numpys_norm_of_the_differences_to_the_bit():
    rng = np.random.default_rng(51)
    for _ in range(2000):
        pts = rng.normal(0.0, rng.choice([1e-4, 1.0, 100.0]), (int(rng.integers(2, 60)), 3))
        assert longest_step(pts) == np.max(np.linalg.norm(np.diff(pts, axis=0), axis=1))
    with np.errstate(divide="ignore"):
        assert longest_step(np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 1.0]])) / 0.0 == np.inf  # numpy's division
