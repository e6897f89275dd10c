"""Air moves in joint space: via points whose tong turns with the joints keep the arm
near the direct joint move (less travel than turning the tong between the end
orientations), and the joint shortcut drops exactly the via points a clear straight
joint move can pass, re-checked here whole-arm and for the TCP's free space."""

import json

import numpy as np
import pytest

from conftest import SAMPLE_OUTPUT
from weldop.avoid.route import make_context
from weldop.collision.arm import build_arm_collision
from weldop.collision.motion import check_motion
from weldop.geometry import inverse
from weldop.kinematics import fk_tcp
from weldop.plan.program import (Raw, joint_move_clear, joint_shortcut, nearest_solution, route_points, seed_for,
                                 via_targets)


@pytest.fixture(scope="module")
def golden_steps():
    data = json.loads((SAMPLE_OUTPUT / "plan.json").read_text())
    return {r["task"]: {s["target"]: s for s in r["steps"]} for r in data["plan"]["robots"]}


def raw(step, kind=None):
    from weldop.geometry import quat_to_matrix

    pose = np.eye(4)
    pose[:3, :3] = quat_to_matrix(np.array(step["quat_wxyz"]))
    pose[:3, 3] = np.array(step["xyz_mm"]) / 1000.0
    return Raw(kind or step["kind"], step["target"], step["joint_id"], pose, np.radians(step["q_deg"]), "joint",
               "air", "air")


def travel(qs):
    return float(sum(np.max(np.abs(b - a)) for a, b in zip(qs[:-1], qs[1:])))


@pytest.fixture(scope="module")
def world(sample_cell, sample_robots):
    robot = sample_robots[1]
    return sample_cell, robot, build_arm_collision(sample_cell, robot), make_context(sample_cell)


def test_vias_turned_with_the_joints_travel_less_than_turned_between_the_ends(world, golden_steps):
    cell, robot, ac, ctx = world
    steps = golden_steps["T_ROB2"]
    a, b = raw(steps["pR013"]), raw(steps["pA009"])
    route = route_points(ctx, a, b, seed_for(cell.seed, 13, 9))
    assert len(route.points) >= 1
    by_mode = {}
    for mode in ("joint", "slerp"):
        vias, _ = via_targets(robot, cell.workpiece.pose, a, b, list(route.points), list(route.kinds), False, mode)
        by_mode[mode] = travel([a.q] + [v.q for v in vias] + [b.q])
        for v in vias:  # every via still puts the TCP on its route point
            assert np.allclose((inverse(cell.workpiece.pose) @ fk_tcp(robot, v.q))[:3, 3], v.pose[:3, 3], atol=1e-6)
    direct = travel([a.q, b.q])
    assert by_mode["joint"] <= by_mode["slerp"] and by_mode["joint"] <= 1.05 * direct
    # the golden plan's move: its vias' joints as written, and no slower on the robot's clock than
    # the TCP route's, both flown by with the whole-arm check (a joint-space path replaces a route
    # only where it is quicker)
    from weldop.plan.schedule import time_program

    order = list(golden_steps["T_ROB2"])
    inner = order[order.index("pR013") + 1:order.index("pA009")]
    qs = [a.q] + [np.radians(steps[t]["q_deg"]) for t in inner] + [b.q]
    vias, _ = via_targets(robot, cell.workpiece.pose, a, b, list(route.points), list(route.kinds), False, "joint")

    def check(qs):  # the fly-by checked whole-arm, as the program times it
        res = check_motion(ac, qs, cell.process.clearance_margin)
        return res.worst.distance if res.ok else None

    def timed(chain):
        n = len(chain)
        return time_program(robot, chain, [cell.process.tcp_speed] * n, [0.0] * n,
                            [False] + [True] * (n - 2) + [False], check).end()

    assert travel(qs) <= 1.01 * direct or timed(qs) < timed([a.q] + [v.q for v in vias] + [b.q])


def test_the_shortcut_drops_a_via_a_clear_joint_move_passes_and_keeps_transitions(world, golden_steps):
    cell, robot, ac, ctx = world
    margin = cell.process.clearance_margin
    steps = golden_steps["T_ROB2"]
    a, b = raw(steps["pR004"]), raw(steps["pA003"])  # planned as one direct MoveJ
    assert joint_move_clear(robot, ac, ctx, a.q, b.q, margin)
    detour = np.eye(4)
    detour[:3, :3] = a.pose[:3, :3]
    detour[:3, 3] = 0.5 * (a.pose[:3, 3] + b.pose[:3, 3]) + np.array([0.0, 0.0, 0.15])
    q = nearest_solution(robot, cell.workpiece.pose @ detour, a.q)
    assert q is not None
    via = Raw("via", "", None, detour, q, "joint", "air", "air")
    assert joint_shortcut(robot, ac, ctx, cell.workpiece.pose, a, [via], b, margin, np.inf) == []
    assert b.clearance == pytest.approx(check_motion(ac, [a.q, b.q], margin).worst.distance)
    kept = Raw("transition", "", None, detour, q, "joint", "air", "air", reversal=True)
    assert joint_shortcut(robot, ac, ctx, cell.workpiece.pose, a, [kept], b, margin, np.inf) == [kept]


def test_the_shortcut_keeps_what_the_direct_move_needs(world, golden_steps):
    """T_ROB2's move home from its last joint: its direct joint move is not clear, so vias
    stay, and every move of the result passes the whole-arm check and the TCP's free space."""
    cell, robot, ac, ctx = world
    margin = cell.process.clearance_margin
    steps = golden_steps["T_ROB2"]
    order = list(steps)
    k = max(i for i, t in enumerate(order) if steps[t]["kind"] == "retract")
    chain = [raw(steps[t]) for t in order[k:] if steps[t]["kind"] in ("retract", "via")] + [raw(steps["jHome"])]
    a, vias, b = chain[0], chain[1:-1], chain[-1]
    assert vias and not joint_move_clear(robot, ac, ctx, a.q, b.q, margin)
    result = joint_shortcut(robot, ac, ctx, cell.workpiece.pose, a, vias, b, margin, np.inf)
    assert result
    full = [a] + result + [b]
    index = [next(k for k, c in enumerate(chain) if c is r) for r in full]
    assert index == sorted(index) and all(c.kind == "via" for c in chain if not any(c is r for r in full))
    for (i0, r0), (i1, r1) in zip(zip(index, full), zip(index[1:], full[1:])):
        assert check_motion(ac, [r0.q, r1.q], margin).ok
        if i1 > i0 + 1:  # a shortcut: also the TCP's free space
            assert joint_move_clear(robot, ac, ctx, r0.q, r1.q, margin)


def test_relaxing_moves_a_detour_via_to_its_neighbours_midpoint(world, golden_steps):
    """A via point off a clear move goes to the joint midpoint of its neighbours (both
    halves clear), its target where the TCP then is; a transition point stays."""
    from weldop.plan.program import relax_vias

    cell, robot, ac, ctx = world
    margin = cell.process.clearance_margin
    steps = golden_steps["T_ROB2"]
    a, b = raw(steps["pR004"]), raw(steps["pA003"])
    detour = np.eye(4)
    detour[:3, :3] = a.pose[:3, :3]
    detour[:3, 3] = 0.5 * (a.pose[:3, 3] + b.pose[:3, 3]) + np.array([0.0, 0.0, 0.15])
    q = nearest_solution(robot, cell.workpiece.pose @ detour, a.q)
    (moved,) = relax_vias(robot, ac, ctx, cell.workpiece.pose, a, [Raw("via", "", None, detour, q, "joint", "air",
                                                                      "air")], b, margin)
    np.testing.assert_allclose(moved.q, 0.5 * (a.q + b.q), atol=1e-12)
    np.testing.assert_allclose(cell.workpiece.pose @ moved.pose, fk_tcp(robot, moved.q), atol=1e-12)
    assert joint_move_clear(robot, ac, ctx, a.q, moved.q, margin) and joint_move_clear(robot, ac, ctx, moved.q, b.q,
                                                                                        margin)
    kept = Raw("transition", "", None, detour, q, "joint", "air", "air", reversal=True)
    assert relax_vias(robot, ac, ctx, cell.workpiece.pose, a, [kept], b, margin) == [kept]


def test_the_joint_space_planner_keeps_the_tcp_above_the_floor_and_off_the_fixtures():
    """The side frame's T_ROB1 move 19 -> 23 (no TCP route works for the arm): with the
    plan's seed, RRT-Connect checked whole-arm alone (its path not tightened) dips the TCP
    below the floor (the floor is no obstacle of the arm model); with the avoidance context
    every sample of every piece, tightened or not, keeps the floor and the fixtures'
    safety distance, as a TCP route does."""
    from conftest import ROOT
    from weldop.avoid.rrt import RRTOptions, TightenOptions
    from weldop.cell import load_cell
    from weldop.collision.motion import densify
    from weldop.collision.points import min_fixture_distance
    from weldop.kinematics import load_robot, tcp_points
    from weldop.plan.program import joint_space_move

    cell = load_cell(ROOT / "cells" / "sideframe_upright_irb2400" / "cell.yaml")
    robot = load_robot(cell.robots[0])
    ac, ctx = build_arm_collision(cell, robot), make_context(cell)
    qa = np.radians([28.3, 37.5, -43.5, 180.0, -96.0, 118.3])  # its retract point of joint 19
    qb = np.radians([38.1, 63.6, 18.3, 38.4, -83.6, -5.0])  # its approach point of joint 23
    a = Raw("retract", "pR019", 19, np.eye(4), qa, "linear", "approach", "approach")
    b = Raw("approach", "pA023", 23, np.eye(4), qb, "joint", "air", "approach")

    def tcp_along(vias):
        chain = [qa] + [v.q for v in vias] + [qb]
        return np.vstack([tcp_points(robot, [x] + densify(robot, [x, y])) for x, y in zip(chain[:-1], chain[1:])])

    options, seed, slack = RRTOptions(quicken_trials=0), seed_for(1, 19, 23), TightenOptions(passes=0)
    unguarded = tcp_along(joint_space_move(cell, robot, ac, a, b, seed, options, 0.005, None, slack))
    assert unguarded[:, 2].min() < cell.process.floor_z
    for trials, taut in ((0, slack), (50, slack), (50, TightenOptions())):
        vias = joint_space_move(cell, robot, ac, a, b, seed, RRTOptions(quicken_trials=trials), 0.005, ctx, taut)
        world = tcp_along(vias)
        assert world[:, 2].min() >= ctx.floor_z  # the floor plus the safety distance
        assert min_fixture_distance(cell.fixtures, world).min() >= cell.process.safety_distance
        for r0, r1 in zip([a] + vias, vias + [b]):
            assert check_motion(ac, [r0.q, r1.q], cell.process.clearance_margin).ok


def test_a_direct_move_held_back_by_the_tcp_speed_is_flown_through_its_midpoint(sample_cell, sample_robots,
                                                                                golden_steps):
    """The sample's T_ROB1 home -> joint 31 is a clear direct MoveJ that the TCP speed
    stretches; the program passes it through its exact joint-space midpoint. Timed as the
    program times it (fly-by, the timed motion checked whole-arm), that is quicker than the
    direct move by more than SPEED_SPLIT_GAIN, and it is what ``speed_split`` gives for
    the move's ends; a move the TCP speed does not hold back gets no via point."""
    from weldop.plan.jerk import time_segment
    from weldop.plan.program import SPEED_SPLIT_GAIN, speed_split
    from weldop.plan.schedule import time_program

    cell, robot = sample_cell, sample_robots[0]
    ac = build_arm_collision(cell, robot)
    steps = golden_steps["T_ROB1"]
    a, via, b = raw(steps["jHome"], "home"), steps["pVH_031_1"], raw(steps["pA031"], "approach")
    np.testing.assert_allclose(np.radians(via["q_deg"]), 0.5 * (a.q + b.q), atol=1e-9)
    speed, margin = cell.process.tcp_speed, cell.process.clearance_margin
    direct = time_segment(robot, a.q, b.q, speed)
    assert direct.inputs[2] is not None  # stretched for the TCP speed
    assert check_motion(ac, [a.q, b.q], margin).ok

    def check(qs):
        res = check_motion(ac, qs, margin)
        return res.worst.distance if res.ok else None

    mid = 0.5 * (a.q + b.q)
    timed = time_program(robot, [a.q, mid, b.q], [speed] * 3, [0.0] * 3, [False, True, False], check)
    assert timed.clearance and timed.end() < direct.duration - SPEED_SPLIT_GAIN
    got = speed_split(cell, robot, ac, cell.workpiece.pose, a, b, np.inf)
    assert len(got) == 1 and np.array_equal(got[0].q, mid)
    near = raw(steps["pA031"], "approach")
    near.q = a.q + 0.02 * (b.q - a.q)  # a short move: the TCP speed does not stretch it
    assert time_segment(robot, a.q, near.q, speed).inputs[2] is None
    assert speed_split(cell, robot, ac, cell.workpiece.pose, a, near, np.inf) == []


def test_structured_detours_of_a_blocked_move_pass_the_whole_arm_check(world, golden_steps):
    """``detour_moves`` on the sample's T_ROB2 13 -> 9, whose direct MoveJ is blocked:
    at most ``count`` detours of one or two via points, every motion clear whole-arm at
    the margin, every via within the joint limits with its pose the FK of its joints,
    the end's clearance that of its own last motion (the target passed in untouched),
    ranked by their pieces' rest-to-rest times."""
    from weldop.plan.jerk import time_segment
    from weldop.plan.program import detour_moves

    cell, robot, ac, ctx = world
    steps = golden_steps["T_ROB2"]
    a, b = raw(steps["pR013"]), raw(steps["pA009"], "approach")
    margin, speed = cell.process.clearance_margin, cell.process.tcp_speed
    assert not check_motion(ac, [a.q, b.q], margin).ok
    found = detour_moves(cell, robot, ac, a, b, 3, room=0.005, ctx=ctx)
    assert 1 <= len(found) <= 3 and b.clearance == np.inf
    times = []
    for vias, end in found:
        qs = [a.q] + [v.q for v in vias] + [b.q]
        assert 1 <= len(vias) <= 2 and np.array_equal(end.q, b.q)
        for x, y in zip(qs, qs[1:]):
            assert check_motion(ac, [x, y], margin).ok
        assert end.clearance == pytest.approx(check_motion(ac, qs[-2:], margin).worst.distance, abs=1e-12)
        for v in vias:
            assert np.all(v.q >= robot.lower) and np.all(v.q <= robot.upper)
            assert np.allclose(cell.workpiece.pose @ v.pose, fk_tcp(robot, v.q), atol=1e-9)
        times.append(sum(time_segment(robot, x, y, speed).duration for x, y in zip(qs, qs[1:])))
    assert times == sorted(times)


@pytest.mark.parametrize("shared", [False, True])
def test_the_shared_out_alternatives_are_the_quickest_of_the_detours_timed_in_turn(sample_cell, sample_robots,
                                                                                   golden_steps, shared, monkeypatch):
    """``_alternatives`` (each step's items shared out between two processes, or all here)
    gives the blocked move T_ROB2 13 -> 9 the quickest of ``detour_moves``' detours,
    each timed as the program times it one after the other: the same vias, the same time."""
    import copy

    from weldop.avoid.rrt import TightenOptions
    from weldop.parallel import Helper
    from weldop.plan.options import planner_options
    from weldop.plan.pipeline import _alternatives, helper_stages, prepare, timed_program
    from weldop.plan.program import detour_moves, name_vias

    cell = sample_cell
    env = prepare(cell, sample_robots, cell.seed, planner_options(cell.process.advanced))
    steps = golden_steps["T_ROB2"]
    a, b = raw(steps["pR013"]), raw(steps["pA009"], "approach")
    options = env.options.program
    found = detour_moves(cell, sample_robots[1], env.arms[1], a, b, options.detours, room=options.shortcut_keep,
                         ctx=env.ctx, taut=TightenOptions(passes=options.tighten_passes))
    assert len(found) >= 2
    times = [timed_program(env, 1, [copy.copy(a)] + name_vias(vias, a, end) + [end]).end() for vias, end in found]
    quickest = found[int(np.argmin(times))][0]
    monkeypatch.delenv("WELDOP_JOBS", raising=False)
    with Helper(helper_stages, (cell, cell.seed), shared) as helper:
        if shared:
            env.helper = helper
            helper.ready(env)
            assert helper.pool is not None
        got = _alternatives(env, [(1, [(a, b, [1, 2], False)])])
    (ends, (t, vias, end)), = got.values()
    assert ends == (a, b) and t == min(times)
    assert [v.target for v in vias] == [v.target for v in quickest]
    assert all(np.array_equal(v.q, w.q) for v, w in zip(vias, quickest)) and len(vias) == len(quickest)
    assert end.clearance == pytest.approx(check_motion(env.arms[1], [vias[-1].q, b.q],
                                                       cell.process.clearance_margin).worst.distance, abs=1e-12)
