"""The motion checks' sampling against plain reference loops: the coarse-to-fine order
of ``motion_clear`` and ``densify_tcp``'s samples (halvings skipped where they must
fail) are those of the loops they replace, and a path checked whole answers as its
pieces checked one by one."""

import math

import numpy as np

from weldop.collision.arm import build_arm_collision
from weldop.collision.motion import MAX_JOINT_STEP, MAX_TCP_STEP, _bisection_order, densify_tcp
from weldop.kinematics import tcp_points


def reference_order(n):
    """Steps 2^L >= n, then halved: the indices step - 1, 2 step - 1, ... not listed yet."""
    order, seen, step = [], set(), 1 << max(0, (n - 1).bit_length())
    while step >= 1:
        for k in range(step - 1, n, step):
            if k not in seen:
                seen.add(k)
                order.append(k)
        step //= 2
    return order


def test_bisection_order_is_the_halving_loops():
    for n in range(1, 700):
        assert _bisection_order(n) == reference_order(n), n


def reference_densify(robot, qs):
    """Halving every piece's step one at a time until no TCP step is over 5 mm."""
    out, tcp = [], []
    for i, (qa, qb) in enumerate(zip(qs[:-1], qs[1:])):
        n = max(1, math.ceil(float(np.max(np.abs(qb - qa))) / MAX_JOINT_STEP))
        while True:
            seg = qa + np.linspace(0.0, 1.0, n + 1)[1:, None] * (qb - qa)
            pts = tcp_points(robot, np.vstack([qa, seg]))
            if np.max(np.linalg.norm(np.diff(pts, axis=0), axis=1)) <= MAX_TCP_STEP or n > 4096:
                break
            n *= 2
        out += list(seg)
        tcp.append(pts if i == 0 else pts[1:])
    return out, np.vstack(tcp)


def test_densify_gives_the_samples_of_halving_one_at_a_time(sample_robots):
    rng = np.random.default_rng(21)
    robot = sample_robots[0]
    for _ in range(400):
        scale = rng.choice([0.001, 0.05, 0.5, 2.0, 6.0])  # rad: from no halving to several skipped
        qs = [rng.uniform(robot.lower, robot.upper)]
        for _ in range(int(rng.choice([1, 2, 3, 15]))):  # one piece, a few, an approach line's layers
            qs.append(np.clip(qs[-1] + rng.normal(0.0, scale, 6), robot.lower, robot.upper))
        got, got_tcp = densify_tcp(robot, qs)
        want, want_tcp = reference_densify(robot, qs)
        assert len(got) == len(want) and all(np.array_equal(a, b) for a, b in zip(got, want))
        assert np.array_equal(got_tcp, want_tcp)


def test_a_path_checked_whole_answers_as_its_pieces(sample_cell, sample_robots):
    """``program._joint_space_checks``' motion check of a two- and three-piece path near
    home against the segment check of each piece, blocked and clear ones both met."""
    from weldop.avoid.route import make_context
    from weldop.plan.program import Raw, _joint_space_checks

    robot = sample_robots[1]
    ac, ctx = build_arm_collision(sample_cell, robot), make_context(sample_cell)
    rng = np.random.default_rng(22)
    home = robot.spec.home
    answers = set()
    for _ in range(40):
        qs = [np.clip(home + rng.normal(0.0, 0.6, 6), robot.lower, robot.upper) for _ in range(int(rng.integers(3, 5)))]
        a, b = (Raw("via", "", None, np.eye(4), q, "joint", "air", "air") for q in (qs[0], qs[-1]))
        _, segment_with, motion_with = _joint_space_checks(robot, ac, ctx, a, b)
        margin = sample_cell.process.clearance_margin
        whole = motion_with(margin)(qs)
        assert whole == all(segment_with(margin)(x, y) for x, y in zip(qs, qs[1:]))
        answers.add(whole)
    assert answers == {True, False}
