"""The paper's time model: TCP path length / TCP speed + weld time per joint
+ reversal time per tong reversal at a transition point."""

from __future__ import annotations

import numpy as np


def paper_step_times(lengths: list[float], weld_times: list[float], reversals: list[bool],
                     tcp_speed: float, reversal_time: float) -> list[tuple[float, float]]:
    """(arrival, leave) per step in s. ``lengths[i]`` is the TCP travel (m) into step i,
    ``weld_times[i]`` the time spent at it, ``reversals[i]`` whether the tong reverses there."""
    out = []
    t = 0.0
    for length, dwell, rev in zip(lengths, weld_times, reversals):
        t += length / tcp_speed
        arrive = t
        t += dwell + (reversal_time if rev else 0.0)
        out.append((arrive, t))
    return out


def tcp_lengths(points: np.ndarray) -> list[float]:
    """TCP travel (m) into each of a sequence of points (0 for the first)."""
    p = np.asarray(points, dtype=float)
    if len(p) == 0:
        return []
    return [0.0] + np.linalg.norm(np.diff(p, axis=0), axis=1).tolist()
