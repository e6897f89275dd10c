"""The CSV's quadrant-boundary flag: axes 1, 4, 6 within 0.01 deg of a multiple of 90 deg."""

import numpy as np

from weldop.report import quadrant_boundary


def test_quadrant_boundary_flags_axes_near_multiples_of_90_deg():
    assert quadrant_boundary(np.radians([0.0, 10, 20, 45, 30, 45])) == "1"
    assert quadrant_boundary(np.radians([90.005, 10, 20, -0.004, 30, 179.995])) == "1 4 6"
    assert quadrant_boundary(np.radians([90.02, 0.0, 90.0, 45, 0.0, -89.98])) == ""  # axes 2, 3, 5 do not count
