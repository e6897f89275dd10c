"""Ruckig timing, the one-clock interlocks, the exact two-robot oracle and the assignment rules."""

import dataclasses
import itertools
import math

import numpy as np
import pytest

from output_checks import calls, first_name
from rapid_checker import check_module
from weldop.plan.jerk import Segment, tcp_peak_speed, time_segment
from weldop.plan.schedule import Timeline
from weldop.sequence import Problem
from weldop.sequence.exact import subset_path_costs, two_robot_minmax


def test_tcp_peak_speed_is_the_linspace_and_norm_reference_to_the_bit(sample_robots):
    """The peak TCP speed of a trajectory over SAMPLES chords at ``np.linspace`` times,
    lengths by ``np.linalg.norm``: the same float, on short, long and stretched moves."""
    from weldop.kinematics import tcp_points
    from weldop.plan.jerk import SAMPLES, _calculate

    robot = sample_robots[0]
    rng = np.random.default_rng(31)
    for _ in range(300):
        qa = rng.uniform(robot.lower, robot.upper)
        qb = np.clip(qa + rng.normal(0.0, rng.choice([0.01, 0.3, 1.5]), 6), robot.lower, robot.upper)
        traj = _calculate(robot, qa, qb, None)
        duration = traj.duration * rng.choice([1.0, rng.uniform(1.0, 3.0)])
        pts = tcp_points(robot, [traj.at_time(t)[0] for t in np.linspace(0.0, duration, SAMPLES + 1)])
        want = float(np.max(np.linalg.norm(np.diff(pts, axis=0), axis=1)) / (duration / SAMPLES))
        assert tcp_peak_speed(robot, traj, duration) == want


def test_ruckig_segment_respects_limits(sample_robots):
    robot = sample_robots[0]
    qa = robot.spec.home
    qb = qa + np.radians([60, 20, -15, 90, 30, 180])
    seg = time_segment(robot, qa, qb, 10.0)
    # no faster than the slowest axis at its velocity limit, and ends where it should
    assert seg.duration >= np.max(np.abs(qb - qa) / robot.velocity) - 1e-9
    np.testing.assert_allclose(seg.at(seg.duration), qb, atol=1e-9)
    ts = np.linspace(0, seg.duration, 200)
    vel = np.array([seg.trajectory.at_time(t)[1] for t in ts])
    acc = np.array([seg.trajectory.at_time(t)[2] for t in ts])
    assert np.all(np.abs(vel) <= robot.velocity * (1 + 1e-6))
    assert np.all(np.abs(acc) <= robot.spec.accel_limits * (1 + 1e-6))
    # jerk within its limit (acceleration differenced between samples), and the duration is the
    # jerk-limited bound: the slowest axis's closed-form rest-to-rest time, Ruckig synchronising the rest
    from weldop.plan.jerk import rest_to_rest_time

    fine = np.linspace(0, seg.duration, 4001)
    acc = np.array([seg.trajectory.at_time(t)[2] for t in fine])
    jerk = np.abs(np.diff(acc, axis=0)) / (fine[1] - fine[0])
    assert np.all(jerk <= robot.spec.jerk_limits * (1 + 1e-3))
    bound = max(rest_to_rest_time(np.array([d]), np.array([v]), np.array([a]), np.array([j]))
                for d, v, a, j in zip(qb - qa, robot.velocity, robot.spec.accel_limits, robot.spec.jerk_limits))
    assert seg.duration == pytest.approx(bound, rel=1e-9)
    # a TCP speed limit stretches the move until the sampled TCP speed keeps it
    slow = time_segment(robot, qa, qb, 0.3)
    assert slow.duration > seg.duration
    assert tcp_peak_speed(robot, slow.trajectory, slow.duration) <= 0.3 * 1.001


def test_a_stretched_move_is_within_0_2_percent_of_the_shortest_that_keeps_the_tcp_limit(sample_robots):
    """The TCP stretch keeps the sampled peak and is at most 0.2 % longer than the
    shortest duration that keeps it, found by a 40-step bisection (rest to rest and
    fly-by, 2 m/s): the stretch once stopped 1.4 % long (six bisection steps)."""
    from weldop.plan.jerk import TCP_TOLERANCE, ZERO, _calculate

    robot = sample_robots[0]
    rng = np.random.default_rng(3)
    limit, stretched = 2.0 * TCP_TOLERANCE, 0

    def keeps(t, qa, qb, vb):
        c = _calculate(robot, qa, qb, t, ZERO, vb)
        return c is not None and tcp_peak_speed(robot, c, c.duration) <= limit

    for i in range(45):
        qa = robot.spec.home + rng.uniform(-0.8, 0.8, 6)
        qb = qa + rng.uniform(-1.0, 1.0, 6)
        vb = 0.3 * robot.velocity * rng.uniform(-1, 1, 6) if i % 3 == 0 else ZERO
        seg = time_segment(robot, qa, qb, 2.0, ZERO, vb)
        free = _calculate(robot, qa, qb, None, ZERO, vb)
        if seg is None or seg.duration <= free.duration:
            continue
        stretched += 1
        assert tcp_peak_speed(robot, seg.trajectory, seg.duration) <= limit
        lo, hi = free.duration, free.duration
        while not keeps(hi, qa, qb, vb):
            lo, hi = hi, 2.0 * hi
        for _ in range(40):
            mid = 0.5 * (lo + hi)
            lo, hi = (lo, mid) if keeps(mid, qa, qb, vb) else (mid, hi)
        assert seg.duration <= hi * 1.002, (i, seg.duration, hi)
    assert stretched >= 20


def test_csv_times_are_no_faster_than_the_velocity_limits(sample_plan_dir, sample_robots):
    import csv

    for robot in sample_robots:
        with open(sample_plan_dir / robot.task / "sequence.csv") as fh:
            rows = list(csv.DictReader(fh))
        for a, b in zip(rows[:-1], rows[1:]):
            qa = np.radians([float(a[f"q{k}_deg"]) for k in range(1, 7)])
            qb = np.radians([float(b[f"q{k}_deg"]) for k in range(1, 7)])
            dt = float(b["t_start_s"]) - float(a["t_end_s"])
            assert dt >= np.max(np.abs(qb - qa) / robot.velocity) - 2e-3


def test_interlocks_are_written_into_both_programs(sample_cell, sample_robots, tmp_path):
    from weldop.plan.pipeline import plan_cell
    from postprocessors import abb_rapid


    from conftest import small_doc, write_cell
    from weldop.cell import load_cell
    from weldop.kinematics import load_robot

    cell = load_cell(write_cell(tmp_path, small_doc()))
    plan = plan_cell(cell, [load_robot(r) for r in cell.robots])
    r1, r2 = plan.robots
    s1 = list(r1.steps)
    s2 = list(r2.steps)
    s1[3] = dataclasses.replace(s1[3], interlocks=("syncI1",))
    s2[5] = dataclasses.replace(s2[5], interlocks=("syncI1",))
    # syncI2: robot 2 waits before its step 8 until robot 1's program has ended
    s2[8] = dataclasses.replace(s2[8], interlocks=("syncI2",))
    plan = dataclasses.replace(plan, robots=(dataclasses.replace(r1, steps=tuple(s1), end_interlocks=("syncI2",)),
                                             dataclasses.replace(r2, steps=tuple(s2))), interlocks=("syncI1", "syncI2"))
    for rp in plan.robots:
        text = abb_rapid.write_module(plan, rp)
        gun = rp.gun
        mod = check_module(text, {gun.close_output: "signaldo", gun.open_output: "signaldo"})
        assert "VAR syncident syncI1;" in text and "VAR syncident syncI2;" in text
        waits = [c for c in calls(mod.routine("main")) if c.routine == "WaitSyncTask"]
        assert len(waits) == 4
        # the interlocks (not syncStart/syncEnd) wait for the robot to stand still at the point
        interlocks = [c for c in waits if first_name(c).startswith("syncI")]
        assert len(interlocks) == 2 and all(c.args[0].name == "InPos" and c.args[0].value is None for c in interlocks)
        assert all([a.value.name for a in c.args if a.name == "TimeOut"] == ["syncTimeout"] for c in interlocks)
    # robot 1: the end interlock comes after its last move, just before syncEnd
    mod = check_module(abb_rapid.write_module(plan, plan.robots[0]), {g: "signaldo" for g in (
        plan.robots[0].gun.close_output, plan.robots[0].gun.open_output)})
    seq = [(c.routine, first_name(c)) for c in calls(mod.routine("main")) if c.routine in ("MoveAbsJ", "WaitSyncTask")]
    assert seq[-3:] == [("MoveAbsJ", "jHome"), ("WaitSyncTask", "syncI2"), ("WaitSyncTask", "syncEnd")]


def brute_minmax(p1, p2):
    n = p1.n
    best = math.inf
    for mask in range(1 << n):
        a = [k for k in range(n) if mask >> k & 1]
        b = [k for k in range(n) if not mask >> k & 1]

        def best_path(p, nodes):
            if not nodes:
                return 0.0
            return min(p.length(list(o)) for o in itertools.permutations(nodes))

        sub = lambda p, nodes: Problem(p.cost[np.ix_(nodes, nodes)], p.start_cost[nodes], p.end_cost[nodes])  # noqa: E731
        ta = best_path(sub(p1, a), list(range(len(a)))) if a else 0.0
        tb = best_path(sub(p2, b), list(range(len(b)))) if b else 0.0
        best = min(best, max(ta, tb))
    return best


def test_two_robot_minmax_matches_brute_force():
    rng = np.random.default_rng(2)
    n = 6
    xy = rng.random((n, 2))
    c = np.sqrt(((xy[:, None] - xy[None]) ** 2).sum(-1))
    h1, h2 = np.array([0.0, -1.0]), np.array([0.0, 2.0])
    p1 = Problem(c, np.linalg.norm(xy - h1, axis=1), np.linalg.norm(xy - h1, axis=1))
    p2 = Problem(c, np.linalg.norm(xy - h2, axis=1), np.linalg.norm(xy - h2, axis=1))
    value, mask = two_robot_minmax(p1, p2)
    assert value == pytest.approx(brute_minmax(p1, p2))
    costs = subset_path_costs(p1)
    assert costs[1 << 2] == pytest.approx(p1.start_cost[2] + p1.end_cost[2])


def test_assignment_follows_the_paper_rules(sample_plan_dir, sample_cell):
    import json

    s = json.loads((sample_plan_dir / "plan.json").read_text())
    owner = {j: r["task"] for r in s["robots"] for j in r["joints"]}
    for joint in sample_cell.joints:
        if joint.pose == -1:
            assert owner[joint.id] == "T_ROB2"
        if joint.pose == 1:
            assert owner[joint.id] == "T_ROB1"
    trace = s["assignment_trace"]
    assigned = [t["joint"] for t in trace if "joint" in t and "from" not in t]
    assert sorted(assigned) == sorted(j.id for j in sample_cell.joints)
    assert any(t["rule"].startswith("balance") for t in trace)


def _still(q, n, dwell):
    """A timeline of n steps standing at q with fixed-duration fake segments of 1 s."""
    segs = [Segment(q, q, 0.0, None)] + [Segment(q, q, 1.0, None) for _ in range(n - 1)]
    return Timeline(segs, [dwell] * n, [0.0] * n)


def test_syncs_are_rendezvous_as_the_controller_runs_them():
    from weldop.plan.schedule import apply_syncs

    q = np.zeros(6)
    a, b = _still(q, 5, 0.5), _still(q, 5, 0.0)
    # without syncs a's segments 1-4 start at 0.5, 2, 3.5, 5 s; b's at 0, 1, 2, 3 s
    apply_syncs(a, b, [(2, 4)])  # a's segment 2 and b's segment 4 start together, when both are ready
    assert a.move_start(2) == pytest.approx(3.0) and b.move_start(4) == pytest.approx(3.0)
    assert sum(a.waits) == pytest.approx(1.0) and sum(b.waits) == 0.0
    # a later sync at the same point of b: b now waits for a's segment 4 (ready at 6 s)
    apply_syncs(a, b, [(2, 4), (4, 4)])
    assert a.move_start(4) == pytest.approx(6.0) and b.move_start(4) == pytest.approx(6.0)
    assert a.end() == pytest.approx(7.5) and b.end() == pytest.approx(7.0)
    # a sync one past a's last segment is a's end: b's segment 2 waits for it
    apply_syncs(a, b, [(5, 2)])
    assert b.move_start(2) == pytest.approx(a.end()) == pytest.approx(6.5) and sum(a.waits) == 0.0


def test_a_rendezvous_wait_counts_to_the_target_the_robot_waits_at():
    from weldop.plan.schedule import Timeline

    class Still:  # a move of fixed duration
        def __init__(self, duration):
            self.duration, self.qa, self.qb = duration, np.zeros(6), np.zeros(6)

        def at(self, t):
            return self.qb

    tl = Timeline([Still(0.0), Still(1.0), Still(2.0)], [0.0, 0.5, 0.0], [0.0, 0.0, 3.0])
    (a0, l0), (a1, l1), (a2, l2) = tl.times()
    assert (a1, l1) == (1.0, 4.5)  # arrives at 1.0, dwells 0.5, waits 3.0 s before the next move
    assert (a2, l2) == (6.5, 6.5)


def test_ruckig_failures_stop_at_the_point_or_are_named(sample_robots):
    """A fly-by state Ruckig cannot reach (faster than the joint may move) gives no segment, so
    the caller stops there; a rest-to-rest move it cannot time raises, naming Ruckig."""
    from weldop.plan.jerk import ZERO, _ruckig

    robot = sample_robots[0]
    qa, qb = robot.spec.home, robot.spec.home + np.radians([30, 0, 0, 0, 0, 0])
    v, a, j = robot.ruckig_limits
    too_fast = np.array(v) * 3.0
    assert _ruckig(qa, qb, None, ZERO, too_fast, v, a, j) is None
    with pytest.raises(RuntimeError, match="Ruckig could not time a segment"):
        _ruckig(qa, qb, None, ZERO, ZERO, tuple(-x for x in v), a, j)


def test_a_stretch_timed_once_is_the_same_in_every_program_that_runs_it(sample_robots):
    """``time_program``'s memo: a second program sharing a fly-by stretch (at another
    place in the program) gets that stretch's segments as timed the first time, and its
    whole timeline (durations, clearances by step) equals timing it without the memo."""
    from weldop.plan.schedule import time_program

    robot = sample_robots[0]
    home = robot.spec.home
    p0, p1, via, p2, p3 = (home + np.radians(d) for d in ([10, 5, 0, 0, 10, 0], [30, 10, 5, 0, 20, 0],
                                                            [45, 15, 10, 5, 25, 10], [60, 10, 5, 10, 30, 20],
                                                            [70, 0, 0, 0, 20, 0]))

    def check(qs):  # a clearance (m) that depends on the motion, to see it land on the right step
        return 0.1 + float(np.min([q[0] for q in qs]))

    def timed(qs, flyby, memo=None):
        return time_program(robot, qs, [2.0] * len(qs), [0.0] * len(qs), flyby, check, memo)

    memo: dict = {}
    a = timed([home, p1, via, p2, p3], [False, False, True, False, False], memo)
    b_qs, b_fly = [home, p0, p1, via, p2, home], [False, False, False, True, False, False]
    b = timed(b_qs, b_fly, memo)
    fresh = timed(b_qs, b_fly)
    assert b.segments[3] is a.segments[2] and b.segments[4] is a.segments[3]  # the stretch p1 -> via -> p2
    assert [s.duration for s in b.segments] == [s.duration for s in fresh.segments]
    assert b.clearance == fresh.clearance and set(b.clearance) == {3, 4}
    assert np.any(b.segments[3].inputs[4])  # flown by, not stopped at
