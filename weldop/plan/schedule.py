"""The robots on one clock: Ruckig-timed programs (``time_program``), the robot-robot
distance (``PairDistance``, ``clock_clearance``), and the rendezvous (``WaitSyncTask``)
as the controller runs them (``apply_syncs``); ``weldop.plan.interlock`` chooses them.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass, field
from collections.abc import Callable

import numpy as np

from weldop.collision.arm import reach_per_axis
from weldop.collision.pair import PairDistance
from weldop.plan.jerk import (VIA_RULES, Segment, axis_durations, ruckig_duration, sample_positions, time_segment,
                              via_velocities, within_limits)

DT = 0.01  # s, finest sampling of the common clock


@dataclass
class Timeline:
    """One robot's program on the clock: segment k leads into step k (segment 0 is empty)."""

    segments: list[Segment]
    dwell: list[float]
    waits: list[float] = field(default_factory=list)  # s, before segment k
    interlocks: dict = field(default_factory=dict)  # step index -> sync name (wait before moving into it)
    clearance: dict = field(default_factory=dict)  # step index -> m, whole-arm clearance of a fly-by motion
    _key: tuple | None = field(default=None, init=False, repr=False, compare=False)  # the waits _cache is for
    _cache: tuple = field(default=(), init=False, repr=False, compare=False)

    def _table(self):
        """(move start, arrival, leave) per step; cached until the waits change."""
        key = tuple(self.waits)
        if self._key != key:
            starts, arrivals, leaves = [], [], []
            t = 0.0
            for seg, dwell, wait in zip(self.segments, self.dwell, self.waits):
                t += wait
                starts.append(t)
                t += seg.duration
                arrivals.append(t)
                t += dwell
                leaves.append(t)
            self._cache = (np.array(starts), np.array(arrivals), np.array(leaves))
            self._key = key
        return self._cache

    def times(self) -> list[tuple[float, float]]:
        """(arrival, departure) per step: the robot leaves a target when it starts the next
        move, so a rendezvous wait before that move counts to the target it waits at."""
        starts, arrivals, leaves = self._table()
        departs = np.append(starts[1:], leaves[-1:]) if len(starts) else leaves
        return list(zip(arrivals.tolist(), np.maximum(departs, leaves).tolist()))

    def end(self) -> float:
        return float(self._table()[2][-1])

    def state(self, t: float) -> tuple[np.ndarray, int, bool]:
        """(joints, index of the step being moved into or dwelt at, moving?) at time t."""
        starts, arrivals, leaves = self._table()
        k = int(np.searchsorted(leaves, t, side="right"))
        if k >= len(self.segments):
            return self.segments[-1].qb, len(self.segments) - 1, False
        seg = self.segments[k]
        if t < starts[k]:
            return seg.qa, k, False
        if t < arrivals[k]:
            return seg.at(t - starts[k]), k, True
        return seg.qb, k, False

    def move_start(self, k: int) -> float:
        return float(self._table()[0][k])

    def ready(self, k: int) -> float:
        """When the robot could start segment k with the waits so far (s); for k one past
        the last segment, the end of the program."""
        return self.end() if k >= len(self.segments) else self.move_start(k)


FLYBY_PASSES = 2  # via velocities from the rest-to-rest pieces, then from the fly-by pieces


def time_program(robot, qs: list[np.ndarray], limits: list[float], dwell: list[float],
                 flyby: list[bool] | None = None,
                 check: Callable[[list[np.ndarray]], float | None] | None = None,
                 memo: dict | None = None) -> Timeline:
    """Ruckig segments into every step (the first step is the start: an empty segment).

    Steps marked ``flyby`` (via and transition points) are passed without stopping when
    that is faster and the timed motion passes ``check`` (whole-arm, on the sampled
    trajectory, which leaves the straight joint line checked when the program was built:
    returns the clearance in m, or None if it comes too close); otherwise the robot stops
    there. The clearance of every fly-by motion is kept in ``Timeline.clearance``.
    ``memo`` (one per robot and ``check``) keeps each stretch between two stops as timed:
    the planner times many programs that share most of their moves, and a stretch's
    timing depends on its own joint positions and speed limits alone."""
    flyby = flyby or [False] * len(qs)
    memo = {} if memo is None else memo
    segs = [Segment(qs[0], qs[0], 0.0, None)]
    clear: dict[int, float] = {}
    k = 1
    while k < len(qs):
        end = k
        while end < len(qs) - 1 and flyby[end]:
            end += 1
        chain = qs[k - 1:end + 1]
        lims = limits[k:end + 1]
        key = (np.stack(chain).tobytes(), tuple(lims))
        if key not in memo:
            memo[key] = _timed_stretch(robot, chain, lims, check)
        best, best_clear = memo[key]
        segs += best
        clear.update({k + i: d for i, d in best_clear.items()})
        k = end + 1
    return Timeline(segs, list(dwell), [0.0] * len(qs), clearance=clear)


def _timed_stretch(robot, chain: list[np.ndarray], lims: list[float], check) -> tuple[list, dict]:
    """The segments of ``chain`` (rest at its ends, fly-by through its inner points where
    quicker and clear) and the clearance (m) of its fly-by pieces by piece index."""
    rest = [time_segment(robot, qa, qb, lim) for qa, qb, lim in zip(chain[:-1], chain[1:], lims)]
    best, best_clear = rest, {}
    if len(chain) > 2:
        durations = [sg.duration for sg in rest]
        for _ in range(FLYBY_PASSES):
            found = _quickest_flyby(robot, chain, durations, lims, sum(sg.duration for sg in best), 0, check)
            if found is None:
                break
            best, best_clear = found
            durations = [sg.duration for sg in best]
    return best, best_clear


FLYBY_SCALES = (1.0, 1.5, 2.0, 3.0)  # via velocities tried, times the rule's
FLYBY_CHECKS = 12  # the quickest timed candidates checked whole-arm, at most
FLYBY_SEARCH = 128  # trials per via point of the local search from the quickest rule's velocities
FLYBY_SEARCH_MAX = 1024  # trials of one chain's search, at most
FLYBY_STEP = 0.1  # its first step, a share of the axis speed and acceleration limits (halved every FLYBY_HALVE rounds)
FLYBY_SLOWEST = 0.7  # share of its trials that move the axis its piece is synchronised to (the others: a random axis)
FLYBY_SEARCH_PICKS = 4  # of its improvements, how many (the last and evenly before it) are candidates
FLYBY_BLENDS = (0.9, 0.75, 0.5)  # shares of a refused candidate's via states blended with a passing one's
FLYBY_HALVE = 32  # rounds (one trial at every via point) between halvings of the step


def _quickest_flyby(robot, chain, durations, lims, to_beat, first, check):
    """The quickest fly-by timing of ``chain`` over the via-velocity rules and scales
    (``via_velocities``, at zero acceleration) and the local search from the quickest of
    them (``_search_states``) that is faster than ``to_beat`` (s), stays within the joint
    limits (exactly: ``Segment.position_range``) and passes ``check``:
    (segments, clearance per step) or None. Timing is cheap and the whole-arm check is
    not, so the candidates are timed first and checked quickest first. Where the
    quickest fails, blends of its via states with those of the one that passed (or
    with rest, if none did) are tried too (``FLYBY_BLENDS``): slower fly-bys leave the
    checked joint lines less."""
    timed = []
    zero = [np.zeros_like(q) for q in chain]
    for rule in VIA_RULES:
        for scale in FLYBY_SCALES:
            vel = via_velocities(robot, chain, durations, min(lims), rule, scale)
            quicker = _quicker_chain(robot, chain, lims, vel, zero, to_beat)
            if quicker is not None:
                timed.append((quicker[0], len(timed), quicker[1], vel, zero))
    if timed:
        quickest = min(timed, key=lambda c: (c[0], c[1]))
        for found in spread(_search_states(robot, chain, lims, quickest[3], quickest[0])):
            timed.append((found[0], len(timed), *found[1:]))
    failed, passed = None, None
    for total, _, trial, vel, acc in sorted(timed, key=lambda c: (c[0], c[1]))[:FLYBY_CHECKS]:
        clear = _flyby_clearance(robot, trial, first, check)
        if clear is not None:
            passed = (total, trial, clear, vel, acc)
            break
        failed = failed or (vel, acc)
    if failed is None:
        return None if passed is None else passed[1:3]
    partner, slowest = (passed[3:5], passed[0]) if passed is not None else ((zero, zero), to_beat)
    for share in FLYBY_BLENDS:  # within the axis and TCP limits, as both ends are
        vel, acc = ([share * f + (1.0 - share) * p for f, p in zip(failed[i], partner[i])] for i in (0, 1))
        quicker = _quicker_chain(robot, chain, lims, vel, acc, slowest)
        if quicker is not None and (clear := _flyby_clearance(robot, quicker[1], first, check)) is not None:
            return quicker[1], clear
    return None if passed is None else passed[1:3]


def _flyby_clearance(robot, trial, first, check) -> dict | None:
    """The clearance per step of a timed fly-by chain (``check`` on its samples every
    10 ms; empty without one), or None where an axis passes its limit (exactly: Ruckig's
    position extrema) or ``check`` refuses a piece."""
    lo, hi = robot.lower - 1e-9, robot.upper + 1e-9
    if not all(np.all(sg.position_range[0] >= lo) and np.all(sg.position_range[1] <= hi) for sg in trial):
        return None  # a fly-by state carries an axis past its limit before it turns
    samples = [sample_positions(sg) for sg in trial]
    clear = {}
    if check is not None:
        for i, qs in enumerate(samples):
            d = check(qs)
            if d is None:
                return None
            clear[first + i] = d
    return clear


def spread(found: list, picks: int = FLYBY_SEARCH_PICKS) -> list:
    """The search's last improvement and ``picks`` - 1 evenly before it, in the order
    found: where the quickest fails the whole-arm check, its near twins mostly fail too,
    so the checks go to the rules' candidates and a few earlier, gentler improvements."""
    return [found[i] for i in sorted({len(found) - 1 - (len(found) * k) // picks for k in range(picks)}) if i >= 0]


def _quicker_chain(robot, chain, lims, vel, acc, to_beat: float):
    """(total s, segments) of the chain timed through these via velocities and
    accelerations, if it takes less than ``to_beat`` (s), else None (also where a piece
    cannot be timed)."""
    if not _may_beat(robot, chain, vel, acc, to_beat):
        return None
    trial = [time_segment(robot, chain[i], chain[i + 1], lims[i], vel[i], vel[i + 1], acc[i], acc[i + 1])
             for i in range(len(lims))]
    if any(sg is None for sg in trial):
        return None
    total = sum(sg.duration for sg in trial)
    return (total, trial) if total < to_beat - 1e-6 else None


def _may_beat(robot, chain, vel, acc, to_beat: float) -> bool:
    """Whether the chain through these via states may take less than ``to_beat`` (s):
    its pieces' Ruckig durations without the TCP limit (which only stretches them) sum
    to less. The TCP checks are the expensive part of timing a candidate."""
    total = 0.0
    for i in range(len(chain) - 1):
        d = ruckig_duration(robot, chain[i], chain[i + 1], vel[i], vel[i + 1], acc[i], acc[i + 1])
        if d is None:
            return False
        total += d
    return total < to_beat - 1e-6


def _search_states(robot, chain, lims, vel, total):
    """Random local search over the via points' velocities and accelerations, from
    ``vel`` at zero acceleration (timing ``total`` s), one via point at a time in turn
    and, in alternate rounds, the piece into it or out of it: a trial moves one axis's
    velocity and acceleration at the point by normal steps (FLYBY_STEP of the axis's
    speed and acceleration limits, halved every FLYBY_HALVE rounds), within the axis and
    TCP limits, and is kept if the chain is quicker. Ruckig synchronises a piece's axes
    to its slowest, and only that axis's boundary state can make the piece quicker: most
    trials (FLYBY_SLOWEST) move it, the others a random axis (a trade between the two
    pieces). A smooth motion through a point is mostly not at zero acceleration there:
    on the rear-floor cell's 17 via moves this search takes 13.2 s where the velocities
    alone (at zero acceleration) took 14.6 s. Only the two pieces beside the point
    change, so only they are timed again (Ruckig's duration without the TCP limit first:
    it rejects most trials before the TCP checks; a trial it passes reuses that
    trajectory). Returns every improvement found, as
    (total s, segments, velocities, accelerations). Seeded: the same chain gives the
    same result."""
    inner = len(chain) - 2
    if inner < 1:
        return []
    rng = np.random.default_rng(FLYBY_SEARCH)
    tcp, v_max, a_max = min(lims), robot.velocity, np.asarray(robot.spec.accel_limits, dtype=float)
    vel, acc = list(vel), [np.zeros_like(q) for q in chain]
    segs = [time_segment(robot, chain[i], chain[i + 1], lims[i], vel[i], vel[i + 1]) for i in range(len(lims))]
    axes = [axis_durations(robot, chain[i], chain[i + 1], vel[i], vel[i + 1]) for i in range(len(lims))]
    if any(sg is None for sg in segs) or any(a is None for a in axes):
        return []
    slowest = [a[1] for a in axes]
    found, step = [], FLYBY_STEP
    trials = min(FLYBY_SEARCH_MAX, FLYBY_SEARCH * inner)
    noise, picks = rng.normal(size=(trials, 2)), rng.random(trials)
    others_axis = rng.integers(len(v_max), size=trials)
    for trial_no in range(trials):
        if trial_no and trial_no % (FLYBY_HALVE * inner) == 0:
            step *= 0.5
        k = 1 + trial_no % inner
        piece = k - 1 + (trial_no // inner) % 2
        i = int(np.argmax(slowest[piece])) if picks[trial_no] < FLYBY_SLOWEST else int(others_axis[trial_no])
        cand_v, cand_a = vel[k].copy(), acc[k].copy()
        cand_v[i] += step * v_max[i] * noise[trial_no, 0]
        cand_a[i] = min(a_max[i], max(-a_max[i], cand_a[i] + step * a_max[i] * noise[trial_no, 1]))
        cand_v = within_limits(robot, chain[k], cand_v, tcp)
        others = total - segs[k - 1].duration - segs[k].duration
        into = axis_durations(robot, chain[k - 1], chain[k], vel[k - 1], cand_v, acc[k - 1], cand_a)
        out = None if into is None else axis_durations(robot, chain[k], chain[k + 1], cand_v, vel[k + 1], cand_a,
                                                       acc[k + 1])
        if out is None or others + into[0] + out[0] >= total - 1e-6:
            continue
        first = time_segment(robot, chain[k - 1], chain[k], lims[k - 1], vel[k - 1], cand_v, acc[k - 1], cand_a,
                             into[2])
        second = None if first is None else time_segment(robot, chain[k], chain[k + 1], lims[k], cand_v, vel[k + 1],
                                                         cand_a, acc[k + 1], out[2])
        if second is None or others + first.duration + second.duration >= total - 1e-6:
            continue
        segs[k - 1], segs[k], vel[k], acc[k] = first, second, cand_v, cand_a
        slowest[k - 1], slowest[k] = into[1], out[1]
        total = sum(sg.duration for sg in segs)
        found.append((total, list(segs), list(vel), list(acc)))
    return found


def apply_syncs(a: Timeline, b: Timeline, syncs: list[tuple[int, int]]) -> None:
    """Set both robots' waits from rendezvous points, as the controller runs WaitSyncTask:
    for a sync (ka, kb), robot a starts its segment ka and robot b its segment kb at the
    same moment, when both are ready (each has finished the step before). An index one
    past the last segment is the end of that program. ``syncs`` must be in the same
    order in both programs (sorted by either index)."""
    apply_meets([a, b], [(0, ka, 1, kb) for ka, kb in sorted(syncs)])


def apply_meets(timelines: list[Timeline], meets: list[tuple[int, int, int, int]]) -> None:
    """Every robot's waits from rendezvous of two robots ``(x, step of x, y, step of y)``,
    as the controller runs WaitSyncTask: both start the move into their step at the same
    moment, when both are ready. ``meets`` in an order every robot runs its own in (a
    robot with several at one step runs them in this order; at its end too: its end
    time stays the end of its last step, the meets after it wait on from there)."""
    for tl in timelines:
        tl.waits = [0.0] * len(tl.segments)
    after_end: dict[int, float] = {}  # s, when a robot has passed its meets at its end so far
    for x, kx, y, ky in meets:
        ready = []
        for r, k in ((x, kx), (y, ky)):
            tl = timelines[r]
            ready.append(after_end.get(r, tl.end()) if k >= len(tl.segments) else tl.ready(k))
        go = max(ready)
        for (r, k), t in zip(((x, kx), (y, ky)), ready):
            tl = timelines[r]
            if k < len(tl.segments):
                tl.waits[k] += go - t
            else:
                after_end[r] = go


def clock_clearance(a: Timeline, b: Timeline, pair: PairDistance, margin: float) -> float:
    """Smallest robot-robot distance (m) over the common clock's DT grid, sampled with
    conservative advancement (``_clock_walk``); exact below ``margin``."""
    return _clock_walk(a, b, pair, margin)


def clock_minimum(a: Timeline, b: Timeline, pair: PairDistance) -> float:
    """The robots' smallest distance (m) over the common clock's DT grid, from exact
    distance queries: every sample's pairs that may be nearer than the smallest distance
    found so far are computed with coal, the rest bounded by their spheres; the grid
    times skipped are those at which the robots cannot have closed the gap above that
    distance (``_clock_walk``). The figure is the distance of an actual configuration pair."""
    return _clock_walk(a, b, pair, None)


def _clock_walk(a: Timeline, b: Timeline, pair: PairDistance, margin: float | None) -> float:
    """Conservative advancement over the DT grid towards ``margin``, or (None) towards the
    smallest distance found so far; the smallest sampled distance (m). From a sample
    whose distance (or its spheres' lower bound) is a gap g above that floor, the walk
    skips every grid time before the robots may have closed g: no point of a moving arm
    is faster than its move's peak joint velocities times each axis's reach
    (``reach_per_axis``), and a standing arm does not move."""
    speeds = [_arm_speeds(tl, reach_per_axis(arm)) for tl, arm in zip((a, b), pair.arms)]
    worst, k, horizon = math.inf, 0, max(a.end(), b.end())
    while k * DT <= horizon + DT:
        t = k * DT
        floor = worst if margin is None else margin
        d, _, _, bound = pair.distance_and_bound(a.state(t)[0], b.state(t)[0], floor)
        worst = min(worst, d)
        gap = min(d, bound) - (worst if margin is None else margin)
        closing = _closing_time(speeds, t, gap) if gap > 0.0 else t
        if closing == math.inf:  # neither moves again: the distance stays
            break
        k += max(1, math.floor((closing - t) / DT))
    return worst


def _arm_speeds(tl: Timeline, reach: np.ndarray) -> tuple[list[float], list[float]]:
    """The robot's clock cut where it starts and ends its moves (s), and per piece a bound
    (m/s) of how fast any point of the arm moves in it: its move's peak joint velocities
    (rad/s) times the axes' reach (m/rad), summed; 0 where it stands (dwells, waits)."""
    starts, arrivals, _ = tl._table()
    cuts, speed = [], []
    for seg, start, arrival in zip(tl.segments, starts.tolist(), arrivals.tolist()):
        cuts += [start, arrival]
        speed += [float(np.abs(seg.peak_velocity) @ reach), 0.0]
    return cuts, speed


def _closing_time(speeds: list, t: float, gap: float) -> float:
    """The first time (s) after t at which the two robots may have closed ``gap`` (m)
    between them, both moving at their pieces' speed bounds (``_arm_speeds``); inf if
    neither moves again."""
    at = [bisect.bisect_right(cuts, t) - 1 for cuts, _ in speeds]  # -1: before the first cut, standing
    left, now = gap, t
    while True:
        rate = sum(sp[i] if i >= 0 else 0.0 for (_, sp), i in zip(speeds, at))
        nxt = min(cuts[i + 1] if i + 1 < len(cuts) else math.inf for (cuts, _), i in zip(speeds, at))
        if rate > 0.0 and rate * (nxt - now) >= left:
            return now + left / rate
        if nxt == math.inf:
            return math.inf
        left -= rate * (nxt - now)
        now = nxt
        at = [i + 1 if i + 1 < len(cuts) and cuts[i + 1] == nxt else i for (cuts, _), i in zip(speeds, at)]


def tool_reach(tool) -> float:
    """Radius (m) of the sphere around the TCP that holds the tool's collision geometry."""
    pts = [p.to_mesh().vertices for p in tool.geometry]
    if not pts:
        return 0.0
    v = np.vstack(pts)
    return float(np.max(np.linalg.norm(v - tool.tcp[:3, 3], axis=1)))


def crowding(windows_a: np.ndarray, pos_a: np.ndarray, windows_b: np.ndarray, pos_b: np.ndarray,
             clash: float) -> float:
    """Time (s) during which the two robots are expected at joints closer than ``clash``
    (m): the overlap of their (start, end) time windows, summed over such pairs."""
    if len(windows_a) == 0 or len(windows_b) == 0:
        return 0.0
    close = np.linalg.norm(pos_a[:, None, :] - pos_b[None, :, :], axis=2) < clash
    overlap = np.minimum(windows_a[:, None, 1], windows_b[None, :, 1]) - np.maximum(windows_a[:, None, 0],
                                                                                       windows_b[None, :, 0])
    return float(np.sum(np.where(close, np.maximum(overlap, 0.0), 0.0)))


def joint_windows(problem, own: np.ndarray, order: list[int]) -> np.ndarray:
    """Estimated (arrival, leave) times (s) of each joint of ``order`` (indices into the
    problem) from the cost model: legs and each joint's own time, cumulated."""
    out, t, prev = [], 0.0, None
    for k in order:
        t += float(problem.start_cost[k] if prev is None else problem.cost[prev, k])
        out.append((t, t + float(own[k])))
        t += float(own[k])
        prev = k
    return np.array(out).reshape(-1, 2)
