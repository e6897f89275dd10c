"""The configuration choice with infeasible air moves: the Viterbi chain equals brute
force over every chain, blocked moves are never used, and None comes back only when
every chain uses one; the sequencer leaves out a move that no attempt could make."""

import itertools
import math

import numpy as np
import pytest

from weldop.plan.configs import choose_configurations
from weldop.plan.jerk import rest_to_rest_time
from weldop.plan.reach import Candidate


class FakeSolution:
    def __init__(self, q):
        self.q = np.asarray(q, dtype=float)
        self.conf = (0, 0, 0, 0)


def layers_of(rng, sizes):
    out = []
    for n in sizes:
        layer = []
        for _ in range(n):
            w = rng.uniform(-1, 1, 6)
            layer.append(Candidate(1, FakeSolution(w), w + rng.uniform(-0.1, 0.1, 6), 0.5))
        out.append(layer)
    return out


def brute_force(robot, home, layers, blocked):
    def t(a, b):
        return float(rest_to_rest_time(b - a, robot.velocity, robot.spec.accel_limits, robot.spec.jerk_limits))

    best, best_idx = math.inf, None
    for idx in itertools.product(*[range(len(layer)) for layer in layers]):
        legs = [(0, -1, idx[0])] + [(k, idx[k - 1], idx[k]) for k in range(1, len(layers))] + \
               [(len(layers), idx[-1], -1)]
        if any(leg in blocked for leg in legs):
            continue
        cands = [layer[i] for layer, i in zip(layers, idx)]
        cost = t(home, cands[0].approach_q) + t(cands[-1].approach_q, home)
        cost += sum(t(a.approach_q, b.approach_q) for a, b in zip(cands[:-1], cands[1:]))
        cost += sum(2 * t(c.approach_q, c.weld.q) for c in cands)
        if cost < best - 1e-12:
            best, best_idx = cost, idx
    return best_idx


@pytest.mark.parametrize("seed", range(6))
def test_viterbi_with_blocked_moves_equals_brute_force(seed, sample_robots):
    robot = sample_robots[0]
    rng = np.random.default_rng(seed)
    layers = layers_of(rng, [3, 2, 3, 2])
    home = np.zeros(6)
    legs = [(0, -1, j) for j in range(3)] + [(k, i, j) for k in range(1, 4) for i in range(len(layers[k - 1]))
                                                for j in range(len(layers[k]))] + [(4, i, -1) for i in range(2)]
    blocked = frozenset(legs[i] for i in rng.choice(len(legs), 6, replace=False))
    chosen = choose_configurations(robot, home, layers, blocked)
    expect = brute_force(robot, home, layers, blocked)
    if expect is None:
        assert chosen is None
    else:
        assert [next(i for i, c in enumerate(layer) if c is x) for layer, x in zip(layers, chosen)] == list(expect)


def test_none_when_every_chain_is_blocked(sample_robots):
    robot = sample_robots[0]
    layers = layers_of(np.random.default_rng(1), [2, 2])
    blocked = frozenset((1, i, j) for i in range(2) for j in range(2))
    assert choose_configurations(robot, np.zeros(6), layers, blocked) is None


def test_the_sequencer_leaves_out_a_forbidden_move(sample_cell, sample_robots):
    from weldop.avoid.route import make_context
    from weldop.collision.arm import build_arm_collision
    from weldop.plan.pipeline import candidates_of, order_joints, reach

    robot = sample_robots[0]
    ids = [19, 20, 21, 22, 29, 30]
    candidates = candidates_of(reach(sample_cell, [robot], [build_arm_collision(sample_cell, robot)]))
    ctx = make_context(sample_cell)
    order, _, _ = order_joints(sample_cell, robot, ctx, ids, 1, 0, candidates)
    pair = (order[1], order[2])
    again, _, _ = order_joints(sample_cell, robot, ctx, ids, 1, 0, candidates, forbidden={pair})
    assert sorted(again) == sorted(ids)
    adjacent = set(zip(again[:-1], again[1:])) | set(zip(again[1:], again[:-1]))
    assert pair not in adjacent


def test_nearest_split_moves_only_movable_joints_to_the_nearer_robot():
    from conftest import ROOT
    from weldop.cell import load_cell
    from weldop.collision.arm import build_arm_collision
    from weldop.kinematics import load_robot
    from weldop.plan.pipeline import candidates_of, nearest_split, reach

    cell = load_cell(ROOT / "cells" / "rocker_same_side_irb2400" / "cell.yaml")
    robots = [load_robot(s) for s in cell.robots]
    candidates = candidates_of(reach(cell, robots, [build_arm_collision(cell, r) for r in robots]))
    tasks = [r.task for r in robots]
    # everything the first robot reaches on it, the rest on the second
    start = {tasks[0]: [j.id for j in cell.joints if candidates[(tasks[0], j.id)]]}
    start[tasks[1]] = [j.id for j in cell.joints if j.id not in start[tasks[0]]]
    split = nearest_split(cell, robots, candidates, start)
    assert sorted(split[tasks[0]] + split[tasks[1]]) == sorted(j.id for j in cell.joints)
    for task, spec in zip(tasks, cell.robots):
        other = cell.robots[1 - tasks.index(task)]
        for jid in split[task]:
            assert candidates[(task, jid)]  # only to a robot that reaches it
            joint = cell.joint(jid)
            p = (cell.workpiece.pose @ np.append(joint.position, 1.0))[:3]
            mine, theirs = (np.linalg.norm(p - s.base[:3, 3]) for s in (spec, other))
            movable = joint.pose == 0 and all(candidates[(t, jid)] for t in tasks)
            assert (mine <= theirs) if movable else (jid in start[task])


def test_a_home_outside_the_joint_limits_is_refused_naming_it(tmp_path):
    import copy

    from conftest import BASE, write_cell
    from weldop.cell import load_cell
    from weldop.errors import InputError
    from weldop.kinematics import load_robot
    from weldop.plan.pipeline import plan_cell

    doc = copy.deepcopy(BASE)
    doc["robots"][1]["joint_limits_deg"] = [None, [-20, 90], None, None, None, None]  # home has axis 2 at -30
    cell = load_cell(write_cell(tmp_path, doc))
    with pytest.raises(InputError) as err:
        plan_cell(cell, [load_robot(r) for r in cell.robots])
    assert err.value.key == "robots[1].home_deg[1]"
    assert err.value.expected == "expected axis 2 within its joint limits -20 to 90 deg, got -30"


def test_robots_that_meet_at_home_are_refused_before_planning(tmp_path):
    import copy

    from conftest import BASE, write_cell
    from weldop.cell import load_cell
    from weldop.errors import InputError
    from weldop.kinematics import load_robot
    from weldop.plan.pipeline import plan_cell

    doc = copy.deepcopy(BASE)
    doc["robots"][1]["base_frame"] = copy.deepcopy(doc["robots"][0]["base_frame"])  # both robots on one spot
    cell = load_cell(write_cell(tmp_path, doc))
    with pytest.raises(InputError) as err:
        plan_cell(cell, [load_robot(r) for r in cell.robots])
    assert err.value.key == "robots[1].base_frame"
    assert "T_ROB2 at home: its " in err.value.expected and " overlaps T_ROB1's " in err.value.expected
