"""TCP path lengths of a program, for the paper's time model (path length / TCP speed +
weld time per joint + reversal time per tong reversal; summed in the pipeline)."""

from __future__ import annotations

import numpy as np


def tcp_lengths(points: np.ndarray) -> list[float]:
    """TCP travel (m) into each of a sequence of points (0 for the first)."""
    p = np.asarray(points, dtype=float)
    if len(p) == 0:
        return []
    return [0.0] + np.linalg.norm(np.diff(p, axis=0), axis=1).tolist()
