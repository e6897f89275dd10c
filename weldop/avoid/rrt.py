"""Joint-space path planning for the whole arm: bidirectional RRT-Connect (Kuffner and
LaValle 2000) with path shortcutting, for the air moves that a TCP route cannot give
(a tong that must back out, turn and come down again near the part).

The algorithm only asks two questions of the caller: is a configuration valid, and is
the straight joint-space segment between two valid configurations valid; the caller
answers them with the whole-arm collision model. Deterministic for a given generator.

OMPL 2.0.1 (``pip install ompl``) installs and plans here, but its nanobind bindings
print reference-leak reports on stderr at every interpreter exit and its planners stop
on wall-clock time; this small planner stops on an iteration count, so the same seed
gives the same path on any machine.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from collections.abc import Callable

import numpy as np

Segment = Callable[[np.ndarray, np.ndarray], bool]


@dataclass(frozen=True)
class RRTOptions:
    max_iterations: int = 600  # extensions of either tree before giving up (successes here took < 260 checks)
    step: float = math.radians(12.0)  # longest extension, max over the joints of |dq| * scale (rad for scale 1;
    # the arm's planner scales by 1 / joint speed, so this is 0.21 s of the slowest joint at full speed)
    goal_bias: float = 0.1  # probability of sampling the other tree's root
    shortcut_passes: int = 3  # greedy shortcutting passes over the found path
    quicken_trials: int = 50  # seeded moves of the shortcut path's inner configurations tried (``quicken``)
    quicken_step: float = 0.3  # rad, their first standard deviation at the fastest joint (others by speed)


class _Tree:
    def __init__(self, root: np.ndarray, capacity: int) -> None:
        self.q = np.empty((capacity + 1, len(root)))
        self.parent = np.full(capacity + 1, -1, dtype=np.int64)
        self.q[0] = root
        self.n = 1

    def nearest(self, q: np.ndarray, scale: np.ndarray) -> int:
        d = np.max(np.abs((self.q[:self.n] - q) * scale), axis=1)
        return int(np.argmin(d))

    def add(self, q: np.ndarray, parent: int) -> int:
        self.q[self.n] = q
        self.parent[self.n] = parent
        self.n += 1
        return self.n - 1

    def branch(self, k: int) -> list[np.ndarray]:
        out = []
        while k >= 0:
            out.append(self.q[k].copy())
            k = int(self.parent[k])
        return out


def _steer(q_from: np.ndarray, q_to: np.ndarray, step: float, scale: np.ndarray) -> tuple[np.ndarray, bool]:
    d = float(np.max(np.abs((q_to - q_from) * scale)))
    if d <= step:
        return q_to.copy(), True
    return q_from + (q_to - q_from) * (step / d), False


def rrt_connect(q_start: np.ndarray, q_goal: np.ndarray, lower: np.ndarray, upper: np.ndarray,
                valid: Callable[[np.ndarray], bool], segment_valid: Segment, rng: np.random.Generator,
                options: RRTOptions = RRTOptions(), scale: np.ndarray | None = None) -> list[np.ndarray] | None:
    """A valid joint path q_start -> ... -> q_goal (both included), shortcut, or None
    after ``options.max_iterations`` extensions. ``scale`` weighs the joints in the
    distance (default 1: radians); ``segment_valid(qa, qb)`` checks the straight
    joint-space segment (the caller's discretisation)."""
    q_start, q_goal = np.asarray(q_start, dtype=float), np.asarray(q_goal, dtype=float)
    scale = np.ones(len(q_start)) if scale is None else np.asarray(scale, dtype=float)
    if segment_valid(q_start, q_goal):
        return [q_start, q_goal]
    trees = [_Tree(q_start, 4 * options.max_iterations), _Tree(q_goal, 4 * options.max_iterations)]
    for it in range(options.max_iterations):
        grow, other = trees[it % 2], trees[(it + 1) % 2]
        if grow.n >= len(grow.q) or other.n >= len(other.q):
            break
        target = other.q[0] if rng.random() < options.goal_bias else rng.uniform(lower, upper)
        near = grow.nearest(target, scale)
        q_new, _ = _steer(grow.q[near], target, options.step, scale)
        if not valid(q_new) or not segment_valid(grow.q[near], q_new):
            continue
        k_new = grow.add(q_new, near)
        # connect: the other tree walks towards q_new until it arrives or is blocked
        k_other = other.nearest(q_new, scale)
        while True:
            q_next, arrived = _steer(other.q[k_other], q_new, options.step, scale)
            if not (arrived or valid(q_next)) or not segment_valid(other.q[k_other], q_next):
                break
            if arrived:
                a, b = grow.branch(k_new), other.branch(k_other)
                path = a[::-1] + b if grow is trees[0] else b[::-1] + a
                return shortcut(path, segment_valid, options.shortcut_passes)
            if other.n >= len(other.q):
                break
            k_other = other.add(q_next, k_other)
    return None


def shortcut(path: list[np.ndarray], segment_valid: Segment, passes: int = 3) -> list[np.ndarray]:
    """From each kept node, jump to the farthest later node joined by a valid segment;
    repeated while a pass removes nodes (at most ``passes`` times)."""
    for _ in range(passes):
        out, i = [path[0]], 0
        while i < len(path) - 1:
            j = len(path) - 1
            while j > i + 1 and not segment_valid(path[i], path[j]):
                j -= 1
            out.append(path[j])
            i = j
        if len(out) == len(path):
            break
        path = out
    return path


def quicken(path: list[np.ndarray], piece_cost: Callable[[np.ndarray, np.ndarray], float],
            valid: Callable[[np.ndarray], bool], segment_valid: Segment, rng: np.random.Generator,
            lower: np.ndarray, upper: np.ndarray, options: RRTOptions = RRTOptions(),
            scale: np.ndarray | None = None) -> list[np.ndarray]:
    """The path with its inner configurations moved where that makes it cheaper: in
    turn, each is moved by a seeded normal step (``options.quicken_step`` over ``scale``
    per joint, relative to the smallest: larger for the quicker joints; shrunk by 0.6
    after each fifth of ``options.quicken_trials``) and kept where the two pieces beside
    it cost less together (``piece_cost``) and it and both pieces are valid. The
    planner's paths are shortest in its joint metric, not in time: a piece that swings
    the tool far is slow under the TCP speed limit."""
    path = [np.array(q, dtype=float) for q in path]
    if len(path) < 3 or options.quicken_trials <= 0:
        return path
    scale = np.ones(len(path[0])) if scale is None else np.asarray(scale, dtype=float)
    sigma = options.quicken_step * scale.min() / scale
    costs = [piece_cost(a, b) for a, b in zip(path[:-1], path[1:])]
    shrink_every = max(1, options.quicken_trials // 5)
    for trial in range(options.quicken_trials):
        if trial and trial % shrink_every == 0:
            sigma = 0.6 * sigma
        k = 1 + trial % (len(path) - 2)
        q = np.clip(path[k] + sigma * rng.normal(size=len(sigma)), lower, upper)
        before, after = costs[k - 1] + costs[k], (piece_cost(path[k - 1], q), piece_cost(q, path[k + 1]))
        if (sum(after) < before - 1e-9 and valid(q) and segment_valid(path[k - 1], q)
                and segment_valid(q, path[k + 1])):
            path[k], (costs[k - 1], costs[k]) = q, after
    return path


@dataclass(frozen=True)
class TightenOptions:
    steps: tuple[float, ...] = (1.0, 0.5, 0.25, 0.125)  # fractions of the way to the neighbours' midpoint tried
    passes: int = 6  # sweeps over the path at most (it stops at the first that moves nothing)
    groups: tuple[tuple[int, ...], ...] = ((3, 4, 5), (0, 1, 2))  # axes moved alone where all together cannot


def tighten(path: list[np.ndarray], segment_valid: Segment, options: TightenOptions = TightenOptions(),
            movable: list[bool] | None = None, valid: Callable[[np.ndarray], bool] | None = None,
            piece_cost: Callable[[np.ndarray, np.ndarray], float] | None = None) -> tuple[list[np.ndarray], bool]:
    """The path with its inner configurations (those ``movable``, default all) moved
    towards the midpoint of their neighbours, the largest of ``options.steps`` that keeps
    the point ``valid`` and both segments beside it valid (and, given ``piece_cost``,
    makes the two pieces cheaper together); where no step of the whole configuration
    does, the same steps of each of ``options.groups`` of axes alone (the wrist where the
    arm must keep a detour round an obstacle); sweeps repeated until one moves nothing.
    Any norm of the joint path is never longer after a move of the whole configuration
    (the sum of the distances to two points is convex and least at their midpoint), and
    no axis travels farther over the two pieces after a move of a group: a taut string
    where the detours of a TCP route or a sampling planner left slack. Returns (path,
    whether a point moved)."""
    path = [np.array(q, dtype=float) for q in path]
    movable = movable or [True] * len(path)
    moved = False
    dof = len(path[0])
    masks = [np.zeros(dof, dtype=bool) for _ in options.groups]  # the axes each group moves
    for m, group in zip(masks, options.groups):
        m[[k for k in group if k < dof]] = True
    tries = [(f, np.ones(dof, dtype=bool)) for f in options.steps]  # the whole configuration first
    tries += [(f, m) for m in masks if m.any() and not m.all() for f in options.steps]
    for _ in range(options.passes):
        moved_now = False
        for i in range(1, len(path) - 1):
            if not movable[i]:
                continue
            q, mid = path[i], 0.5 * (path[i - 1] + path[i + 1])
            before = None if piece_cost is None else piece_cost(path[i - 1], q) + piece_cost(q, path[i + 1])
            for f, mask in tries:
                if not np.any(np.abs(mid - q)[mask] > 1e-12):
                    continue
                qn = np.where(mask, q + f * (mid - q), q)
                if before is not None and piece_cost(path[i - 1], qn) + piece_cost(qn, path[i + 1]) >= before - 1e-9:
                    continue
                if ((valid is None or valid(qn)) and segment_valid(path[i - 1], qn)
                        and segment_valid(qn, path[i + 1])):
                    path[i] = qn
                    moved = moved_now = True
                    break
        if not moved_now:
            break
    return path, moved
