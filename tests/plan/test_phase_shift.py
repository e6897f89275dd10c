"""Cyclic shifts of a robot's order (``cyclic_shifts``) against brute force: every shift's
whole tour cost computed from the cost matrix, the cheapest returned in order; and on a
planned cell, the kept shift is what the plan runs."""

import numpy as np
import pytest

from weldop.plan.pipeline import cyclic_shifts
from weldop.sequence import Problem


def tour_cost(problem: Problem, x: list[int]) -> float:
    return float(problem.start_cost[x[0]] + sum(problem.cost[a, b] for a, b in zip(x[:-1], x[1:]))
                 + problem.end_cost[x[-1]])


@pytest.mark.parametrize("seed", range(6))
def test_cyclic_shifts_are_the_cheapest_rotations_by_brute_force(seed):
    rng = np.random.default_rng(seed)
    n = 9
    cost = rng.uniform(0.2, 2.0, (n, n))  # asymmetric, as measured air moves may be
    problem = Problem(cost, rng.uniform(0.5, 3.0, n), rng.uniform(0.5, 3.0, n))
    ids = [10 + 3 * k for k in range(n)]  # joint ids, not matrix rows
    pos = {j: k for k, j in enumerate(ids)}
    order = [ids[k] for k in rng.permutation(n)]
    rotations = [order[k:] + order[:k] for k in range(1, n)]
    costs = [tour_cost(problem, [pos[j] for j in r]) for r in rotations]
    expected = [rotations[k] for k in sorted(range(n - 1), key=lambda k: (costs[k], k))[:3]]
    assert cyclic_shifts(problem, pos, order, 3) == expected
    assert cyclic_shifts(problem, pos, order, 100) == [rotations[k] for k in sorted(range(n - 1),
                                                                                    key=lambda k: (costs[k], k))]
    assert cyclic_shifts(problem, pos, order, 0) == [] and cyclic_shifts(problem, pos, order[:1], 3) == []


@pytest.mark.slow
def test_a_kept_shift_is_what_the_plan_runs_and_none_is_tried_when_off(tmp_path):
    """A synthetic 30-joint cell whose robots wait: the kept shift's plan end is the
    makespan, the shifted robot's written order starts at the joint the trace names and
    is a cyclic rotation of the order it was shifted from (the same joints, the same
    cyclic succession); with ``phase_shifts: 0`` nothing is shifted and the plan ends
    where the first try's "as chosen" end says."""
    import re

    import yaml

    from weldop.bench.cells import write_synthetic_cell
    from weldop.cell import load_cell
    from weldop.kinematics import load_robot
    from weldop.plan.pipeline import plan_cell

    path = write_synthetic_cell(tmp_path, 30, 3)
    cell = load_cell(path)
    robots = [load_robot(r) for r in cell.robots]
    plan = plan_cell(cell, robots)
    tries = [t for t in plan.assignment_trace if "starting at another joint" in t["rule"]]
    kept = [t for t in tries if t["kept"]]
    assert kept
    unshifted = float(re.search(r"([0-9.]+) s as chosen", tries[0]["rule"])[1])
    rule = kept[-1]["rule"]
    chosen, shifted = (float(x) for x in re.findall(r"([0-9.]+) s (?:as chosen|starting at joint)", rule))
    assert shifted < chosen <= unshifted and plan.makespan == pytest.approx(shifted, abs=1e-3)
    task, first = re.search(r"so (\S+)'s order", rule).group(1), int(re.search(r"starting at joint (\d+)", rule)[1])
    robot_plan = next(r for r in plan.robots if r.task == task)
    assert robot_plan.joints[0] == first

    doc = yaml.safe_load(path.read_text())
    doc.setdefault("process", {}).setdefault("advanced", {})["interlocks"] = {"phase_shifts": 0}
    off_path = path.with_name("off.yaml")
    off_path.write_text(yaml.safe_dump(doc))
    off = plan_cell(load_cell(off_path), robots)
    assert not [t for t in off.assignment_trace if "starting at another joint" in t["rule"]]
    assert off.makespan == pytest.approx(unshifted, abs=1e-3)
    order = {r.task: r.joints for r in off.robots}[task]
    assert sorted(order) == sorted(robot_plan.joints)
    k = order.index(first)
    assert list(robot_plan.joints) == list(order[k:]) + list(order[:k])
