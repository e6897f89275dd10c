"""Structured joint-space detours for an air move whose direct joint move is blocked:
the paths an engineer would teach by hand, where a sampling planner finds a roundabout
one. Two shapes, each along a fixed set of arm-axis directions d (axes 1-3 alone and in
pairs, both signs):

- ``mid``: one via point, the joint-space midpoint pushed by m along d
  (``qa -> (qa + qb) / 2 + m d -> qb``: over or round an obstacle in the middle);
- ``lift``: two via points, both ends pushed by m along d (``qa -> qa + m d -> qb +
  m d -> qb``: back out, cross, go in again, where the obstacle is near the ends).

For each shape and direction the smallest magnitude of ``DetourOptions.magnitudes`` that
gives a valid path is kept. Like ``rrt``, the module only asks the caller whether a
configuration and a joint-interpolated motion are valid; deterministic (no sampling).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Collection
from dataclasses import dataclass

import numpy as np

Motion = Callable[[list[np.ndarray]], bool]  # whether the joint-interpolated motion through the configurations is valid


@dataclass(frozen=True)
class DetourOptions:
    magnitudes: tuple[float, ...] = tuple(math.radians(d) for d in (5, 10, 15, 20, 30, 40, 50, 60, 75, 90))  # rad
    axes: tuple[int, ...] = (0, 1, 2)  # the axes pushed (the wrist follows the joint interpolation)
    tightened_per_timed: int = 2  # detours pulled taut (plan.program.detour_moves) per detour timed


def detour_directions(dof: int, axes: tuple[int, ...]) -> list[np.ndarray]:
    """Unit joint-space directions: each of ``axes`` alone, then each pair at 45 deg, both signs."""
    out = []
    for ax in axes:
        for sign in (1.0, -1.0):
            d = np.zeros(dof)
            d[ax] = sign
            out.append(d)
    for x, y in itertools.combinations(axes, 2):
        for sx, sy in itertools.product((1.0, -1.0), repeat=2):
            d = np.zeros(dof)
            d[x], d[y] = sx / math.sqrt(2.0), sy / math.sqrt(2.0)
            out.append(d)
    return out


def detour_path(qa: np.ndarray, qb: np.ndarray, shape: str, d: np.ndarray, m: float) -> list[np.ndarray]:
    """The ``mid`` or ``lift`` path of magnitude m (rad) along d."""
    if shape == "mid":
        return [qa, 0.5 * (qa + qb) + m * d, qb]
    return [qa, qa + m * d, qb + m * d, qb]


def detour_combos(dof: int, axes: tuple[int, ...]) -> list[tuple[str, np.ndarray]]:
    """Every (shape, direction) ``detour_search`` tries, in its order: ``mid`` ones first."""
    return [(shape, d) for shape in ("mid", "lift") for d in detour_directions(dof, axes)]


def detour_search(qa: np.ndarray, qb: np.ndarray, lower: np.ndarray, upper: np.ndarray,
                  valid: Callable[[np.ndarray], bool], motion_valid: Motion,
                  options: DetourOptions = DetourOptions(), picks: Collection[int] | None = None
                  ) -> list[tuple[int, list[np.ndarray]]]:
    """``detour_paths`` with the index of each path's (shape, direction) in
    ``detour_combos``; with ``picks``, only those combos are tried (each combo's search
    depends on that combo alone, so two processes can share them out)."""
    qa, qb = np.asarray(qa, dtype=float), np.asarray(qb, dtype=float)
    found = []
    for k, (shape, d) in enumerate(detour_combos(len(qa), options.axes)):
        if picks is not None and k not in picks:
            continue
        for m in options.magnitudes:
            path = detour_path(qa, qb, shape, d, m)
            if any(np.any(q < lower) or np.any(q > upper) for q in path[1:-1]):
                break  # farther along d only leaves the limits further
            if all(valid(q) for q in path[1:-1]) and motion_valid(path):
                found.append((k, path))
                break
    return found


def detour_paths(qa: np.ndarray, qb: np.ndarray, lower: np.ndarray, upper: np.ndarray,
                 valid: Callable[[np.ndarray], bool], motion_valid: Motion,
                 options: DetourOptions = DetourOptions()) -> list[list[np.ndarray]]:
    """Every valid detour qa -> qb, one per shape and direction (its smallest valid
    magnitude; none past the joint limits), ``mid`` ones first, in direction order. A
    path is asked of ``motion_valid`` whole, not piece by piece, so a caller can check
    its samples coarse to fine over all its pieces (a blocked last piece is found before
    the first is checked through)."""
    return [path for _, path in detour_search(qa, qb, lower, upper, valid, motion_valid, options)]
