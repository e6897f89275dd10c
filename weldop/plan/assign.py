"""Joint-to-robot assignment by the paper's principles (Steps 1-7).

1. A joint only one robot reaches goes to that robot.
2. Joints with the same tong pose go to the same robot: the pose groups (1 and -1) are
   mapped to the robots jointly, every mapping where a robot reaches its whole group
   scored by the robots' estimated times (makespan, then total), so two groups that are
   equally near both robots do not both go to the first.
3. Either-pose joints (0) go to the nearer robot, so the workspaces do not overlap.
4. Balance (min-max over all robots): while the robots' times differ, move the movable
   joint (pose 0, reachable by another robot) of the slowest robot that lies farthest
   from it to the quickest other robot that reaches it, re-sequence both, and keep the
   move only if the makespan improves; stop when it no longer does.
   Then (beyond the paper) a local search: the best move of one movable joint either
   way or swap of two between any two robots, while one shortens the makespan; a few seeded
   perturbations of its result (two pairs swapped, local search again) on small cells;
   and the next best mapping of the pose groups balanced the same way.
Times here are the paper's model (air-path length / TCP speed + weld times + the
approach and retract moves), from a quick run of the sequencer. Every decision is
recorded in the trace so an engineer can see why a joint went where it went.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from collections.abc import Callable

import numpy as np

from weldop.cell.model import Cell
from weldop.plan.configs import Candidate

@dataclass(frozen=True)
class AssignOptions:
    """The assignment search (the cell file's ``process.advanced.assignment``)."""

    quick_population: int = 15  # swarm of the quick time estimate of a robot's joint set
    quick_iterations: int = 30
    quick_kicks_per_node: float = 10.0  # the quick estimate's final iterated local search (gcpso-ls: 300)
    best_move_candidates: int = 10  # per robot: the movable joints nearest the other robot are tried
    swap_candidates: int = 6  # per robot, of those: every pair is tried as a swap
    screen: int = 8  # changes solved per batch when they are screened by the estimate
    screen_batches: int = 3
    kicks: int = 6  # perturbations of the local optimum (two random pairs swapped, then local search again)
    kick_max_joints: int = 60  # ... on cells up to this size, where a local search is cheap


def _distance(cell: Cell, robot_spec, joint) -> float:
    p = (cell.workpiece.pose @ np.append(joint.position, 1.0))[:3]
    return float(np.linalg.norm(p - robot_spec.base[:3, 3]))


def assign_joints(cell: Cell, tasks: list[str], candidates: dict[tuple[str, int], list[Candidate]],
                  robot_time: Callable[[str, list[int]], float],
                  estimate: Callable[[str, list[int], list[int], list[int]], float] | None = None,
                  options: AssignOptions = AssignOptions(),
                  prefetch: Callable[[list[tuple[str, list[int]]]], None] | None = None,
                  ) -> tuple[dict[str, list[int]], list[dict]]:
    """``robot_time(task, joint_ids)`` estimates a robot's time for a set of joints (s);
    ``estimate(task, joint_ids, removed, added)``, if given, screens the local search's
    changes cheaply so that only the most promising are solved with ``robot_time``.
    ``prefetch(sets)``, if given, is told every (task, joint ids) the search is about to
    ask ``robot_time`` for at once (to solve them side by side): it changes no result."""
    prefetch = prefetch or (lambda sets: None)
    specs = {r.task: r for r in cell.robots}
    reach = {j.id: [t for t in tasks if candidates.get((t, j.id))] for j in cell.joints}
    trace: list[dict] = []
    fixed = [(j.id, reach[j.id][0]) for j in cell.joints if len(reach[j.id]) == 1]
    pending = [j for j in cell.joints if len(reach[j.id]) > 1]
    groups = [pose for pose in (1, -1) if any(j.pose == pose for j in pending)]
    def nearer(j) -> str:
        return min(reach[j.id], key=lambda t: _distance(cell, specs[t], j))

    def start_for(mapping: dict | None) -> dict[str, list[int]]:
        """The single-robot joints, each pose group to its mapped robot (None: every
        pending joint to the nearer robot), either-pose joints to the nearer robot."""
        start = {t: [] for t in tasks}
        for jid, t in fixed:
            start[t].append(jid)
        for j in pending:
            start[mapping[j.pose] if mapping is not None and j.pose != 0 else nearer(j)].append(j.id)
        return start

    starts = []  # every mapping of the pose groups to robots that reach all their joints
    for tasks_of in itertools.product(tasks, repeat=len(groups)):
        mapping = dict(zip(groups, tasks_of))
        if any(mapping[j.pose] not in reach[j.id] for j in pending if j.pose != 0):
            continue
        start = start_for(mapping)
        prefetch([(t, start[t]) for t in tasks])
        starts.append((_objective({t: robot_time(t, start[t]) for t in tasks}), len(starts), mapping, start))
    if not starts:  # no robot reaches a whole group: each joint of it to the nearer robot
        starts.append(((0.0, 0.0), 0, {}, start_for(None)))
    starts.sort(key=lambda s: (s[0], s[1]))
    for jid, t in fixed:
        trace.append({"step": len(trace), "joint": jid, "to": t, "rule": "only this robot reaches it"})
    if len(starts) > 1:
        for (obj, _, mapping, _) in starts:
            trace.append({"step": len(trace), "rule": "tong pose groups to robots: " + ", ".join(
                f"pose {p} -> {t}" for p, t in mapping.items()) + f", either-pose joints to the nearer robot: "
                f"makespan {obj[0]:.3f} s", "makespan_s": round(obj[0], 3)})
    best = starts[0]
    out = best[3]
    for j in sorted(pending, key=lambda j: {1: 0, -1: 1, 0: 2}[j.pose]):  # the paper's order of the rules
        t = next(t for t in tasks if j.id in out[t])
        rule = f"tong pose {j.pose} joints go to one robot" if j.pose != 0 else "either pose: the nearer robot"
        trace.append({"step": len(trace), "joint": j.id, "to": t, "rule": rule})
    if len(tasks) < 2:
        return out, trace
    out, trace = _balance(cell, tasks, reach, specs, out, trace, robot_time, estimate, options, prefetch)
    if len(starts) > 1:
        return _next_mapping(cell, tasks, reach, specs, starts[1], out, trace, robot_time, estimate, options,
                             prefetch)
    return out, trace


def _next_mapping(cell: Cell, tasks: list[str], reach: dict, specs: dict, start: tuple, out: dict, trace: list,
                  robot_time, estimate, options: AssignOptions, prefetch) -> tuple[dict[str, list[int]], list[dict]]:
    """The next best mapping of the pose groups (``start``), balanced too: the better of it
    and the balanced ``out``, recorded in the trace."""
    alt_trace = [{"step": 0, "rule": "alternative: the next best mapping of the tong pose groups, "
                  + ", ".join(f"pose {p} -> {t}" for p, t in start[2].items())}]
    alt, alt_trace = _balance(cell, tasks, reach, specs, start[3], alt_trace, robot_time, estimate, options,
                              prefetch)
    if alt_trace[-1]["makespan_s"] < trace[-1]["makespan_s"] - 1e-6:
        for rec in alt_trace:
            rec["step"] = len(trace)
            trace.append(rec)
        trace.append({"step": len(trace), "rule": "kept the alternative mapping of the pose groups (shorter "
                      "makespan)", "makespan_s": alt_trace[-1]["makespan_s"]})
        return alt, trace
    trace.append({"step": len(trace), "rule": "the alternative mapping of the pose groups was tried and was not "
                  "shorter", "makespan_s": alt_trace[-1]["makespan_s"]})
    return out, trace


def _balance(cell, tasks, reach, specs, out, trace, robot_time, estimate, options, prefetch):
    out = {t: list(v) for t, v in out.items()}
    prefetch([(t, out[t]) for t in tasks])
    times = {t: robot_time(t, out[t]) for t in tasks}
    trace.append({"step": len(trace), "rule": "balance: start", "times_s": {t: round(v, 3) for t, v in times.items()},
                  "makespan_s": round(max(times.values()), 3)})
    tried: set[int] = set()
    while True:
        slow = max(tasks, key=lambda t: times[t])
        movable = [jid for jid in out[slow] if jid not in tried and cell.joint(jid).pose == 0
                   and any(t != slow for t in reach[jid])]
        if not movable or len(out[slow]) <= 1:
            break
        jid = max(movable, key=lambda k: _distance(cell, specs[slow], cell.joint(k)))
        fast = min((t for t in reach[jid] if t != slow), key=lambda t: (times[t], tasks.index(t)))
        tried.add(jid)
        new_slow = [k for k in out[slow] if k != jid]
        new_fast = out[fast] + [jid]
        prefetch([(slow, new_slow), (fast, new_fast)])
        t_slow, t_fast = robot_time(slow, new_slow), robot_time(fast, new_fast)
        before, after = max(times.values()), max({**times, slow: t_slow, fast: t_fast}.values())
        keep = after < before - 1e-6
        trace.append({"step": len(trace), "joint": jid, "from": slow, "to": fast,
                      "rule": "balance: farthest movable joint of the slower robot",
                      "times_s": {slow: round(t_slow, 3), fast: round(t_fast, 3)},
                      "makespan_s": round(after, 3), "kept": keep})
        if not keep:
            break
        out[slow], out[fast] = new_slow, new_fast
        times[slow], times[fast] = t_slow, t_fast
    # then (beyond the paper) local search, and a few perturbations of its result
    out, times, records = _local_search(cell, tasks, reach, specs, out, times, robot_time, estimate, options,
                                        prefetch)
    for rec in records:
        trace.append(dict(rec, step=len(trace)))
    rng = np.random.default_rng(len(cell.joints))
    kicks = options.kicks if len(cell.joints) <= options.kick_max_joints else 0
    couples = list(itertools.combinations(tasks, 2))
    for kick in range(kicks):
        a, b = couples[kick % len(couples)]
        ma = [j for j in out[a] if cell.joint(j).pose == 0 and b in reach[j]]
        mb = [j for j in out[b] if cell.joint(j).pose == 0 and a in reach[j]]
        if len(ma) < 2 or len(mb) < 2:
            continue
        ga = [int(j) for j in rng.choice(ma, 2, replace=False)]
        gb = [int(j) for j in rng.choice(mb, 2, replace=False)]
        start = {**out, a: sorted([j for j in out[a] if j not in ga] + gb),
                 b: sorted([j for j in out[b] if j not in gb] + ga)}
        prefetch([(t, start[t]) for t in tasks])
        t0 = {t: robot_time(t, start[t]) for t in tasks}
        alt, alt_times, alt_records = _local_search(cell, tasks, reach, specs, start, t0, robot_time, estimate,
                                                    options, prefetch)
        keep = _objective(alt_times) < _objective(times)
        trace.append({"step": len(trace), "rule": f"balance: perturbation {kick + 1}: swap joints {ga} with {gb}, "
                      "then local search", "makespan_s": round(max(alt_times.values()), 3), "kept": keep})
        if keep:
            for rec in alt_records:
                trace.append(dict(rec, step=len(trace)))
            out, times = alt, alt_times
    trace.append({"step": len(trace), "rule": "balance: done", "times_s": {t: round(v, 3) for t, v in times.items()},
                  "makespan_s": round(max(times.values()), 3)})
    return out, trace


def _objective(times: dict) -> tuple[float, float]:
    """Makespan first, then the total time (s), rounded so equal plans compare equal."""
    return (round(max(times.values()), 9), round(sum(times.values()), 9))


def _local_search(cell, tasks, reach, specs, out, times, robot_time, estimate, options, prefetch):
    """The best single move of a movable joint either way, or swap of two movable joints,
    between any two robots, while one improves ``_objective``; candidates are the movable
    joints nearest the other robot. Returns (assignment, times, trace records)."""
    out = {t: list(v) for t, v in out.items()}
    times = dict(times)
    records = []

    def movable(src: str, dst: str) -> list[int]:
        ids = [jid for jid in out[src] if cell.joint(jid).pose == 0 and dst in reach[jid]]
        ids.sort(key=lambda k: _distance(cell, specs[dst], cell.joint(k)))
        return ids[:options.best_move_candidates]

    couples = list(itertools.combinations(tasks, 2))
    for _ in range(4 * len(cell.joints)):
        best = None
        current = _objective(times)
        moves, swaps = [], []
        for a, b in couples:
            ma, mb = movable(a, b), movable(b, a)
            moves += [(a, b, [j], []) for j in ma] + [(b, a, [j], []) for j in mb]
            swaps += [(a, b, [ja], [jb]) for ja in ma[:options.swap_candidates] for jb in mb[:options.swap_candidates]]
        changes = [o for o in moves + swaps if len(out[o[0]]) > len(o[2]) or o[3]]
        batches = [changes]
        if estimate is not None:
            def screened(o):
                src, dst, give_ids, take_ids = o
                return _objective({**times, src: estimate(src, out[src], give_ids, take_ids),
                                   dst: estimate(dst, out[dst], take_ids, give_ids)})
            ranked = sorted(changes, key=screened)
            size = options.screen
            batches = [ranked[i:i + size] for i in range(0, min(len(ranked), size * options.screen_batches), size)]
        for batch in batches:
            sets = []
            for src, dst, give_ids, take_ids in batch:
                sets += [(src, [k for k in out[src] if k not in give_ids] + take_ids),
                         (dst, [k for k in out[dst] if k not in take_ids] + give_ids)]
            prefetch(sets)
            for src, dst, give_ids, take_ids in batch:
                new_src = [k for k in out[src] if k not in give_ids] + take_ids
                new_dst = [k for k in out[dst] if k not in take_ids] + give_ids
                cand = {src: robot_time(src, new_src), dst: robot_time(dst, new_dst)}
                score = _objective({**times, **cand})
                if score < current and (best is None or score < best[0]):
                    best = (score, src, dst, give_ids, take_ids, new_src, new_dst, cand)
            if best is not None:
                break
        if best is None:
            break
        _, src, dst, give_ids, take_ids, new_src, new_dst, cand = best
        out[src], out[dst] = sorted(new_src), sorted(new_dst)
        times.update(cand)
        rec = {"joint": give_ids[0], "from": src, "to": dst}
        if take_ids:
            rec.update({"swapped_with": take_ids[0], "rule": "balance: swap two joints between the robots"})
        else:
            rec["rule"] = "balance: the move that shortens the makespan most"
        rec.update({"times_s": {t: round(v, 3) for t, v in times.items()}, "makespan_s": round(max(times.values()), 3),
                    "kept": True})
        records.append(rec)
    return out, times, records
