"""Joint-to-robot assignment.

``assign_by_margin``: each joint to the robot that reaches it with the largest
joint-limit margin (the interim rule until the paper's balancing loop lands).
"""

from __future__ import annotations

from weldop.cell.model import Cell
from weldop.plan.configs import Candidate


def assign_by_margin(cell: Cell, tasks: list[str], candidates: dict[tuple[str, int], list[Candidate]]) -> dict[str, list[int]]:
    out: dict[str, list[int]] = {t: [] for t in tasks}
    for joint in cell.joints:
        best_task, best_margin = None, -1.0
        for task in tasks:  # ties go to the first robot listed
            cands = candidates.get((task, joint.id), [])
            if cands:
                margin = max(c.margin for c in cands)
                if margin > best_margin:
                    best_task, best_margin = task, margin
        if best_task is not None:
            out[best_task].append(joint.id)
    return out
