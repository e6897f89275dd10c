"""Rendezvous of 3 and 4 robots: on random conflict patterns, every interleaving the
rendezvous allow (an exhaustive search of the station's states) is free of deadlock and
never runs two conflicting units side by side, nor one beside a robot standing where it
conflicts; the clock (``apply_meets``) agrees with an event simulation of the same
rendezvous."""

import itertools

import numpy as np
import pytest

from weldop.plan.interlock import Conflicts, schedule_syncs
from weldop.plan.rendezvous import allowed_meets, choose_meets, meet_order
from weldop.plan.schedule import Timeline, apply_meets
from weldop.plan.jerk import Segment


def standing(units: np.ndarray, rng) -> np.ndarray:
    """(U + 1, V): a robot standing between its units s - 1 and s conflicts only where both
    do (its pose is in both sweeps), and then at random."""
    u, v = units.shape
    before = np.vstack([np.ones((1, v), bool), units])  # unit s - 1 (none before the first)
    after = np.vstack([units, np.ones((1, v), bool)])  # unit s (none after the last)
    return before & after & (rng.random((u + 1, v)) < 0.5)


def random_station(rng, robots):
    units = [int(u) for u in rng.integers(1, 4, size=robots)]
    conflicts = {}
    for x, y in itertools.combinations(range(robots), 2):
        c = rng.random((units[x], units[y])) < 0.3
        conflicts[(x, y)] = Conflicts(c, standing(c, rng), standing(c.T, rng).T, {})
    times = [rng.uniform(0.5, 3.0, u) for u in units]
    return units, conflicts, times


def plan_station(units, conflicts, times):
    bounds = [list(range(u + 1)) for u in units]  # step k: the start of unit k (u: the end)

    def schedule(x, y, allowed, _times):
        return schedule_syncs(conflicts[(x, y)], times[x], times[y], 1e-6, allowed)

    pairs = [p for p, c in conflicts.items() if c.units.any()]
    return choose_meets(pairs, len(units), bounds, schedule, lambda meets: times)


def programs(units, meets):
    """Per robot its tokens in run order: ("meet", k) and ("unit", u)."""
    out = []
    for r, n in enumerate(units):
        mine = [(kx if x == r else ky, k) for k, (x, kx, y, ky) in enumerate(meets) if r in (x, y)]
        tokens = []
        for step in range(n + 1):
            tokens += [("meet", k) for s, k in sorted(mine) if s == step]  # run order: meets is in run order
            if step < n:
                tokens.append(("unit", step))
        out.append(tokens)
    return out


def explore(units, conflicts, meets):
    """Every state reachable by any interleaving: (deadlocks, unsafe states) found."""
    progs = programs(units, meets)
    n = len(units)
    start = tuple((0, False) for _ in range(n))  # (token index, inside that unit)
    seen, todo = {start}, [start]
    deadlocks, unsafe = 0, 0

    def where(r, state):  # ("run", unit) or ("stand", boundary)
        i, inside = state[r]
        if inside:
            return "run", progs[r][i][1]
        done_units = sum(1 for t in progs[r][:i] if t[0] == "unit")
        return "stand", done_units

    while todo:
        state = todo.pop()
        for x, y in itertools.combinations(range(n), 2):
            c = conflicts[(x, y)]
            (kx, ux), (ky, uy) = where(x, state), where(y, state)
            if (kx, ky) == ("run", "run") and c.units[ux, uy]:
                unsafe += 1
            if (kx, ky) == ("stand", "run") and c.stand_a[ux, uy]:
                unsafe += 1
            if (kx, ky) == ("run", "stand") and c.stand_b[ux, uy]:
                unsafe += 1
        nexts = []
        for r in range(n):
            i, inside = state[r]
            if i == len(progs[r]):
                continue
            kind, k = progs[r][i]
            if kind == "unit":
                s = list(state)
                s[r] = (i, True) if not inside else (i + 1, False)
                nexts.append(tuple(s))
            else:
                x, _, y, _ = meets[k]
                other = y if r == x else x
                j, _ = state[other]
                if r < other and j < len(progs[other]) and progs[other][j] == ("meet", k):
                    s = list(state)
                    s[r], s[other] = (i + 1, False), (j + 1, False)
                    nexts.append(tuple(s))
        if not nexts and any(state[r][0] < len(progs[r]) for r in range(n)):
            deadlocks += 1
        for s in nexts:
            if s not in seen:
                seen.add(s)
                todo.append(s)
    return deadlocks, unsafe


@pytest.mark.parametrize("robots", [3, 4])
def test_random_stations_never_deadlock_nor_collide_in_any_interleaving(robots):
    rng = np.random.default_rng(robots)
    planned, circles = 0, 0
    for _ in range(100 if robots == 3 else 120):
        units, conflicts, times = random_station(rng, robots)
        meets, failed = plan_station(units, conflicts, times)
        if meets is None:  # refused: the pair cannot be kept apart alone, or only in a circle
            x, y = failed
            circles += schedule_syncs(conflicts[(x, y)], times[x], times[y]) is not None
            continue
        planned += 1
        assert meet_order(meets, robots) == list(range(len(meets)))  # given in run order
        assert explore(units, conflicts, meets) == (0, 0)
    assert planned >= 30 and circles <= planned // 20


def test_the_exhaustive_search_finds_a_deadlock_and_a_collision():
    # the oracle itself: three pairwise rendezvous that wait in a circle, and no rendezvous at all
    units = [2, 2, 2]
    conflicts = {p: Conflicts(np.ones((2, 2), bool), np.zeros((3, 2), bool), np.zeros((2, 3), bool), {})
                 for p in itertools.combinations(range(3), 2)}
    circle = [(0, 1, 1, 0), (1, 1, 2, 0), (0, 0, 2, 1)]  # 0 waits for 1 late, 1 for 2 late, 2 for 0 late
    assert meet_order(circle, 3) is None
    assert explore(units, conflicts, [circle[2], circle[0], circle[1]])[0] > 0
    assert explore(units, conflicts, [])[1] > 0


def test_a_meet_that_would_close_a_circle_is_not_allowed():
    # robot 0 meets robot 1 at 0's step 1 / 1's step 2; robot 1 meets robot 2 at 1's step 1 / 2's step 1
    meets = [(1, 1, 2, 1), (0, 1, 1, 2)]
    order = meet_order(meets, 3)
    allowed = allowed_meets(meets, 3, order, 0, 2, [0, 1, 2], [0, 1, 2])
    # 0 at step >= 1 (after its meet with 1, which waits for 1's step 2, after 1 met 2 at 2's
    # step 1) meeting 2 before 2's step 1 would wait for itself
    assert not allowed[1, 0] and not allowed[2, 0]
    assert allowed[0, 0] and allowed[1, 1] and allowed[2, 2] and allowed[0, 2]
    for i, j in itertools.product(range(3), range(3)):
        assert allowed[i, j] == (meet_order(meets + [(0, i, 2, j)], 3) is not None), (i, j)


def end_meets_case():
    """Robot 2 meets robot 0 and then robot 1 at its end: robot 1 must wait for robot 0's
    end too (found by review: the clock had robot 1 start 0.44 s early)."""
    return [2, 2, 1], [np.array([1.65, 2.58]), np.array([1.21, 1.78]), np.array([0.77])], \
        [(0, 1, 2, 1), (1, 1, 2, 1)]


def test_the_clock_matches_an_event_simulation_of_the_meets():
    rng = np.random.default_rng(7)
    cases = [end_meets_case()]
    for _ in range(40):
        units, conflicts, times = random_station(rng, 3)
        meets, _ = plan_station(units, conflicts, times)
        if meets is not None:
            cases.append((units, times, meets))
    for _units, times, meets in cases:
        q = np.zeros(6)
        tls = [Timeline([Segment(q, q, float(t), None) for t in ts], [0.0] * len(ts), [0.0] * len(ts))
               for ts in times]  # segment k: unit k
        apply_meets(tls, meets)
        # event simulation: a robot runs its units and meets in program order; a meet starts
        # both robots' next units together; a robot's end is when it finishes its last unit
        clock = [0.0] * 3
        pos = [0] * 3  # next unit
        ends = [None] * 3
        for x, kx, y, ky in meets:
            for r, k in ((x, kx), (y, ky)):
                while pos[r] < k:
                    clock[r] += times[r][pos[r]]
                    pos[r] += 1
                if pos[r] == len(times[r]) and ends[r] is None:
                    ends[r] = clock[r]
            clock[x] = clock[y] = max(clock[x], clock[y])
        ends = [e if e is not None else clock[r] + float(np.sum(times[r][pos[r]:])) for r, e in enumerate(ends)]
        assert [tl.end() for tl in tls] == pytest.approx(ends)
