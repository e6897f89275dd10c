"""Air moves through via points against the whole-arm joint-space planner's paths, once
the plan is coordinated: which moves are looked at, which robot is tried, and on the
sample a kept change is what the plan runs."""

import dataclasses
import json
import math
import re

import numpy as np

from weldop.plan.pipeline import Coordinated, _next_to_quicken, direct_legs, via_legs
from weldop.plan.program import Raw
from weldop.plan.schedule import Timeline


def raws(kinds, reversal=()):
    return [Raw(k, "", None, np.eye(4), np.zeros(6), "joint", "air", "air", reversal=i in reversal)
            for i, k in enumerate(kinds)]


def test_via_legs_are_the_moves_through_via_points_without_a_reversal():
    kinds = ["home", "via", "approach", "weld", "retract", "approach", "weld", "retract", "via", "transition",
             "approach", "weld", "retract", "transition", "approach", "weld", "retract", "via", "home"]
    assert via_legs(raws(kinds)) == [(0, 2), (7, 10), (12, 14), (16, 18)]
    assert via_legs(raws(kinds, reversal={13})) == [(0, 2), (7, 10), (16, 18)]
    assert via_legs(raws(["home", "approach", "weld", "retract", "home"])) == []


def test_direct_legs_are_the_air_moves_without_via_points():
    kinds = ["home", "via", "approach", "weld", "retract", "approach", "weld", "retract", "via", "transition",
             "approach", "weld", "retract", "home"]
    assert direct_legs(raws(kinds)) == [(4, 5), (12, 13)]
    assert direct_legs(raws(["home", "approach", "weld", "retract", "home"])) == [(0, 1), (3, 4)]
    assert direct_legs(raws(["home", "home"])) == []  # a robot without joints stays at home


def run_of(ends, waits):
    """A coordinated run whose robots end at ``ends`` (s), each with one still step and
    ``waits`` (s) of rendezvous waits."""
    from weldop.plan.jerk import Segment

    q = np.zeros(6)
    tls = [Timeline([Segment(q, q, 0.0, None), Segment(q, q, e - w, None)], [0.0, 0.0], [0.0, w])
           for e, w in zip(ends, waits)]
    return Coordinated([None] * len(ends), tls, math.inf, [], [], max(ends))


def test_the_robot_that_ends_last_is_tried_and_the_others_only_where_it_waits():
    """First the robots whose moves can shorten the plan (True): the last, and the others
    only where it waits; then the rest, latest end first, for their own cycles (False)."""
    def walk(run):
        tried, order = set(), []
        while (pick := _next_to_quicken(run, tried)) is not None:
            tried.add(pick[0])
            order.append(pick)
        return order

    # it does not wait: only its own moves can shorten the plan
    assert walk(run_of([30.0, 31.0, 29.0], [0.0, 0.0, 0.5])) == [(1, True), (0, False), (2, False)]
    # it waits: the others' moves may shorten its waits, latest end first
    assert walk(run_of([30.0, 31.0, 29.0], [0.0, 0.4, 0.0])) == [(1, True), (0, True), (2, True)]
    assert _next_to_quicken(run_of([31.0, 31.0], [0.0, 0.0]), set()) == (0, True)  # equals: the lower index


def test_a_robot_that_cannot_shorten_the_plan_keeps_moves_that_end_it_earlier_and_the_plan_no_later():
    from weldop.plan.pipeline import plan_ends_earlier, robot_ends_earlier

    base = run_of([25.0, 31.0], [0.0, 0.0])
    assert robot_ends_earlier(0, run_of([24.0, 31.0], [0.0, 0.0]), base)
    assert not robot_ends_earlier(0, run_of([24.0, 31.0 + 1e-6], [0.0, 0.0]), base)  # the plan later
    assert not robot_ends_earlier(0, run_of([25.0, 30.0], [0.0, 0.0]), base)  # the robot no earlier
    assert not plan_ends_earlier(run_of([24.0, 31.0], [0.0, 0.0]), base)
    assert plan_ends_earlier(run_of([25.0, 30.5], [0.0, 0.0]), base)
    failed = dataclasses.replace(run_of([20.0, 25.0], [0.0, 0.0]), error=ValueError("no plan"))
    assert not robot_ends_earlier(0, failed, base) and not plan_ends_earlier(failed, base)


def test_a_kept_joint_space_path_is_what_the_sample_runs(sample_plan_dir):
    """The sample's trace: each try names the plan end as routed and with the quicker
    moves; a kept one is the makespan, and the robot's program holds the planner's
    via targets between the joints the moves join."""
    data = json.loads((sample_plan_dir / "plan.json").read_text())
    plan = data["plan"]
    tries = [t for t in plan["assignment_trace"] if t["rule"].startswith("air moves: ")]
    assert tries
    ends = {r["task"]: r["end_time_s"] for r in plan["robots"]}
    shortening = []
    for k, t in enumerate(tries):
        own = re.search(r"for (T_\w+)'s own cycle", t["rule"])
        if own:  # a robot that cannot shorten the plan: its end and the plan's, without and with
            (routed, plan_routed), (quicker, plan_quicker) = (
                (float(a), float(b)) for a, b in re.findall(
                    r"([0-9.]+) s (?:as routed|without it|with them|with it) \(plan end ([0-9.]+) s\)", t["rule"]))
            assert t["kept"] == (quicker < routed - 1e-9 and plan_quicker <= plan_routed)
            assert t["makespan_s"] == round(plan_quicker if t["kept"] else plan_routed, 3)
            if t["kept"] and not any(u["kept"] for u in tries[k + 1:]):  # the plan as written
                assert abs(ends[own[1]] - quicker) < 1e-3
            continue
        shortening.append(t)
        routed, quicker = (float(x) for x in re.findall(r"([0-9.]+) s (?:as routed|without it|with them|with it)",
                                                        t["rule"]))
        assert t["kept"] == (quicker < routed - 1e-9)
        assert t["makespan_s"] == round(min(routed, quicker), 3)
    kept = [t for t in shortening if t["kept"]]
    last = float(re.findall(r"([0-9.]+) s with (?:them|it)", kept[-1]["rule"])[0]) if kept else math.nan
    assert abs(data["makespan_s"] - last) < 1e-3
    task = re.search(r"(T_\w+)'s", kept[-1]["rule"])[1]
    steps = next(r for r in plan["robots"] if r["task"] == task)["steps"]
    vias = [s["target"] for s in steps if s["kind"] == "via"]
    assert vias and all(re.fullmatch(r"pV(H|\d{3})_(H|\d{3})_\d+", v) for v in vias)


def test_move_slack_is_zero_for_the_direct_move_and_what_a_detour_costs(sample_robots):
    """The direct rest-to-rest move takes its bound (Ruckig's duration is the closed
    form's): no slack; a stop at a point off the line costs what the two moves take
    beyond it."""
    from weldop.plan.jerk import Segment, rest_to_rest_time, time_segment
    from weldop.plan.pipeline import move_slack, move_time

    robot = sample_robots[0]
    qa = robot.spec.home
    qb = qa + np.radians([50, 15, -10, 60, 20, 90])
    mid = qa + np.radians([5, 30, 20, 10, -10, 45])
    direct = Timeline([Segment(qa, qa, 0.0, None), time_segment(robot, qa, qb, 10.0)], [0.0, 0.0], [0.0, 0.0])
    ends = raws(["retract", "approach"])
    ends[0].q, ends[1].q = qa, qb
    assert abs(move_slack(robot, ends, direct, 0, 1)) < 1e-9
    segs = [Segment(qa, qa, 0.0, None), time_segment(robot, qa, mid, 10.0), time_segment(robot, mid, qb, 10.0)]
    detour = Timeline(segs, [0.0] * 3, [0.0] * 3)
    three = raws(["retract", "via", "approach"])
    three[0].q, three[1].q, three[2].q = qa, mid, qb
    bound = float(rest_to_rest_time(qb - qa, robot.velocity, robot.spec.accel_limits, robot.spec.jerk_limits))
    assert move_time(detour, 0, 2) == segs[1].duration + segs[2].duration
    assert move_slack(robot, three, detour, 0, 2) == move_time(detour, 0, 2) - bound > 0.1


def test_quicker_moves_are_kept_together_or_one_at_a_time_where_the_plan_ends_earlier():
    """All quicker moves together first; where that plan ends later, each move alone, the
    largest gain first, on top of the ones kept before it, kept only where the plan ends
    earlier: the oracle is every plan end the greedy walk asks for, from a table."""
    from weldop.plan.pipeline import keep_quicker_moves

    a, b, c = (0.5, 3, 7, "A"), (0.3, 9, 12, "B"), (0.2, 14, 18, "C")
    ends = {frozenset("ABC"): 22.5, frozenset("A"): 21.0, frozenset("AB"): 21.2, frozenset("AC"): 20.9}
    asked = []

    def attempt(moves):
        asked.append([m[3] for m in moves])
        return Coordinated([], [], math.inf, [], [f"run {''.join(m[3] for m in moves)}"],
                           ends[frozenset(m[3] for m in moves)])

    start = Coordinated([], [], math.inf, [], ["start"], 21.57)
    run, tries = keep_quicker_moves(start, [c, a, b], attempt)
    assert asked == [["C", "A", "B"], ["A"], ["A", "B"], ["A", "C"]]
    assert run.end == 20.9 and run.trace == ["start", "run AC"]
    assert [(t[0] and t[0][3], t[1] and (t[1][0], t[1][1].end), t[3]) for t in tries] == [
        (None, None, False), ("A", (0, 21.57), True), ("B", (1, 21.0), False), ("C", (1, 21.0), True)]
    # together quicker: kept at once; one quicker move: tried once; none: the plan as it was
    asked.clear()
    ends[frozenset("ABC")] = 20.0
    assert keep_quicker_moves(start, [a, b, c], attempt)[0].end == 20.0 and len(asked) == 1
    assert len(keep_quicker_moves(start, [b], lambda m: Coordinated([], [], 0, [], [], 30.0))[1]) == 1
    assert keep_quicker_moves(start, [], attempt) == (start, [])
