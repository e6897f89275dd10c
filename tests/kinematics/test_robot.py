"""The batch FK (``tcp_points``) against Pinocchio's, one configuration at a time."""

import dataclasses

import numpy as np
import pytest

from weldop.kinematics import fk_tcp, tcp_points


def _one_by_one(robot, qs):
    return np.array([fk_tcp(robot, q)[:3, 3] for q in qs])


@pytest.mark.parametrize("count", [1, 15, 300])
def test_tcp_points_are_fk_tcp(sample_robots, count):
    """Both robots of the sample (rotated bases, the gun's TCP), one and many
    configurations: equal to rounding (m)."""
    rng = np.random.default_rng(7)
    for robot in sample_robots:
        qs = rng.uniform(robot.lower, robot.upper, size=(count, 6))
        np.testing.assert_allclose(tcp_points(robot, qs), _one_by_one(robot, qs), rtol=0, atol=1e-12)


def test_an_unaligned_axis_turns_by_rodrigues(sample_robots):
    """The same arm with every joint taken as a general axis (the branch a URDF whose
    axes are not x, y or z takes) gives the same points; and a joint turning about -z
    is the +z joint turned the other way."""
    robot = sample_robots[0]
    joints, flange = robot.chain
    general = dataclasses.replace(robot, chain=(tuple(j[:5] + (None,) for j in joints), flange))
    qs = np.random.default_rng(8).uniform(robot.lower, robot.upper, size=(64, 6))
    np.testing.assert_allclose(tcp_points(general, qs), _one_by_one(robot, qs), rtol=0, atol=1e-12)
    flipped = list(general.chain[0])
    flipped[0] = flipped[0][:4] + (-flipped[0][4], None)  # axis 1 is z: -z with -q1 is the same arm
    mirrored = dataclasses.replace(robot, chain=(tuple(flipped), flange))
    qs_neg = qs.copy()
    qs_neg[:, 0] *= -1.0
    np.testing.assert_allclose(tcp_points(mirrored, qs_neg), _one_by_one(robot, qs), rtol=0, atol=1e-12)


def test_tcp_points_takes_one_configuration_none_and_refuses_a_wrong_shape(sample_robots):
    robot = sample_robots[0]
    q = np.zeros(6)
    np.testing.assert_allclose(tcp_points(robot, q), fk_tcp(robot, q)[None, :3, 3], rtol=0, atol=1e-12)
    assert tcp_points(robot, []).shape == (0, 3)
    with pytest.raises(ValueError):
        tcp_points(robot, np.zeros((6, 20)))  # transposed
