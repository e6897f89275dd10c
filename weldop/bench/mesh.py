"""``weldop bench mesh``: a cell planned with its part's mesh split finer, the same
surface (each triangle into 4^k by ``trimesh.remesh.subdivide``), as a user's STL of
tens or hundreds of thousands of triangles would be: the planning time per size, and
whether the plan is the one of the mesh as given (the same targets and joints, the
clearances to a micrometre: coal's distances to other triangles of the same surface).
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np
import trimesh


def split_mesh(mesh: trimesh.Trimesh, times: int) -> trimesh.Trimesh:
    """The mesh with each triangle split into 4^times (midpoints: the same surface)."""
    v, f = mesh.vertices, mesh.faces
    for _ in range(times):
        v, f = trimesh.remesh.subdivide(v, f)
    return trimesh.Trimesh(v, f, process=False)


def _steps(plan) -> list:
    return [(s.target, tuple(s.q.tolist()), s.clearance) for rp in plan.robots for s in rp.steps]


def run(cell_file: str, splits: list[int], progress=lambda m: None) -> str:
    from weldop.cell import load_cell
    from weldop.kinematics import load_robot
    from weldop.plan.pipeline import plan_cell

    cell = load_cell(cell_file)
    rows = [f"cell {cell_file}: its part's triangles split into 4^k (the same surface), planned in this process",
            f"{'k':>3} {'triangles':>10} {'plan s':>8} {'makespan s':>11}  same plan as k = {splits[0]}"]
    first = None
    for k in splits:
        mesh = split_mesh(cell.workpiece.mesh, k)
        split = dataclasses.replace(cell, workpiece=dataclasses.replace(cell.workpiece, mesh=mesh))
        progress(f"k = {k}: {len(mesh.faces)} triangles")
        robots = [load_robot(spec) for spec in split.robots]
        t = time.perf_counter()
        plan = plan_cell(split, robots)
        wall = time.perf_counter() - t
        steps = _steps(plan)
        if first is None:
            first, same = steps, "-"
        elif [s[:2] for s in steps] != [s[:2] for s in first]:
            same = "no: other targets or joints"
        else:
            gaps = [abs(a[2] - b[2]) for a, b in zip(steps, first) if np.isfinite(a[2]) and np.isfinite(b[2])]
            same = f"yes (clearances within {max(gaps, default=0.0) * 1e6:.2f} um)"
        rows.append(f"{k:>3} {len(mesh.faces):>10} {wall:>8.2f} {plan.makespan:>11.3f}  {same}")
    return "\n".join(rows)
