"""A robot's program as steps: home, then per joint approach / weld / retract with the
air moves between them routed around the part and the fixtures (via and transition
points), every target given an IK solution, and every motion checked whole-arm.

Air moves are MoveJ between the route's points; a MoveJ whose swept arm comes closer
than the margin is split halfway along the straight TCP line and both halves checked
again (down to 50 mm). Then, in order: the ant colony's route instead of a transition
point the arm cannot follow, the route with the gun body's clearance to the fixtures,
and a whole-arm joint-space path (RRT-Connect). An air move that fails them all is an
infinite edge for the configuration choice, which is made again; if no choice works
the plan fails naming the robot, the move and what each attempt measured.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass

import numpy as np

from weldop.avoid.detour import DetourOptions, detour_search
from weldop.avoid.route import AvoidContext, air_path, wide_context
from weldop.cell.model import Cell
from weldop.avoid.rrt import RRTOptions, TightenOptions, quicken, rrt_connect, tighten
from weldop.collision.arm import ArmCollision, clearance
from weldop.collision.motion import check_motion, clearance_check, densify_tcp, motion_clear
from weldop.collision.points import fixtures_kept, min_fixture_distance
from weldop.geometry import inverse, matrix_to_quat, quat_to_matrix
from weldop.kinematics import Robot, confdata, fk_tcp, ik_all, tcp_points, weld_tcp_pose
from weldop.plan.configs import Candidate, choose_configurations, ptp_time
from weldop.plan.jerk import time_segment
from weldop.plan.model import Step
from weldop.plan.schedule import time_program

SPLIT_STEP = 0.05  # m, shortest MoveJ split in two when its swept arm comes too close


@dataclass
class Raw:
    kind: str
    target: str
    joint_id: int | None
    pose: np.ndarray  # workpiece frame
    q: np.ndarray
    move: str
    speed: str
    zone: str
    dwell: float = 0.0
    tong: int | None = None
    reversal: bool = False
    clearance: float = math.inf


def slerp(r0: np.ndarray, r1: np.ndarray, t: float) -> np.ndarray:
    q0, q1 = matrix_to_quat(r0), matrix_to_quat(r1)
    dot = float(q0 @ q1)
    if dot < 0.0:
        q1, dot = -q1, -dot
    if dot > 0.9995:
        q = q0 + t * (q1 - q0)
    else:
        th = math.acos(dot)
        q = (math.sin((1 - t) * th) * q0 + math.sin(t * th) * q1) / math.sin(th)
    return quat_to_matrix(q / np.linalg.norm(q))


def nearest_solution(robot: Robot, pose_world: np.ndarray, q_prev: np.ndarray) -> np.ndarray | None:
    sols = ik_all(robot, pose_world)
    if not sols:
        return None
    return min(sols, key=lambda s: ptp_time(robot, q_prev, s.q)).q


def home_pose(cell: Cell, robot: Robot) -> np.ndarray:
    return inverse(cell.workpiece.pose) @ fk_tcp(robot, robot.spec.home)


def _tag(joint_id: int | None) -> str:
    return "H" if joint_id is None else f"{joint_id:03d}"


def route_points(ctx: AvoidContext, a: Raw, b: Raw, seed: int | None, allow_transition: bool = True):
    """The TCP route from a to b (workpiece frame): (points, kinds, method)."""
    return air_path(ctx, a.pose[:3, 3], b.pose[:3, 3], seed, route_label(a, b), allow_transition)


@dataclass(frozen=True)
class ProgramOptions:
    joint_space: RRTOptions = RRTOptions()  # the whole-arm planner of the last attempt
    joint_shortcut: bool = True  # drop via points a straight joint move can pass (joint_shortcut), relax the others
    shortcut_keep: float = 0.005  # m beyond the margin the shortcut's and relaxation's moves keep (zone room)
    tighten_passes: int = 6  # sweeps pulling via points towards their neighbours' midpoints (tighten; 0: off)
    config_retries: int = 12  # configuration choices tried after an infeasible air move
    leg_retries: int = 3  # configuration pairs tried for one air move before the plan is refused
    joint_space_pairs: int = 2  # of those, how many get the joint-space planner (a failing search costs seconds)
    alternative_seeds: int = 2  # joint-space paths tried for each air move through via points once coordinated (0: off)
    alternative_from: float = 0.1  # s a move must take over the direct rest-to-rest move to get those paths
    speed_split: bool = True  # a direct move held back by the TCP speed flown through its joint-space midpoint
    detours: int = 3  # structured detours (avoid.detour) timed first; those paths only where none clears (0: off)


@dataclass(frozen=True)
class AirMoveFailure:
    """An air move that no attempt could make collision-free: what each attempt measured."""

    leg: int  # leg k ends at the k-th joint of the order (len(order): the move home)
    label: str  # "from joint 13 to joint 1"
    tried: tuple[str, ...]
    joints: tuple = (None, None)  # the move's two joint ids (None: home)


def _describe(ac: ArmCollision, c) -> str:
    text = c.text()
    names = ac.robot_names
    if c.robot_part in names and ac.gmodel.geometryObjects[names.index(c.robot_part)].parentJoint == 1:
        text += " (a part only axis 1 moves: the robot's column cannot swing past it; move the robot away)"
    return text


VIA_ORIENTATIONS = ("joint", "slerp")  # how via_targets turns the tong, in the order air_move tries them


def via_targets(robot: Robot, wobj: np.ndarray, a: Raw, b: Raw, points: list, kinds: list,
                tong_change: bool, orientation: str = "slerp") -> tuple[list[Raw] | None, str]:
    """Targets at the route's points (work-object frame, m), or None and which point has
    no IK solution. At the fraction f of the TCP path, ``orientation`` "slerp" turns the
    tong from a's orientation to b's by f, with the IK solution nearest the one before;
    "joint" takes the tong orientation of the joint interpolation a.q + f (b.q - a.q) and
    the solution nearest that interpolation, so the arm follows the direct joint move as
    closely as the route lets it (the orientation in an air move is free)."""
    out, q = [], a.q
    total = [np.linalg.norm(points[0] - a.pose[:3, 3])] if points else []
    for p0, p1 in zip(points[:-1], points[1:]):
        total.append(total[-1] + np.linalg.norm(p1 - p0))
    full = (total[-1] + np.linalg.norm(b.pose[:3, 3] - points[-1])) if points else 1.0
    wobj_inv = inverse(wobj)
    for k, (p, kind) in enumerate(zip(points, kinds)):
        f = total[k] / max(full, 1e-9)
        pose = np.eye(4)
        if orientation == "joint":
            q = a.q + f * (b.q - a.q)
            pose[:3, :3] = (wobj_inv @ fk_tcp(robot, q))[:3, :3]
        else:
            pose[:3, :3] = slerp(a.pose[:3, :3], b.pose[:3, :3], f)
        pose[:3, 3] = p
        qn = nearest_solution(robot, wobj @ pose, q)
        if qn is None:
            return None, f"{kind} point {k + 1} of {len(points)}"
        out.append(Raw(kind, "", None, pose, qn, "joint", "air", "air", reversal=kind == "transition" and tong_change))
        q = qn
    return out, ""


def air_move(cell: Cell, robot: Robot, ac: ArmCollision, ctx: AvoidContext, a: Raw, b: Raw, seed: int,
             tong_change: bool, options: ProgramOptions = ProgramOptions(),
             joint_space: bool = True) -> tuple[list[Raw] | None, list[str]]:
    """Via/transition targets between a and b (not including them), with checked motions,
    or None; and what each attempt measured (the last says "clear" on success). Attempts,
    in order: the TCP route (straight, else a fixture transition point, else the ant
    colony's), each MoveJ that fails the
    whole-arm check split along the TCP line; the ant-colony route instead of a
    transition point the arm cannot follow; the route with the fixtures kept at the gun
    body's clearance; the whole-arm joint-space planner (RRT-Connect), if ``joint_space``."""
    margin = cell.process.clearance_margin
    wobj = cell.workpiece.pose
    taut = TightenOptions(passes=options.tighten_passes)
    tried: list[str] = []
    b_clearance = b.clearance  # each attempt measures b's motion afresh (a failed one leaves partial minima)

    routes = [("TCP route", ctx, True)]
    seen: set = set()
    while routes:
        name, context, allow = routes.pop(0)
        air = route_points(context, a, b, seed, allow)
        if air.method == "none":
            tried.append(f"{name}: no collision-free TCP path on the grid")
        elif (key := tuple(tuple(np.round(p, 9)) for p in air.points)) in seen:
            tried.append(f"{name} ({air.method}): the same route as before")
        else:
            seen.add(key)
            for orientation in VIA_ORIENTATIONS if air.points else VIA_ORIENTATIONS[-1:]:
                b.clearance = b_clearance
                label = f"{name} ({air.method}{', tong turned with the joints' if orientation == 'joint' else ''})"
                vias, missing = via_targets(robot, wobj, a, b, list(air.points), list(air.kinds), tong_change,
                                            orientation)
                if vias is None:
                    tried.append(f"{label}: no IK solution near the arm's configuration at its {missing}")
                    continue
                checked = _split_failing(cell, robot, ac, a, vias, b, margin)
                if checked is not None:
                    if options.joint_shortcut:
                        room = options.shortcut_keep
                        checked = joint_shortcut(robot, ac, context, wobj, a, checked, b, margin, b_clearance, room)
                        while (relaxed := relax_vias(robot, ac, context, wobj, a, checked, b, margin, room, taut)) \
                                is not checked:
                            checked = joint_shortcut(robot, ac, context, wobj, a, relaxed, b, margin, b_clearance,
                                                     room)
                            if checked is relaxed:  # nothing dropped: the moved points' clearances are not known yet
                                _recheck(ac, a, checked, b, margin, b_clearance)
                                break
                    if not checked and options.speed_split:
                        checked = speed_split(cell, robot, ac, wobj, a, b, b_clearance)
                    return name_vias(checked, a, b), tried + [f"{label}: clear"]
                tried.append(f"{label}: {_describe(ac, _worst(ac, a, vias, b))}")
        if name == "TCP route":
            if air.method == "transition":  # the arm cannot follow it: the ants' route over the fixture
                routes.append(("route without transition point", ctx, False))
            routes.append(("route with the gun body's clearance to fixtures", wide_context(ctx), True))
    b.clearance = b_clearance
    if not joint_space:
        tried.append(f"whole-arm joint-space planner: failed for the first {options.joint_space_pairs} configuration "
                     "pairs of this move, not tried again")
        return None, tried
    vias = joint_space_move(cell, robot, ac, a, b, seed, options.joint_space, options.shortcut_keep, ctx, taut)
    if vias is not None:
        return name_vias(vias, a, b), tried + ["whole-arm joint-space planner: clear"]
    tried.append(f"whole-arm joint-space planner (RRT-Connect, {options.joint_space.max_iterations} extensions): "
                 "no collision-free path")
    return None, tried


def joint_space_move(cell: Cell, robot: Robot, ac: ArmCollision, a: Raw, b: Raw, seed: int,
                     options: RRTOptions, room: float = 0.0, ctx: AvoidContext | None = None,
                     taut: TightenOptions = TightenOptions()) -> list[Raw] | None:
    """Via targets of a whole-arm joint-space path a -> b (RRT-Connect over the arm's
    joint limits, every configuration and joint-interpolated segment checked whole-arm
    with the clearance margin and, given ``ctx``, the TCP kept above the floor and the
    safety distance from the fixtures as the TCP routes keep it: ``tcp_keeps``), its via
    points then moved where the rest-to-rest times at the air speed get shorter
    (``quicken``, then towards their neighbours' midpoints: ``tighten`` with ``taut``; the
    moved ones keep ``room``, m, beyond the margin), or None."""
    margin = cell.process.clearance_margin
    valid_with, segment_with, _ = _joint_space_checks(robot, ac, ctx, a, b)
    rng = np.random.default_rng(seed)
    path = rrt_connect(a.q, b.q, robot.lower, robot.upper, valid_with(margin), segment_with(margin), rng, options,
                       scale=1.0 / robot.velocity)
    if path is None:
        return None
    keep = margin + room  # the moved points leave room for a corner zone
    piece_time = _piece_time(robot, cell.process.tcp_speed)
    path = quicken(path, piece_time, valid_with(keep), segment_with(keep), rng, robot.lower, robot.upper, options,
                   scale=1.0 / robot.velocity)
    path, _ = tighten(path, segment_with(keep), taut, valid=valid_with(keep), piece_cost=piece_time)
    return _path_vias(cell, robot, ac, a, b, path)


def detour_moves(cell: Cell, robot: Robot, ac: ArmCollision, a: Raw, b: Raw, count: int,
                 options: DetourOptions = DetourOptions(), room: float = 0.0, ctx: AvoidContext | None = None,
                 taut: TightenOptions | None = TightenOptions()) -> list[tuple[list[Raw], Raw]]:
    """(via targets, b's copy with the clearance of its new last motion) of the ``count``
    quickest structured detours a -> b (``detour_paths``:
    the midpoint or both ends pushed along an arm-axis direction, checked as
    ``joint_space_move`` checks its paths), ranked by their pieces' rest-to-rest times at
    the air speed; given ``taut``, the ``options.tightened_per_timed * count`` quickest pulled taut
    (``tighten``: the points it moves keep ``room`` m beyond the margin) and ranked again:
    where a sampling planner's path swings round, the taught-by-hand one. The steps are
    ``find_detours``, ``detours_to_tighten``, ``tightened_detour``, ``quickest_detours``
    and ``detour_vias`` (the plan shares each step's items out between two processes)."""
    found = find_detours(cell, robot, ac, a, b, ctx, options)
    ranked = detours_to_tighten(cell, robot, found, count, options, taut)
    if taut is not None:
        ranked = [(k, tightened_detour(cell, robot, ac, a, b, path, room, ctx, taut)) for k, path in ranked]
    return [detour_vias(cell, robot, ac, a, b, path)
            for _, path in quickest_detours(cell, robot, ranked, count)]


def find_detours(cell: Cell, robot: Robot, ac: ArmCollision, a: Raw, b: Raw, ctx: AvoidContext | None,
                 options: DetourOptions = DetourOptions(),
                 picks: frozenset[int] | None = None) -> list[tuple[int, list[np.ndarray]]]:
    """``detour_search`` a -> b (of the combos ``picks``, default all) with the checks of
    ``joint_space_move`` at the clearance margin: (combo index, path) each."""
    valid_with, _, motion_with = _joint_space_checks(robot, ac, ctx, a, b)
    margin = cell.process.clearance_margin
    return detour_search(a.q, b.q, robot.lower, robot.upper, valid_with(margin), motion_with(margin), options, picks)


def quickest_detours(cell: Cell, robot: Robot, found: list[tuple[int, list[np.ndarray]]],
                     count: int) -> list[tuple[int, list[np.ndarray]]]:
    """The ``count`` detours of ``found`` ((index, path), index breaking ties) with the
    least summed rest-to-rest time of their pieces at the air speed, quickest first."""
    piece_time = _piece_time(robot, cell.process.tcp_speed)
    ranked = sorted((sum(piece_time(x, y) for x, y in zip(path, path[1:])), k, path) for k, path in found)
    return [(k, path) for _, k, path in ranked[:count]]


def detours_to_tighten(cell: Cell, robot: Robot, found: list[tuple[int, list[np.ndarray]]], count: int,
                       options: DetourOptions, taut: TightenOptions | None) -> list[tuple[int, list[np.ndarray]]]:
    """The detours ``detour_moves`` pulls taut given ``taut`` (the ``tightened_per_timed *
    count`` quickest, quickest first), else all of ``found``, as (index, path)."""
    if taut is None:  # as found (pulled taut, a fly-by round a clear move's midpoint may not clear)
        return found
    # tightening costs whole-arm checks: the likeliest only
    return quickest_detours(cell, robot, found, options.tightened_per_timed * count)


def tightened_detour(cell: Cell, robot: Robot, ac: ArmCollision, a: Raw, b: Raw, path: list[np.ndarray],
                     room: float, ctx: AvoidContext | None, taut: TightenOptions) -> list[np.ndarray]:
    """The detour pulled taut (``tighten``; the points it moves keep ``room`` m beyond the margin)."""
    valid_with, segment_with, _ = _joint_space_checks(robot, ac, ctx, a, b)
    keep = cell.process.clearance_margin + room
    return tighten(path, segment_with(keep), taut, valid=valid_with(keep),
                   piece_cost=_piece_time(robot, cell.process.tcp_speed))[0]


def detour_vias(cell: Cell, robot: Robot, ac: ArmCollision, a: Raw, b: Raw,
                path: list[np.ndarray]) -> tuple[list[Raw], Raw]:
    """(via targets of the detour, b's copy with the clearance of its new last motion)."""
    end = copy.copy(b)
    end.clearance = math.inf  # measured afresh on the new path's last motion
    return _path_vias(cell, robot, ac, a, end, path), end


def _joint_space_checks(robot: Robot, ac: ArmCollision, ctx: AvoidContext | None, a: Raw, b: Raw):
    """(valid(keep), segment_valid(keep), motion_valid(keep)): the tests of a joint-space
    path a -> b, for a clearance ``keep`` (m): the whole arm that far from everything, the
    TCP as ``tcp_keeps`` keeps it; of a configuration, of a joint segment (qa, qb) and of
    the joint-interpolated motion through a list of configurations (all its samples in
    one ``motion_clear``: the answer of checking each segment, found sooner where a
    later segment is blocked)."""
    tcp_ok = tcp_keeps(robot, ctx, a.q, b.q)

    def valid_with(keep):
        return lambda q: tcp_ok(tcp_points(robot, q[None])) and clearance(ac, q, below=keep).distance >= keep

    def motion_with(keep):
        def motion_valid(qs):
            dense, world = densify_tcp(robot, qs)
            return tcp_ok(world) and motion_clear(ac, qs, keep, dense)
        return motion_valid

    def segment_with(keep):
        motion_valid = motion_with(keep)
        return lambda qa, qb: motion_valid([qa, qb])

    return valid_with, segment_with, motion_with


def _piece_time(robot: Robot, tcp_speed: float):
    """The rest-to-rest time (s) of a joint move at the air speed: the cost the paths are shortened by."""
    return lambda qa, qb: time_segment(robot, qa, qb, tcp_speed).duration


def _path_vias(cell: Cell, robot: Robot, ac: ArmCollision, a: Raw, b: Raw, path: list[np.ndarray]) -> list[Raw]:
    """Via targets at the path's inner configurations; each motion's whole-arm clearance
    recorded on the target it ends at (b's lowered only)."""
    wobj_inv = inverse(cell.workpiece.pose)
    out = []
    for q in path[1:-1]:
        pose = wobj_inv @ fk_tcp(robot, q)
        out.append(Raw("via", "", None, pose, np.array(q), "joint", "air", "air"))
    for r0, r1 in zip([a] + out, out + [b]):
        r1.clearance = min(r1.clearance, check_motion(ac, [r0.q, r1.q], cell.process.clearance_margin).worst.distance)
    return out


def _tcp_within(world: np.ndarray, fixtures, floor: float, safety: float) -> bool:
    """Whether every world TCP point (k, 3) is at least ``floor`` (m) high and ``safety``
    (m) from every fixture."""
    if np.any(world[:, 2] < floor):
        return False
    return not fixtures or bool(fixtures_kept(fixtures, world, safety).all())


def tcp_keeps(robot: Robot, ctx: AvoidContext | None, qa: np.ndarray, qb: np.ndarray):
    """A test of world TCP points (k, 3) for a joint-space move qa -> qb: every one above
    the floor (``ctx.floor_z``, the safety distance included) and the safety distance
    from the fixtures, or no lower and no nearer than the move's own ends where these
    are (an approach point may lie nearer than a route's cubes); always true without
    ``ctx``."""
    if ctx is None:
        return lambda world: True
    fixtures = ctx.cell.fixtures
    ends = tcp_points(robot, [qa, qb])
    floor = min(ctx.floor_z, float(ends[:, 2].min()))
    safety = min(ctx.safety, float(min_fixture_distance(fixtures, ends).min())) if fixtures else 0.0
    return lambda world: _tcp_within(world, fixtures, floor, safety)


def joint_move_clear(robot: Robot, ac: ArmCollision, ctx: AvoidContext, qa: np.ndarray, qb: np.ndarray,
                     margin: float) -> bool:
    """Whether the MoveJ qa -> qb (joint interpolation) keeps the TCP the safety distance
    from the fixtures and above the floor (as the TCP routes do: its TCP path is not the
    straight line a route was found for) and the whole arm, the gun included, the margin
    from the part and everything else."""
    dense, world = densify_tcp(robot, [qa, qb])
    if not _tcp_within(world, ctx.cell.fixtures, ctx.floor_z, ctx.safety):
        return False
    return motion_clear(ac, [qa, qb], margin, dense)


def _recheck(ac: ArmCollision, a: Raw, vias: list[Raw], b: Raw, margin: float, b_clearance: float) -> None:
    """Each target's clearance: that of its incoming motion (b's also its own before)."""
    chain = [a] + vias + [b]
    for r0, r1 in zip(chain[:-1], chain[1:]):
        worst = check_motion(ac, [r0.q, r1.q], margin).worst.distance
        r1.clearance = min(b_clearance, worst) if r1 is b else worst


def joint_shortcut(robot: Robot, ac: ArmCollision, ctx: AvoidContext, wobj: np.ndarray, a: Raw, vias: list[Raw],
                   b: Raw, margin: float, b_clearance: float, room: float = 0.0) -> list[Raw]:
    """The checked chain a -> vias -> b with the via points dropped (never a transition
    point) wherever the MoveJ from the point before them to the point after is clear
    (``joint_move_clear``): the route's points were placed for the TCP, and a straight
    joint move past them is often shorter in joint space, so quicker. Greedy, farthest
    first. The new moves keep ``room`` (m) beyond the margin for a corner zone (a
    via point with less gets a smaller zone or a stop). The targets' clearances are those
    of their new incoming motions."""
    chain = [a] + vias + [b]
    keep, i = [0], 0
    while i < len(chain) - 1:
        j = len(chain) - 1
        while j > i + 1 and not (all(chain[m].kind == "via" for m in range(i + 1, j))
                                 and joint_move_clear(robot, ac, ctx, chain[i].q, chain[j].q, margin + room)):
            j -= 1
        keep.append(j)
        i = j
    if len(keep) == len(chain):
        return vias
    new = [chain[k] for k in keep][1:-1]
    _recheck(ac, a, new, b, margin, b_clearance)
    return new


def speed_split(cell: Cell, robot: Robot, ac: ArmCollision, wobj: np.ndarray, a: Raw, b: Raw,
                b_clearance: float) -> list[Raw]:
    """[a via point at the joint-space midpoint] of the clear direct MoveJ a -> b where
    the TCP speed holds that move back and flying through the midpoint is quicker (its
    timed motion checked whole-arm as the program's timing checks it), else []. The
    direct move is stretched evenly until its TCP peak keeps the air speed, so it crawls
    where the TCP moves slowly too; through the midpoint each half is held to its own
    peak. The side frame's T_ROB1 home -> 11: 1.215 -> 1.090 s. The path is the direct
    move's, so its clearances are."""
    speed, margin = cell.process.tcp_speed, cell.process.clearance_margin
    direct = time_segment(robot, a.q, b.q, speed)
    if direct.trajectory is None or direct.inputs[2] is None:  # not stretched: the TCP speed does not hold it back
        return []

    mid = 0.5 * (a.q + b.q)
    timed = time_program(robot, [a.q, mid, b.q], [speed] * 3, [0.0] * 3, [False, True, False],
                         clearance_check(ac, margin))
    if not timed.clearance or timed.end() >= direct.duration - SPEED_SPLIT_GAIN:
        return []
    via = Raw("via", "", None, inverse(wobj) @ fk_tcp(robot, mid), mid, "joint", "air", "air")
    direct_clearance = b.clearance
    _recheck(ac, a, [via], b, margin, b_clearance)
    if min(via.clearance, b.clearance) - margin < 0.001:  # no room for a corner zone: a stop (``corner_zones``)
        b.clearance = direct_clearance
        return []
    return [via]


SPEED_SPLIT_GAIN = 0.005  # s a speed split must gain over the direct move to be worth a target


def relax_vias(robot: Robot, ac: ArmCollision, ctx: AvoidContext, wobj: np.ndarray, a: Raw, vias: list[Raw],
               b: Raw, margin: float, room: float = 0.0, taut: TightenOptions = TightenOptions()) -> list[Raw]:
    """The via points (never a transition point) moved in joint space towards the
    midpoint of their neighbours where both MoveJ into and out of the moved point stay
    clear (``joint_move_clear``, with ``room`` beyond the margin as in ``joint_shortcut``;
    ``tighten`` with ``taut``): a shorter joint path, so a quicker move. A moved point's
    target is where the TCP then is (the orientation of an air move is free)."""
    chain = [a] + list(vias) + [b]
    path, moved = tighten([r.q for r in chain],
                          lambda qa, qb: joint_move_clear(robot, ac, ctx, qa, qb, margin + room), taut,
                          movable=[r.kind == "via" for r in chain])
    if not moved:
        return vias
    wobj_inv = inverse(wobj)
    return [r if np.array_equal(q, r.q) else Raw("via", "", None, wobj_inv @ fk_tcp(robot, q), q, "joint", "air", "air")
            for r, q in zip(vias, path[1:-1])]


def name_vias(vias: list[Raw], a: Raw, b: Raw) -> list[Raw]:
    """The move a -> b's via (and transition) targets named in place, in order: pV<a>_<b>_<k>."""
    for k, r in enumerate(vias):
        r.target = f"p{'T' if r.kind == 'transition' else 'V'}{_tag(a.joint_id)}_{_tag(b.joint_id)}_{k + 1}"
    return vias


def _split_failing(cell: Cell, robot: Robot, ac: ArmCollision, a: Raw, vias: list[Raw], b: Raw,
                   margin: float) -> list[Raw] | None:
    """Check every MoveJ of the chain a -> vias -> b; a move whose swept arm comes closer
    than the margin gets a via point halfway along the straight TCP line (orientation
    interpolated), and both halves are checked again, down to SPLIT_STEP. Only the
    failing moves are split, so the program keeps few via points. None if a piece of
    SPLIT_STEP still collides or has no IK solution near its neighbours."""
    wobj = cell.workpiece.pose

    def pieces(r0: Raw, r1: Raw, depth: int) -> list[Raw] | None:
        res = check_motion(ac, [r0.q, r1.q], margin)
        if res.ok:
            r1.clearance = min(r1.clearance, res.worst.distance)
            return [r1]
        if np.linalg.norm(r1.pose[:3, 3] - r0.pose[:3, 3]) < SPLIT_STEP or depth > 8:
            return None
        pose = np.eye(4)
        pose[:3, :3] = slerp(r0.pose[:3, :3], r1.pose[:3, :3], 0.5)
        pose[:3, 3] = 0.5 * (r0.pose[:3, 3] + r1.pose[:3, 3])
        qm = nearest_solution(robot, wobj @ pose, r0.q)
        if qm is None:
            return None
        mid = Raw("via", "", None, pose, qm, "joint", "air", "air")
        first = pieces(r0, mid, depth + 1)
        second = pieces(mid, r1, depth + 1) if first is not None else None
        return None if second is None else first + second

    out: list[Raw] = []
    for r0, r1 in zip([a] + vias, vias + [b]):
        part = pieces(r0, r1, 0)
        if part is None:
            return None
        out += part
    return out[:-1]


def route_label(a: Raw, b: Raw) -> str:
    def name(r):
        return "home" if r.joint_id is None else f"joint {r.joint_id}"
    return f"from {name(a)} to {name(b)}"


def _worst(ac: ArmCollision, a: Raw, vias: list[Raw], b: Raw):
    chain = [a] + vias + [b]
    worst = None
    for r0, r1 in zip(chain[:-1], chain[1:]):
        res = check_motion(ac, [r0.q, r1.q], -math.inf)
        if worst is None or res.worst.distance < worst.distance:
            worst = res.worst
    return worst


def build_program(cell: Cell, robot: Robot, ac: ArmCollision, ctx: AvoidContext, order: list[int],
                  chosen: list[Candidate], seed: int, options: ProgramOptions = ProgramOptions(),
                  legs: dict | None = None, failed: dict | None = None
                  ) -> tuple[list[Raw] | None, AirMoveFailure | None]:
    """The program along ``order`` in the configurations ``chosen``, or the first air
    move that cannot be made collision-free. ``legs`` caches air moves between calls
    (keyed by their end configurations); ``failed`` counts the failed configuration
    pairs per move (joint ids), which get the joint-space planner only so many times."""
    legs = {} if legs is None else legs
    failed = {} if failed is None else failed
    d = cell.process.approach_distance
    home = Raw("home", "jHome", None, home_pose(cell, robot), robot.spec.home, "abs_joint", "air", "fine")
    home.clearance = check_motion(ac, [robot.spec.home, robot.spec.home], -math.inf).worst.distance
    out = [home]
    prev = home
    prev_tong = None

    def leg(k: int, a: Raw, b: Raw, change: bool):
        pair = (a.joint_id, b.joint_id)
        planner = failed.get(pair, 0) < options.joint_space_pairs  # the joint-space planner for this pair too
        key = (a.joint_id, b.joint_id, a.q.tobytes(), b.q.tobytes(), change, planner)
        if key not in legs:
            vias, tried = air_move(cell, robot, ac, ctx, a, b, seed_for(seed, a.joint_id, b.joint_id), change, options,
                                   planner)
            legs[key] = (vias, tried, b.clearance)
        vias, tried, clear = legs[key]
        if vias is None:  # counted whether found now or in ``legs``: the same as a first search
            failed[pair] = failed.get(pair, 0) + 1
            return None, AirMoveFailure(k, route_label(a, b), tuple(tried), (a.joint_id, b.joint_id))
        b.clearance = min(b.clearance, clear)
        return [copy.copy(v) for v in vias], None

    for k, (jid, cand) in enumerate(zip(order, chosen)):
        joint = cell.joint(jid)
        tag = f"{jid:03d}"
        common = dict(joint_id=jid, tong=cand.tong_pose)
        app = Raw("approach", f"pA{tag}", pose=weld_tcp_pose(joint, cand.tong_pose, d), q=cand.approach_q,
                  move="joint", speed="air", zone="approach", **common)
        weld = Raw("weld", f"pW{tag}", pose=weld_tcp_pose(joint, cand.tong_pose), q=cand.weld.q, move="linear",
                   speed="approach", zone="fine", dwell=joint.weld_time_s, **common)
        ret = Raw("retract", f"pR{tag}", pose=app.pose, q=cand.approach_q, move="linear", speed="approach",
                  zone="approach", **common)
        change = prev_tong is not None and prev_tong != cand.tong_pose
        vias, failure = leg(k, prev, app, change)
        if failure is not None:
            return None, failure
        out += vias
        out.append(app)
        weld.clearance = ret.clearance = cand.clearance  # the straight approach, checked in reach
        out += [weld, ret]
        prev, prev_tong = ret, cand.tong_pose
    end = Raw("home", "jHome", None, home.pose, robot.spec.home, "abs_joint", "air", "fine")
    vias, failure = leg(len(order), prev, end, False)
    if failure is not None:
        return None, failure
    out += vias
    out.append(end)
    return out, None


def plan_program(cell: Cell, robot: Robot, ac: ArmCollision, ctx: AvoidContext, order: list[int],
                 layers: list[list[Candidate]], seed: int, options: ProgramOptions = ProgramOptions(),
                 legs: dict | None = None) -> tuple[list[Raw] | None, AirMoveFailure | None, str]:
    """The cheapest configuration chain whose every air move can be made collision-free:
    an air move that fails every attempt becomes an infinite edge of the configuration
    graph and the chain is chosen again (up to ``options.config_retries`` times, and
    ``options.leg_retries`` configuration pairs per move). Returns the program, or None
    with the failing move and a one-line account of what was tried. ``legs`` keeps the
    air moves between calls for the same robot (``build_program``): only a memo, the
    failed configuration pairs are counted per call, so a call's result is the same
    with or without it."""
    blocked: set = set()
    legs = {} if legs is None else legs
    failed: dict = {}  # failed configuration pairs per move (its joint ids), counted by build_program
    last = None
    for _ in range(options.config_retries + 1):
        chosen = choose_configurations(robot, robot.spec.home, layers, frozenset(blocked))
        if chosen is None:
            break
        raws, failure = build_program(cell, robot, ac, ctx, order, chosen, seed, options, legs, failed)
        if failure is None:
            return raws, None, ""
        last = failure
        if failed[failure.joints] >= options.leg_retries:
            break
        k = failure.leg
        i = -1 if k == 0 else _index(layers[k - 1], chosen[k - 1])
        j = -1 if k == len(order) else _index(layers[k], chosen[k])
        blocked.add((k, i, j))
    pairs = failed[last.joints]
    return None, last, (f"{robot.task}: no collision-free air move {last.label} (margin "
                        f"{cell.process.clearance_margin * 1000:.0f} mm) for {pairs} configuration pair(s) tried; "
                        "tried: " + "; ".join(last.tried) + ". Run weldop check; move the joint's approach, the "
                        "fixture or the robot")


def _index(layer: list[Candidate], cand: Candidate) -> int:
    return next(i for i, c in enumerate(layer) if c is cand)


def seed_for(seed: int, a: int | None, b: int | None) -> int:
    """The ant colony's seed of one air move: fixed by the plan's seed and the two joints
    (either direction), so a move's route does not depend on where it falls in the order."""
    a, b = sorted((a, b), key=lambda v: -1 if v is None else v)
    words = [abs(seed), 0 if a is None else a + 1, 0 if b is None else b + 1]
    return int(np.random.SeedSequence(words).generate_state(1)[0]
               % (2**31 - 1))


def to_steps(robot: Robot, raws: list[Raw], times: list[tuple[float, float]], lengths: list[float],
             interlocks: dict | None = None, labels: dict | None = None) -> list[Step]:
    """The plain-data steps; ``labels``: joint id -> its weld-point list name, if any."""
    interlocks, labels = interlocks or {}, labels or {}
    return [
        Step(kind=r.kind, target=r.target, joint_id=r.joint_id, pose=r.pose, q=np.array(r.q), conf=confdata(robot, r.q),
             move=r.move, speed=r.speed, zone=r.zone, t_start=t0, t_end=t1, weld_time=r.dwell, tong_pose=r.tong,
             length=length, clearance=r.clearance, reversal=r.reversal, interlocks=tuple(interlocks.get(k, ())),
             label=labels.get(r.joint_id, "") if r.joint_id is not None else "")
        for k, (r, (t0, t1), length) in enumerate(zip(raws, times, lengths))
    ]
