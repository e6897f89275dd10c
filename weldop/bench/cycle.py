"""``weldop bench cycle``: how far each robot's planned cycle is from what its arm can
physically do in the same weld order.

The bound keeps the plan's weld order, configurations, approach/weld/retract motions and
waits out, and replaces every air move (home or a retract point to the next approach
point, or home) by the direct jerk-limited rest-to-rest joint move between its end
configurations (closed form, the URDF velocity and the cell's acceleration and jerk
limits; obstacles and the TCP speed ignored): a lower bound of any plan with that order.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from weldop.plan.jerk import rest_to_rest_time


def robot_bound(steps, robot) -> tuple[float, float, float]:
    """(bound s, planned air-move time s, the bound's air-move time s) of one robot's steps."""
    v, a, j = robot.velocity, robot.spec.accel_limits, robot.spec.jerk_limits
    total, planned_air, bound_air = 0.0, 0.0, 0.0
    start = 0  # the step an air move leaves from (home or a retract point)
    for k in range(1, len(steps)):
        s = steps[k]
        if s.kind in ("via", "transition"):
            continue
        if s.kind in ("approach", "home"):  # the end of an air move from steps[start]
            t_plan = s.t_start - steps[start].t_end
            t_bound = float(np.max(rest_to_rest_time(np.abs(s.q - steps[start].q), v, a, j)))
            planned_air += t_plan
            bound_air += t_bound
            total += t_bound
        else:  # weld or retract: the plan's own linear move
            total += s.t_start - steps[k - 1].t_end
        total += s.t_end - s.t_start  # the dwell at the step: the weld time, or a rendezvous wait
        if s.kind in ("retract", "home"):
            start = k
    return total, planned_air, bound_air


def run(cells: list[str]) -> str:
    from weldop.cell import load_cell
    from weldop.kinematics import load_robot
    from weldop.plan.pipeline import plan_cell

    lines = ["planned cycle against the jerk-limited bound of the same weld order (direct rest-to-rest air moves)",
             f"{'cell':<32} {'robot':<7} {'planned s':>9} {'bound s':>8} {'ratio':>6} {'air planned s':>13} "
             f"{'air bound s':>11} {'plan s':>7}"]
    for path in cells:
        cell = load_cell(Path(path))
        robots = [load_robot(r) for r in cell.robots]
        t0 = time.perf_counter()
        plan = plan_cell(cell, robots)
        wall = time.perf_counter() - t0
        for rp, robot in zip(plan.robots, robots):
            bound, air_plan, air_bound = robot_bound(rp.steps, robot)
            lines.append(f"{cell.name[:32]:<32} {rp.task:<7} {rp.end_time:>9.3f} {bound:>8.3f} "
                         f"{rp.end_time / bound:>6.3f} {air_plan:>13.3f} {air_bound:>11.3f} {wall:>7.1f}")
    lines.append("(both include the plan's interlock waits, which count to the step a robot waits at; "
                 "goal: ratio <= 1.05)")
    return "\n".join(lines)
