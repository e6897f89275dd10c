"""Every bundled cell plans, and its output passes the independent re-checks; weldop
check reports exactly the planner's reach; on the shared-zone cell the assignment is as
good as the best split an engineer would make by hand."""


import pytest

from conftest import ROOT
from output_checks import check_linkage, check_motions, check_rows, replayed_clearances

CELLS = sorted(p.parent.name for p in (ROOT / "cells").glob("*/cell.yaml"))
PLANNED = [c for c in CELLS if c != "whitebody_dual_irb2400"]  # the sample has its own tests


def load(name):
    from weldop.cell import load_cell
    from weldop.kinematics import load_robot

    cell = load_cell(ROOT / "cells" / name / "cell.yaml")
    return cell, [load_robot(s) for s in cell.robots]


def test_the_library_covers_the_cell_classes():
    assert len(PLANNED) >= 5
    assert {"sideframe_upright_irb2400", "floorpan_rotated_riser_irb2400", "rocker_same_side_irb2400",
            "roof_gantry_inverted_irb2400", "panel_shared_zone_irb2400", "underbody_triple_irb2400",
            "rearfloor_irb6700", "dash_mixed_cgun_irb2400_irb6700"} <= set(PLANNED)


@pytest.fixture(scope="module")
def planned(tmp_path_factory):
    """Plans a bundled cell on first use (once per module): (cell, robots, plan, output folder)."""
    import postprocessors
    from weldop import compiled
    from weldop.plan.pipeline import plan_cell
    from weldop.report import write_reports

    done = {}

    def get(name):
        if name not in done:
            cell, robots = load(name)
            before = sum(compiled.fallbacks.values())
            plan = plan_cell(cell, robots)
            assert sum(compiled.fallbacks.values()) == before, dict(compiled.fallbacks)  # every kernel as compiled
            out = tmp_path_factory.mktemp(name)
            postprocessors.get("abb_rapid").write(plan, out)
            write_reports(plan, out, "abb_rapid")
            done[name] = (cell, robots, plan, out)
        return done[name]

    return get


@pytest.mark.slow
@pytest.mark.parametrize("name", PLANNED)
def test_bundled_cell_plans_and_passes_the_re_checks(planned, name):
    cell, robots, plan, out = planned(name)
    check_rows(out, cell, robots)
    check_linkage(out, cell, robots)
    check_motions(out, cell, robots)
    assert plan.robot_clearance >= cell.process.clearance_margin
    # robot-robot with either robot slowed down, the written rendezvous run as the controller does
    from weldop.collision.arm import build_arm_collision

    arms = [build_arm_collision(cell, r) for r in robots]
    n = len(robots)
    slowed = [tuple(0.5 if k == r else 1.0 for k in range(n)) for r in range(n)]  # each robot at half speed
    for d in replayed_clearances(plan, arms, [(1.0,) * n] + slowed):
        assert d >= cell.process.clearance_margin - 1e-4
    # any timing the rendezvous allow: at least the margin, and at most what one timing of the
    # programmed paths gives exactly (up to the 5 mm / 1 deg sampling of the sweeps)
    assert plan.robot_clearance_any_timing >= cell.process.clearance_margin - 1e-9
    one_timing = replayed_clearances(plan, arms, ((1.0,) * n,), exact=True)[0]
    assert plan.robot_clearance_any_timing <= one_timing + 0.005
    if name == "rocker_same_side_irb2400":  # the check bites: without the rendezvous the robots collide
        assert plan.interlocks
        free = replayed_clearances(plan, arms, ((0.5, 1.0), (1.0, 0.5), (0.7, 1.0), (1.0, 0.7)), rendezvous=False)
        assert min(free) < cell.process.clearance_margin
    if n > 2:  # a station: rendezvous of more than one pair, each WaitSyncTask naming its two tasks
        from output_checks import controller_meets

        pairs = {(x, y) for x, _, y, _ in controller_meets(plan)}
        assert len(pairs) >= 2
        for x, y in pairs:
            text = (out / robots[x].task / f"Weld_{robots[x].task}.mod").read_text()
            assert f'PERS tasks taskList{x + 1}{y + 1}{{2}} := [["{robots[x].task}"],["{robots[y].task}"]];' in text
    assert all(r.joints for r in plan.robots)  # no robot idle


@pytest.mark.parametrize("name", CELLS)
def test_check_reports_the_planners_reach(name):
    from weldop.check import check_cell
    from weldop.collision.arm import build_arm_collision
    from weldop.plan.pipeline import candidates_of, reach

    cell, robots = load(name)
    planner = candidates_of(reach(cell, robots, [build_arm_collision(cell, r) for r in robots]))
    for rep in check_cell(cell, robots):
        for robot in robots:
            checked = [c for p in rep.poses if p.task == robot.task for c in p.candidates]
            assert [(c.tong_pose, tuple(c.weld.q)) for c in checked] == \
                [(c.tong_pose, tuple(c.weld.q)) for c in planner[(robot.task, rep.joint.id)]], (name, rep.joint.id)
        for p in rep.poses:
            assert p.reachable == (p.reason == "")


@pytest.mark.slow
def test_a_mounted_robot_plans_and_its_mounting_is_reported():
    from weldop.check import check_cell, format_report

    cell, robots = load("roof_gantry_inverted_irb2400")
    text = format_report(cell, robots, check_cell(cell, robots))
    assert "T_ROB1: base_link_0 (fixed to the base)" in text and "gantry_beam: mounting contact" in text


@pytest.mark.slow
def test_shared_zone_assignment_within_two_percent_of_the_best_hand_split(planned):
    cell, robots, plan, _ = planned("panel_shared_zone_irb2400")
    from weldop.plan.options import planner_options
    from weldop.plan.pipeline import coordinate_assignment, estimate_times, prepare

    env = prepare(cell, robots, cell.seed, planner_options(cell.process.advanced))
    estimate_times(env)
    a, b = (r.task for r in robots)
    left = [j.id for j in cell.joints if j.position[0] < 0]
    right = [j.id for j in cell.joints if j.position[0] >= 0]
    near_a = [j.id for j in cell.joints if j.pose == 1 or (j.pose == 0 and j.position[0] < 0)]
    splits = {"left/right": {a: left, b: right}, "right/left": {a: right, b: left},
              "pose groups, either-pose by half": {a: near_a, b: [j.id for j in cell.joints if j.id not in near_a]}}
    ends = {}
    for name, split in splits.items():
        run = coordinate_assignment(env, split)
        ends[name] = run.end
    assert plan.makespan <= 1.02 * min(ends.values()), (plan.makespan, ends)
    assert all(r.joints for r in plan.robots)
    # the nearest-robot split its estimate kept from being planned would not have ended earlier
    from weldop.plan.pipeline import nearest_split

    skipped = [t for t in plan.assignment_trace if "nearer robot not planned" in t["rule"]]
    assert len(skipped) == 1
    nearest = nearest_split(cell, robots, env.candidates, {r.task: list(r.joints) for r in plan.robots})
    assert coordinate_assignment(env, nearest).end >= skipped[0]["makespan_s"] - 5e-4


def _names(rp):
    return [x for s in rp.steps for x in s.interlocks] + list(rp.end_interlocks)


@pytest.mark.slow
@pytest.mark.parametrize("name", PLANNED)
def test_bundled_cell_krl_passes_the_checks_and_kuka_kinematics(planned, name, tmp_path):
    """The same plan through the KUKA post: the KRL check, every E6POS on the TCP a
    KUKA-convention forward kinematics gives for the planned solution (1 um) with its
    Status and Turn, every pair of robots passing their rendezvous in the same order,
    and the handshakes of a station run without a deadlock."""
    import sys

    import numpy as np

    sys.path.insert(0, str(ROOT / "tests" / "posts"))
    from krl_checker import check_program
    from postprocessors import kuka_krl
    from test_kuka_krl import arm_lengths, kuka_fk, kuka_status_turn, pose_of

    cell, robots, plan, _ = planned(name)
    kuka_krl.write(plan, tmp_path)
    meets = []
    for rp, robot in zip(plan.robots, robots):
        assert rp.task == robot.task
        g = arm_lengths(robot.spec.urdf)
        prog = check_program(tmp_path / rp.task / f"{kuka_krl.program_name(rp.task)}.src")
        base, tool = pose_of(prog.points["BASE_W"][1]), pose_of(prog.points["TOOL_W"][1])
        for step in rp.steps[1:-1]:
            if step.kind == "home":
                continue
            axes = kuka_krl.kuka_axes(step.q)
            tcp = np.linalg.inv(base) @ rp.base @ kuka_fk(axes, g)[0] @ tool
            written = pose_of(prog.points[step.target][1])
            assert np.abs(written[:3, 3] - tcp[:3, 3]).max() < 1e-6
            assert np.abs(written[:3, :3] - tcp[:3, :3]).max() < 1e-6
            assert np.abs(step.pose[:3, 3] - tcp[:3, 3]).max() < 1e-6
            fields = prog.points[step.target][1]
            assert (fields["S"], fields["T"]) == kuka_status_turn(axes, g), step.target
        meets.append([(n, int(a)) for n, a in prog.calls if n.startswith("MEET")])
    n = len(robots)
    routine = {(x, y): "MEET" if n == 2 else f"MEET_{y + 1}" for x in range(n) for y in range(n) if x != y}
    for x in range(n):
        for y in range(x + 1, n):  # each pair: the start, its interlocks, the end (at least three), the same in both
            shared = set(_names(plan.robots[x])) & set(_names(plan.robots[y]))
            mine = [k for r, k in meets[x] if r == routine[(x, y)]]
            assert mine == [k for r, k in meets[y] if r == routine[(y, x)]]
            assert mine == list(range(1, max(len(shared) + 2, 3) + 1))
    # the controllers run every robot's handshakes in program order without waiting in a circle
    pending = [[(r, k) for r, k in m] for m in meets]
    while any(pending):
        fired = False
        for x in range(n):
            if not pending[x]:
                continue
            r, k = pending[x][0]
            y = next(y for y in range(n) if y != x and routine[(x, y)] == r)
            if pending[y] and pending[y][0] == (routine[(y, x)], k):
                pending[x].pop(0)
                pending[y].pop(0)
                fired = True
        assert fired, "the KRL handshakes wait for each other in a circle"
