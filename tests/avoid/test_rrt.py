"""RRT-Connect against brute force on 2-D scenes: it finds a valid path whenever a fine
grid search says start and goal are connected (easy scenes), returns None when a wall
separates them, and is deterministic for a seed. ``tighten`` against the exact chord and
the exact best via point round a disc. Then on the arm: a move of the upright
side-frame cell that no TCP route gives is found in joint space and passes the
whole-arm check."""

from collections import deque

import numpy as np
import pytest

from weldop.avoid.rrt import RRTOptions, TightenOptions, quicken, rrt_connect, shortcut, tighten


def scene(rng, n):
    """n random discs in the unit square, none covering the start or the goal."""
    start, goal = np.array([0.05, 0.05]), np.array([0.95, 0.95])
    discs = []
    while len(discs) < n:
        c, r = rng.uniform(0.1, 0.9, 2), rng.uniform(0.05, 0.15)
        if min(np.linalg.norm(c - start), np.linalg.norm(c - goal)) > r + 0.03:
            discs.append((c, r))
    return start, goal, discs


def make_checks(discs, walls=()):
    """(valid(q), segment(a, b)): q in the unit square, outside every disc and wall; the
    segment valid at every 2 mm (numpy over the samples: the same answers as a loop)."""
    def free(pts):  # (k, 2) -> (k,) bool
        ok = np.all((pts >= 0) & (pts <= 1), axis=1)
        for c, r in discs:
            ok &= np.linalg.norm(pts - c, axis=1) >= r
        for lo, hi in walls:
            ok &= ~((lo[0] <= pts[:, 0]) & (pts[:, 0] <= hi[0]) & (lo[1] <= pts[:, 1]) & (pts[:, 1] <= hi[1]))
        return ok

    def valid(q):
        return bool(free(np.asarray(q, dtype=float)[None])[0])

    def segment(a, b):
        n = max(1, int(np.ceil(np.linalg.norm(b - a) / 0.002)))
        return bool(np.all(free(a + (b - a) * np.linspace(0, 1, n + 1)[1:, None])))

    valid.free = free
    return valid, segment


def grid_connected(valid, start, goal, n=200):
    """Brute force: 4-connected flood fill over an n x n grid of valid cells."""
    centres = (np.arange(n) + 0.5) / n
    ok = valid.free(np.stack(np.meshgrid(centres, centres, indexing="ij"), axis=-1).reshape(-1, 2)).reshape(n, n)
    s = tuple(np.minimum((start * n).astype(int), n - 1))
    g = tuple(np.minimum((goal * n).astype(int), n - 1))
    seen, todo = {s}, deque([s])
    while todo:
        i, j = todo.popleft()
        if (i, j) == g:
            return True
        for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            k = (i + di, j + dj)
            if 0 <= k[0] < n and 0 <= k[1] < n and ok[k] and k not in seen:
                seen.add(k)
                todo.append(k)
    return False


@pytest.mark.parametrize("seed", range(8))
def test_finds_a_valid_path_wherever_brute_force_connects(seed):
    rng = np.random.default_rng(seed)
    start, goal, discs = scene(rng, 6)
    valid, segment = make_checks(discs)
    connected = grid_connected(valid, start, goal)
    opts = RRTOptions(max_iterations=3000, step=0.05)
    path = rrt_connect(start, goal, np.zeros(2), np.ones(2), valid, segment, np.random.default_rng(seed), opts)
    assert (path is not None) == connected
    if path is not None:
        assert np.allclose(path[0], start) and np.allclose(path[-1], goal)
        assert all(segment(a, b) for a, b in zip(path[:-1], path[1:]))
        again = rrt_connect(start, goal, np.zeros(2), np.ones(2), valid, segment, np.random.default_rng(seed), opts)
        assert all(np.array_equal(a, b) for a, b in zip(path, again)) and len(path) == len(again)


def test_a_wall_that_separates_start_and_goal_gives_none():
    valid, segment = make_checks([], walls=[((0.0, 0.48), (1.0, 0.52))])
    assert not grid_connected(valid, np.array([0.5, 0.1]), np.array([0.5, 0.9]))
    path = rrt_connect(np.array([0.5, 0.1]), np.array([0.5, 0.9]), np.zeros(2), np.ones(2), valid, segment,
                       np.random.default_rng(1), RRTOptions(max_iterations=400, step=0.05))
    assert path is None


def test_a_gap_in_the_wall_is_found():
    valid, segment = make_checks([], walls=[((0.0, 0.48), (0.8, 0.52))])
    path = rrt_connect(np.array([0.1, 0.1]), np.array([0.1, 0.9]), np.zeros(2), np.ones(2), valid, segment,
                       np.random.default_rng(2), RRTOptions(max_iterations=3000, step=0.05))
    assert path is not None and max(p[0] for p in path) > 0.8  # it goes round the end of the wall


def test_shortcut_never_keeps_a_removable_corner():
    path = [np.array([0.0, 0.0]), np.array([0.5, 0.0]), np.array([1.0, 0.0])]
    assert len(shortcut(path, lambda a, b: True)) == 2
    assert len(shortcut(path, lambda a, b: np.linalg.norm(b - a) < 0.6)) == 3


def test_quicken_comes_near_the_best_via_point_of_a_grid_search():
    """Around one disc with a via point set far out: the quickened path is never longer,
    keeps its ends, has every piece valid, is the same for the same seed, and is within
    2 % of the best single via point of a 2 mm grid search (the oracle)."""
    valid, segment = make_checks([(np.array([0.5, 0.5]), 0.2)])
    start, goal = np.array([0.05, 0.5]), np.array([0.95, 0.5])
    path = [start, np.array([0.5, 0.98]), goal]

    def length(p):
        return sum(float(np.linalg.norm(b - a)) for a, b in zip(p[:-1], p[1:]))

    def piece(a, b):
        return float(np.linalg.norm(b - a))

    xs, ys = np.meshgrid(np.linspace(0.0, 1.0, 501), np.linspace(0.0, 1.0, 501))
    vias = np.stack([xs.ravel(), ys.ravel()], axis=1)
    costs = np.linalg.norm(vias - start, axis=1) + np.linalg.norm(vias - goal, axis=1)

    def apart(a, b):  # (k, 2) each, exactly: each segment's nearest point to the disc's centre is outside it
        d = b - a
        t = np.clip(np.sum((0.5 - a) * d, axis=1) / np.maximum(np.sum(d * d, axis=1), 1e-18), 0.0, 1.0)
        return np.linalg.norm(a + t[:, None] * d - 0.5, axis=1) >= 0.2

    starts, goals = np.broadcast_to(start, vias.shape), np.broadcast_to(goal, vias.shape)
    ok = valid.free(vias) & apart(starts, vias) & apart(vias, goals)
    best = costs[ok].min()  # the cheapest valid one
    options = RRTOptions(quicken_trials=400, quicken_step=0.1)
    out = quicken(path, piece, valid, segment, np.random.default_rng(3), np.zeros(2), np.ones(2), options)
    again = quicken(path, piece, valid, segment, np.random.default_rng(3), np.zeros(2), np.ones(2), options)
    assert np.array_equal(out[0], start) and np.array_equal(out[-1], goal) and len(out) == 3
    assert all(segment(a, b) for a, b in zip(out[:-1], out[1:])) and all(valid(q) for q in out)
    assert length(out) < length(path) and length(out) <= 1.02 * best
    assert all(np.array_equal(a, b) for a, b in zip(out, again))
    untouched = quicken(path, piece, valid, segment, np.random.default_rng(3), np.zeros(2), np.ones(2),
                        RRTOptions(quicken_trials=0))
    assert all(np.array_equal(a, b) for a, b in zip(untouched, path))


def _length(path):
    return sum(float(np.linalg.norm(b - a)) for a, b in zip(path[:-1], path[1:]))


def test_tighten_pulls_a_free_zigzag_onto_its_chord():
    """In free space every sweep leaves the path no longer, and the sweeps converge on the
    straight chord (the exact shortest path); a point not ``movable`` stays where it is."""
    rng = np.random.default_rng(5)
    path = [np.zeros(3)] + [rng.uniform(-1, 1, 3) for _ in range(5)] + [np.ones(3)]
    lengths, p = [_length(path)], path
    for _ in range(40):
        p, _ = tighten(p, lambda a, b: True, TightenOptions(passes=1))
        lengths.append(_length(p))
    assert all(b <= a + 1e-12 for a, b in zip(lengths[:-1], lengths[1:]))
    out, moved = tighten(path, lambda a, b: True, TightenOptions(passes=400))
    assert moved and abs(_length(out) - np.sqrt(3.0)) < 1e-9
    assert np.array_equal(out[0], path[0]) and np.array_equal(out[-1], path[-1])
    held, _ = tighten(path, lambda a, b: True, movable=[True, True, True, False, True, True, True])
    assert np.array_equal(held[3], path[3]) and _length(held) < _length(path)


def test_tighten_comes_near_the_best_via_point_round_a_disc():
    """A via point set far out over a disc comes down to within 2 % of the length through
    the best via point (the two tangents' crossing, exact; 0.2 % with steps down to 1/128),
    every piece still valid; with a piece cost that a move towards the midpoint never lowers, nothing moves."""
    valid, segment = make_checks([(np.array([0.5, 0.5]), 0.2)])
    start, goal = np.array([0.05, 0.5]), np.array([0.95, 0.5])
    path = [start, np.array([0.5, 0.98]), goal]
    out, moved = tighten(path, segment, TightenOptions(passes=100), valid=valid)
    best = 2.0 * 0.45 / np.cos(np.arcsin(0.2 / 0.45))  # through (0.5, 0.5 + 0.45 tan(asin(0.2/0.45)))
    assert moved and all(segment(a, b) for a, b in zip(out[:-1], out[1:])) and valid(out[1])
    assert best <= _length(out) <= 1.02 * best  # the finest step: 1/8 of the way left to the midpoint
    fine, _ = tighten(path, segment, TightenOptions(steps=tuple(0.5 ** k for k in range(8)), passes=100), valid=valid)
    assert best <= _length(fine) <= 1.002 * best
    same, moved = tighten(path, segment, valid=valid, piece_cost=lambda a, b: -float(np.linalg.norm(b - a)))
    assert not moved and all(np.array_equal(a, b) for a, b in zip(same, path))


def test_tighten_moves_the_wrist_alone_where_the_arm_must_keep_its_detour():
    """A wall in axes 0-1 (axis 1 at least 0.8 where axis 0 is within 0.05 of 0.5) holds
    the via point's arm axes, so no step of the whole configuration towards the midpoint
    keeps both pieces valid; the wrist axes (3-5) alone go all the way to their midpoint,
    each axis's travel then that of the direct move, the arm's as before. Without the axis
    groups nothing moves."""
    def segment(qa, qb):
        qs = qa + np.linspace(0.0, 1.0, 401)[:, None] * (qb - qa)
        return bool(np.all((np.abs(qs[:, 0] - 0.5) >= 0.05) | (qs[:, 1] >= 0.8)))

    a, b = np.zeros(6), np.array([1.0, 0.0, 0.0, 1.0, 1.0, 1.0])
    via = np.array([0.5, 1.0, 0.0, 3.0, -2.0, 3.0])
    assert segment(a, via) and segment(via, b) and not segment(a, b)
    out, moved = tighten([a, via, b], segment)
    assert moved and np.array_equal(out[1][:3], via[:3]) and np.allclose(out[1][3:], 0.5 * (a + b)[3:])
    assert segment(a, out[1]) and segment(out[1], b)
    travel = np.abs(out[1] - a) + np.abs(b - out[1])
    assert np.allclose(travel[3:], np.abs(b - a)[3:])
    assert np.allclose(travel[:3], (np.abs(via - a) + np.abs(b - via))[:3])
    same, moved = tighten([a, via, b], segment, TightenOptions(groups=()))
    assert not moved and np.array_equal(same[1], via)


@pytest.mark.slow
def test_side_frame_move_that_no_tcp_route_gives_is_planned_in_joint_space():
    from conftest import ROOT
    from weldop.avoid.route import make_context
    from weldop.cell import load_cell
    from weldop.collision.arm import build_arm_collision
    from weldop.collision.motion import check_motion
    from weldop.kinematics import load_robot, weld_tcp_pose
    from weldop.plan.program import Raw, air_move, seed_for
    from weldop.plan.reach import joint_reach

    cell = load_cell(ROOT / "cells" / "sideframe_upright_irb2400" / "cell.yaml")
    robot = load_robot(cell.robots[1])
    ac = build_arm_collision(cell, robot)
    ctx = make_context(cell)
    d = cell.process.approach_distance
    ja, jb = cell.joint(13), cell.joint(1)  # the roof rail, then the flange inside the door opening
    ca = joint_reach(cell, robot, ac, ja)[0].candidates[0]
    cb = joint_reach(cell, robot, ac, jb)[0].candidates[0]
    a = Raw("retract", "pR013", 13, weld_tcp_pose(ja, ca.tong_pose, d), ca.approach_q, "linear", "approach", "approach")
    b = Raw("approach", "pA001", 1, weld_tcp_pose(jb, cb.tong_pose, d), cb.approach_q, "joint", "air", "approach")
    vias, tried = air_move(cell, robot, ac, ctx, a, b, seed_for(1, 13, 1), False)
    assert tried[0].startswith("TCP route") and "comes" in tried[0]  # the TCP route fails for the arm
    # then the route that keeps the fixtures at the gun body's clearance, measured the same way
    assert any(t.startswith("route with the gun body's clearance to fixtures") for t in tried[1:-1])
    assert tried[-1] == "whole-arm joint-space planner: clear"
    # without the joint-space planner the move has no attempt left: None, and every attempt's figure
    none, said = air_move(cell, robot, ac, ctx, a, b, seed_for(1, 13, 1), False, joint_space=False)
    assert none is None and said[:-1] == tried[:-1] and "not tried again" in said[-1]
    assert vias is not None
    chain = [a.q] + [v.q for v in vias] + [b.q]
    for qa, qb in zip(chain[:-1], chain[1:]):
        assert check_motion(ac, [qa, qb], cell.process.clearance_margin).ok
