"""``plan_cell``: the pipeline from a loaded cell to a checked, timed Plan, as a list of
stages: home checks -> avoid (the part's grid, fixture distances) -> reach (every IK
candidate of every joint, with a clean linear approach) -> time estimates -> assign
-> per assignment ``coordinate_assignment``: order (sequencer on a cost matrix that
includes detours and reversals), configuration choice and program (routed air
moves, whole-arm checked motions), timing, and the rendezvous of every pair of robots -> the
better of the balanced and the nearest-robot split -> the plain-data Plan. Each
stage is a function of its own module; this one wires them (``Stages`` holds what
the stages after the assignment share) and reports progress.
"""

from __future__ import annotations

import copy
import dataclasses
import functools
import hashlib
import math
from dataclasses import dataclass
from collections.abc import Callable

import numpy as np

from weldop.avoid.route import (REGION_MARGIN, AirPath, AvoidContext, air_path, make_context, packed_context,
                                point_key, unpacked_context)
from weldop.cell.model import Cell, Tool
from weldop.collision.arm import ArmCollision, build_arm_collision, clearance
from weldop.collision.motion import clearance_check
from weldop.errors import InputError, PlanningError
from weldop.kinematics import Robot
from weldop.kinematics import load_robot
from weldop import warmup
from weldop.parallel import Helper
from weldop.plan.assign import AssignOptions, assign_joints
from weldop.plan.reach import PoseReach, ReachOptions, joint_reach
from weldop.plan.costs import approach_point, cost_problem, joint_times
from weldop.plan.model import Plan, RobotPlan, ToolLoad
from weldop.plan.options import PlannerOptions, SequencingOptions, planner_options
from weldop.avoid.detour import DetourOptions, detour_combos
from weldop.avoid.rrt import TightenOptions
from weldop.plan.program import (AirMoveFailure, detour_vias, detours_to_tighten, find_detours, home_pose,
                                 joint_space_move, name_vias, plan_program, quickest_detours, tightened_detour,
                                 seed_for, to_steps)
from weldop.plan.interlock import plan_syncs, write_interlocks
from weldop.plan.jerk import rest_to_rest_time
from weldop.collision.pair import PairDistance
from weldop.plan.schedule import Timeline, clock_minimum, crowding, joint_windows, time_program, tool_reach
from weldop.plan.timing import tcp_lengths
from weldop.sequence import Problem, solve
from weldop.sequence.gcpso import polish

Progress = Callable[[str], None]


def tool_load(tool: Tool) -> ToolLoad:
    """The tooldata the controller needs of the cell's tool (inertia as given or estimated)."""
    return ToolLoad(tool.name, tool.tcp, tool.mass_kg, tool.cog, tool.inertia())


def input_hash(cell: Cell) -> str:
    """sha256 of the cell file and the contents of every file it names (not their paths),
    so moving a cell folder does not change the programs."""
    h = hashlib.sha256()
    for f in cell.input_files():
        data = f.read_bytes()
        h.update(len(data).to_bytes(8, "little"))
        h.update(data)
    return h.hexdigest()


def reach(cell: Cell, robots: list[Robot], arms: list,
          options: ReachOptions = ReachOptions()) -> dict[tuple[str, int], list[PoseReach]]:
    """Per (task, joint id) the planner's reach of every allowed tong pose."""
    return {(r.task, j.id): joint_reach(cell, r, ac, j, options) for r, ac in zip(robots, arms) for j in cell.joints}


def candidates_of(reports: dict[tuple[str, int], list[PoseReach]]) -> dict[tuple[str, int], list]:
    """Per (task, joint id) every usable candidate, over the allowed tong poses."""
    return {k: [c for p in poses for c in p.candidates] for k, poses in reports.items()}


def unreached_error(cell: Cell, reports: dict, unreached: list) -> InputError:
    """One line: which joints no robot reaches, and why for the first of them."""
    ids = ", ".join(str(j.id) for j in unreached)
    first = unreached[0]
    why = "; ".join(f"{p.task} pose {p.tong_pose}: {p.reason}" for (task, jid), poses in reports.items()
                    if jid == first.id for p in poses)
    return InputError(str(cell.path), first.key if len(unreached) == 1 else "weld_joints",
                      f"no robot reaches weld joint(s) {ids} in an allowed pose (joint {first.id}: {why}; "
                      "run weldop check for every joint)")


def order_joints(cell: Cell, robot: Robot, ctx: AvoidContext, joint_ids: list[int], seed: int,
                 index: int, candidates: dict, memo: dict | None = None, forbidden: set | None = None,
                 options: SequencingOptions = SequencingOptions(), measured: dict | None = None,
                 start: list[int] | None = None) -> tuple[list[int], np.ndarray, dict]:
    """Order by the cell's sequencer (default gcpso-ls) on ``cost_problem``, exactly for
    at most ``options.exact_up_to`` joints; then the pairs
    the order uses get their ant-colony routes and the order is solved again, until it
    uses only pairs whose programmed route is known (at most ``options.refine_rounds`` rounds).
    ``measured``: air moves' programmed times (s) the costs keep to (``cost_problem``);
    with ``start`` (an order of ``joint_ids``), gcpso-ls's iterated local search runs
    from it instead of the swarm (``polish``; the curve is then empty; other sequencers
    solve afresh). Returns the order, the sequencer's curve and the estimated time (s)
    of each of the order's moves, by joint pair (None: home)."""
    if not joint_ids:
        return [], np.zeros(0), {}
    proc = cell.process
    exact: dict = {}
    for a, b in forbidden or ():  # moves known to be impossible: the estimate's prohibitive cost
        pa = home_pose(cell, robot)[:3, 3] if a is None else approach_point(cell, a)
        pb = home_pose(cell, robot)[:3, 3] if b is None else approach_point(cell, b)
        exact[(a, b)] = AirPath((), (), 100.0 * max(float(np.linalg.norm(pb - pa)), 1.0), "none")
    order, curve = None, np.zeros(0)
    home = home_pose(cell, robot)[:3, 3]
    for rnd in range(options.refine_rounds):
        problem = cost_problem(cell, robot, ctx, joint_ids, exact, candidates, memo=memo, measured=measured)
        if start is not None and proc.sequencer == "gcpso-ls" and len(joint_ids) > options.exact_up_to:
            pos = {j: i for i, j in enumerate(joint_ids)}
            found, _ = polish(problem, [pos[j] for j in start], [seed, index, rnd, 1])
            new = start = [joint_ids[i] for i in found]
        else:
            res = solve(problem, proc.sequencer, proc.sequencer_population, proc.sequencer_iterations,
                        np.random.default_rng([seed, index, rnd]), exact_up_to=options.exact_up_to)
            new = [joint_ids[i] for i in res.order]
            curve = res.curve
        pairs = list(zip([None] + new, new + [None]))
        missing = [p for p in pairs if p not in exact and p[::-1] not in exact]
        if not missing and new == order:
            break
        order = new
        for a, b in missing:
            pa = home if a is None else approach_point(cell, a)
            pb = home if b is None else approach_point(cell, b)
            label = f"from {'home' if a is None else f'joint {a}'} to {'home' if b is None else f'joint {b}'}"
            exact[(a, b)] = air_path(ctx, pa, pb, seed_for(seed, a, b), label)
    return order, curve, move_estimates(problem, joint_ids, order)


def move_estimates(problem: Problem, joint_ids: list[int], order: list[int]) -> dict:
    """The estimated time (s) of each move of ``order`` in ``problem``, by joint pair (None: home)."""
    index = {j: i for i, j in enumerate(joint_ids)}
    out = {(None, order[0]): float(problem.start_cost[index[order[0]]]),
           (order[-1], None): float(problem.end_cost[index[order[-1]]])}
    for a, b in zip(order[:-1], order[1:]):
        out[(a, b)] = float(problem.cost[index[a], index[b]])
    return out


@dataclass
class Coordinated:
    """One assignment sequenced, programmed, timed and coordinated."""

    programs: list  # RobotProgram per robot
    timelines: list
    robot_clear: float  # m, on the planned clock (NaN until ``with_robot_clearance``)
    interlocks: list
    trace: list  # assignment_trace records of this stage (the second robot's direction)
    end: float  # s, plan end on the coordinated clock
    error: InputError | None = None
    robot_clear_any_timing: float = math.inf  # m, over every timing the rendezvous allow
    directions: int = 1  # the second robot's directions coordinated (2: as sequenced and reversed)
    uncoordinated: bool = False  # not coordinated: ``end`` is its longest own cycle, no earlier than the plan to beat


class RobotTimes:
    """The assignment's quick estimate of a robot's time for a set of joints (s, in
    ``model``, default the cell's time model): gcpso-ls on one cost matrix per robot over
    every joint it reaches, sub-indexed per call, plus each joint's own time; cached per
    joint set. ``estimate`` screens a change without solving: the known tour with joints
    spliced out and the new ones put in at their cheapest places. ``memos`` (per task)
    keep the leg times for the sequencing stage."""

    def __init__(self, cell: Cell, robots: list[Robot], candidates: dict, ctx: AvoidContext, seed: int,
                 model: str | None = None, memos: dict | None = None,
                 options: AssignOptions = AssignOptions()) -> None:
        self.cell, self.candidates, self.ctx, self.seed, self.options = cell, candidates, ctx, seed, options
        self.model = model or cell.process.time_model
        self.memos = {} if memos is None else memos
        self.by_task = {r.task: (i, r) for i, r in enumerate(robots)}
        self.full: dict[str, tuple[dict[int, int], Problem, np.ndarray]] = {}
        self.seen: dict[tuple, tuple[float, list[int]]] = {}

    def matrix(self, task: str) -> tuple[dict[int, int], Problem, np.ndarray]:
        """(index of each joint id, cost Problem over every joint the robot reaches, own times)."""
        if task not in self.full:
            _, robot = self.by_task[task]
            ids = [j.id for j in self.cell.joints if self.candidates[(task, j.id)]]
            p = cost_problem(self.cell, robot, self.ctx, ids, {}, self.candidates, self.model,
                             self.memos.setdefault(task, {}))
            own = joint_times(self.cell, robot, ids, self.candidates, self.model)
            self.full[task] = ({j: i for i, j in enumerate(ids)}, p, own)
        return self.full[task]

    def __call__(self, task: str, joint_ids: list[int]) -> float:
        return self.solved(task, joint_ids)[0]

    def knows(self, task: str, joint_ids: list[int]) -> bool:
        return (task, tuple(sorted(joint_ids))) in self.seen

    def remember(self, task: str, joint_ids: list[int], result: tuple[float, list[int]]) -> None:
        """``solved``'s result for the set, found in another process."""
        self.seen[(task, tuple(sorted(joint_ids)))] = result

    def solved(self, task: str, joint_ids: list[int]) -> tuple[float, list[int]]:
        """(time s, the order of the joints) of the set, cached."""
        if not joint_ids:
            return 0.0, []
        key = (task, tuple(sorted(joint_ids)))
        if key not in self.seen:
            index, _ = self.by_task[task]
            pos, p, own = self.matrix(task)
            k = [pos[j] for j in key[1]]
            problem = Problem(p.cost[np.ix_(k, k)], p.start_cost[k], p.end_cost[k])
            res = solve(problem, "gcpso-ls", self.options.quick_population, self.options.quick_iterations,
                        np.random.default_rng([self.seed, index, 99]),
                        kicks_per_node=self.options.quick_kicks_per_node)
            self.seen[key] = (res.cost + float(own[k].sum()), [key[1][i] for i in res.order])
        return self.seen[key]

    def estimate(self, task: str, joint_ids: list[int], removed: list[int], added: list[int]) -> float:
        """Approximate time (s) of ``joint_ids`` minus ``removed`` plus ``added``."""
        t, tour = self.solved(task, joint_ids)
        pos, p, own = self.matrix(task)
        seq = [pos[j] for j in tour]

        def c(i: int, k: int) -> float:  # -1: home
            if i < 0 and k < 0:
                return 0.0
            return float(p.start_cost[k] if i < 0 else p.end_cost[i] if k < 0 else p.cost[i, k])

        for j in removed:
            i = seq.index(pos[j])
            prev, nxt = (seq[i - 1] if i > 0 else -1), (seq[i + 1] if i + 1 < len(seq) else -1)
            t += c(prev, nxt) - c(prev, seq[i]) - c(seq[i], nxt) - float(own[seq[i]])
            del seq[i]
        for j in added:
            x = pos[j]
            ext = np.array([-1] + seq + [-1])
            prev, nxt = ext[:-1], ext[1:]
            into = np.where(prev < 0, p.start_cost[x], p.cost[prev, x])
            out_ = np.where(nxt < 0, p.end_cost[x], p.cost[x, nxt])
            gone = np.array([c(int(a), int(b)) for a, b in zip(prev, nxt)])
            best = int(np.argmin(into + out_ - gone))
            t += float((into + out_ - gone)[best]) + float(own[x])
            seq.insert(best, x)
        return t


def choose_direction(cell: Cell, robots: list[Robot], times: RobotTimes, orders: list[list[int]]):
    """The second robot's order, as sequenced or reversed (the same time: home -> ... ->
    home on symmetric costs), whichever keeps the two robots' tools apart for longer,
    judged from the estimated time windows of the joints (``schedule.crowding``), so
    that fewer interlocks are needed. Returns (order, crowding as sequenced, reversed)."""
    clash = sum(tool_reach(r.spec.tool) for r in robots) + cell.process.clearance_margin
    wobj = cell.workpiece.pose

    def windows(task, order):
        pos, p, own = times.matrix(task)
        return joint_windows(p, own, [pos[j] for j in order])

    def positions(order):
        return np.array([(wobj @ np.append(cell.joint(j).position, 1.0))[:3] for j in order]).reshape(-1, 3)

    a, b = orders
    wa, pa = windows(robots[0].task, a), positions(a)
    forward = crowding(wa, pa, windows(robots[1].task, b), positions(b), clash)
    backward = crowding(wa, pa, windows(robots[1].task, b[::-1]), positions(b[::-1]), clash)
    return (b[::-1] if backward < forward - 1e-9 else b), forward, backward


@dataclass
class Stages:
    """What every stage after the assignment reads: the cell and its robots, their
    collision models, the avoidance context, each joint's IK candidates, the time
    estimates and the seed (the values plan_cell computed once)."""

    cell: Cell
    robots: list[Robot]
    arms: list  # ArmCollision per robot
    ctx: AvoidContext
    candidates: dict  # (task, joint id) -> IK candidates
    robot_time: RobotTimes
    memos: dict  # task -> leg-time memo of the cost matrices
    seed: int
    progress: Progress
    options: PlannerOptions = PlannerOptions()
    helper: Helper | None = None  # the plan's helper process (this process's copy only)
    air_moves: dict = dataclasses.field(default_factory=dict)  # task -> the air moves built (build_program's legs)
    sequenced: dict = dataclasses.field(default_factory=dict)  # _sequence_job's results (this process's)
    conflicts: dict = dataclasses.field(default_factory=dict)  # plan_syncs' unit pairs looked at (this process's)
    helper_reach: set = dataclasses.field(default_factory=set)  # the (task, joint id) whose reach the helper found

    def side_by_side(self, fn, argsets: list[tuple]) -> list:
        """fn(stages, *args) per argset, the first in the helper process (or all here)."""
        if self.helper is None:
            return [fn(self, *a) for a in argsets]
        return self.helper.side_by_side(fn, argsets)


@dataclass
class Built:
    """A robot's program for one order: the checked targets and their timeline, or the air
    move no attempt could make (``failure``) and the refusal's text."""

    raws: list | None  # program.Raw targets
    timeline: Timeline | None
    failure: AirMoveFailure | None = None
    message: str = ""


@dataclass
class RobotProgram:
    """One robot's coordinated program: its order, the sequencer's convergence curve, its
    collision model and the checked targets."""

    robot: Robot
    order: list[int]
    curve: np.ndarray
    arm: ArmCollision
    raws: list


@dataclass(frozen=True)
class Syncs:
    """The rendezvous of the programs (``plan_syncs``), or the error when none keep them apart."""

    at_steps: list | None  # meets (x, step of x, y, step of y) in run order; None with ``error``
    end: float  # s
    clock_clearance: float  # m
    any_timing_clearance: float  # m
    error: InputError | None = None


def program_robot(env: Stages, index: int, order: list[int]) -> Built:
    """One robot's checked program and its timeline for ``order``, or the air move that
    has no collision-free attempt."""
    cell, robot = env.cell, env.robots[index]
    raws, failure, message = plan_program(cell, robot, env.arms[index], env.ctx, order,
                                          [env.candidates[(robot.task, j)] for j in order], env.seed,
                                          env.options.program, env.air_moves.setdefault(robot.task, {}))
    if raws is None:
        return Built(None, None, failure, message)
    return Built(raws, timed_program(env, index, raws))  # the rows keep the programmed path's clearance


def timed_program(env: Stages, index: int, raws: list) -> Timeline:
    """The timeline of robot ``index``'s targets (their corner zones set first): Ruckig
    segments, fly-by through via and transition points whose timed motion passes the
    whole-arm check."""
    robot, proc = env.robots[index], env.cell.process
    corner_zones(raws, proc.air_zone, proc.clearance_margin)
    limits = [proc.approach_speed if r.speed == "approach" else proc.tcp_speed for r in raws]
    flyby = [r.kind in ("via", "transition") and r.zone != "fine" for r in raws]
    return time_program(robot, [r.q for r in raws], limits, [r.dwell for r in raws], flyby,
                        clearance_check(env.arms[index], proc.clearance_margin),
                        env.memos.setdefault(("stretches", robot.task), {}))


def unused_copy(built: Built | None) -> Built | None:
    """A built program as it was built: its own targets and a timeline without the waits
    and interlocks a coordination writes into it (the segments are shared: never changed)."""
    if built is None or built.raws is None:
        return built
    tl = built.timeline
    timeline = Timeline(list(tl.segments), list(tl.dwell), [0.0] * len(tl.segments), clearance=dict(tl.clearance))
    return dataclasses.replace(built, raws=[copy.copy(r) for r in built.raws], timeline=timeline)


def programmed_moves(built: Built) -> dict:
    """The time (s) of each air move of a built program on its own clock (no waits), by
    joint pair (None: home): from the retract point (or home) to the next approach point
    (or home), its via points included."""
    raws, segments = built.raws, built.timeline.segments
    out, start, t = {}, 0, 0.0
    for k in range(1, len(raws)):
        t += segments[k].duration
        kind = raws[k].kind
        if kind in ("approach", "home"):
            out[(raws[start].joint_id, raws[k].joint_id)] = t
        if kind in ("retract", "home"):
            start, t = k, 0.0
        elif kind in ("approach", "weld"):
            t = 0.0
    return out


def _sequence_job(env: Stages, index: int, joint_ids: list[int], forbidden: set, longest: float = 0.0):
    """The robot's order, its program (None if an air move of it has no collision-free
    attempt: the caller sequences again) and the routes found on the way (for the other
    process's cache). Air moves the program measures more than
    ``sequencing.measured_slack`` slower than their estimate raise their cost, and the
    order is solved again (``sequencing.measured_rounds`` times); the quickest program is
    kept (with the first order's sequencer curve). A round whose program ends more than
    ``sequencing.measured_within`` below ``longest`` (s: the longest estimated time of the
    other robots) is the last: the robot does not set the cycle."""
    known, robot, options = set(env.ctx.cache), env.robots[index], env.options.sequencing

    def ordered(measured, start=None):
        return order_joints(env.cell, robot, env.ctx, joint_ids, env.seed, index, env.candidates,
                            env.memos.setdefault(robot.task, {}), forbidden, options, measured, start)

    measured: dict = {}
    order, curve, estimates = ordered(measured)
    best = None  # (order, curve, built): set by the first round, replaced only by a quicker program
    tried = set()
    for rnd in range(options.measured_rounds + 1):
        tried.add(tuple(order))
        built = program_robot(env, index, order)
        if built.raws is None:
            best = best or (order, curve, built)
            break
        if best is None or built.timeline.end() < best[2].timeline.end() - 1e-9:
            best = (order, curve, built)
        slower = {pair: t for pair, t in programmed_moves(built).items()  # home -> home (no joints): none
                  if t > estimates.get(pair, math.inf) + options.measured_slack and measured.get(pair, 0.0) < t}
        off_cycle = built.timeline.end() < (1.0 - options.measured_within) * longest
        if not slower or rnd == options.measured_rounds or off_cycle:
            break
        measured.update(slower)
        order, _, estimates = ordered(measured, order)
        if tuple(order) in tried:
            break
    return best, {k: v for k, v in env.ctx.cache.items() if k not in known}


def _programs_job(env: Stages, index: int, order: list[int], other: list[int] | None, built: Built | None = None):
    """The robot's program for its order (``built`` when the sequencing built it), and
    (the helper's share) the second robot's for ``other``, its order the other way round."""
    out = [built if built is not None else program_robot(env, index, order)]
    if other is not None:
        out.append(program_robot(env, 1, other))
    return out


def sequence_and_program(env: Stages, assignment: dict[str, list[int]], trace: list[dict],
                         both_directions: bool = False):
    """Order every robot's joints and build its program; a robot whose program has an
    impossible air move is sequenced again without that move (``sequencing.retries`` times).
    The second robot's order is also programmed the other way round where the estimate
    sees the robots near each other either way, or with ``both_directions``.
    Returns (orders as (order, curve), built programs per robot, the second robot's
    other direction or None); built[0] holds that direction's program second."""
    cell, robots, ctx = env.cell, env.robots, env.ctx
    for robot in robots:
        n = len(assignment[robot.task])
        exact = n <= env.options.sequencing.exact_up_to
        env.progress(f"sequence {robot.task}: {n} joints, {'exact' if exact else cell.process.sequencer}")
    forbidden: list[set] = [set() for _ in robots]  # air moves no attempt could make, per robot
    history: list = []  # (robot index, (failure, message)) of every round
    for _ in range(env.options.sequencing.retries + 1):
        orders, prebuilt = [], []
        estimated = [env.robot_time(r.task, assignment[r.task]) for r in robots]
        longest = [max([t for k, t in enumerate(estimated) if k != i], default=0.0) for i in range(len(robots))]
        keys = [(i, tuple(assignment[r.task]), frozenset(forbidden[i]), longest[i]) for i, r in enumerate(robots)]
        jobs = [(i, assignment[r.task], forbidden[i], longest[i]) for i, r in enumerate(robots)
                if keys[i] not in env.sequenced]
        for job, (result, routes) in zip(jobs, env.side_by_side(_sequence_job, jobs)):
            env.sequenced[keys[job[0]]] = result
            ctx.cache.update(routes)
        for key in keys:
            order, curve, built = env.sequenced[key]
            orders.append((order, curve))
            prebuilt.append(unused_copy(built))
        other = None  # the second robot's order the other way round, when it is worth planning too
        if len(robots) == 2:
            order, forward, backward = choose_direction(cell, robots, env.robot_time, [o for o, _ in orders])
            reversed_ = order != orders[1][0]
            if reversed_:
                prebuilt[1] = None
            if both_directions or min(forward, backward) > 0.0:  # near the other robot either way: keep the better
                other = order[::-1]
            orders[1] = (order, orders[1][1])
            trace.append({"rule": f"direction: {robots[1].task}'s order "
                          f"{'reversed' if reversed_ else 'kept'}, estimated time near the other robot's tool "
                          f"{forward:.3f} s as sequenced, {backward:.3f} s reversed", "kept": reversed_})
        for robot in robots:
            env.progress(f"program {robot.task}: routes, whole-arm collision checks, Ruckig jerk-limited timing")
        built = env.side_by_side(_programs_job, [(i, orders[i][0], other if i == 0 else None, prebuilt[i])
                                                 for i in range(len(robots))])
        failed = [(i, (b[0].failure, b[0].message)) for i, b in enumerate(built) if b[0].raws is None]
        if not failed:
            if other is not None and built[0][1].raws is None:  # the other direction cannot be programmed
                other = None
            return orders, built, other
        history += failed
        for i, (failure, _) in failed:  # sequence again without that move
            forbidden[i].add(failure.joints)
            trace.append({"rule": f"sequence: {robots[i].task} again without the air move {failure.label} "
                          f"(no attempt made it collision-free)"})
            env.progress(f"sequence {robots[i].task} again without the air move {failure.label}")
    key, message = _trapped(cell, robots, history) or (robots[failed[0][0]].spec.key, failed[0][1][1])
    raise PlanningError(str(cell.path), key, message)


def coordinate_assignment(env: Stages, assignment: dict[str, list[int]], both_directions: bool = False,
                          beat: float = math.inf) -> Coordinated:
    """Sequence, program, time and coordinate the robots for one assignment: the orders,
    the checked programs and timelines, and the rendezvous that keep the robots apart.
    ``end`` is the plan's end on the coordinated clock (inf, with ``error``, when the
    interlocks cannot keep the robots apart). Options whose longest own cycle already
    ends at or after ``beat`` s (waits only add to it) are not coordinated
    (``coordinate_robots``)."""
    trace: list[dict] = []
    orders, built, other = sequence_and_program(env, assignment, trace, both_directions)
    programs = [RobotProgram(robot, order, curve, ac, b[0].raws)
                for robot, (order, curve), ac, b in zip(env.robots, orders, env.arms, built)]
    timelines = [b[0].timeline for b in built]
    env.progress("time: the robots on one clock, interlocks")
    if len(programs) == 1:
        return Coordinated(programs, timelines, math.inf, [], trace, timelines[0].end())
    options = [(orders[1][0], built[1][0])]
    if other is not None:
        options.append((other, built[0][1]))
    return coordinate_robots(env, programs, timelines, options, trace, beat=beat)


def _coordinate_job(env: Stages, raws: list[list], timelines: list) -> tuple[Syncs, dict]:
    """The rendezvous of the robots' programs, or the error when no rendezvous keep them
    apart; and the unit pairs the conflict search looked at for it (``conflicts_looked``)."""
    steps = [[(r.kind, r.joint_id) for r in rs] for rs in raws]
    tasks = [r.task for r in env.robots]
    known = {pair: set(found) for pair, found in _unit_memos(env).items()}
    try:
        found = plan_syncs(timelines, steps, env.arms, env.cell.process.clearance_margin, tasks,
                           str(env.cell.path), env.options.interlocks, env.conflicts)
        syncs = Syncs(found.meets, found.end, found.clock_clearance, found.any_timing_clearance)
    except InputError as exc:
        syncs = Syncs(None, math.inf, math.inf, math.inf, exc)
    return syncs, {pair: {k: v for k, v in found.items() if k not in known.get(pair, ())}
                   for pair, found in _unit_memos(env).items()}


def _unit_memos(env: Stages) -> dict:
    """The conflict search's memos of unit pairs, per pair of tasks (``plan_syncs``' memo
    also holds each task's samples and part placements: arrays, kept where they were made)."""
    return {key: found for key, found in env.conflicts.items() if key[0] != "samples"}


def _keep_conflicts_job(env: Stages, looked: dict) -> None:
    """Keep the unit pairs another process looked at (the same answers: a unit pair's
    answer is a function of its samples and the margin alone)."""
    for pair, found in looked.items():
        memo = env.conflicts.setdefault(pair, {})
        for key, answer in found.items():
            memo.setdefault(key, answer)


def share_conflicts(env: Stages, looked: list[dict]) -> None:
    """Each process keeps the unit pairs the other looked at (``looked``: per job of the
    batch just run, the first the helper's where there were two or more): the next batch
    (a robot's phase shifts, the nearest-robot split) then finds in either process what
    both found."""
    if env.helper is None or env.helper.pool is None:
        return
    if len(looked) > 1:  # the first job ran in the helper
        _keep_conflicts_job(env, looked[0])
        looked = looked[1:]
    mine: dict = {}
    for found in looked:
        for pair, entries in found.items():
            mine.setdefault(pair, {}).update(entries)
    env.side_by_side(_keep_conflicts_job, [(mine,), ({},)])


def coordinate_robots(env: Stages, programs: list[RobotProgram], timelines: list,
                      options: list[tuple[list, Built]], trace: list[dict], directions: bool = True,
                      index: int = 1, beat: float = math.inf) -> Coordinated:
    """The rendezvous of the robots for each option of robot ``index``'s program ((order,
    built): the second robot's as sequenced, and the other way round when both were built,
    or, not ``directions``, other orders), the earliest plan end kept; the exact
    robot-robot clearance (every pair) on the clock of the result. An option whose
    longest own cycle ends at or after ``beat`` s cannot give an earlier plan (waits only
    add to the cycles) and is not coordinated; where none is left, the result is
    ``uncoordinated`` with that cycle as its ``end``."""
    own = [max(b.timeline.end() if k == index else t.end() for k, t in enumerate(timelines)) for _, b in options]
    if min(own) >= beat - 1e-9:
        return Coordinated(programs, timelines, math.inf, [], trace, min(own), uncoordinated=True)
    left = [k for k in range(len(options)) if own[k] < beat - 1e-9]
    if directions and len(options) == 2 and len(left) == 1:
        gone = 1 - left[0]
        trace.append({"rule": f"direction: {env.robots[1].task}'s order {('as chosen', 'the other way')[gone]} "
                      f"not coordinated: the longest own cycle with it ends at {own[gone]:.3f} s, no earlier "
                      f"than the plan to beat ({beat:.3f} s)", "kept": left[0] == 1})
        directions = False
    options = [options[k] for k in left]
    jobs = []
    for _, b in options:
        raws = [p.raws for p in programs]
        tls = list(timelines)
        raws[index], tls[index] = b.raws, b.timeline
        jobs.append((raws, tls))
    answers = env.side_by_side(_coordinate_job, jobs)
    share_conflicts(env, [looked for _, looked in answers])
    results: list[Syncs] = [syncs for syncs, _ in answers]
    best = min(range(len(options)), key=lambda k: (results[k].end, k))
    if results[best].at_steps is None:
        return Coordinated(programs, timelines, math.inf, [], trace, math.inf, results[0].error)
    if directions and len(options) == 2:
        ends = ", ".join(f"{results[k].end:.3f} s {('as chosen', 'the other way')[k]}" for k in range(2))
        trace.append({"rule": f"direction: both of {env.robots[1].task}'s directions "
                      f"coordinated: plan end {ends}", "kept": best == 1})
    order, chosen = options[best]
    programs[index] = dataclasses.replace(programs[index], order=order, raws=chosen.raws)
    timelines[index] = chosen.timeline
    interlocks = write_interlocks(timelines, results[best].at_steps)
    return Coordinated(programs, timelines, math.nan, interlocks, trace, results[best].end, None,
                       results[best].any_timing_clearance, len(options))


def with_robot_clearance(run: Coordinated) -> Coordinated:
    """The plan with its exact robot-robot clearance (m, every pair, on its clock), found
    only for the plan chosen (``coordinate_robots`` leaves it unset, NaN)."""
    programs, timelines = run.programs, run.timelines
    if len(programs) < 2:
        return run
    clear = min(clock_minimum(timelines[x], timelines[y], PairDistance(programs[x].arm, programs[y].arm))
                for x in range(len(programs)) for y in range(x + 1, len(programs)))
    return dataclasses.replace(run, robot_clear=clear)


def corner_zones(raws: list, air_zone: float, margin: float) -> None:
    """A via or transition point whose motions in and out keep less than the air zone
    plus the margin gets a smaller zone (whole mm, "air5" = 5 mm), or ``fine`` (a stop)
    under 1 mm: the controller cuts the corner by up to the zone radius, which the
    clearance checks (of the programmed joint paths) do not see."""
    for k, r in enumerate(raws[:-1]):
        if r.kind not in ("via", "transition") or r.zone != "air":
            continue
        room = min(r.clearance, raws[k + 1].clearance) - margin  # m the corner may cut
        if room < air_zone - 1e-9:
            mm = math.floor(room * 1000.0 + 1e-9)
            r.zone = "fine" if mm < 1 else f"air{mm}"


def _trapped(cell: Cell, robots: list[Robot], history: list) -> tuple[str, str] | None:
    """(key, message) for failures that all leave (or all reach) the same joint of one
    robot: that joint's configuration is the trap, not the moves; None otherwise."""
    if len({i for i, _ in history}) != 1:
        return None
    for end, word in ((0, "out of"), (1, "into")):
        ends = {f.joints[end] for _, (f, _) in history}
        if len(ends) == 1 and None not in ends:
            jid = ends.pop()
            others = sorted({f.joints[1 - end] for _, (f, _) in history}, key=lambda j: -1 if j is None else j)
            names = ", ".join("home" if j is None else f"joint {j}" for j in others)
            f, message = history[-1][1]
            last = message.split(": ", 1)[1].split(". Run weldop check", 1)[0]
            task = robots[history[0][0]].task
            return cell.joint(jid).key, (f"{task}: every air move {word} joint {jid} that was tried "
                                         f"({'to' if end == 0 else 'from'} {names}) collides, so the arm is boxed "
                                         f"in there; last: {last}. Change joint {jid}'s normal or tong pose, or "
                                         "move the robot")
    return None


def nearest_split(cell: Cell, robots: list[Robot], candidates: dict,
                  assignment: dict[str, list[int]]) -> dict[str, list[int]] | None:
    """The assignment with every movable joint (either pose, reached by another robot) given
    to the robot whose base is nearest of those that reach it, the others as they are: the split that keeps the robots
    in their own halves. None when it equals ``assignment``."""
    tasks = [r.task for r in robots]
    out = {t: [] for t in tasks}
    for task in tasks:
        for jid in assignment[task]:
            joint = cell.joint(jid)
            to = task
            reachers = [u for u in tasks if candidates[(u, jid)]]
            if joint.pose == 0 and len(reachers) > 1:
                p = (cell.workpiece.pose @ np.append(joint.position, 1.0))[:3]
                to = min(reachers, key=lambda u: float(np.linalg.norm(p - cell.robots[tasks.index(u)].base[:3, 3])))
            out[to].append(jid)
    out = {t: sorted(v) for t, v in out.items()}
    if all(not v for v in out.values()) or out == {t: sorted(v) for t, v in assignment.items()}:
        return None
    return out


def check_home_limits(cell: Cell, robots: list[Robot]) -> None:
    for r in robots:
        out = np.flatnonzero((r.spec.home < r.lower - 1e-9) | (r.spec.home > r.upper + 1e-9))
        if len(out):
            k = int(out[0])
            raise InputError(str(cell.path), f"{r.spec.key}.home_deg[{k}]",
                             f"expected axis {k + 1} within its joint limits {math.degrees(r.lower[k]):g} to "
                             f"{math.degrees(r.upper[k]):g} deg, got {math.degrees(r.spec.home[k]):g}")


def check_home_clearance(cell: Cell, robots: list[Robot], arms: list) -> None:
    for r, ac in zip(robots, arms):
        at_home = clearance(ac, r.spec.home)
        if at_home.distance < cell.process.clearance_margin:
            raise InputError(str(cell.path), f"{r.spec.key}.home_deg",
                             f"{r.task} at home: {at_home.text()} (margin "
                             f"{cell.process.clearance_margin * 1000:.0f} mm); expected a home position clear of the "
                             "part and the fixtures")


def check_homes_apart(cell: Cell, robots: list[Robot], arms: list) -> None:
    """Every two robots keep the clearance margin at their home poses, where they all
    start and end: refused here, before any planning, where they do not."""
    margin = cell.process.clearance_margin
    for x in range(len(robots)):
        for y in range(x + 1, len(robots)):
            d, part_x, part_y = PairDistance(arms[x], arms[y]).distance(robots[x].spec.home, robots[y].spec.home,
                                                                        margin)
            if d < margin:  # exact below the cutoff
                what = "overlaps" if d <= 0.0 else f"comes {d * 1000:.1f} mm from"
                raise InputError(str(cell.path), f"{robots[y].spec.key}.base_frame",
                                 f"{robots[y].task} at home: its {part_y} {what} {robots[x].task}'s {part_x} at home "
                                 f"(margin {margin * 1000:.0f} mm); expected the robots apart at their home poses "
                                 "(check the base frames and home_deg)")


def reachable(cell: Cell, robots: list[Robot], reports: dict[tuple[str, int], list[PoseReach]]
              ) -> dict[tuple[str, int], list]:
    """Every usable IK candidate per (task, joint id) of ``reach``'s reports; refuses
    joints no robot reaches."""
    candidates = candidates_of(reports)
    unreached = [j for j in cell.joints if not any(candidates[(r.task, j.id)] for r in robots)]
    if unreached:
        raise unreached_error(cell, reports, unreached)
    return candidates


def prepare(cell: Cell, robots: list[Robot], seed: int, options: PlannerOptions,
            progress: Progress = lambda msg: None, with_reach: bool = True, with_context: bool = True) -> Stages:
    """Everything the stages share, up to the assignment's (still empty) time estimates:
    the home checks, the collision models, the avoidance context, the reach (or, with
    ``with_reach`` False, no candidates yet: ``find_reach`` finds them later, side by
    side once the plan's helper runs; with ``with_context`` False too, no avoidance
    context yet: ``find_reach`` makes it beside the helper's share of the reach)."""
    check_home_limits(cell, robots)
    arms = [build_arm_collision(cell, robot) for robot in robots]
    check_home_clearance(cell, robots, arms)
    check_homes_apart(cell, robots, arms)
    ctx = None
    if with_context or with_reach:
        progress("avoid: 3-D grid of the part and free space around the fixtures")
        ctx = make_context(cell, aco=options.ant_colony)
    memos: dict[str, dict] = {}
    candidates: dict[tuple[str, int], list] = {}  # filled in place: the time estimates hold it
    robot_time = RobotTimes(cell, robots, candidates, ctx, seed, memos=memos, options=options.assignment)
    env = Stages(cell, robots, arms, ctx, candidates, robot_time, memos, seed, progress, options)
    if with_reach:
        find_reach(env)
    return env


def _set_context(env: Stages, ctx: AvoidContext) -> None:
    env.ctx = env.robot_time.ctx = ctx


def _reach_job(env: Stages, pairs: list[tuple[int, int]], context: bool = False,
               keep: bool = False) -> list[list[PoseReach]]:
    """``joint_reach`` of each (robot index, joint index); with ``context``, the avoidance
    context is made first (the reach does not need it); with ``keep``, their candidates
    are kept here too (the helper's: ``share_reach`` then sends it only the others)."""
    if context and env.ctx is None:
        _set_context(env, make_context(env.cell, aco=env.options.ant_colony))
    found = [joint_reach(env.cell, env.robots[i], env.arms[i], env.cell.joints[k], env.options.reach)
             for i, k in pairs]
    if keep:
        cell, robots = env.cell, env.robots
        env.candidates.update(candidates_of({(robots[i].task, cell.joints[k].id): poses
                                             for (i, k), poses in zip(pairs, found)}))
    return found


def _keep_candidates_job(env: Stages, candidates: dict, ctx: tuple | None = None) -> None:
    """Keep the candidates this process does not have yet (the same values), and the
    avoidance context (``packed_context``) where it has none."""
    for key, found in candidates.items():
        env.candidates.setdefault(key, found)
    if env.ctx is None and ctx is not None:
        _set_context(env, unpacked_context(env.cell, ctx))


REACH_PAIRS_PER_CELL = 1.0 / 500_000.0  # the context's cost in reach pairs per cube of its region (measured)


def reach_shares(env: Stages, pairs: list) -> tuple[list, list]:
    """(the helper's pairs, this process's): every other pair, or, where this process
    makes the avoidance context too, fewer here by the context's estimated cost in pairs
    (``REACH_PAIRS_PER_CELL`` per cube of its region: on the sample 0.2 s, some 30 of
    its 7 ms pairs), spread evenly over the list. Fixed by the cell alone, never by timing."""
    if env.ctx is not None:
        return pairs[0::2], pairs[1::2]
    cell = env.cell
    size = cell.workpiece.mesh.bounds[1] - cell.workpiece.mesh.bounds[0] + 2.0 * REGION_MARGIN
    cost = float(np.prod(np.floor(size / cell.process.grid_pitch) + 1.0)) * REACH_PAIRS_PER_CELL
    here = max(0, min(len(pairs) // 2, round((len(pairs) - cost) / 2.0)))
    mine = [(p + 1) * here // len(pairs) > p * here // len(pairs) for p in range(len(pairs))]
    return [q for q, m in zip(pairs, mine) if not m], [q for q, m in zip(pairs, mine) if m]


def find_reach(env: Stages) -> None:
    """Every robot's IK candidates per joint (refusing joints no robot reaches), half of
    the (robot, joint) pairs in the helper when one runs (more, where this process makes
    the avoidance context beside them: ``reach_shares``). Each pair's reach depends on
    that pair alone, so where it is found changes nothing."""
    cell, robots = env.cell, env.robots
    what = f"IK candidates of {len(cell.joints)} joints x {len(robots)} robots"
    env.progress(f"reach: {what}" if env.ctx is not None else
                 f"avoid and reach: 3-D grid of the part and free space around the fixtures, beside the {what}")
    pairs = [(i, k) for i in range(len(robots)) for k in range(len(cell.joints))]
    shares = reach_shares(env, pairs)
    found: dict[tuple[int, int], list[PoseReach]] = {}
    context = env.ctx is None
    for share, results in zip(shares, env.side_by_side(_reach_job, [(shares[0], False, True), (shares[1], context)])):
        found.update(zip(share, results))
    reports = {(robots[i].task, cell.joints[k].id): found[(i, k)] for i, k in pairs}
    env.candidates.update(reachable(cell, robots, reports))
    if env.helper is not None:  # the helper kept its share's candidates
        env.helper_reach = {(robots[i].task, cell.joints[k].id) for i, k in shares[0]}


def share_reach(env: Stages, context: bool = False) -> None:
    """The helper keeps this process's candidates (one it spawned, or forked before
    ``find_reach``, has none but those it found: ``helper_reach``) and, with ``context``
    (it was forked before the avoidance context was made), the context."""
    ctx = packed_context(env.ctx) if context else None
    missing = {key: found for key, found in env.candidates.items() if key not in env.helper_reach}
    env.side_by_side(_keep_candidates_job, [(missing, ctx), ({},)])


def _quiet(message: str) -> None:
    """The helper process reports no progress."""


def helper_stages(cell: Cell, seed: int) -> Stages:
    """The helper process's own Stages, built from the cell as this process builds its own
    (the candidates come from ``share_reach``)."""
    return prepare(cell, [load_robot(s) for s in cell.robots], seed, planner_options(cell.process.advanced), _quiet,
                   with_reach=False)


def quick_route_ends(env: Stages) -> list[tuple[np.ndarray, np.ndarray, tuple]]:
    """Every quick route (``air_path`` without a seed) the robots' cost matrices ask for,
    once: (start, end, their ``point_key``s), in air_path's own order of the ends, over
    every pair of each robot's home and the approach points of the joints it reaches."""
    cell, ends = env.cell, {}
    for robot in env.robots:
        ids = [j.id for j in cell.joints if env.candidates[(robot.task, j.id)]]
        pts = [home_pose(cell, robot)[:3, 3]] + [approach_point(cell, j) for j in ids]
        keys = [point_key(p) for p in pts]
        for i in range(len(pts)):
            for k in range(i + 1, len(pts)):
                a, b = (i, k) if keys[i] <= keys[k] else (k, i)
                ends.setdefault((keys[a], keys[b]), (pts[a], pts[b]))
    return [(s, e, key) for key, (s, e) in ends.items()]


def _routes_job(env: Stages, ends: list[tuple]) -> dict:
    """The quick routes of ``ends`` (``quick_route_ends``), as the routes this found (every
    route is a function of its ends and the avoidance context alone)."""
    known = set(env.ctx.cache)
    for s, e, keys in ends:
        air_path(env.ctx, s, e, None, keys=keys)
    return {k: v for k, v in env.ctx.cache.items() if k not in known}


def _matrix_job(env: Stages, index: int, routes: dict):
    """The robot's cost matrix, its leg times and the routes found on the way (``routes``:
    those the other process found first)."""
    env.ctx.cache.update(routes)
    known, task = set(env.ctx.cache), env.robots[index].task
    full = env.robot_time.matrix(task)
    return full, env.memos[task], {k: v for k, v in env.ctx.cache.items() if k not in known}


def estimate_times(env: Stages) -> None:
    """The assignment's time estimates: the quick routes of every robot's cost matrix, half
    of them in the helper (a robot's matrix is mostly its routes, and the robots reach
    different numbers of joints: the sample's took 0.57 and 1.28 s), then every robot's
    cost matrix, side by side; then the helper gets the matrices it did not compute
    (``solve_side_by_side`` solves on them)."""
    ends = quick_route_ends(env)
    helper_routes, own_routes = env.side_by_side(_routes_job, [(ends[0::2],), (ends[1::2],)])
    env.ctx.cache.update(helper_routes)
    jobs = [(i, own_routes if i == 0 else {}) for i in range(len(env.robots))]
    for robot, (full, memo, routes) in zip(env.robots, env.side_by_side(_matrix_job, jobs)):
        env.robot_time.full[robot.task], env.memos[robot.task] = full, memo
        env.ctx.cache.update(routes)
    env.side_by_side(_share_matrices_job, [(env.robot_time.full,), ({},)])


def _share_matrices_job(env: Stages, full: dict) -> None:
    """Keep the cost matrices this process does not have yet (the same values)."""
    for task, matrix in full.items():
        env.robot_time.full.setdefault(task, matrix)


def _solves_job(env: Stages, sets: list[tuple[str, list[int]]]) -> list[tuple[float, list[int]]]:
    """The quick estimate (time, order) of every (task, sorted joint ids)."""
    return [env.robot_time.solved(task, ids) for task, ids in sets]


def solve_side_by_side(env: Stages, sets: list[tuple[str, list[int]]]) -> None:
    """The assignment's quick estimates of ``sets`` not yet known, half of them in the
    helper: each is a function of its joint set alone (its own seeded generator), so
    where it is solved changes nothing."""
    todo, keys = [], set()
    for task, ids in sets:
        key = (task, tuple(sorted(ids)))
        if ids and key not in keys and not env.robot_time.knows(task, ids):
            keys.add(key)
            todo.append((task, list(key[1])))
    if env.helper is None or len(todo) < 2:
        return
    for (task, ids), result in zip(todo, _shared(env, _solves_job, todo)):
        env.robot_time.remember(task, ids, result)


def cyclic_shifts(problem: Problem, pos: dict[int, int], order: list[int], count: int) -> list[list[int]]:
    """The ``count`` cyclic shifts of ``order`` (each robot's cycle leaves home and comes
    back: starting at another joint changes only the moves out of home, back home and the
    one that joins the old ends) that ``problem``'s estimate finds quickest, quickest
    first (the order itself not among them). Shifting one robot's cycle shifts when it is
    where the other robot works, which the rendezvous then need not wait for."""
    if len(order) < 2 or count <= 0:
        return []
    x = [pos[j] for j in order]
    base = problem.start_cost[x[0]] + problem.end_cost[x[-1]]
    extra = [problem.start_cost[x[k]] + problem.end_cost[x[k - 1]] + problem.cost[x[-1], x[0]]
             - problem.cost[x[k - 1], x[k]] - base for k in range(1, len(x))]
    best = sorted(range(1, len(x)), key=lambda k: (extra[k - 1], k))[:count]
    return [order[k:] + order[:k] for k in best]


def phase_shifted(env: Stages, run: Coordinated, index: int = 1) -> Coordinated | None:
    """Robot ``index``'s order started at other joints (``cyclic_shifts``,
    ``interlocks.phase_shifts`` of them), each programmed and coordinated with the other
    robots' programs as they are; the earliest plan end, or None (none to try, or no
    shift programmed). The planner shifts the second robot, then the first where they
    still wait: on the bundled cells the second's shifts gave the roof's and the rocker's
    gains (the first's alone none), the first's the four-robot station's (its own
    quicker cycle); the third's and fourth's shifts found nothing more."""
    pos, problem, _ = env.robot_time.matrix(env.robots[index].task)
    shifts = cyclic_shifts(problem, pos, run.programs[index].order, env.options.interlocks.phase_shifts)
    built = [b[0] for b in env.side_by_side(_programs_job, [(index, order, None) for order in shifts])]
    options = [(order, b) for order, b in zip(shifts, built) if b.raws is not None]
    if not options:
        return None
    timelines = [dataclasses.replace(t, waits=[0.0] * len(t.segments), interlocks={}) for t in run.timelines]
    alt = coordinate_robots(env, list(run.programs), timelines, options, [], directions=False, index=index,
                            beat=run.end)
    return None if alt.error is not None else alt


def via_legs(raws: list) -> list[tuple[int, int]]:
    """(index of the move's start, index of its end) of every air move of the program
    through via or transition points, none of them a tong reversal."""
    out, k = [], 1
    while k < len(raws):
        if raws[k].kind in ("via", "transition"):
            end = k
            while raws[end].kind in ("via", "transition"):
                end += 1
            if not any(r.reversal for r in raws[k:end]):
                out.append((k - 1, end))
            k = end
        k += 1
    return out


def move_time(timeline: Timeline, start: int, end: int) -> float:
    """Seconds the program's move from target ``start`` to target ``end`` takes on its own clock."""
    return sum(sg.duration for sg in timeline.segments[start + 1:end + 1])


def move_slack(robot: Robot, raws: list, timeline: Timeline, start: int, end: int) -> float:
    """Seconds the move takes beyond the direct jerk-limited rest-to-rest move between its
    ends (a lower bound of any path's time): the most another path could gain."""
    bound = rest_to_rest_time(raws[end].q - raws[start].q, robot.velocity, robot.spec.accel_limits,
                              robot.spec.jerk_limits)
    return move_time(timeline, start, end) - float(bound)


def _detours_job(env: Stages, items: list[tuple]) -> list[list[tuple]]:
    """``find_detours`` of each (robot index, start target, end target, the combos tried)."""
    return [find_detours(env.cell, env.robots[i], env.arms[i], a, b, env.ctx, picks=picks) for i, a, b, picks in items]


def _tighten_job(env: Stages, items: list[tuple]) -> list[list[np.ndarray]]:
    """``tightened_detour`` of each (robot index, start target, end target, path)."""
    options = env.options.program
    taut = TightenOptions(passes=options.tighten_passes)
    return [tightened_detour(env.cell, env.robots[i], env.arms[i], a, b, path, options.shortcut_keep, env.ctx, taut)
            for i, a, b, path in items]


def _timed_alternatives_job(env: Stages, items: list[tuple]) -> list[tuple | None]:
    """Per (robot index, start target, end target, ("path", a detour) or ("seed", a seed of
    the whole-arm joint-space planner)): the path's (s, via targets, the end target with
    its new clearance) timed as the program times them; None where the planner found none."""
    cell, options = env.cell, env.options.program
    taut = TightenOptions(passes=options.tighten_passes)
    out = []
    for index, a, b, (kind, what) in items:
        robot, arm = env.robots[index], env.arms[index]
        if kind == "path":
            vias, end = detour_vias(cell, robot, arm, a, b, what)
        else:
            end = copy.copy(b)
            end.clearance = math.inf  # measured afresh on the new path's last motion
            vias = joint_space_move(cell, robot, arm, a, end, what, options.joint_space, options.shortcut_keep,
                                    env.ctx, taut)
            if vias is None:
                out.append(None)
                continue
        chain = [copy.copy(a)] + name_vias(vias, a, end) + [end]
        out.append((timed_program(env, index, chain).end(), chain[1:-1], end))
    return out


def _shared(env: Stages, fn: Callable, items: list) -> list:
    """fn's answers for ``items``, every other item in the helper, in the items' order."""
    halves = [items[0::2], items[1::2]]
    answers = [None] * len(items)
    for start, found in enumerate(env.side_by_side(fn, [(half,) for half in halves])):
        answers[start::2] = found
    return answers


def direct_legs(raws: list) -> list[tuple[int, int]]:
    """(index of the move's start, index of its end) of every direct air move of the
    program: from a retract or home target straight to an approach or home target."""
    return [(k - 1, k) for k in range(1, len(raws))
            if raws[k - 1].kind in ("retract", "home") and raws[k].kind in ("approach", "home")
            and not raws[k - 1].kind == raws[k].kind == "home"]


def _next_to_quicken(run: Coordinated, tried: set[int]) -> tuple[int, bool] | None:
    """The robot whose air moves ``quicker_air_moves`` tries next, and whether its moves
    can shorten the plan: first the one that ends last (the lowest index of equals); if
    it waits at rendezvous, the others too, latest end first (quicker moves of theirs may
    shorten its waits); a robot that ends last without waiting ends when its own moves
    and welds do, so only its own moves can shorten the plan. Then the others, latest end
    first, for their own cycles (False). Each robot once; None when none is left."""
    ends = [tl.end() for tl in run.timelines]
    by_end = sorted(range(len(ends)), key=lambda r: (-ends[r], r))
    last = by_end[0]
    waits = sum(run.timelines[last].waits) > 1e-9
    index = next((r for r in (by_end if waits else [last]) if r not in tried), None)
    if index is not None:
        return index, True
    index = next((r for r in by_end if r not in tried), None)
    return None if index is None else (index, False)


def quicker_air_moves(env: Stages, run: Coordinated, trace: list[dict]) -> Coordinated:
    """Each robot's air moves through via points against the whole-arm joint-space
    planner's paths (``program.alternative_seeds`` seeds a move) and the structured
    detours (``program.detours``), and its direct moves held back by the TCP speed
    against the detours alone (the moves with more than ``program.alternative_from`` of
    ``move_slack``; ``_alternatives``, shared out between the two processes), robot by
    robot (``_next_to_quicken``): where one is quicker on the robot's own clock, the robot's
    program with those moves is coordinated with the others' again and kept if the plan
    ends earlier, or, for a robot that cannot shorten the plan, if it ends
    earlier and the plan no later (recorded in ``trace``). The TCP routes go round the part
    and the fixtures as a tool-point path; a joint-space path may take the arm another
    way round."""
    count = env.options.program.alternative_seeds
    if count <= 0 or run.error is not None:
        return run
    # every robot is tried once, on the program it has now (only its own turn replaces it),
    # so all robots' moves are looked at in one batch shared out between the two processes
    # (a batch per robot left one process idle while the other did that robot's slowest)
    done = _alternatives(env, [(index, _slow_moves(env, run, index)[1]) for index in range(len(run.programs))])
    tried: set[int] = set()
    while (pick := _next_to_quicken(run, tried)) is not None:
        index, shortens = pick
        tried.add(index)
        program, timeline, robot = run.programs[index], run.timelines[index], env.robots[index]
        legs, jobs = _slow_moves(env, run, index)
        if not legs:
            continue
        keys = [(index, id(a), id(b)) for a, b, _, _ in jobs]
        if any(key not in done for key in keys):  # should its program have changed since: looked at again
            done = _alternatives(env, [(index, jobs)])
        found = [done[key][1] for key in keys]
        quicker = [(move_time(timeline, i, e) - alt[0], i, e, alt) for (i, e), alt in zip(legs, found)
                   if alt is not None and alt[0] < move_time(timeline, i, e) - 1e-3]
        base, tried_moves = run, {}

        def attempt(moves, base=base, index=index, tried_moves=tried_moves):  # each set of moves coordinated once
            key = tuple(sorted((m[1], m[2]) for m in moves))
            if key not in tried_moves:
                tried_moves[key] = _with_moves(env, base, index, moves)
            return tried_moves[key]

        # a robot that can shorten the plan but does not, with these moves, and ends before
        # the plan: the same moves for its own cycle
        for shortening in (True, False) if shortens else (False,):
            if not shortening and run.timelines[index].end() >= run.end - 1e-9:
                break
            start = run
            better = plan_ends_earlier if shortening else functools.partial(robot_ends_earlier, index)
            run, tries = keep_quicker_moves(run, quicker, attempt, better)
            for move, before, alt_run, keep in tries:
                trace.append(_quicker_moves_record(robot.task, index, shortening, len(legs), len(quicker),
                                                   program.raws, start if move is None else before[1], move,
                                                   0 if move is None else before[0], alt_run, keep))
            if any(t[3] for t in tries):
                break
    return run


def _slow_moves(env: Stages, run: Coordinated, index: int) -> tuple[list[tuple[int, int]], list[tuple]]:
    """Robot ``index``'s air moves ``quicker_air_moves`` looks at, as (start target, end
    target) indices, and their ``_alternatives`` jobs: the moves through via points
    with more than ``program.alternative_from`` of ``move_slack`` and, with detours on,
    the direct moves held back that much by the TCP speed."""
    program, timeline, robot = run.programs[index], run.timelines[index], env.robots[index]
    limit, count = env.options.program.alternative_from, env.options.program.alternative_seeds
    slow = [(i, e) for i, e in via_legs(program.raws) if move_slack(robot, program.raws, timeline, i, e) > limit]
    direct = ([(i, e) for i, e in direct_legs(program.raws) if move_slack(robot, program.raws, timeline, i, e) > limit]
              if env.options.program.detours > 0 else [])
    legs = sorted(slow + direct)
    jobs = [(program.raws[i], program.raws[e],  # a clear direct move: only detours can be quicker
             [] if (i, e) in direct else [seed_for(env.seed, program.raws[i].joint_id, program.raws[e].joint_id)
                                          + 1 + k for k in range(count)], (i, e) in direct)
            for i, e in legs]
    return legs, jobs


DETOUR_SHARE_SEED = 20261222  # the fixed draw of which detour combos each process tries


def _alternatives(env: Stages, batches: list[tuple[int, list]]) -> dict[tuple, tuple]:
    """Per air move of ``batches`` ((robot index, its ``_slow_moves`` jobs: start target,
    end target, seeds, direct) each): the quickest of the ``program.detours`` quickest
    structured detours (``detour_moves``' steps; not pulled taut for a ``direct`` move,
    whose fly-by round the midpoint is what they offer) or, where none clears, of the
    whole-arm joint-space planner's paths, one per seed, timed as the program times them,
    as (s, via targets, the end target with its new clearance), None where none was
    found; keyed (robot index, id of the move's start target, id of its end target) ->
    (the targets, the answer), the targets kept so that their ids stay theirs. With
    detours found, the planner's paths gained 2-21 ms on 3 of the side frame's 10 moves
    and nothing on the sample's 5, and cost a fifth of the planning time.

    Each step's items are shared out between the two processes (``_shared``): every
    move's detour directions (half of each move's drawn at random, fixed: every other one
    in their order, all one sign, left one process twice the other's time), then the
    detours pulled taut, then the paths timed. A move's time varies too much to share
    out whole moves (the sample's five took 0.41-0.92 s, and every other one left one
    process 2.7 s against 1.3 s)."""
    legs = [(index, *job) for index, jobs in batches for job in jobs]
    if not legs:
        return {}
    cell, options = env.cell, env.options.program
    count = options.detours
    found: list[list] = [[] for _ in legs]
    if count > 0:
        items = []  # each move's combos in two halves drawn at random (fixed): one per process
        for n, (index, a, b, _, _) in enumerate(legs):
            rank = np.random.default_rng([DETOUR_SHARE_SEED, n]).permutation(len(detour_combos(len(a.q),
                                                                                              DetourOptions().axes)))
            items += [(index, a, b, frozenset(np.nonzero(rank % 2 == parity)[0].tolist())) for parity in (0, 1)]
        halves = _shared(env, _detours_job, items)
        found = [sorted(halves[2 * n] + halves[2 * n + 1], key=lambda kp: kp[0]) for n in range(len(legs))]
        taut = TightenOptions(passes=options.tighten_passes)
        wanted = [detours_to_tighten(cell, env.robots[leg[0]], paths, count, DetourOptions(), None if leg[4] else taut)
                  for leg, paths in zip(legs, found)]
        taut_items = [(n, k, path) for n, leg in enumerate(legs) if not leg[4] for k, path in wanted[n]]
        tight = _shared(env, _tighten_job, [(legs[n][0], legs[n][1], legs[n][2], path) for n, _, path in taut_items])
        for n, leg in enumerate(legs):
            found[n] = wanted[n] if leg[4] else []
        for (n, k, _), path in zip(taut_items, tight):
            found[n].append((k, path))
    timed = []  # (move, what): the quickest detours, or where there is none the planner's seeds
    for n, (index, _, _, seeds, _) in enumerate(legs):
        if found[n]:
            timed += [(n, ("path", path)) for _, path in quickest_detours(cell, env.robots[index], found[n], count)]
        else:
            timed += [(n, ("seed", seed)) for seed in seeds]
    answers = _shared(env, _timed_alternatives_job, [(*legs[n][:3], what) for n, what in timed])
    best: list = [None] * len(legs)
    for (n, _), alt in zip(timed, answers):
        if alt is not None and (best[n] is None or alt[0] < best[n][0]):
            best[n] = alt
    return {(index, id(a), id(b)): ((a, b), alt) for (index, a, b, _, _), alt in zip(legs, best)}


def plan_ends_earlier(alt: Coordinated, run: Coordinated) -> bool:
    """Whether the plan ``alt`` ends earlier than ``run``: a robot's quicker moves kept."""
    return alt.error is None and alt.end < run.end - 1e-9


def robot_ends_earlier(index: int, alt: Coordinated, run: Coordinated) -> bool:
    """Whether in ``alt`` robot ``index`` ends earlier than in ``run`` and the plan no
    later: the quicker moves of a robot that cannot shorten the plan kept for its own
    cycle (the bench's per-robot figure, and room before it would set the plan's end)."""
    return (alt.error is None and alt.end <= run.end
            and alt.timelines[index].end() < run.timelines[index].end() - 1e-9)


def _quicker_moves_record(task: str, index: int, shortens: bool, looked: int, count: int, raws: list,
                          before: Coordinated, move: tuple | None, kept_before: int, alt: Coordinated,
                          keep: bool) -> dict:
    """The trace record of one try of ``quicker_air_moves``: the plan end (or, for a robot
    that cannot shorten the plan, the robot's end and the plan's) without and with the
    quicker moves (all of them: ``move`` None; or ``move`` on top of ``kept_before``)."""
    if move is None:
        what = (f"{count} of the {looked} of {task}'s slow air moves looked at are quicker on a "
                f"whole-arm joint-space path")
        routed, quicker = "as routed", "with them"
    else:
        what = (f"{task}'s quicker move {_move_name(raws, move[1], move[2])} "
                + (f"with the {kept_before} kept before it" if kept_before else "alone"))
        routed, quicker = "without it", "with it"
    if shortens:
        after = f"{alt.end:.3f} s" if alt.error is None else "no plan"
        rule = f"{what}: plan end {before.end:.3f} s {routed}, {after} {quicker}"
    else:
        after = (f"{alt.timelines[index].end():.3f} s {quicker} (plan end {alt.end:.3f} s)" if alt.error is None
                 else f"no plan {quicker}")
        rule = (f"{what}, for {task}'s own cycle (it ends {before.end - before.timelines[index].end():.3f} s "
                f"before the plan; kept where it ends earlier and the plan no later): {task} ends "
                f"{before.timelines[index].end():.3f} s {routed} (plan end {before.end:.3f} s), {after}")
    end = min(before.end, alt.end) if shortens else (alt.end if keep else before.end)
    return {"rule": f"air moves: {rule}", "makespan_s": round(end, 3), "kept": keep}


def keep_quicker_moves(run: Coordinated, quicker: list, attempt: Callable[[list], Coordinated],
                       better: Callable[[Coordinated, Coordinated], bool] = plan_ends_earlier
                       ) -> tuple[Coordinated, list[tuple]]:
    """The plan with the quicker air moves ``quicker`` ((gain s, start, end, path) each)
    that make it better (``better(plan with, plan without)``: by default, it ends
    earlier): all of them together (``attempt(moves)`` is the plan with them); where that
    plan is not better (a quicker move may meet the other robots elsewhere), one at a
    time, the largest gain first, each kept where it makes the plan better with the ones
    kept before it. Returns (the plan, the tries as (move or None for all, None or (moves
    kept before it, the plan without it), the plan with it, kept))."""
    tries: list[tuple] = []
    if not quicker:
        return run, tries
    base, kept = run, []
    singles = sorted(quicker, key=lambda q: (-q[0], q[1])) if len(quicker) > 1 else []
    for move in [None] + singles:
        alt = attempt(quicker if move is None else kept + [move])
        keep = better(alt, run)
        tries.append((move, None if move is None else (len(kept), run), alt, keep))
        if keep:
            run = dataclasses.replace(alt, trace=base.trace + alt.trace)
            if move is None:
                break
            kept.append(move)
    return run, tries


def _move_name(raws: list, start: int, end: int) -> str:
    """'from joint 12 to joint 15' (home for a home target)."""
    def name(r):
        return "home" if r.joint_id is None else f"joint {r.joint_id}"
    return f"from {name(raws[start])} to {name(raws[end])}"


def _with_moves(env: Stages, run: Coordinated, index: int, moves: list[tuple]) -> Coordinated:
    """``run`` with robot ``index``'s air moves ``moves`` ((gain s, start target, end
    target, (s, via targets, end target)) each) on their joint-space paths: its program
    timed again and coordinated with the others' programs."""
    program = run.programs[index]
    raws = list(program.raws)
    for _, i, e, alt in sorted(moves, key=lambda m: -m[1]):  # from the last: the indices before stay
        raws[i + 1:e + 1] = alt[1] + [alt[2]]
    raws = [copy.copy(r) for r in raws]
    built = Built(raws, timed_program(env, index, raws))
    if len(run.programs) == 1:
        return dataclasses.replace(run, programs=[dataclasses.replace(program, raws=raws)],
                                   timelines=[built.timeline], end=built.timeline.end())
    timelines = [dataclasses.replace(t, waits=[0.0] * len(t.segments), interlocks={}) for t in run.timelines]
    return coordinate_robots(env, list(run.programs), timelines, [(program.order, built)], [], directions=False,
                             index=index)


def total_waits(run: Coordinated) -> float:
    """Seconds all robots of the coordinated plan wait at rendezvous, together."""
    return sum(sum(t.waits) for t in run.timelines)


def best_coordinated(env: Stages, assignment: dict[str, list[int]], trace: list[dict]) -> Coordinated:
    """The assignment coordinated; where the robots wait for each other, the second
    robot's order reversed as well (if not coordinated already; two robots), then the
    second's and the first's orders started at other joints (``phase_shifted``), and
    (also where it has no plan) the nearest-robot split, unless its quick estimate is
    more than ``interlocks.nearest_within`` above the plan's end; the earliest end kept
    (recorded in ``trace``). The
    orders and programs found once are not found again (``Stages.sequenced``)."""
    def attempt(split: dict[str, list[int]], both: bool = False, beat: float = math.inf) -> Coordinated:
        try:  # a failure is kept, not raised
            return coordinate_assignment(env, split, both, beat)
        except PlanningError as exc:  # e.g. an air move no attempt can make: the other split may avoid it
            return Coordinated([], [], math.inf, [], [], math.inf, exc)

    run = attempt(assignment)
    waits = total_waits(run)
    if run.error is None and run.directions == 1 and len(env.robots) == 2 and waits > 0.01 * run.end:
        env.progress("coordinate: the robots wait for each other; the second robot's order reversed too")
        alt = attempt(assignment, True, run.end)
        keep = alt.end < run.end - 1e-9 and not alt.uncoordinated
        second = (f"{alt.end:.3f} s with both directions" if alt.error is None and not alt.uncoordinated
                  else f"not coordinated with both directions: the longest own cycle ends at {alt.end:.3f} s, "
                  "no earlier"
                  if alt.error is None else "no plan with both directions")
        trace.append({"rule": f"coordinated: the robots wait {waits:.3f} s for each other, so "
                      f"{env.robots[1].task}'s order was coordinated reversed too: plan end {run.end:.3f} s as "
                      f"chosen, {second}", "makespan_s": round(min(run.end, alt.end), 3), "kept": keep})
        if keep:
            run = alt
            waits = total_waits(run)
    for index in (1, 0):  # the second robot's order started elsewhere, then the first's
        if (run.error is not None or len(env.robots) < 2 or waits <= 0.01 * run.end
                or env.options.interlocks.phase_shifts <= 0):
            break
        task = env.robots[index].task
        env.progress(f"coordinate: the robots wait for each other; {task}'s order started elsewhere too")
        alt = phase_shifted(env, run, index)
        if alt is not None:
            keep = alt.end < run.end - 1e-9 and not alt.uncoordinated
            shifted = (f"{alt.end:.3f} s starting at joint {alt.programs[index].order[0]}" if not alt.uncoordinated
                       else f"not coordinated: the longest own cycle with any of them ends at {alt.end:.3f} s, "
                       "no earlier")
            trace.append({"rule": f"coordinated: the robots wait {waits:.3f} s for each other, so "
                          f"{task}'s order was coordinated starting at another joint too: plan end "
                          f"{run.end:.3f} s as chosen, {shifted}", "makespan_s": round(min(run.end, alt.end), 3),
                          "kept": keep})
            if keep:
                run = dataclasses.replace(alt, trace=run.trace + alt.trace)
                waits = total_waits(run)
    other = nearest_split(env.cell, env.robots, env.candidates, assignment)
    if other is not None and run.error is None and waits > 0.01 * run.end:
        estimate = max(env.robot_time(task, ids) for task, ids in other.items())
        if estimate > (1.0 + env.options.interlocks.nearest_within) * run.end:
            trace.append({"rule": f"coordinated: the balanced assignment ends at {run.end:.3f} s ({waits:.3f} s of "
                          f"waits), each movable joint with the nearer robot not planned: estimated at "
                          f"{estimate:.3f} s, more than {env.options.interlocks.nearest_within:.0%} above it",
                          "makespan_s": round(run.end, 3), "kept": False})
            other = None
    if other is not None and (run.error is not None or waits > 0.01 * run.end):
        env.progress("assign: the robots wait for each other; planning the nearest-robot split too")
        alt = attempt(other, beat=run.end)  # only an alternative: its failure keeps the first plan
        keep = alt.end < run.end - 1e-9 and not alt.uncoordinated
        first = f"ends at {run.end:.3f} s ({waits:.3f} s of waits)" if run.error is None else "has no plan"
        second = (f"at {alt.end:.3f} s" if alt.error is None and not alt.uncoordinated
                  else f"not coordinated: its longest own cycle ends at {alt.end:.3f} s, no earlier"
                  if alt.error is None else "no plan")
        trace.append({"rule": f"coordinated: the balanced assignment {first}, each movable joint with the nearer "
                      f"robot {second}",
                      "makespan_s": round(min(run.end, alt.end), 3), "kept": keep})
        if keep:
            run = alt
    if run.error is not None:
        raise run.error
    run = quicker_air_moves(env, run, trace)
    trace += run.trace
    return with_robot_clearance(run)


def timing_note(robots: int) -> str:
    """plan.json's note on what makespan_s is, for a cell of ``robots`` robots."""
    return TIMING_NOTE if robots == 2 else TIMING_NOTE.replace("both robots", "all robots")


TIMING_NOTE = ("makespan_s: Ruckig jerk-limited joint-space segments, at rest at every weld, approach and "
               "retract point, via and transition points passed without stopping (the controller's zone "
               "blending is not modelled), TCP speed held to the move's speeddata, both robots on one clock "
               "with the interlocks run as rendezvous (they keep the robots apart at any timing along the "
               "programmed joint paths: no two units (air moves, welds) that come closer than the margin are "
               "ever run side by side; the corner zones of air moves are not modelled); paper_makespan_s: "
               "path length / TCP speed + weld times + reversal times")


def robot_plans(cell: Cell, run: Coordinated) -> tuple[RobotPlan, ...]:
    """The plain-data plan of every robot: its steps on the coordinated clock and totals."""
    proc = cell.process
    plans = []
    for program, timeline in zip(run.programs, run.timelines):
        robot, order, curve, raws = program.robot, program.order, program.curve, program.raws
        lengths = tcp_lengths(np.array([r.pose[:3, 3] for r in raws]))
        steps = to_steps(robot, raws, timeline.times(), lengths, timeline.interlocks,
                         {j.id: j.label for j in cell.joints if j.label})
        weld_total = float(sum(s.weld_time for s in steps))
        length = float(sum(s.length for s in steps))
        reversals = sum(1 for s in steps if s.reversal)
        paper = length / proc.tcp_speed + weld_total + reversals * proc.reversal_time_s
        spec = robot.spec
        plans.append(RobotPlan(spec.task, spec.base, spec.home, tool_load(spec.tool), spec.gun_io, tuple(order),
                               tuple(steps), length, steps[-1].t_end, paper, weld_total,
                               waits=float(sum(timeline.waits)), curve=curve,
                               min_clearance=min(s.clearance for s in steps),
                               end_interlocks=tuple(timeline.interlocks.get(len(raws), ()))))
    return tuple(plans)


def plan_cell(cell: Cell, robots: list[Robot], *, seed: int | None = None,
              progress: Progress = lambda msg: None) -> Plan:
    """The cell's Plan: avoid, reach, assign, then sequence, program, time and coordinate
    (``coordinate_assignment``), and the result as plain data."""
    seed = cell.seed if seed is None else seed
    options = planner_options(cell.process.advanced)
    compiling = warmup.start()  # first run on this machine: the kernels compile beside the plan
    late = None
    try:
        with Helper(helper_stages, (cell, seed), len(robots) > 1) as helper:  # a spawned one builds its Stages now
            cold = compiling is not None
            # warm: the helper forks before the avoidance context, made here beside its share of the reach
            env = prepare(cell, robots, seed, options, progress, with_reach=False, with_context=cold)
            if cold:  # first run: the reach here, while the kernels compile beside it
                find_reach(env)
            warmup.finish(compiling)  # the helper forked next finds every kernel compiled
            env.helper = helper
            helper.ready(env)
            if not cold:
                find_reach(env)  # the larger share in the helper
            if not (cold and helper.method == "fork"):  # a helper forked after the reach has it
                share_reach(env, context=not cold and helper.method == "fork")
            if len(robots) > 1:  # the coordination's kernels, beside the assignment and the sequencing
                late = warmup.start_late()
            progress("assign: the paper's principles, then balance the robots' times")
            estimate_times(env)
            assignment, trace = assign_joints(cell, [r.task for r in robots], env.candidates, env.robot_time,
                                              env.robot_time.estimate, options.assignment,
                                              lambda sets: solve_side_by_side(env, sets))
            run = best_coordinated(env, assignment, trace)
    finally:
        warmup.stop(compiling)
        warmup.stop(late)
    trace = [{"step": k, **{key: v for key, v in rec.items() if key != "step"}} for k, rec in enumerate(trace)]
    return Plan(cell.name, cell.workpiece.pose, cell.process, seed, robot_plans(cell, run), "ruckig",
                input_hash(cell), (), (timing_note(len(robots)),), tuple(run.interlocks), run.robot_clear, tuple(trace),
                run.robot_clear_any_timing)
