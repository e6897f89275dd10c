"""The time model behind the sequencer (closed-form jerk-limited times against Ruckig),
fly-by chains through via points, and the time-model setting."""

import numpy as np
import pytest
from ruckig import InputParameter, Ruckig, Trajectory

from weldop.avoid.route import AirPath
from weldop.kinematics import fk_tcp
from weldop.plan.costs import piece_lengths, ruckig_leg
from weldop.plan.jerk import rest_to_rest_time, tcp_peak_speed, time_segment
from weldop.plan.schedule import time_program


def _ruckig_duration(d, v, a, j):
    n = len(d)
    inp = InputParameter(n)
    inp.current_position = [0.0] * n
    inp.target_position = list(map(float, d))
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = list(v), list(a), list(j)
    traj = Trajectory(n)
    Ruckig(n).calculate(inp, traj)
    return traj.duration


def test_closed_form_rest_to_rest_time_equals_ruckig():
    rng = np.random.default_rng(7)
    for _ in range(300):
        v, a, j = rng.uniform(0.5, 3, 6), rng.uniform(1, 20, 6), rng.uniform(5, 200, 6)
        # every profile shape: jerk-only, acceleration-limited, cruising at v
        d = rng.uniform(-1, 1, 6) * rng.choice([0.003, 0.3, 4.0])
        assert rest_to_rest_time(d, v, a, j) == pytest.approx(_ruckig_duration(d, v, a, j), rel=1e-9, abs=1e-12)


def test_straight_leg_estimate_is_the_timed_segment(sample_robots):
    robot = sample_robots[0]
    qa = robot.spec.home
    qb = qa + np.radians([40, 15, -10, 60, 25, 90])
    seg = time_segment(robot, qa, qb, 50.0)  # no TCP stretch at this limit
    length = np.linalg.norm(fk_tcp(robot, qb)[:3, 3] - fk_tcp(robot, qa)[:3, 3])
    est = ruckig_leg(robot, qa[None], qb[None], np.array([length]), 50.0)
    assert est == pytest.approx(seg.duration, rel=1e-6)
    # the cheapest pair of candidates counts
    far = qa + np.radians([170, 0, 0, 0, 0, 0])
    assert ruckig_leg(robot, np.array([qa, far]), qb[None], np.array([length]), 50.0) == pytest.approx(est)


def test_piece_lengths_follow_the_route():
    s, e = np.zeros(3), np.array([1.0, 0, 0])
    air = AirPath((np.array([0.5, 0.5, 0]),), ("via",), 2 * np.sqrt(0.5), "aco")
    np.testing.assert_allclose(piece_lengths(air, s, e), [np.sqrt(0.5)] * 2)


def _chain(robot, n=6):
    qa = robot.spec.home
    qb = qa + np.radians([80, 10, -10, 0, 20, 0])
    return [qa + (qb - qa) * k / n for k in range(n + 1)]


def test_flyby_chain_is_faster_continuous_and_keeps_limits(sample_robots):
    robot = sample_robots[0]
    qs = _chain(robot)
    limits, dwell = [2.0] * len(qs), [0.0] * len(qs)
    rest = time_program(robot, qs, limits, dwell)
    fly = time_program(robot, qs, limits, dwell, [False] + [True] * (len(qs) - 2) + [False], lambda q: 1.0)
    assert fly.end() < 0.8 * rest.end()
    segs = fly.segments[1:]
    for s0, s1 in zip(segs[:-1], segs[1:]):  # velocity continuous at every via point
        v_out = np.asarray(s0.trajectory.at_time(s0.duration)[1])
        v_in = np.asarray(s1.trajectory.at_time(0.0)[1])
        np.testing.assert_allclose(v_out, v_in, atol=1e-6)
        assert np.linalg.norm(v_in) > 0.1
        np.testing.assert_allclose(s0.at(s0.duration), s1.qa, atol=1e-9)
    for s in segs:
        assert tcp_peak_speed(robot, s.trajectory, s.duration) <= 2.0 * 1.001
        ts = np.linspace(0, s.duration, 50)
        assert np.all(np.abs([s.trajectory.at_time(t)[1] for t in ts]) <= robot.velocity * (1 + 1e-6))
    assert set(fly.clearance) == set(range(1, len(qs)))
    # ends at rest
    np.testing.assert_allclose(segs[-1].trajectory.at_time(segs[-1].duration)[1], 0.0, atol=1e-9)


def test_flyby_falls_back_to_stops_when_the_timed_motion_fails_the_check(sample_robots):
    robot = sample_robots[0]
    qs = _chain(robot)
    limits, dwell = [2.0] * len(qs), [0.0] * len(qs)
    rest = time_program(robot, qs, limits, dwell)
    refused = time_program(robot, qs, limits, dwell, [False] + [True] * (len(qs) - 2) + [False], lambda q: None)
    assert refused.end() == pytest.approx(rest.end())
    assert refused.clearance == {}


@pytest.mark.parametrize("value,ok", [(None, "ruckig"), ("paper", "paper"), ("ruckig", "ruckig"), ("fast", None)])
def test_time_model_setting(tmp_path, value, ok):
    from conftest import small_doc, write_cell
    from weldop.cell import load_cell
    from weldop.errors import InputError

    doc = small_doc()
    if value is not None:
        doc.setdefault("process", {})["time_model"] = value
    path = write_cell(tmp_path, doc)
    if ok is None:
        with pytest.raises(InputError, match="process.time_model"):
            load_cell(path)
    else:
        assert load_cell(path).process.time_model == ok


def test_crowding_windows_and_tool_reach():
    from weldop.cell.model import Primitive, Tool
    from weldop.plan.schedule import crowding, joint_windows, tool_reach
    from weldop.sequence import Problem

    wa, pa = np.array([[0.0, 2.0]]), np.array([[0.0, 0.0, 0.0]])
    wb = np.array([[1.0, 3.0], [0.0, 5.0]])
    pb = np.array([[0.1, 0.0, 0.0], [1.0, 0.0, 0.0]])
    assert crowding(wa, pa, wb, pb, 0.2) == pytest.approx(1.0)  # only the near joint, overlapping 1 s
    assert crowding(wa, pa, wb, pb, 2.0) == pytest.approx(3.0)
    assert crowding(wa, pa, wb[:0], pb[:0], 2.0) == 0.0
    p = Problem(np.array([[0.0, 1.0, 2.0], [1.0, 0.0, 4.0], [2.0, 4.0, 0.0]]), np.array([0.5, 0.6, 0.7]),
                np.zeros(3))
    np.testing.assert_allclose(joint_windows(p, np.array([1.0, 2.0, 3.0]), [2, 0, 1]),
                               [[0.7, 3.7], [5.7, 6.7], [7.7, 9.7]])
    tcp = np.eye(4)
    tcp[2, 3] = 0.25
    tool = Tool("t", tcp, 1.0, (0, 0, 0), (Primitive("box", np.eye(4), size=(0.1, 0.1, 0.1)),))
    assert tool_reach(tool) == pytest.approx(np.sqrt(0.05**2 + 0.05**2 + 0.3**2))


def test_a_route_found_the_other_way_costs_the_same_both_ways(sample_cell, sample_robots):
    """A route stored under (b, a) is walked a -> b when it prices a -> b (it was priced in
    b -> a order: sample T_ROB1 24 -> 25 cost 1.648 s against 1.530 s for 25 -> 24)."""
    from weldop.avoid.route import air_path, make_context
    from weldop.collision.arm import build_arm_collision
    from weldop.plan.costs import approach_point, cost_problem
    from weldop.plan.pipeline import candidates_of, reach
    from weldop.plan.program import seed_for

    robot = sample_robots[0]
    candidates = candidates_of(reach(sample_cell, [robot], [build_arm_collision(sample_cell, robot)]))
    ctx = make_context(sample_cell)
    ids = [24, 25, 28]
    routed = {}
    for a, b in ((25, 24), (28, 25)):  # only one direction of each pair is known
        routed[(a, b)] = air_path(ctx, approach_point(sample_cell, a), approach_point(sample_cell, b),
                                  seed_for(1, a, b))
    assert any(r.points for r in routed.values())  # at least one is a real detour
    p = cost_problem(sample_cell, robot, ctx, ids, routed, candidates)
    assert np.allclose(p.cost, p.cost.T, atol=1e-9)


def test_flyby_takes_the_quickest_candidate_that_passes_the_check(sample_robots):
    """Against brute force over the via-velocity rules and scales, and the local search
    from the quickest of them: with every candidate accepted, the chain's time is the
    quickest candidate's; with the quickest refused by the check, the first blend of its
    via velocities with the next quickest's that is quicker than that (else the next
    quickest itself); with the quickest two refused, the blend with the third's."""
    from weldop.plan.jerk import VIA_RULES, time_segment, via_velocities
    from weldop.plan.schedule import FLYBY_BLENDS, FLYBY_SCALES, _quickest_flyby, _search_states, spread

    robot = sample_robots[0]
    qs = _chain(robot)
    lims = [2.0] * (len(qs) - 1)
    rest = [time_segment(robot, qa, qb, 2.0) for qa, qb in zip(qs[:-1], qs[1:])]
    durations = [s.duration for s in rest]
    zero = [np.zeros(6) for _ in qs]

    def timed(vel, acc):
        segs = [time_segment(robot, qs[i], qs[i + 1], 2.0, vel[i], vel[i + 1], acc[i], acc[i + 1])
                for i in range(len(lims))]
        return None if any(s is None for s in segs) else sum(s.duration for s in segs)

    cands = []
    for rule in VIA_RULES:
        for scale in FLYBY_SCALES:
            vel = via_velocities(robot, qs, durations, 2.0, rule, scale)
            if (t := timed(vel, zero)) is not None:
                cands.append((t, vel, zero))
    best = min(cands, key=lambda c: c[0])
    cands += [(t, vel, acc) for t, _, vel, acc in spread(_search_states(robot, qs, lims, best[1], best[0]))]
    cands.sort(key=lambda c: c[0])
    assert len(cands) >= 3 and cands[0][0] < sum(durations)
    found, _ = _quickest_flyby(robot, qs, durations, lims, sum(durations), 1, lambda q: 1.0)
    assert sum(s.duration for s in found) == pytest.approx(cands[0][0])

    def expected(refused: int) -> float:
        partner = cands[refused]
        for share in FLYBY_BLENDS:
            t = timed(*([share * f + (1.0 - share) * p for f, p in zip(cands[0][i], partner[i])] for i in (1, 2)))
            if t is not None and t < partner[0]:
                return t
        return partner[0]

    def refusing(refused: int):
        calls = []

        def refuse(q):  # refuses the first ``refused`` candidates checked (at their first segment)
            calls.append(1)
            return None if len(calls) <= refused else 1.0
        return refuse

    for refused in (1, 2):
        refuse = refusing(refused)

        found, _ = _quickest_flyby(robot, qs, durations, lims, sum(durations), 1, refuse)
        assert sum(s.duration for s in found) == pytest.approx(expected(refused))
        assert sum(s.duration for s in found) < cands[refused][0]  # a blend is quicker here


def test_flyby_blends_with_rest_where_every_checked_candidate_is_refused(sample_robots):
    """With the first FLYBY_CHECKS candidates refused, the quickest is blended with rest
    (its via velocities scaled by FLYBY_BLENDS): a fly-by quicker than the rest-to-rest
    chain is the result, and its clearances are the check's, per piece."""
    from weldop.plan.jerk import time_segment
    from weldop.plan.schedule import FLYBY_CHECKS, _quickest_flyby

    robot = sample_robots[0]
    qa = robot.spec.home
    qb = qa + np.radians([80, 10, -10, 0, 20, 0])
    qs = [qa + (qb - qa) * k / 6 for k in range(7)]
    lims = [2.0] * 6
    durations = [time_segment(robot, a, b, 2.0).duration for a, b in zip(qs[:-1], qs[1:])]
    calls = []

    def refuse(q):
        calls.append(1)
        return None if len(calls) <= FLYBY_CHECKS else 0.5

    segs, clear = _quickest_flyby(robot, qs, durations, lims, sum(durations), 1, refuse)
    assert len(calls) == FLYBY_CHECKS + len(segs)  # each refused at its first piece, then one blend
    assert sorted(clear) == list(range(1, 7)) and set(clear.values()) == {0.5}
    total = sum(s.duration for s in segs)
    assert total < sum(durations)
    vias = [s.inputs[4] for s in segs[:-1]]  # each piece's end velocity but the last: the via velocities
    assert all(np.max(np.abs(v)) > 0 for v in vias)  # a fly-by, not the stops


def test_flyby_never_carries_an_axis_past_its_limit(sample_robots):
    """Random chains with a via point 0.1 deg inside a joint limit: the fly-by chosen stays
    within the limits, sampled every 2 ms (five times finer than the planner samples),
    to 1e-4 rad (before the limit check, 16 of 60 such chains went up to 2.7 deg past; 12
    chains here, as each costs the planner's whole fly-by search, about 0.4 s)."""
    from weldop.plan.jerk import sample_positions, time_segment
    from weldop.plan.schedule import _quickest_flyby

    robot = sample_robots[0]
    rng = np.random.default_rng(0)
    flew = 0
    for _ in range(12):
        qs = [robot.spec.home.copy()]
        axis = rng.integers(0, 3)
        for _ in range(3):
            qs.append(np.clip(qs[-1] + rng.normal(0, 0.25, 6), robot.lower, robot.upper))
        qs[2][axis] = robot.upper[axis] - 0.002
        qs.append(robot.spec.home.copy())
        rest = [time_segment(robot, a, b, 2.0) for a, b in zip(qs[:-1], qs[1:])]
        durations = [s.duration for s in rest]
        found = _quickest_flyby(robot, qs, durations, [2.0] * 4, sum(durations), 1, lambda q: 1.0)
        if found is None:
            continue
        flew += 1
        pos = np.array([p for s in found[0] for p in sample_positions(s, 0.002)])
        assert np.all(pos <= robot.upper + 1e-4) and np.all(pos >= robot.lower - 1e-4)
    assert flew >= 9


def test_the_cost_matrix_is_each_legs_own_estimate_both_ways(sample_cell, sample_robots):
    """Every leg of a cost matrix (straight legs timed a row at a time, each once for both
    directions) against ``ruckig_leg`` of that leg alone, to the bit; a straight leg and
    its way back cost the same float, a routed one the same to rounding."""
    from weldop.avoid.route import air_path, make_context
    from weldop.collision.arm import build_arm_collision
    from weldop.plan.costs import approach_point, cost_problem, piece_lengths, ruckig_leg
    from weldop.plan.pipeline import candidates_of, reach

    robot = sample_robots[0]
    candidates = candidates_of(reach(sample_cell, [robot], [build_arm_collision(sample_cell, robot)]))
    ids = [j.id for j in sample_cell.joints if candidates[(robot.task, j.id)]][:12]
    ctx = make_context(sample_cell)
    p = cost_problem(sample_cell, robot, ctx, ids, {}, candidates)
    pts = {j: approach_point(sample_cell, j) for j in ids}
    qs = {j: np.array([c.approach_q for c in candidates[(robot.task, j)]]) for j in ids}
    methods = {}
    for i, a in enumerate(ids):
        for k, b in enumerate(ids):
            if i != k:
                air = air_path(ctx, pts[a], pts[b], None)
                methods[(i, k)] = air.method
                speed = sample_cell.process.tcp_speed
                want = ruckig_leg(robot, qs[a], qs[b], piece_lengths(air, pts[a], pts[b]), speed)
                assert p.cost[i, k] == want, (a, b, air.method)
    straight = [ik for ik, m in methods.items() if m == "straight"]
    assert straight and len(straight) < len(methods)  # straight legs and routed ones
    assert all(p.cost[i, k] == p.cost[k, i] for i, k in straight)  # the same float both ways
    np.testing.assert_allclose(p.cost, p.cost.T, rtol=1e-12)  # a route's pieces summed the other way round


def test_the_straight_legs_kernel_gives_numpys_closed_form_to_the_bit():
    """The cost matrix's straight legs: the kernel's shortlist, timed by numpy, equals the
    numpy closed form over every candidate pair (bit for bit, so plans do not change)."""
    from weldop.plan.costs import quickest_pairs
    from weldop.plan.jerk import rest_to_rest_time

    rng = np.random.default_rng(0)
    v, a, j = np.radians([150, 150, 150, 360, 360, 450.0]), np.radians([600, 600, 600, 1500, 1500, 2000.0]), \
        np.radians([3000, 3000, 3000, 8000, 8000, 10000.0])
    for scale in (1e-4, 1e-3, 0.05, 0.5, 1.0):  # every branch: jerk-, acceleration- and velocity-limited
        big = rng.uniform(-3, 3, (30, 8, 6)) * scale
        big[:, 5:] = big[:, :1]  # padded as the cost matrix pads (the first candidate repeated)
        ks = np.array([k for k in range(30) if k != 3], dtype=np.int64)
        dq = big[ks][:, None, :, :] - big[3][None, :, None, :]
        expected = rest_to_rest_time(dq, v, a, j).min(axis=(1, 2))
        near = np.argwhere(quickest_pairs(big, 3, ks, v, a, j))
        got = np.full(len(ks), np.inf)
        np.minimum.at(got, near[:, 0], rest_to_rest_time(big[ks[near[:, 0]], near[:, 2]] - big[3, near[:, 1]], v, a, j))
        assert np.array_equal(got, expected)
        assert len(near) < 3 * len(ks)  # a shortlist, not every pair


def test_the_via_state_search_is_quicker_on_a_small_detour_and_keeps_the_limits(sample_robots):
    """A via point a few degrees off the straight joint move: the rules' velocities come
    from each axis' own pieces at zero acceleration, the search moves the velocity and the
    acceleration of one axis at a time. Every improvement it returns is quicker than the
    one before, its velocities and accelerations within the axis limits, the TCP at the
    via point at most 0.9 x the TCP limit, and the pieces meet in that state; on these
    chains it gains 5.1-16.3 %, mean 12.6 % (the velocities alone at zero acceleration,
    as the search did before: 3.0-9.6 %, mean 6.4 %)."""
    from weldop.plan.jerk import VIA_RULES, via_velocities
    from weldop.plan.schedule import FLYBY_SCALES, _search_states

    robot = sample_robots[0]
    a_max = np.asarray(robot.spec.accel_limits)
    rng = np.random.default_rng(2)
    gains = []
    for _ in range(5):
        qa = robot.spec.home + rng.uniform(-0.4, 0.4, 6)
        qb = qa + rng.uniform(-0.8, 0.8, 6)
        off = rng.normal(size=6)
        qs = [qa, 0.5 * (qa + qb) + 0.05 * robot.velocity * off / np.max(np.abs(off)), qb]
        lims = [2.0, 2.0]
        durations = [time_segment(robot, a, b, 2.0).duration for a, b in zip(qs[:-1], qs[1:])]
        start = None
        for rule in VIA_RULES:
            for scale in FLYBY_SCALES:
                vel = via_velocities(robot, qs, durations, 2.0, rule, scale)
                segs = [time_segment(robot, qs[i], qs[i + 1], 2.0, vel[i], vel[i + 1]) for i in range(2)]
                if all(sg is not None for sg in segs) and (start is None or sum(sg.duration for sg in segs) < start[0]):
                    start = (sum(sg.duration for sg in segs), vel)
        found = _search_states(robot, qs, lims, start[1], start[0])
        last = start[0]
        for total, segs, vel, acc in found:
            assert total < last and total == pytest.approx(sum(sg.duration for sg in segs))
            last = total
            assert np.all(np.abs(vel[1]) <= robot.velocity * (1 + 1e-12)) and np.all(np.abs(acc[1]) <= a_max)
            for end in (0, 2):
                np.testing.assert_array_equal(vel[end], 0.0)
                np.testing.assert_array_equal(acc[end], 0.0)
            h = 1e-4
            tcp = np.linalg.norm(fk_tcp(robot, qs[1] + h * vel[1])[:3, 3] - fk_tcp(robot, qs[1])[:3, 3]) / h
            assert tcp <= 0.9 * 2.0 * (1 + 1e-6)
            _, v_in, a_in = segs[0].trajectory.at_time(segs[0].duration)
            _, v_out, a_out = segs[1].trajectory.at_time(0.0)
            np.testing.assert_allclose([v_in, v_out], [vel[1], vel[1]], atol=1e-9)
            np.testing.assert_allclose([a_in, a_out], [acc[1], acc[1]], atol=1e-9)
        again = _search_states(robot, qs, lims, start[1], start[0])
        assert [t for t, *_ in again] == [t for t, *_ in found]  # seeded
        gains.append(1.0 - last / start[0])
    assert min(gains) >= 0.045 and np.mean(gains) >= 0.11, gains


def test_a_segments_position_range_is_that_of_its_samples(sample_robots):
    """Random fly-by pieces (boundary velocities and accelerations within the limits):
    the exact range of every axis (``Segment.position_range``, from the constant-jerk
    phases) holds every position sampled every 0.1 ms and is reached by them to 1e-6 rad,
    where a turn inside a phase carries an axis beyond both ends."""
    robot = sample_robots[0]
    v_max, a_max = robot.velocity, np.asarray(robot.spec.accel_limits)
    rng = np.random.default_rng(4)
    beyond = 0
    for _ in range(40):
        qa = robot.spec.home + rng.uniform(-0.5, 0.5, 6)
        qb = qa + rng.uniform(-0.3, 0.3, 6)
        va, vb = (rng.uniform(-0.6, 0.6, 6) * v_max for _ in range(2))
        aa, ab = (rng.uniform(-0.6, 0.6, 6) * a_max for _ in range(2))
        seg = time_segment(robot, qa, qb, 50.0, va, vb, aa, ab)
        if seg is None:
            continue
        ts = np.linspace(0.0, seg.duration, max(2, int(seg.duration / 1e-4)))
        pos = np.array([seg.trajectory.at_time(t)[0] for t in ts])
        lo, hi = seg.position_range
        assert np.all(seg.peak_velocity <= v_max * (1.0 + 1e-9))  # Ruckig's braking beyond the limit refused
        assert np.all(pos >= lo - 1e-12) and np.all(pos <= hi + 1e-12)
        np.testing.assert_allclose(pos.min(0), lo, atol=1e-6)
        np.testing.assert_allclose(pos.max(0), hi, atol=1e-6)
        beyond += int(np.any(hi > np.maximum(qa, qb) + 1e-4) or np.any(lo < np.minimum(qa, qb) - 1e-4))
    assert beyond >= 20


def test_ruckig_duration_never_exceeds_the_tcp_limited_time(sample_robots):
    """The early rejection of fly-by candidates is exact: Ruckig's duration without the
    TCP limit is at most ``time_segment``'s, and equal where the TCP keeps its limit."""
    from weldop.plan.jerk import ruckig_duration

    robot = sample_robots[0]
    rng = np.random.default_rng(4)
    stretched = 0
    for _ in range(40):
        qa = robot.spec.home + rng.uniform(-0.5, 0.5, 6)
        qb = qa + rng.uniform(-0.6, 0.6, 6)
        vb = 0.3 * robot.velocity * rng.uniform(-1, 1, 6)
        for limit in (0.3, 5.0):
            seg = time_segment(robot, qa, qb, limit, np.zeros(6), vb)
            raw = ruckig_duration(robot, qa, qb, np.zeros(6), vb)
            if seg is None:
                continue
            assert raw <= seg.duration + 1e-12
            if limit == 5.0:
                assert raw == seg.duration
            stretched += raw < seg.duration - 1e-6
    assert stretched >= 10


def test_spread_keeps_the_last_improvement_and_evenly_before_it():
    from weldop.plan.schedule import spread

    assert spread(list(range(10)), 4) == [2, 4, 7, 9]
    assert spread([5, 6], 4) == [5, 6]
    assert spread([], 4) == []
    assert spread(list(range(3)), 1) == [2]


def test_a_fly_by_state_that_carries_an_axis_past_its_speed_limit_is_refused(sample_robots):
    """Leaving at axis 1's speed limit while still accelerating: Ruckig would brake from
    beyond the limit (a pre-trajectory), so the piece cannot be flown and ``time_segment``
    says so (None); decelerating from the same speed is a fly-by within the limits."""
    robot = sample_robots[0]
    qa = robot.spec.home
    qb = qa + np.radians([40.0, 5.0, 5.0, 0.0, 0.0, 0.0])
    va = np.zeros(6)
    va[0] = robot.velocity[0]
    aa = np.zeros(6)
    aa[0] = 0.5 * robot.spec.accel_limits[0]
    assert time_segment(robot, qa, qb, 50.0, va, np.zeros(6), aa) is None
    seg = time_segment(robot, qa, qb, 50.0, va, np.zeros(6), -aa)
    assert seg is not None and np.all(seg.peak_velocity <= robot.velocity * (1.0 + 1e-9))
