"""``weldop bench cycle``: how far each robot's planned cycle is from what its arm can
physically do in the same weld order.

The bound keeps the plan's weld order, configurations, approach/weld/retract motions and
waits out, and replaces every air move (home or a retract point to the next approach
point, or home) by the longer of the direct jerk-limited rest-to-rest joint move between
its end configurations (closed form, the URDF velocity and the cell's acceleration and
jerk limits; obstacles ignored) and the straight TCP distance between its ends at the
cell's TCP speed (no path can be shorter, and the programs keep that speed, to the
timing's tolerance of 0.1 %): a lower bound of any plan with that order.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from weldop.plan.jerk import TCP_TOLERANCE, rest_to_rest_time, time_segment


def robot_bound(steps, robot, tcp_speed: float = np.inf, movej: bool = False) -> tuple[float, float, float]:
    """(bound s, planned air-move time s, the bound's air-move time s) of one robot's
    steps; ``tcp_speed`` (m/s) the air moves' TCP limit. With ``movej`` every air move is
    instead the direct MoveJ as the plan times it (Ruckig, stretched to the TCP limit,
    obstacles ignored): not a bound (another path may keep the TCP slower), the reference
    of what one joint move at that speeddata takes."""
    v, a, j = robot.velocity, robot.spec.accel_limits, robot.spec.jerk_limits
    total, planned_air, bound_air = 0.0, 0.0, 0.0
    start = 0  # the step an air move leaves from (home or a retract point)
    for k in range(1, len(steps)):
        s = steps[k]
        if s.kind in ("via", "transition"):
            continue
        if s.kind in ("approach", "home"):  # the end of an air move from steps[start]
            t_plan = s.t_start - steps[start].t_end
            if movej:
                t_bound = time_segment(robot, steps[start].q, s.q, tcp_speed).duration
            else:
                t_bound = max(float(np.max(rest_to_rest_time(np.abs(s.q - steps[start].q), v, a, j))),
                              float(np.linalg.norm(s.pose[:3, 3] - steps[start].pose[:3, 3]))
                              / (TCP_TOLERANCE * tcp_speed))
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

    lines = ["planned cycle against the bound of the same weld order (air moves: the direct jerk-limited "
             "rest-to-rest joint move, or the straight TCP distance at the TCP speed if longer)",
             f"{'cell':<32} {'robot':<7} {'planned s':>9} {'bound s':>8} {'ratio':>6} {'air planned s':>13} "
             f"{'air bound s':>11} {'movej s':>8} {'ratio':>6} {'waits s':>7} {'plan s':>7}"]
    for path in cells:
        cell = load_cell(Path(path))
        robots = [load_robot(r) for r in cell.robots]
        t0 = time.perf_counter()
        plan = plan_cell(cell, robots)
        wall = time.perf_counter() - t0
        for rp, robot in zip(plan.robots, robots):
            bound, air_plan, air_bound = robot_bound(rp.steps, robot, cell.process.tcp_speed)
            movej = robot_bound(rp.steps, robot, cell.process.tcp_speed, movej=True)[0]
            lines.append(f"{cell.name[:32]:<32} {rp.task:<7} {rp.end_time:>9.3f} {bound:>8.3f} "
                         f"{rp.end_time / bound:>6.3f} {air_plan:>13.3f} {air_bound:>11.3f} {movej:>8.3f} "
                         f"{rp.end_time / movej:>6.3f} {rp.waits:>7.3f} {wall:>7.1f}")
    lines.append("(all include the plan's interlock waits, which count to the step a robot waits at; goal: "
                 "ratio <= 1.05; movej s: every air move the direct MoveJ at the air speeddata, as the plan "
                 "times one, obstacles ignored: a reference, not a bound; waits s: the robot's rendezvous waits, "
                 "in both the planned time and the bound)")
    return "\n".join(lines)
