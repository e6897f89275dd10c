"""Interlocks that hold at any timing: unit conflicts against brute-force coal distances,
the rendezvous programme against exhaustive search, and a plan that keeps the margin
when one robot runs at another speed."""

import itertools
import math

import numpy as np
import pytest

from weldop.collision.arm import build_arm_collision
from weldop.errors import InputError
from weldop.collision.pair import PairDistance, any_timing_minimum, sweep
from weldop.plan import interlock
from weldop.plan.interlock import (Conflicts, find_conflicts, plan_syncs, schedule_syncs, side_by_side_blocks,
                                   unit_bounds, unit_keys, unit_labels, unit_samples, write_interlocks)
from weldop.plan.jerk import Segment, time_segment
from weldop.plan.schedule import Timeline, apply_syncs, clock_clearance

MARGIN = 0.01
D = np.radians
HOME = D([0, -30, 0, 0, 60, 0])
MID = D([0, 40, -20, 0, 40, 0])  # both robots here: their tools overlap
NEAR = D([0, 20, -20, 0, 40, 0])  # both here: tools 84 mm apart
AWAY = D([60, 10, 0, 0, 40, 0])


@pytest.fixture(scope="module")
def pair(sample_cell, sample_robots):
    return PairDistance(*[build_arm_collision(sample_cell, r) for r in sample_robots])


def program(robot, targets, dwell=0.2):
    """A timeline and step kinds: from home to each target (a weld: approach, weld and
    retract, all at the target for this test), then home."""
    qs, kinds = [HOME], ["home"]
    for q in targets:
        qs += [q, q, q]
        kinds += ["approach", "weld", "retract"]
    qs.append(HOME)
    kinds.append("home")
    segs = [Segment(HOME, HOME, 0.0, None)] + [time_segment(robot, a, b, 10.0) for a, b in zip(qs[:-1], qs[1:])]
    dwells = [dwell if k == "weld" else 0.0 for k in kinds]
    return Timeline(segs, dwells, [0.0] * len(qs)), kinds


def test_unit_bounds_cut_after_every_approach_point_and_retract():
    kinds = ["home", "via", "approach", "weld", "retract", "approach", "weld", "retract", "via", "home"]
    assert unit_bounds(kinds) == [1, 3, 5, 6, 8, 10]
    assert unit_bounds(["home", "home"]) == [1, 2]


def test_unit_conflicts_match_brute_force_distances(pair, sample_robots, monkeypatch):
    # small moves around the place where the two tools meet, some pairs just clear, some not
    ta = [NEAR + D([0, 4, 0, 0, 0, 0]), NEAR + D([0, 10, 0, 0, 0, 0]), NEAR + D([0, 14, 0, 0, 0, 0])]
    tb = [NEAR + D([0, -4, 0, 0, 0, 0]), NEAR + D([0, 6, 0, 0, 0, 0]), NEAR + D([0, 12, 0, 0, 0, 0])]
    sweeps, samples = [], []
    for side, (robot, targets) in enumerate(zip(sample_robots, (ta, tb))):
        tl, kinds = program(robot, targets)
        # start each unit near the conflict zone (the moves from and to home are long)
        tl.segments[1] = time_segment(robot, targets[0], targets[0], 10.0)
        tl.segments[-1] = time_segment(robot, targets[-1], targets[-1], 10.0)
        qs = unit_samples(robot, tl, unit_bounds(kinds))
        samples.append(qs)
        sweeps.append(sweep(pair, side, qs))
    conf = find_conflicts(pair, sweeps[0], sweeps[1], MARGIN)
    brute = np.zeros_like(conf.units)
    for i, j in itertools.product(range(len(samples[0])), range(len(samples[1]))):
        brute[i, j] = min(pair.distance(qa, qb, MARGIN)[0] for qa in samples[0][i] for qb in samples[1][j]) < MARGIN
    assert brute.any() and not brute.all()  # the case tests both answers
    np.testing.assert_array_equal(conf.units, brute)
    for d, part_a, part_b in conf.example.values():
        assert d < MARGIN and part_a and part_b
    # with a memo: the same answers; asked again, none is looked for again
    keys, memo = (unit_keys(samples[0]), unit_keys(samples[1])), {}
    first = find_conflicts(pair, sweeps[0], sweeps[1], MARGIN, keys, memo)
    calls = []
    monkeypatch.setattr(interlock, "first_close_pair", lambda *a: calls.append(a))
    again = find_conflicts(pair, sweeps[0], sweeps[1], MARGIN, keys, memo)
    assert memo and not calls
    for c in (first, again):
        for name in ("units", "stand_a", "stand_b"):
            np.testing.assert_array_equal(getattr(c, name), getattr(conf, name))


def test_side_by_side_blocks_between_rendezvous():
    bounds = [[1, 3, 5, 8], [1, 4, 6]]  # a: 3 units, b: 2 units
    assert side_by_side_blocks(bounds, []) == [([0, 1, 2], [0, 1])]
    # a waits before its step 5 (unit 2) for b's step 4 (unit 1); b waits at its end for a's end
    assert side_by_side_blocks(bounds, [(5, 4), (8, 6)]) == [([0, 1], [0]), ([2], [1]), ([-4], [-3])]


def test_any_timing_minimum_matches_brute_force(pair, sample_robots):
    """Branch and bound against every pair of samples that can meet, standing poses included."""
    ta = [NEAR + D([0, 4, 0, 0, 0, 0]), NEAR + D([0, 14, 0, 0, 0, 0])]
    tb = [NEAR + D([0, -4, 0, 0, 0, 0]), NEAR + D([0, 12, 0, 0, 0, 0])]
    sweeps, samples, bounds = [], [], []
    for side, (robot, targets) in enumerate(zip(sample_robots, (ta, tb))):
        tl, kinds = program(robot, targets)
        tl.segments[1] = time_segment(robot, targets[0], targets[0], 10.0)
        tl.segments[-1] = time_segment(robot, targets[-1], targets[-1], 10.0)
        bounds.append(unit_bounds(kinds))
        samples.append(unit_samples(robot, tl, bounds[-1]))
        sweeps.append(sweep(pair, side, samples[-1]))
    for syncs in ([], [(bounds[0][2], bounds[1][1])], [(bounds[0][1], bounds[1][3])]):
        blocks = side_by_side_blocks(bounds, syncs)
        got, part_a, part_b = any_timing_minimum(pair, sweeps[0], sweeps[1], blocks)

        def configs(side, units):
            qs = samples[side]
            return [q for u in units for q in (qs[u] if u >= 0 else [qs[-1 - u][0] if -1 - u < len(qs)
                                                                     else qs[-1][-1]])]
        # every part pair whose bounding spheres come within the figure (+10 mm) is computed exactly
        cutoff = max(got, 0.0) + 0.01
        brute = min(pair.distance(qa, qb, cutoff)[0] for ua, ub in blocks
                    for qa in configs(0, ua) for qb in configs(1, ub))
        assert got == pytest.approx(brute, abs=1e-9) and part_a and part_b


def _exhaustive(conf: Conflicts, ta, tb):
    """The earliest end over every chain of rendezvous (i, j) from (0, 0) to (Ua, Ub)."""
    ua, ub = conf.units.shape

    def free(i, j, i2, j2):
        if i2 > i and j2 > j:
            return not conf.units[i:i2, j:j2].any()
        if i2 == i:
            return not conf.stand_a[i, j:j2].any()
        return not conf.stand_b[i:i2, j].any()

    best = math.inf

    def walk(i, j, t):
        nonlocal best
        if (i, j) == (ua, ub):
            best = min(best, t)
            return
        for i2 in range(i, ua + 1):
            for j2 in range(j, ub + 1):
                if (i2, j2) != (i, j) and free(i, j, i2, j2):
                    walk(i2, j2, t + max(sum(ta[i:i2]), sum(tb[j:j2])))

    walk(0, 0, 0.0)
    return best


def _still_units(times):
    """A timeline whose units (one retract each) take the given times (s)."""
    q = np.zeros(6)
    segs, dwell, kinds = [Segment(q, q, 0.0, None)], [0.0], ["home"]
    for t in times:
        segs.append(Segment(q, q, t, None))
        dwell.append(0.0)
        kinds.append("retract")
    return Timeline(segs, dwell, [0.0] * len(segs)), kinds


def test_rendezvous_programme_is_optimal_and_is_what_the_controller_runs():
    rng = np.random.default_rng(5)
    for _ in range(40):
        ua, ub = rng.integers(1, 5, size=2)
        units = rng.random((ua, ub)) < 0.35
        stand_a = rng.random((ua + 1, ub)) < 0.3
        stand_b = rng.random((ua, ub + 1)) < 0.3
        conf = Conflicts(units, stand_a, stand_b, {})
        ta, tb = rng.uniform(0.5, 3.0, ua), rng.uniform(0.5, 3.0, ub)
        syncs = schedule_syncs(conf, ta, tb)
        best = _exhaustive(conf, ta, tb)
        if syncs is None:
            assert best == math.inf
            continue
        # the controller's clock with these rendezvous ends at the optimum
        a, ka = _still_units(ta)
        b, kb = _still_units(tb)
        bounds = unit_bounds(ka), unit_bounds(kb)
        apply_syncs(a, b, [(bounds[0][i], bounds[1][j]) for i, j in syncs])
        assert max(a.end(), b.end()) == pytest.approx(best, abs=1e-4)


def _plain_programme(conf: Conflicts, ta, tb, sync_cost, allowed):
    """The rendezvous programme as first written: every block from every rendezvous
    looked at (numpy over the blocks of each rendezvous), ties to the first in the order
    both-run (rows, then columns), a stands, b stands; the chain of rendezvous from (0, 0)."""
    ua, ub = conf.units.shape
    pa, pb = np.concatenate([[0.0], np.cumsum(ta)]), np.concatenate([[0.0], np.cumsum(tb)])
    f = np.full((ua + 1, ub + 1), np.inf)
    nxt = {}
    f[ua, ub] = 0.0
    for i in range(ua, -1, -1):
        for j in range(ub, -1, -1):
            if (i, j) == (ua, ub):
                continue
            best, at = math.inf, (-1, -1)
            if i < ua and j < ub:  # block (i..i2-1, j..j2-1) free: no conflict in its rectangle
                hit = np.cumsum(np.cumsum(conf.units[i:, j:], axis=0), axis=1) > 0
                c = (np.maximum((pa[i + 1:] - pa[i])[:, None], (pb[j + 1:] - pb[j])[None, :])
                     + f[i + 1:, j + 1:] + sync_cost)
                c = np.where(hit, np.inf, c)
                k = int(np.argmin(c))  # the first least in row-major order
                if c.flat[k] < best:
                    best, at = float(c.flat[k]), (i + 1 + k // c.shape[1], j + 1 + k % c.shape[1])
            for j2 in range(j + 1, ub + 1):
                if conf.stand_a[i, j2 - 1]:
                    break
                if (c := pb[j2] - pb[j] + f[i, j2] + sync_cost) < best:
                    best, at = c, (i, j2)
            for i2 in range(i + 1, ua + 1):
                if conf.stand_b[i2 - 1, j]:
                    break
                if (c := pa[i2] - pa[i] + f[i2, j] + sync_cost) < best:
                    best, at = c, (i2, j)
            f[i, j] = best if allowed[i, j] or (i, j) == (0, 0) else math.inf
            nxt[(i, j)] = at
    if not math.isfinite(f[0, 0]):
        return None
    out, state = [], (0, 0)
    while state != (ua, ub):
        state = nxt[state]
        if state != (ua, ub):
            out.append(state)
    return out


def test_rendezvous_programme_skips_only_blocks_that_cannot_win():
    """The programme's pruned search (bounds from the finished rows' minima, largest
    blocks first) chooses the same rendezvous as looking at every block, ties included
    (times on a 0.1 s grid), on larger instances than the exhaustive search can take."""
    rng = np.random.default_rng(11)
    for k in range(9):
        ua, ub = rng.integers(20, 60, size=2)
        dense = (0.02, 0.06, 0.2)[k % 3]
        conf = Conflicts(rng.random((ua, ub)) < dense, rng.random((ua + 1, ub)) < 2 * dense,
                         rng.random((ua, ub + 1)) < 2 * dense, {})
        ta, tb = rng.integers(1, 20, ua) * 0.1, rng.integers(1, 20, ub) * 0.1
        allowed = rng.random((ua + 1, ub + 1)) > 0.05
        sync = (0.0, 0.05, 0.5)[k % 3]
        assert schedule_syncs(conf, ta, tb, sync, allowed) == _plain_programme(conf, ta, tb, sync, allowed), k


class Slower:
    """A segment run ``factor`` times slower (a speed override on one robot)."""

    def __init__(self, seg, factor):
        self.seg, self.factor = seg, factor
        self.qa, self.qb, self.duration = seg.qa, seg.qb, seg.duration * factor

    def at(self, t):
        return self.seg.at(t / self.factor)

    @property
    def peak_velocity(self):
        return self.seg.peak_velocity / self.factor


def test_interlocks_keep_the_margin_at_any_speed(pair, sample_robots):
    # both robots go to the middle first: on the nominal clock they would collide
    (a, kinds_a), (b, kinds_b) = program(sample_robots[0], [MID, AWAY]), program(sample_robots[1], [MID, AWAY])
    assert clock_clearance(a, b, pair, MARGIN) < MARGIN
    steps = [[(k, None) for k in kinds] for kinds in (kinds_a, kinds_b)]
    found = plan_syncs([a, b], steps, pair.arms, MARGIN, ["T_ROB1", "T_ROB2"], "cell.yaml")
    names = write_interlocks([a, b], found.meets)
    assert names and found.clock_clearance >= MARGIN
    flat = [n for v in a.interlocks.values() for n in v] + [n for v in b.interlocks.values() for n in v]
    assert sorted(flat) == sorted(names * 2)  # each interlock in both programs
    at_a = {n: k for k, v in a.interlocks.items() for n in v}
    at_b = {n: k for k, v in b.interlocks.items() for n in v}
    syncs = [(at_a[n], at_b[n]) for n in names]
    # the same rendezvous with either robot at a quarter, half or double speed
    for factor, slow in itertools.product((0.5, 2.0, 4.0), (0, 1)):
        tls = [a, b]
        tl = tls[slow]
        tls[slow] = Timeline([Slower(s, factor) for s in tl.segments], [d * factor for d in tl.dwell],
                             [0.0] * len(tl.segments))
        apply_syncs(tls[0], tls[1], syncs)
        assert clock_clearance(tls[0], tls[1], pair, MARGIN) >= MARGIN, (factor, slow)


def test_robots_that_cannot_be_kept_apart_are_refused_naming_the_joints(pair, sample_robots):
    # both robots start in the middle: whoever waits, the other runs into it
    (a, kinds_a), (b, kinds_b) = program(sample_robots[0], [MID, AWAY]), program(sample_robots[1], [MID, AWAY])
    for tl in (a, b):
        tl.segments[0] = Segment(MID, MID, 0.0, None)
        tl.segments[1] = Segment(MID, MID, 0.0, None)
        tl.segments[-1] = time_segment(sample_robots[0], AWAY, MID, 10.0)
    steps = [[(k, j) for k, j in zip(kinds, [None, 7, 7, 7, 8, 8, 8, None])] for kinds in (kinds_a, kinds_b)]
    assert unit_labels(kinds_a, [j for _, j in steps[0]]) == ["move to joint 7", "weld at joint 7",
                                                               "move to joint 8", "weld at joint 8", "move home"]
    with pytest.raises(InputError) as err:
        plan_syncs([a, b], steps, pair.arms, MARGIN, ["T_ROB1", "T_ROB2"], "cell.yaml")
    assert "cannot be kept apart" in str(err.value) and "T_ROB1's move to joint 7" in str(err.value)


def test_a_plan_whose_interlocks_leave_a_timing_too_close_is_refused(pair, sample_robots, monkeypatch):
    """The any-timing clearance is the last word: below the margin, no plan is written
    (the conflicts rule it out; this stands in for a fault that let one through)."""
    import weldop.plan.interlock as interlock

    (a, kinds_a), (b, kinds_b) = program(sample_robots[0], [MID, AWAY]), program(sample_robots[1], [MID, AWAY])
    steps = [[(k, None) for k in kinds] for kinds in (kinds_a, kinds_b)]
    monkeypatch.setattr(interlock, "any_timing_minimum", lambda *args: (0.004, "tool_0", "tool_0"))
    with pytest.raises(InputError) as err:
        plan_syncs([a, b], steps, pair.arms, MARGIN, ["T_ROB1", "T_ROB2"], "cell.yaml")
    assert err.value.key == "robots"
    assert "T_ROB1 and T_ROB2 can come 4.0 mm close at a timing the interlocks allow (margin 10 mm)" in str(err.value)


@pytest.mark.slow
def test_both_directions_of_the_second_robot_are_coordinated_and_the_better_kept(tmp_path):
    import re

    from weldop.bench.cells import write_synthetic_cell
    from weldop.cell import load_cell
    from weldop.kinematics import load_robot
    from weldop.plan.pipeline import plan_cell

    # 12 joints scattered near the centre line: the robots meet either way round
    cell = load_cell(write_synthetic_cell(tmp_path, 12, 1))
    plan = plan_cell(cell, [load_robot(r) for r in cell.robots])
    rec = [t for t in plan.assignment_trace if "directions coordinated" in t.get("rule", "")]
    assert len(rec) == 1
    ends = [float(x) for x in re.findall(r"plan end ([0-9.]+) s", rec[0]["rule"])] + \
        [float(x) for x in re.findall(r", ([0-9.]+) s the other way", rec[0]["rule"])]
    assert len(ends) == 2 and abs(ends[0] - ends[1]) > 0.1  # the two directions differ on this cell
    assert plan.makespan == pytest.approx(min(ends), abs=1e-3)
    assert rec[0]["kept"] == (ends[1] < ends[0])
    assert plan.interlocks and plan.robot_clearance >= cell.process.clearance_margin


def test_the_clock_check_catches_what_too_coarse_sweeps_miss(pair, sample_robots):
    # robot a swings across where robot b stands welding; the crossing lies between
    # the samples of a sweep sampled only at the start, middle and end of each motion
    qa, qb, stand = D([60, 30, -20, 0, 40, 0]), D([-25, 30, -20, 0, 40, 0]), D([0, 25, -20, 0, 40, 0])

    def plan(options=None):
        (a, ka), (b, kb) = program(sample_robots[0], [qa, qb]), program(sample_robots[1], [stand], dwell=6.0)
        steps = [[(k, None) for k in ka], [(k, None) for k in kb]]
        return interlock.plan_syncs([a, b], steps, pair.arms, MARGIN, ["T_ROB1", "T_ROB2"], "cell.yaml",
                                    options or interlock.InterlockOptions())

    found = plan()
    assert found.meets and found.clock_clearance >= MARGIN and found.any_timing_clearance >= MARGIN
    with pytest.raises(InputError):  # never a plan whose clock comes closer than the margin
        plan(interlock.InterlockOptions(sweep_joint_step=100.0, sweep_tcp_step=100.0))


def test_robot_clearance_is_the_exact_minimum_on_the_clock(pair, sample_robots):
    from weldop.plan.schedule import DT, clock_minimum

    (a, _), (b, _) = program(sample_robots[0], [NEAR, AWAY]), program(sample_robots[1], [AWAY, NEAR])
    got = clock_minimum(a, b, pair)
    horizon = max(a.end(), b.end())
    brute = min(pair.distance(a.state(k * DT)[0], b.state(k * DT)[0], math.inf)[0]
                for k in range(int(horizon / DT) + 2))  # every pair exact at every 10 ms
    assert got == pytest.approx(brute, abs=1e-5)


def test_a_refusal_names_what_blocks_each_robot_running_while_the_other_stands_at_home():
    """Where neither robot can run its whole programme while the other stands at home,
    the message names, for each order, the first unit that comes too near the standing
    robot: b at home against a's units first (b's start), then a at home (its end)
    against b's; and the other way round."""
    from weldop.plan.interlock import Conflicts, sequential_blocks

    units = np.zeros((3, 2), dtype=bool)
    stand_a = np.zeros((4, 2), dtype=bool)  # a standing at the start of its unit i (3: at its end) vs b's unit j
    stand_b = np.zeros((3, 3), dtype=bool)  # a's unit i vs b standing at the start of its unit j (2: its end)
    stand_b[1, 0] = True  # a's second unit comes near b at home (b's start)
    stand_a[0, 1] = True  # b's second unit comes near a at home (a's start)
    labels_a, labels_b = ["move to joint 1", "weld at joint 1", "move home"], ["move to joint 7", "move home"]
    text = sequential_blocks(Conflicts(units, stand_a, stand_b, {}), "T_ROB1", "T_ROB2", labels_a, labels_b)
    assert text == ("T_ROB1 first: T_ROB2 standing at home and T_ROB1's weld at joint 1; "
                    "T_ROB2 first: T_ROB1 standing at home and T_ROB2's move home")
    stand_b[1, 0] = False
    stand_a[3, 0] = True  # a back home (its end) is in the way of b's first unit
    text = sequential_blocks(Conflicts(units, stand_a, stand_b, {}), "T_ROB1", "T_ROB2", labels_a, labels_b)
    assert text.startswith("T_ROB1 first: T_ROB1 standing at home and T_ROB2's move to joint 7; T_ROB2 first: ")


def test_peak_joint_velocity_is_the_largest_sampled_one(sample_robots):
    """Rest-to-rest, stretched (minimum duration) and fly-by moves: the exact peak from
    Ruckig's profiles is never below the velocity at 20 001 samples, and at most 1e-6
    rad/s above it."""
    robot = sample_robots[0]
    rng = np.random.default_rng(5)
    for k in range(24):
        qa, qb = HOME + rng.uniform(-1.0, 1.0, 6), HOME + rng.uniform(-1.0, 1.0, 6)
        va = rng.uniform(-0.5, 0.5, 6) * robot.velocity if k % 3 == 1 else np.zeros(6)
        seg = time_segment(robot, qa, qb, 0.4 if k % 3 == 2 else 10.0, va)
        if seg is None:
            continue
        vel = np.array([seg.trajectory.at_time(t)[1] for t in np.linspace(0.0, seg.duration, 20001)])
        peak = np.abs(vel).max(axis=0)
        assert np.all(seg.peak_velocity >= peak - 1e-12) and np.all(seg.peak_velocity <= peak + 1e-6), k
    assert not Segment(HOME, HOME, 0.0, None).peak_velocity.any()


def test_no_arm_point_outruns_the_clock_walks_speed_bound(pair, sample_robots):
    """The walk skips time on the bound peak joint velocity @ reach (m/s): no corner of
    a collision part's box (points of the arm, tool included, as far out as the reach
    counts) moves faster between 2 ms samples of a move."""
    from weldop.collision.arm import reach_per_axis
    from weldop.plan.schedule import _arm_speeds

    (tl, _), arm = program(sample_robots[0], [MID, AWAY]), pair.arms[0]
    speeds = _arm_speeds(tl, reach_per_axis(arm))[1][0::2]
    corners = []
    for k in range(len(arm.robot_names)):
        box = arm.gmodel.geometryObjects[k].geometry.aabb_local
        lo, hi = np.array(box.min_), np.array(box.max_)
        corners.append(np.array(list(itertools.product(*zip(lo, hi)))))
    moved = 0
    for seg, bound in zip(tl.segments, speeds):
        if seg.duration <= 0.0:
            continue
        placed = [pair.placements(0, seg.at(t)) for t in np.arange(0.0, seg.duration, 0.002)]
        pts = np.array([np.vstack([c @ p.rotation.T + p.translation for p, c in zip(ps, corners)]) for ps in placed])
        fastest = np.max(np.linalg.norm(np.diff(pts, axis=0), axis=2)) / 0.002
        assert fastest <= bound, (fastest, bound)
        moved += fastest > 0.5
    assert moved >= 2  # real moves, not standing ones


def test_closing_time_against_a_brute_force_integral():
    """The first time two robots' piecewise-constant speed bounds may have closed a gap,
    against integrating them on a 0.1 ms grid."""
    from weldop.plan.schedule import _closing_time

    rng = np.random.default_rng(3)
    for _ in range(40):
        speeds = []
        for _ in range(2):
            cuts = np.cumsum(rng.choice([0.0, 0.05, 0.3], size=8)).tolist()
            speeds.append((cuts, [float(rng.uniform(0.0, 5.0)) if i % 2 == 0 else 0.0 for i in range(len(cuts))]))
        t, gap = float(rng.uniform(0.0, 1.0)), float(rng.uniform(0.01, 1.0))
        grid = np.arange(t, 3.0, 1e-4)
        rate = sum(np.array([sp[i] if i >= 0 else 0.0 for i in np.searchsorted(cuts, grid, side="right") - 1])
                   for cuts, sp in speeds)
        closed = np.cumsum(rate) * 1e-4
        got = _closing_time(speeds, t, gap)
        if closed[-1] < gap:
            assert got == math.inf
        else:
            assert got == pytest.approx(grid[np.argmax(closed >= gap)], abs=2e-4)
