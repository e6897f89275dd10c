"""ABB configuration data [cf1, cf4, cf6, cfx] from joint values (DESIGN.md).

cf1, cf4, cf6 = floor(q / 90 deg) of axes 1, 4 and 6 (so -10 deg is quadrant -1);
cfx = 4 * (wrist centre behind axis 1) + 2 * (wrist centre behind the lower arm) + (q5 < 0),
as the RAPID reference defines it for serial arms.
"""

from __future__ import annotations

import math

import numpy as np

from weldop.kinematics.robot import ArmParameters, Robot, wrist_centre_in_arm_plane

_QUADRANT = math.pi / 2.0


def quadrant(q: float) -> int:
    """floor(q / 90 deg), with q rounded to 1e-6 deg first so that a numerical
    -1e-12 reads as the 0 the controller would show."""
    return math.floor(round(math.degrees(q), 6) / 90.0)


def cfx(arm: ArmParameters, q: np.ndarray) -> int:
    r, s = wrist_centre_in_arm_plane(arm, float(q[1]), float(q[2]))
    behind_axis1 = (arm.a1 + r) < 0.0
    # side of the lower-arm line (axis 2 -> axis 3, direction (sin q2, cos q2)) in the arm plane
    behind_lower_arm = (r * math.cos(q[1]) - s * math.sin(q[1])) < 0.0
    wrist_negative = round(math.degrees(q[4]), 6) < 0.0
    return 4 * int(behind_axis1) + 2 * int(behind_lower_arm) + int(wrist_negative)


def confdata(robot: Robot, q: np.ndarray) -> tuple[int, int, int, int]:
    """[cf1, cf4, cf6, cfx] of a joint solution (rad, ABB convention)."""
    return quadrant(q[0]), quadrant(q[3]), quadrant(q[5]), cfx(robot.arm, q)
