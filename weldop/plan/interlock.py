"""Interlocks between every two robots that hold whatever the timing.

Each robot's program is cut into units at its approach points and retract points (the
air move to a joint's approach point; the weld: down, weld, retract; the last unit: the
move home). Two
units *conflict* when a sampled configuration of one comes closer than the margin to
one of the other's (links and tools, coal distances); a robot standing at the start of
a unit is checked the same way. Between two rendezvous (``WaitSyncTask``) the robots
run freely, so a block of units run side by side is safe at any timing (a speed
override, a slower weld, a late start) when no pair in it conflicts; the paths are the
programmed joint paths (the controller's corner zones at via points are not modelled). The rendezvous are chosen by a
dynamic programme over (unit of a, unit of b): the shortest plan on the nominal Ruckig
times among the safe ones, the fewest rendezvous on ties. This is the coordination
diagram of O'Donnell and Lozano-Perez (1989) at the resolution of air moves and welds.
In a station of three or four robots every pair whose units conflict gets its own
rendezvous from this programme, chosen so that the pairs' rendezvous never wait for
each other in a circle (``weldop.plan.rendezvous``).
"""

from __future__ import annotations

import copy
import hashlib
import math
from dataclasses import dataclass

import numpy as np

from weldop.errors import PlanningError
from weldop.geometry import longest_step
from weldop.kinematics import tcp_points
from weldop.collision.pair import (PairDistance, Sweep, any_timing_minimum, box_gap, chunk_boxes, first_close_pair,
                                   sweep)
from weldop.plan import rendezvous
from weldop.plan.kernels import rendezvous_dp
from weldop.plan.schedule import Timeline, apply_meets, clock_clearance



@dataclass(frozen=True)
class InterlockOptions:
    """The sweeps and the rendezvous programme (the cell file's ``process.advanced.interlocks``)."""

    sweep_joint_step: float = math.radians(1.0)  # rad, most any joint moves between two samples ...
    sweep_tcp_step: float = 0.005  # m, ... and the TCP (as the whole-arm checks of each robot)
    sync_cost: float = 1e-6  # s, the tie-break that prefers fewer rendezvous
    rechecks: int = 3  # times the rendezvous are chosen again, on a wider margin, if the clock finds them too close
    phase_shifts: int = 2  # cyclic shifts of a robot's order (the second's, then the first's) tried where they wait
    nearest_within: float = 0.05  # the nearest-robot split is planned where they wait only if its estimate is at
    # most this share above the plan's end (on the bundled cells the estimate came within 2.9 % of its own cycle)


def unit_bounds(kinds: list[str]) -> list[int]:
    """Indices of the segments that start each unit (segment k leads into step k), then
    the number of steps: a unit starts with the first move and after every approach
    point and retract (a robot may wait above a joint or after it)."""
    n = len(kinds)
    return [1] + [k for k in range(2, n) if kinds[k - 1] in ("approach", "retract")] + [n]


def unit_samples(robot, timeline: Timeline, bounds: list[int],
                 options: InterlockOptions = InterlockOptions(), cache: dict | None = None) -> list[np.ndarray]:
    """Configurations along each unit's programmed motions (rad): the straight joint path
    of every move (what the controller interpolates for a MoveJ; for the short MoveL of an
    approach or retract, the joint line between its ends), its start and end included,
    at most ``options.sweep_joint_step`` of any joint and ``sweep_tcp_step`` of the TCP apart (as the
    whole-arm checks of each robot). The timed (Ruckig) path through via points bends
    away from these lines; the clock check walks that one. ``cache`` (of this robot, kept
    by the caller) holds each move's samples: the same arrays."""
    out = []
    for u in range(len(bounds) - 1):
        qs = [timeline.segments[bounds[u]].qa]
        for seg in timeline.segments[bounds[u]:bounds[u + 1]]:
            qa, qb = np.asarray(seg.qa, dtype=float), np.asarray(seg.qb, dtype=float)
            key = None if cache is None else ("move", options.sweep_joint_step, options.sweep_tcp_step,
                                              qa.tobytes(), qb.tobytes())
            dense = None if key is None else cache.get(key)
            if dense is None:
                dense = _move_samples(robot, qa, qb, options)
                if key is not None:
                    cache[key] = dense
            qs += list(dense)
        out.append(np.array(qs))
    return out


def _move_samples(robot, qa: np.ndarray, qb: np.ndarray, options: InterlockOptions) -> np.ndarray:
    """``unit_samples`` of one move, its start left out (none for a move that stays)."""
    delta = qb - qa
    if not np.any(delta):
        return np.zeros((0, len(qa)))
    n = max(1, math.ceil(float(np.max(np.abs(delta))) / options.sweep_joint_step))
    while True:
        dense = qa + np.linspace(0.0, 1.0, n + 1)[:, None] * delta
        tcp = tcp_points(robot, dense)
        step = longest_step(tcp)
        if step <= options.sweep_tcp_step + 1e-12 or n > 1 << 14:
            return dense[1:]
        n = 2 * n


@dataclass
class Conflicts:
    """Which units (and standing poses) of the two robots must not run side by side."""

    units: np.ndarray  # (Ua, Ub) bool: unit i of a and unit j of b
    stand_a: np.ndarray  # (Ua + 1, Ub) bool: a standing at the start of unit i (Ua: at its end) vs b's unit j
    stand_b: np.ndarray  # (Ua, Ub + 1) bool
    example: dict  # (i, j) -> (distance m, part of a, part of b) of a conflicting unit pair


@dataclass(frozen=True)
class UnitKeys:
    """What a robot's units and standing poses are, as digests of their sampled
    configurations: a unit pair met before (the other order of a robot programmed with the
    same moves, e.g. started at another joint) has its answer in a ``find_conflicts`` memo."""

    units: tuple[bytes, ...]
    stands: tuple[bytes, ...]  # standing at the start of each unit, then at the end of the last


def unit_keys(samples: list[np.ndarray]) -> UnitKeys:
    def digest(x: np.ndarray) -> bytes:
        return hashlib.blake2b(np.ascontiguousarray(x).tobytes(), digest_size=16).digest()

    return UnitKeys(tuple(digest(qs) for qs in samples),
                    tuple(digest(qs[:1]) for qs in samples) + (digest(samples[-1][-1:]),))


def find_conflicts(pair: PairDistance, a: Sweep, b: Sweep, margin: float,
                   keys: tuple[UnitKeys, UnitKeys] | None = None, memo: dict | None = None) -> Conflicts:
    """Every unit pair whose sweeps come closer than ``margin`` (m), and the standing poses
    that do (only unit pairs whose boxes come that close are looked at). With ``keys`` (of
    a's and b's units) and a ``memo`` (of this pair of robots), a unit pair or standing
    pose whose samples were looked at before on this margin is not looked at again."""
    ua, ub = len(a.unit), len(b.unit)

    def close(key, *args):  # first_close_pair(pair, *args, margin), from the memo where it is there
        if keys is None or memo is None:
            return first_close_pair(pair, *args)
        key = key + (margin,)
        if key not in memo:
            memo[key] = first_close_pair(pair, *args)
        return memo[key]

    ka, kb = keys if keys is not None else (None, None)
    # the boxes of whole units first (each holds its parts' boxes, so its gap is at most
    # theirs); the parts' boxes only for the unit pairs those leave
    whole = box_gap(a.unit_lo.min(axis=1)[:, None], a.unit_hi.max(axis=1)[:, None],
                    b.unit_lo.min(axis=1)[None], b.unit_hi.max(axis=1)[None])  # (Ua, Ub)
    ci, cj = np.nonzero(whole < margin)
    part_gaps = box_gap(a.unit_lo[ci][:, :, None], a.unit_hi[ci][:, :, None],
                        b.unit_lo[cj][:, None], b.unit_hi[cj][:, None])  # (candidates, parts of a, parts of b)
    units = np.zeros((ua, ub), dtype=bool)
    example = {}
    # (candidate, part of a, part of b) of the part pairs nearer than the margin, in
    # candidate order: each candidate's rows are its parts' np.argwhere
    near = np.argwhere(part_gaps < margin)
    ends = np.searchsorted(near[:, 0], np.arange(len(ci) + 1)).tolist()
    for c, (i, j) in enumerate(zip(ci.tolist(), cj.tolist())):
        if ends[c] == ends[c + 1]:
            continue
        parts = near[ends[c]:ends[c + 1], 1:]  # only these parts' chunks can come that close
        hit = close(keys and ("units", ka.units[i], kb.units[j]), a, a.chunks[i], b, b.chunks[j], margin, parts)
        if hit is not None:
            units[i, j] = True
            example[(int(i), int(j))] = hit
    # a robot standing at the start of unit i (at its end for i = U) is inside the sweeps of
    # units i - 1 and i: only the unit pairs that conflict need a look
    stand_a = np.zeros((ua + 1, ub), dtype=bool)
    for s in range(ua + 1):
        sample = a.unit[s][:1] if s < ua else a.unit[ua - 1][-1:]
        one = chunk_boxes(a, sample)
        for j in np.nonzero(units[min(s, ua - 1)])[0]:
            stand_a[s, j] = close(keys and ("stand a", ka.stands[s], kb.units[j]), a, one, b, b.chunks[j],
                                  margin) is not None
    stand_b = np.zeros((ua, ub + 1), dtype=bool)
    for s in range(ub + 1):
        sample = b.unit[s][:1] if s < ub else b.unit[ub - 1][-1:]
        one = chunk_boxes(b, sample)
        for i in np.nonzero(units[:, min(s, ub - 1)])[0]:
            stand_b[i, s] = close(keys and ("stand b", ka.units[i], kb.stands[s]), a, a.chunks[i], b, one,
                                  margin) is not None
    return Conflicts(units, stand_a, stand_b, example)


def _first_true(row: np.ndarray) -> np.ndarray:
    """For every start index j, the first index >= j where ``row`` is True (len if none)."""
    n = len(row)
    idx = np.where(row, np.arange(n), n)
    return np.minimum.accumulate(idx[::-1])[::-1]


def schedule_syncs(conf: Conflicts, ta: np.ndarray, tb: np.ndarray,
                   sync_cost: float = InterlockOptions.sync_cost,
                   allowed: np.ndarray | None = None) -> list[tuple[int, int]] | None:
    """Rendezvous (unit of a, unit of b) that keep every block of units run side by side
    free of conflicts, with the earliest end on the unit times ``ta``, ``tb`` (s); None
    if there are none. A rendezvous (i, j): a starts unit i and b unit j together (i = Ua:
    a has ended). ``allowed`` (Ua + 1, Ub + 1): the rendezvous that may be used (all by default)."""
    ua, ub = conf.units.shape
    if allowed is None:
        allowed = np.ones((ua + 1, ub + 1), dtype=np.bool_)
    pa, pb = np.concatenate([[0.0], np.cumsum(ta)]), np.concatenate([[0.0], np.cumsum(tb)])
    first_in_row = np.array([_first_true(r) for r in conf.units], dtype=np.int64).reshape(ua, ub)
    first_a = np.array([_first_true(r) for r in conf.stand_a], dtype=np.int64).reshape(ua + 1, ub)
    first_b = np.array([_first_true(c) for c in conf.stand_b.T], dtype=np.int64).reshape(ub + 1, ua)
    f, nxt = np.full((ua + 1, ub + 1), np.inf), np.full((ua + 1, ub + 1, 2), -1, dtype=np.int64)
    levels = (max(1, (ub + 1).bit_length()), ua + 1, ub + 1)
    rendezvous_dp(first_in_row, first_a, first_b, pa, pb, sync_cost, allowed, f, nxt, np.full(levels, np.inf),
                  np.full(levels, np.inf), np.zeros(ua + 1, dtype=np.int64), np.empty(ub + 1))
    if not math.isfinite(f[0, 0]):
        return None
    out, state = [], (0, 0)
    while state != (ua, ub):
        state = (int(nxt[state][0]), int(nxt[state][1]))
        if state != (ua, ub):
            out.append(state)
    return out


def unit_labels(kinds: list[str], joint_ids: list[int | None]) -> list[str]:
    """What each unit does, for messages: the joint it welds, or the move home."""
    bounds = unit_bounds(kinds)
    out = []
    for u in range(len(bounds) - 1):
        last = bounds[u + 1] - 1
        out.append({"approach": f"move to joint {joint_ids[last]}",
                    "retract": f"weld at joint {joint_ids[last]}"}.get(kinds[last], "move home"))
    return out




def sequential_blocks(conf: Conflicts, task_a: str, task_b: str, labels_a: list[str], labels_b: list[str]) -> str:
    """Why neither robot can run its whole programme while the other stands at home
    (where programmes start and end), for messages: for each order, the first unit of
    the running robot that comes too near the standing one."""
    ua, ub = conf.units.shape

    def first(flags, standing, running, labels):
        k = np.flatnonzero(flags)
        return f"{standing} standing at home and {running}'s {labels[int(k[0])]}" if len(k) else None

    out = []
    for name, tries in ((task_a, ((conf.stand_b[:, 0], task_b, task_a, labels_a),
                                  (conf.stand_a[ua, :], task_a, task_b, labels_b))),
                        (task_b, ((conf.stand_a[0, :], task_a, task_b, labels_b),
                                  (conf.stand_b[:, ub], task_b, task_a, labels_a)))):
        found = next((text for text in (first(*t) for t in tries) if text), None)
        if found:
            out.append(f"{name} first: {found}")
    return "; ".join(out)


@dataclass(frozen=True)
class StationSyncs:
    """The station's rendezvous (``plan_syncs``) and what they give on the clock."""

    meets: list  # (x, step of x, y, step of y) in run order (rendezvous.Meet)
    end: float  # s, the plan's end with them
    clock_clearance: float  # m, smallest robot-robot distance on the clock (>= margin)
    any_timing_clearance: float  # m, smallest over every timing the rendezvous allow


def plan_syncs(timelines: list[Timeline], steps: list[list[tuple[str, int | None]]], arms: list,
               margin: float, tasks: list[str], cell_path: str,
               options: InterlockOptions = InterlockOptions(), memo: dict | None = None) -> StationSyncs:
    """The rendezvous of every pair of robots whose units conflict (``rendezvous``), as meets
    of two robots' steps (a sync before the move into those steps; the number of steps:
    after the last), the plan's end with them, the smallest robot-robot distance on the
    clock (>= margin) and at any timing the rendezvous allow (``any_timing_minimum``).
    ``steps``: per robot, the (kind, joint id) of every program step; ``arms``: per robot,
    its collision model. The timelines are left as they are (``write_interlocks`` sets
    the chosen rendezvous on them). The clock is checked exactly (``clock_clearance``);
    should it find two robots closer than the margin between the samples of the sweeps,
    their units are compared again on a margin widened by the shortfall. ``memo`` (kept
    by the caller between calls) holds, per pair of tasks, the unit pairs looked at and,
    per task, its moves' samples and its units' part placements: the same answers, not
    found again."""
    n = len(timelines)
    work = [copy.copy(t) for t in timelines]  # the waits are tried on copies
    kinds = [[k for k, _ in st] for st in steps]
    bounds = [unit_bounds(k) for k in kinds]
    pairs = {(x, y): PairDistance(arms[x], arms[y]) for x in range(n) for y in range(x + 1, n)}
    # a robot's sweep needs only its own arm: that side of any pair holding it
    caches = [None if memo is None else memo.setdefault(("samples", task, "placements"), {}) for task in tasks]
    samples = [unit_samples(arms[x].robot, tl, bd, options, caches[x])
               for x, (tl, bd) in enumerate(zip(timelines, bounds))]
    keys = [unit_keys(qs) for qs in samples] if memo is not None else None
    sweeps = [sweep(pairs[(0, 1)] if x == 0 else pairs[(0, x)], 0 if x == 0 else 1, qs, caches[x],
                    None if keys is None else keys[x].units) for x, qs in enumerate(samples)]
    wide = dict.fromkeys(pairs, margin)
    found: dict = {}  # (pair, margin) -> Conflicts

    def conflicts(p):
        if (p, wide[p]) not in found:
            found[(p, wide[p])] = find_conflicts(
                pairs[p], sweeps[p[0]], sweeps[p[1]], wide[p], None if keys is None else (keys[p[0]], keys[p[1]]),
                None if memo is None else memo.setdefault((tasks[p[0]], tasks[p[1]]), {}))
        return found[(p, wide[p])]

    def unit_times(meets):
        apply_meets(work, meets)
        out = []
        for tl, bd in zip(work, bounds):
            per = np.array([tl.segments[k].duration + tl.dwell[k] + tl.waits[k] for k in range(len(tl.segments))])
            out.append(np.array([per[bd[u]:bd[u + 1]].sum() for u in range(len(bd) - 1)]))
        return out

    def schedule(x, y, allowed, times):
        return schedule_syncs(conflicts((x, y)), times[x], times[y], options.sync_cost, allowed)

    def refusal(x, y, text, sequential=False):
        """The refusal of robots x and y: what blocks each running while the other stands
        at home (``sequential``), else an example pair of conflicting units."""
        conf = conflicts((x, y))
        labels = [unit_labels(kinds[r], [j for _, j in steps[r]]) for r in (x, y)]
        if sequential:
            why = sequential_blocks(conf, tasks[x], tasks[y], *labels)
        else:
            (i, j), (d, part_a, part_b) = min(conf.example.items())
            why = (f"they conflict e.g. in {tasks[x]}'s {labels[0][i]} and {tasks[y]}'s {labels[1][j]}: "
                   f"{part_a} / {part_b} {d * 1000:.2f} mm")
        return PlanningError(cell_path, "robots", f"{tasks[x]} and {tasks[y]} {text} ({why}); check the home poses "
                             "and the assignment")

    for _ in range(options.rechecks + 1):
        coupled = [p for p in pairs if conflicts(p).units.any()]
        coupled.sort(key=lambda p: (-int(conflicts(p).units.sum()), p))  # the most entangled pairs first
        meets, failed = rendezvous.choose_meets(coupled, n, bounds, schedule, unit_times)
        if meets is None:
            x, y = failed
            if schedule(x, y, None, unit_times([])) is None:
                raise refusal(x, y, "cannot be kept apart by interlocks: even one robot's whole program run after "
                              "the other's comes closer than the margin", sequential=True)
            raise refusal(x, y, "cannot be kept apart by interlocks without the robots of the station waiting "
                          "for each other in a circle")
        apply_meets(work, meets)
        worst = {p: clock_clearance(work[p[0]], work[p[1]], pairs[p], margin) for p in pairs}
        if min(worst.values()) >= margin:
            anytime, nearest = math.inf, None  # the pairs nearest on the clock first: the others only where nearer
            for x, y in sorted(pairs, key=lambda p: (worst[p], p)):
                blocks = side_by_side_blocks([bounds[x], bounds[y]],
                                             [(m[1], m[3]) for m in meets if (m[0], m[2]) == (x, y)])
                d = any_timing_minimum(pairs[(x, y)], sweeps[x], sweeps[y], blocks, anytime)[0]
                if d < anytime:
                    anytime, nearest = d, (x, y)
            if anytime < margin:  # the conflicts rule this out: a plan the interlocks do not protect is never written
                x, y = nearest
                raise PlanningError(cell_path, "robots", f"{tasks[x]} and {tasks[y]} can come {anytime * 1000:.1f} mm "
                                    f"close at a timing the interlocks allow (margin {margin * 1000:.0f} mm); no plan "
                                    "keeps them apart at every timing")
            return StationSyncs(meets, max(t.end() for t in work), min(worst.values()), anytime)
        for p, d in worst.items():
            if d < margin:
                wide[p] += (margin - d) + 0.001
    (x, y), d = min(worst.items(), key=lambda kv: kv[1])
    raise PlanningError(cell_path, "robots", f"{tasks[x]} and {tasks[y]} come {d * 1000:.1f} mm close on the "
                        f"planned clock and interlocks chosen on a {wide[(x, y)] * 1000:.0f} mm margin did not keep "
                        "them apart")


def side_by_side_blocks(bounds: list[list[int]], syncs: list[tuple[int, int]]) -> list[tuple[list[int], list[int]]]:
    """The unit indices of a and of b that may run side by side in some timing: between two
    rendezvous (the start, each of ``syncs`` as (step of a, step of b), the end), as
    (units of a, units of b); a robot with no unit in a block stands at the rendezvous,
    given as unit -1 - k for "standing at the start of unit k" (k = U: at the end)."""
    unit_of = [{step: u for u, step in enumerate(bd)} for bd in bounds]
    meets = [(0, 0)] + [(unit_of[0][ka], unit_of[1][kb]) for ka, kb in syncs]
    ends = (len(bounds[0]) - 1, len(bounds[1]) - 1)
    meets.append(ends)
    blocks = []
    for (ia, ib), (ja, jb) in zip(meets, meets[1:]):
        ua = list(range(ia, ja)) or [-1 - ia]
        ub = list(range(ib, jb)) or [-1 - ib]
        blocks.append((ua, ub))
    return blocks


def write_interlocks(timelines: list[Timeline], meets: list) -> list[str]:
    """Set the rendezvous ``meets`` (from ``plan_syncs``, in run order) on the robots'
    timelines as named interlocks, in the order each robot runs them; returns the names."""
    apply_meets(timelines, meets)
    names = []
    for k, (x, kx, y, ky) in enumerate(meets):
        name = f"syncI{k + 1}"
        names.append(name)
        timelines[x].interlocks.setdefault(kx, []).append(name)
        timelines[y].interlocks.setdefault(ky, []).append(name)
    return names
