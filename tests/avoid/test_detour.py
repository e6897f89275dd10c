"""Structured detours against brute force in a 3-axis joint space with a ball obstacle on
the direct move: every path returned is valid when sampled finely, each is the smallest
listed magnitude along its direction that is (the one below is blocked), a free space
gives the smallest magnitude everywhere, a wall across the space gives nothing, and no
via point leaves the joint limits."""

import math

import numpy as np
import pytest

from weldop.avoid.detour import DetourOptions, detour_directions, detour_path, detour_paths

LOWER, UPPER = np.full(3, -3.0), np.full(3, 3.0)


def checks(blocked):
    """valid / segment_valid for a predicate ``blocked(q)``, segments sampled every 1 mrad."""
    def valid(q):
        return not blocked(q)

    def segment(a, b):
        n = max(1, int(np.ceil(np.max(np.abs(b - a)) / 1e-3)))
        return all(valid(a + (b - a) * t) for t in np.linspace(0.0, 1.0, n + 1))

    return valid, segment


def motion(segment):
    """``detour_paths``' motion check: every piece of the path valid."""
    return lambda path: all(segment(x, y) for x, y in zip(path, path[1:]))


def direction_of(path, qa, qb):
    """(shape, unit direction, magnitude) that made ``path``."""
    if len(path) == 3:
        push = path[1] - 0.5 * (qa + qb)
        shape = "mid"
    else:
        push = path[1] - qa
        shape = "lift"
    m = float(np.linalg.norm(push))
    return shape, push / m, m


def test_directions_are_unit_and_cover_each_axis_and_pair_both_ways():
    dirs = detour_directions(6, (0, 1, 2))
    assert len(dirs) == 6 + 12
    assert all(abs(np.linalg.norm(d) - 1.0) < 1e-12 and not d[3:].any() for d in dirs)
    assert len({tuple(np.round(d, 9)) for d in dirs}) == len(dirs)


@pytest.mark.parametrize("radius", [0.1, 0.3, 0.6])
def test_each_detour_is_valid_and_the_smallest_listed_magnitude(radius):
    qa, qb = np.array([-1.0, 0.0, 0.0]), np.array([1.0, 0.2, -0.1])
    centre = 0.5 * (qa + qb)
    valid, segment = checks(lambda q: np.linalg.norm(q - centre) < radius)
    options = DetourOptions()
    found = detour_paths(qa, qb, LOWER, UPPER, valid, motion(segment), options)
    assert found, "a ball on the direct move leaves ways round it"
    for path in found:
        assert all(valid(q) for q in path) and all(segment(x, y) for x, y in zip(path, path[1:]))
        shape, d, m = direction_of(path, qa, qb)
        k = int(np.argmin([abs(m - x) for x in options.magnitudes]))
        assert abs(options.magnitudes[k] - m) < 1e-9
        if k > 0:  # the magnitude below along the same direction is blocked
            smaller = detour_path(qa, qb, shape, d, options.magnitudes[k - 1])
            assert not (all(valid(q) for q in smaller) and all(segment(x, y) for x, y in zip(smaller, smaller[1:])))
    # brute force: a direction with no detour has every listed magnitude blocked or past the limits
    made = {(s, tuple(np.round(direction_of(p, qa, qb)[1], 9))) for p in found for s in [direction_of(p, qa, qb)[0]]}
    for shape in ("mid", "lift"):
        for d in detour_directions(3, (0, 1, 2)):
            if (shape, tuple(np.round(d, 9))) in made:
                continue
            for m in options.magnitudes:
                p = detour_path(qa, qb, shape, d, m)
                inside = all(np.all(q >= LOWER) and np.all(q <= UPPER) for q in p[1:-1])
                assert not inside or not (all(valid(q) for q in p) and all(segment(x, y) for x, y in zip(p, p[1:])))


def test_free_space_gives_the_smallest_magnitude_and_a_wall_gives_none():
    qa, qb = np.array([-1.0, 0.0, 0.0]), np.array([1.0, 0.0, 0.0])
    valid, segment = checks(lambda q: False)
    found = detour_paths(qa, qb, LOWER, UPPER, valid, motion(segment))
    assert len(found) == 2 * 18  # both shapes, every direction
    assert all(abs(direction_of(p, qa, qb)[2] - math.radians(5)) < 1e-9 for p in found)
    valid, segment = checks(lambda q: abs(q[0]) < 0.05)  # a wall across axis 1's whole range
    assert detour_paths(qa, qb, LOWER, UPPER, valid, motion(segment)) == []


def test_no_via_point_leaves_the_joint_limits():
    qa, qb = np.array([-1.0, 2.9, 0.0]), np.array([1.0, 2.9, 0.0])
    centre = 0.5 * (qa + qb)
    valid, segment = checks(lambda q: np.linalg.norm(q - centre) < 0.5)
    found = detour_paths(qa, qb, LOWER, UPPER, valid, motion(segment))
    assert found
    assert all(np.all(q >= LOWER) and np.all(q <= UPPER) for p in found for q in p[1:-1])
