"""The sequencing's measured round: the costs keep to the air moves' programmed times
(both ways, home legs too), a program's air moves are timed as its timeline times them
(checked against the steps the plan writes), the local re-solve is never worse than its
start and finds the optimum on small problems, and the round keeps the quicker program."""

import dataclasses
import math

import numpy as np
import pytest

from weldop.plan.costs import apply_measured
from weldop.sequence import Problem
from weldop.sequence.exact import held_karp
from weldop.sequence.gcpso import polish


def test_apply_measured_raises_the_legs_both_ways_and_nothing_else():
    rng = np.random.default_rng(3)
    ids = [4, 7, 9, 12]
    cost, start, end = rng.uniform(1, 2, (4, 4)), rng.uniform(1, 2, 4), rng.uniform(1, 2, 4)
    before = cost.copy(), start.copy(), end.copy()
    measured = {(7, 12): 5.0, (4, 9): 0.5, (None, 9): 3.0, (4, None): 4.0, (99, 4): 9.0}
    apply_measured(ids, cost, start, end, measured)
    want = before[0].copy()
    want[1, 3] = want[3, 1] = 5.0  # raised, both ways
    # 0.5 is below the estimate: unchanged; 99 is not among the joints
    np.testing.assert_array_equal(cost, want)
    want_start, want_end = before[1].copy(), before[2].copy()
    want_start[2] = want_end[2] = 3.0  # home -> 9 and 9 -> home: the same joint path
    want_start[0] = want_end[0] = 4.0
    np.testing.assert_array_equal(start, want_start)
    np.testing.assert_array_equal(end, want_end)


@pytest.mark.parametrize("seed", range(5))
def test_polish_never_worse_and_optimal_on_small_problems(seed):
    rng = np.random.default_rng(seed)
    n = 10
    xy = rng.uniform(0, 1, (n + 1, 2))
    d = np.linalg.norm(xy[:, None] - xy[None], axis=2)
    problem = Problem(d[1:, 1:], d[0, 1:], d[1:, 0])  # open path from and back to node 0 (home)
    start = list(rng.permutation(n))
    order, cost = polish(problem, start, seed)
    assert sorted(order) == list(range(n))
    assert cost == pytest.approx(problem.length(order))
    assert cost <= problem.length(start) + 1e-12
    assert cost == pytest.approx(held_karp(problem)[1], rel=1e-12)
    skew = Problem(d[1:, 1:] * rng.uniform(0.5, 1.5, (n, n)), d[0, 1:], d[1:, 0])  # asymmetric
    order, cost = polish(skew, start, seed)
    assert cost <= skew.length(start) + 1e-12


@pytest.fixture(scope="module")
def sample_env(sample_cell, sample_robots):
    from weldop.plan.options import planner_options
    from weldop.plan.pipeline import estimate_times, prepare

    env = prepare(sample_cell, sample_robots, sample_cell.seed, planner_options(sample_cell.process.advanced))
    estimate_times(env)
    return env


def test_programmed_moves_are_the_timelines_air_moves(sample_env, sample_cell):
    from weldop.bench.cycle import robot_bound
    from weldop.plan.pipeline import program_robot, programmed_moves
    from weldop.plan.program import to_steps
    from weldop.plan.timing import tcp_lengths

    robot = sample_env.robots[0]
    order = [19, 20, 21, 22, 29, 30]
    built = program_robot(sample_env, 0, order)
    moves = programmed_moves(built)
    assert list(moves) == list(zip([None] + order, order + [None]))
    steps = to_steps(robot, built.raws, built.timeline.times(), tcp_lengths([r.pose[:3, 3] for r in built.raws]),
                     {}, {})
    _, planned_air, _ = robot_bound(steps, robot)  # the steps' own clock, another path through the times
    assert sum(moves.values()) == pytest.approx(planned_air, abs=1e-9)
    own = sum(s.t_end - s.t_start for s in steps)  # welds' dwell
    between = sum(seg.duration for seg, r in zip(built.timeline.segments, built.raws) if r.kind in ("weld", "retract"))
    assert sum(moves.values()) + own + between == pytest.approx(built.timeline.end(), abs=1e-9)


@pytest.mark.slow
def test_measured_round_keeps_the_quicker_program(sample_env):
    from weldop.plan.pipeline import _sequence_job

    task = sample_env.robots[0].task
    joints = [j.id for j in sample_env.cell.joints if j.id >= 19]  # T_ROB1's side of the sample
    plain = dataclasses.replace(sample_env, options=dataclasses.replace(
        sample_env.options, sequencing=dataclasses.replace(sample_env.options.sequencing, measured_rounds=0)))
    (order0, _, built0), _ = _sequence_job(plain, 0, joints, set())
    (order1, _, built1), _ = _sequence_job(sample_env, 0, joints, set())
    assert sorted(order1) == sorted(order0) == sorted(joints)
    assert task == "T_ROB1"
    # the sequenced order's program has air moves well over their estimates: the measured
    # round finds a quicker one (25.68 s -> 24.65 s when this was written)
    assert built1.timeline.end() < built0.timeline.end() - 0.2


def test_a_reused_program_comes_without_the_waits_and_interlocks_of_its_coordination(sample_env):
    from weldop.plan.pipeline import program_robot, unused_copy
    from weldop.plan.schedule import apply_meets

    built = program_robot(sample_env, 0, [19, 20, 21])
    end = built.timeline.end()
    other = program_robot(sample_env, 1, [1, 2])
    apply_meets([built.timeline, other.timeline], [(0, 3, 1, 5)])
    built.timeline.interlocks.setdefault(3, []).append("syncI1")
    copy = unused_copy(built)
    assert copy.timeline.waits == [0.0] * len(built.timeline.segments) and copy.timeline.interlocks == {}
    assert copy.timeline.end() == pytest.approx(end, abs=1e-12)
    assert [s.duration for s in copy.timeline.segments] == [s.duration for s in built.timeline.segments]
    assert all(a is not b and a.target == b.target for a, b in zip(copy.raws, built.raws))
    assert built.timeline.interlocks == {3: ["syncI1"]}  # the original is left as it was


def test_coordinating_again_reuses_the_sequencing_and_adds_the_reversed_order(sample_env, monkeypatch):
    import weldop.plan.pipeline as pipeline

    calls = []
    real = pipeline._sequence_job

    def counted(env, index, *rest):
        calls.append(index)
        return real(env, index, *rest)

    monkeypatch.setattr(pipeline, "_sequence_job", counted)
    assignment = {"T_ROB1": [19, 20, 21, 29], "T_ROB2": [1, 2, 3, 6]}
    orders, built, other = pipeline.sequence_and_program(sample_env, assignment, [])
    assert sorted(calls) == [0, 1]
    again, built2, other2 = pipeline.sequence_and_program(sample_env, assignment, [], both_directions=True)
    assert sorted(calls) == [0, 1]  # not sequenced again
    assert [o for o, _ in again] == [o for o, _ in orders]
    assert other2 == again[1][0][::-1] and built2[0][1].raws is not None  # the reversed order, programmed
    assert [r.joint_id for r in built2[0][1].raws if r.kind == "weld"] == other2
    run = pipeline.coordinate_assignment(sample_env, assignment, both_directions=True)
    assert run.directions == 2 and sorted(calls) == [0, 1]


def test_an_option_whose_own_cycle_cannot_beat_the_plan_is_not_coordinated(sample_env, monkeypatch):
    """``beat``: the longest own cycle is a lower bound of the coordinated end (waits only
    add), so an assignment whose cycle already ends at or after the plan to beat is not
    coordinated and says so; below that bound it is coordinated as before."""
    import weldop.plan.pipeline as pipeline

    assignment = {"T_ROB1": [19, 20, 21, 29], "T_ROB2": [1, 2, 3, 6]}
    full = pipeline.coordinate_assignment(sample_env, assignment)
    _, built, other = pipeline.sequence_and_program(sample_env, assignment, [])
    second = [built[1][0]] + ([built[0][1]] if other is not None else [])
    own = max(built[0][0].timeline.end(), min(b.timeline.end() for b in second))
    assert not full.uncoordinated and full.end >= own - 1e-9
    calls = []
    real = pipeline._coordinate_job
    monkeypatch.setattr(pipeline, "_coordinate_job", lambda *a: calls.append(1) or real(*a))
    cut = pipeline.coordinate_assignment(sample_env, assignment, beat=own)
    assert cut.uncoordinated and cut.end == pytest.approx(own, abs=1e-12) and not calls
    again = pipeline.coordinate_assignment(sample_env, assignment, beat=full.end + 1.0)
    assert not again.uncoordinated and calls and again.end == pytest.approx(full.end, abs=1e-9)
    assert math.isnan(again.robot_clear) and pipeline.with_robot_clearance(again).robot_clear > 0.0


def test_a_robot_well_below_the_others_time_keeps_its_first_program(sample_env):
    """``sequencing.measured_within``: the sample's T_ROB1 (its first program 25.65 s)
    against another robot estimated at 32 s does not set the cycle: no measured round,
    the first order's program; at 27 s it would, and gets the rounds."""
    from weldop.plan.pipeline import _sequence_job, order_joints, program_robot

    env = sample_env
    robot = env.robots[0]
    joints = [j.id for j in env.cell.joints if j.id >= 19]
    first, _, _ = order_joints(env.cell, robot, env.ctx, joints, env.seed, 0, env.candidates, {}, set(),
                               env.options.sequencing)
    (order, _, built), _ = _sequence_job(env, 0, joints, set(), 32.0)
    assert order == first  # the sequencer's own order, no round after it
    assert built.timeline.end() == pytest.approx(program_robot(env, 0, first).timeline.end(), abs=1e-12)
    (order2, _, built2), _ = _sequence_job(env, 0, joints, set(), 27.0)
    assert order2 != first and built2.timeline.end() < built.timeline.end() - 0.2


def test_the_air_move_memo_changes_no_result(sample_env, monkeypatch):
    """``plan_program`` with the air moves of earlier calls (``legs``) gives what a first
    call gives, also where configuration pairs of a move failed before: the failures are
    counted per call (kept across calls, the second call would give up after one more)."""
    import weldop.plan.program as program

    env = sample_env
    robot, ac = env.robots[0], env.arms[0]
    order = [19, 20, 21]
    layers = [env.candidates[(robot.task, j)] for j in order]
    real, bad = program.air_move, []

    def flaky(cell, robot, ac, ctx, a, b, seed, change, options=program.ProgramOptions(), joint_space=True):
        key = (a.q.tobytes(), b.q.tobytes())
        if (a.joint_id, b.joint_id) == (19, 20) and (len(bad) < 2 or key in bad):
            bad.append(key)  # the first two configuration pairs of 19 -> 20 tried fail
            return None, ["flaky"]
        return real(cell, robot, ac, ctx, a, b, seed, change, options, joint_space)

    monkeypatch.setattr(program, "air_move", flaky)
    fresh = program.plan_program(env.cell, robot, ac, env.ctx, order, layers, env.seed)
    assert fresh[0] is not None and len(bad) == 2
    legs: dict = {}
    for _ in range(2):
        bad.clear()
        again = program.plan_program(env.cell, robot, ac, env.ctx, order, layers, env.seed, legs=legs)
        assert again[0] is not None
        assert [(r.target, r.q.tobytes()) for r in again[0]] == [(r.target, r.q.tobytes()) for r in fresh[0]]


def test_a_robot_without_joints_is_sequenced_home_to_home(sample_env):
    from weldop.plan.pipeline import _sequence_job

    (order, _, built), _ = _sequence_job(sample_env, 0, [], set(), 0.0)
    assert order == [] and [r.kind for r in built.raws] == ["home", "home"]
