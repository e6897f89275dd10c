"""Whole-arm collision: real URDF primitives and a real mesh through coal."""

import numpy as np
import pytest

from weldop.collision.arm import build_arm_collision, clearance, clearance_bound, pair_bounds, reach_per_axis
from weldop.collision.motion import MAX_JOINT_STEP, MAX_TCP_STEP, check_motion, densify, motion_clear
from weldop.kinematics import fk_tcp, ik_all, weld_tcp_pose


@pytest.fixture(scope="module")
def robot2(sample_cell, sample_robots):
    return sample_robots[1], build_arm_collision(sample_cell, sample_robots[1])


def test_home_is_free_and_a_pose_inside_the_part_collides(sample_cell, robot2):
    robot, ac = robot2
    home = clearance(ac, robot.spec.home)
    assert home.distance > 0.2
    # the TCP 100 mm inside the floor panel, tool pointing down: the electrode is in the part
    joint = sample_cell.joint(6)
    target = sample_cell.workpiece.pose @ weld_tcp_pose(joint, 1, -0.1)
    q = ik_all(robot, target)[0].q
    hit = clearance(ac, q)
    assert hit.distance <= 0.0
    assert hit.robot_part.startswith("tool") and hit.obstacle == "workpiece"


def test_link_against_fixture_is_named(sample_cell, robot2):
    robot, ac = robot2
    # swing axis 1 so the arm points at the clamp pillar with the wrist low
    best = None
    for a1 in np.radians(np.arange(-30, 31, 2)):
        c = clearance(ac, np.array([a1, np.radians(40), np.radians(20), 0, np.radians(30), 0]))
        if best is None or c.distance < best.distance:
            best = c
    assert best.distance < 0.0
    assert best.obstacle in {"workpiece", "clamp_pillar", "support_left", "support_right"}


def test_densify_step_bounds(sample_robots):
    robot = sample_robots[0]
    qa, qb = robot.spec.home, robot.spec.home + np.radians([40, 10, -10, 90, 20, 180])
    dense = densify(robot, [qa, qb])
    qs = [qa] + dense
    steps = np.abs(np.diff(np.array(qs), axis=0)).max(axis=1)
    assert steps.max() <= MAX_JOINT_STEP + 1e-12
    tcp = np.array([fk_tcp(robot, q)[:3, 3] for q in qs])
    assert np.linalg.norm(np.diff(tcp, axis=0), axis=1).max() <= MAX_TCP_STEP + 1e-12
    np.testing.assert_allclose(dense[-1], qb)


def test_motion_through_the_part_fails(sample_cell, robot2):
    robot, ac = robot2
    j = sample_cell.joint(7)
    above = ik_all(robot, sample_cell.workpiece.pose @ weld_tcp_pose(j, 1, 0.05))[0]
    deep = sample_cell.workpiece.pose @ weld_tcp_pose(j, 1, -0.08)
    below = [s for s in ik_all(robot, deep) if s.conf == above.conf][0]
    res = check_motion(ac, [above.q, below.q], 0.01)
    assert not res.ok and res.worst.obstacle == "workpiece"


def test_bounded_clearance_equals_every_pair_computed(sample_cell, sample_robots):
    """The sphere-to-box bounds only skip pairs that cannot be the nearest (or under
    ``below``): the result is the all-pairs minimum (coal's GJK agrees to ~1e-6 m)."""
    import pinocchio as pin

    def distances(ac, q):  # every (part, obstacle) pair, as pin computes them all
        pin.computeDistances(ac.robot.model, ac.robot.data, ac.gmodel, ac.gdata, q)
        return np.array([r.min_distance for r in ac.gdata.distanceResults])

    rng = np.random.default_rng(4)
    for robot in sample_robots:
        ac = build_arm_collision(sample_cell, robot)
        tip = (ac.pair_robot == ac.tip) & np.isin(ac.pair_obstacle, ac.workpiece)
        for _ in range(300):
            q = rng.uniform(robot.lower, robot.upper)
            d = distances(ac, q)
            for allowed in (False, True):
                dd = np.where(tip, np.inf, d) if allowed else d
                c = clearance(ac, q, allowed)
                assert c.distance == pytest.approx(dd.min(), abs=1e-5)
                if allowed:
                    assert (c.tip_distance <= 0.0) == (d[tip].min() <= 0.0)
                below = float(dd.min()) + rng.uniform(-0.05, 0.05)
                cb = clearance(ac, q, allowed, below)
                if dd.min() < below - 1e-5:
                    assert cb.distance == pytest.approx(dd.min(), abs=1e-5)
                elif dd.min() > below + 1e-5:
                    assert cb.distance >= below


def test_the_lower_bound_holds_whatever_below_is(sample_cell, sample_robots):
    """``clearance_bound``'s second value is at most the all-pairs minimum (pin computes
    every pair) for any ``below``, and is that minimum when nothing is left out."""
    import pinocchio as pin

    rng = np.random.default_rng(5)
    robot = sample_robots[1]
    ac = build_arm_collision(sample_cell, robot)
    for _ in range(200):
        q = rng.uniform(robot.lower, robot.upper)
        pin.computeDistances(ac.robot.model, ac.robot.data, ac.gmodel, ac.gdata, q)
        true = min(r.min_distance for r in ac.gdata.distanceResults)
        for below in (0.0, 0.01, 0.1, np.inf):
            _, lower = clearance_bound(ac, q, below=below)
            assert lower <= true + 1e-5
        assert clearance_bound(ac, q)[1] == pytest.approx(true, abs=1e-5)


def test_no_arm_point_moves_more_than_the_joint_levers_allow(sample_cell, sample_robots):
    """Every corner of every part's box (tool included) moves at most |dq| @ reach_per_axis
    between two configurations, near each other or not."""
    import pinocchio as pin

    rng = np.random.default_rng(6)
    robot = sample_robots[0]
    ac = build_arm_collision(sample_cell, robot)
    reach = reach_per_axis(ac)

    def corners(q):
        pin.updateGeometryPlacements(ac.robot.model, ac.robot.data, ac.gmodel, ac.gdata, q)
        out = []
        for k in range(len(ac.robot_names)):
            geom = ac.gmodel.geometryObjects[k].geometry
            geom.computeLocalAABB()
            lo, hi = np.array(geom.aabb_local.min_), np.array(geom.aabb_local.max_)
            box = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
            placement = ac.gdata.oMg[k]
            out.append(box @ np.array(placement.rotation).T + np.array(placement.translation))
        return np.concatenate(out)

    for scale in (0.01, 0.3, 3.0):
        for _ in range(100):
            q = rng.uniform(robot.lower, robot.upper)
            dq = rng.normal(size=6) * scale
            moved = np.linalg.norm(corners(q + dq) - corners(q), axis=1).max()
            assert moved <= np.abs(dq) @ reach + 1e-12
    for axis in range(6):  # one axis turned a little: the lever is the bound, and axes 2, 3, 5 come near it
        ratios = []
        for _ in range(100):
            q = rng.uniform(robot.lower, robot.upper)
            dq = np.zeros(6)
            dq[axis] = 0.01
            ratios.append(np.linalg.norm(corners(q + dq) - corners(q), axis=1).max() / (0.01 * reach[axis]))
        assert max(ratios) <= 1.0 + 1e-9
        if axis in (1, 2, 4):
            assert max(ratios) > 0.85


def test_motion_clear_answers_as_every_sample_queried(sample_cell, sample_robots):
    """The samples a nearby query proves clear are skipped, and the answer is the one of
    querying every sample, on random motions near home (clear and not) at two margins."""
    rng = np.random.default_rng(9)
    robot = sample_robots[1]
    ac = build_arm_collision(sample_cell, robot)
    home = np.asarray(robot.spec.home, dtype=float)
    answers = set()
    for _ in range(120):
        qa = np.clip(home + rng.normal(size=6) * 0.6, robot.lower, robot.upper)
        qb = np.clip(qa + rng.normal(size=6) * 0.5, robot.lower, robot.upper)
        for margin in (0.01, 0.1):
            every = all(clearance(ac, q, below=margin).distance >= margin for q in densify(robot, [qa, qb]))
            assert motion_clear(ac, [qa, qb], margin) == every
            answers.add(every)
    assert answers == {True, False}


def test_batch_pair_bounds_are_the_per_configuration_ones(sample_cell, sample_robots):
    """``pair_bounds`` (joint frames for all configurations at once) gives the bounds
    ``clearance_bound`` computes from Pinocchio's placements, to rounding; and the
    clearance with them passed in is the clearance without."""
    from weldop.collision.arm import _bounds_data

    rng = np.random.default_rng(12)
    for robot in sample_robots:
        ac = build_arm_collision(sample_cell, robot)
        centre, radius, lo, hi, _ = _bounds_data(ac)
        qs = rng.uniform(robot.lower, robot.upper, size=(60, 6))
        gaps = pair_bounds(ac, qs)
        for q, gap in zip(qs, gaps):
            clearance(ac, q)  # places the parts
            c = np.array([pl.act(x) for pl, x in zip(ac.gdata.oMg, centre)])[ac.pair_robot]
            one = np.linalg.norm(np.maximum(0.0, np.maximum(lo - c, c - hi)), axis=1) - radius
            np.testing.assert_allclose(gap, one, rtol=0, atol=1e-12)
            for below in (np.inf, 0.05):  # coal's GJK, warm-started by the call before, agrees to ~1e-6 m
                c1, low1 = clearance_bound(ac, q, below=below, gap=gap)
                c2, low2 = clearance_bound(ac, q, below=below)
                assert (c1.robot_part, c1.obstacle) == (c2.robot_part, c2.obstacle)
                assert c1.distance == pytest.approx(c2.distance, abs=1e-6) and low1 == pytest.approx(low2, abs=1e-6)
                assert c1.tip_distance == pytest.approx(c2.tip_distance, abs=1e-6)


def test_check_motion_finds_the_smallest_clearance_of_every_sample(sample_cell, sample_robots):
    """The samples whose bounds cannot beat the worst so far are not queried: the worst
    clearance is still the smallest of every sample's exact clearance, on random
    motions near home (with and without the tip allowed to touch the part)."""
    rng = np.random.default_rng(13)
    robot = sample_robots[0]
    ac = build_arm_collision(sample_cell, robot)
    home = np.asarray(robot.spec.home, dtype=float)
    for _ in range(40):
        qa = np.clip(home + rng.normal(size=6) * 0.6, robot.lower, robot.upper)
        qb = np.clip(qa + rng.normal(size=6) * 0.5, robot.lower, robot.upper)
        dense = densify(robot, [qa, qb])
        for allowed in (False, True):
            every = [clearance(ac, q, allowed) for q in dense]
            res = check_motion(ac, [qa, qb], 0.01, allowed)
            touch = [c for c in every if allowed and c.tip_distance <= 0.0]
            if touch:
                assert not res.ok and res.worst.distance <= 0.0
                continue
            least = min(every, key=lambda c: c.distance)
            assert res.worst.distance == pytest.approx(least.distance, abs=1e-6)
            assert res.ok == (least.distance >= 0.01) and res.samples == len(dense)


@pytest.fixture(scope="module")
def fine_part(sample_cell, sample_robots):
    """The sample's part with each triangle split into 64 (4 608: the same surface), as
    pieces of at most 2 048 (``workpiece_pieces``), and the same mesh whole (no pieces,
    no collision test before a distance) as the reference."""
    import dataclasses

    import trimesh

    from weldop.collision import arm

    mesh = sample_cell.workpiece.mesh
    v, f = mesh.vertices, mesh.faces
    for _ in range(3):
        v, f = trimesh.remesh.subdivide(v, f)
    fine = trimesh.Trimesh(v, f, process=False)
    cell = dataclasses.replace(sample_cell, workpiece=dataclasses.replace(sample_cell.workpiece, mesh=fine))
    robot = sample_robots[1]
    pieced = build_arm_collision(cell, robot)
    saved = arm.PIECE_FACES, arm.PASS_FROM
    arm.PIECE_FACES = arm.PASS_FROM = 10 ** 9
    try:
        whole = build_arm_collision(cell, robot)
        clearance(whole, robot.spec.home)  # its caches made while the reference settings hold
    finally:
        arm.PIECE_FACES, arm.PASS_FROM = saved
    whole.extra["mesh_pairs"] = [False] * len(whole.pair_robot)
    return cell, robot, pieced, whole


def test_workpiece_pieces_hold_every_triangle_once(fine_part):
    from weldop.collision.arm import workpiece_pieces

    cell = fine_part[0]
    pieces = workpiece_pieces(cell.workpiece.mesh, 2048)
    assert len(pieces) == 4 and max(len(p) for p in pieces) <= 2048
    assert np.array_equal(np.sort(np.concatenate(pieces)), np.arange(4608))
    assert len(workpiece_pieces(cell.workpiece.mesh, 5000)) == 1
    assert len(fine_part[2].workpiece) == 4 and fine_part[3].workpiece == (0,)


def test_a_pieced_mesh_measures_as_the_whole_mesh(fine_part):
    """On the part in pieces, with the collision test before a piece's distance: the
    clearance (tip excluded or not), its value under ``below``, the lower bound and
    whether the tip touches are those of the whole mesh with every pair computed (coal's
    GJK agrees to 1e-6 m; in contact, both are negative)."""
    import pinocchio as pin

    _, robot, pieced, whole = fine_part
    tip = (whole.pair_robot == whole.tip) & np.isin(whole.pair_obstacle, whole.workpiece)
    rng = np.random.default_rng(6)
    home = np.asarray(robot.spec.home)
    for _ in range(60):
        q = np.clip(home + rng.normal(scale=0.6, size=6), robot.lower, robot.upper)
        pin.computeDistances(whole.robot.model, whole.robot.data, whole.gmodel, whole.gdata, q)
        d = np.array([r.min_distance for r in whole.gdata.distanceResults])
        for allowed in (False, True):
            dd = np.where(tip, np.inf, d) if allowed else d
            c, lower = clearance_bound(pieced, q, allowed)
            if dd.min() < 0.0:  # in contact: coal's depth of a mesh is that of the first triangle pair it meets
                assert c.distance < 0.0 and lower <= c.distance
                continue
            assert c.distance == pytest.approx(dd.min(), abs=1e-6) and lower == pytest.approx(dd.min(), abs=1e-6)
            if allowed:
                assert (c.tip_distance <= 0.0) == (d[tip].min() <= 0.0)
            below = float(dd.min()) + rng.uniform(-0.01, 0.01)
            cb, lower = clearance_bound(pieced, q, allowed, below)
            assert lower <= dd.min() + 1e-6
            if dd.min() < below - 1e-6:
                assert cb.distance == pytest.approx(dd.min(), abs=1e-6)
            elif dd.min() > below + 1e-6:
                assert cb.distance >= below


def test_motions_past_a_pieced_mesh_are_judged_as_past_the_whole(fine_part):
    """Straight joint motions from home towards the part's weld poses and beyond: the
    yes/no of ``motion_clear`` and of ``check_motion`` and its smallest clearance (where
    not in contact) are the whole mesh's."""
    cell, robot, pieced, whole = fine_part
    margin = cell.process.clearance_margin
    home = np.asarray(robot.spec.home)
    rng = np.random.default_rng(7)
    blocked = 0
    for joint in cell.joints[:18]:
        target = cell.workpiece.pose @ weld_tcp_pose(joint, 1, rng.uniform(-0.02, 0.08))
        for sol in ik_all(robot, target)[:1]:
            qs = [home, sol.q]
            assert motion_clear(pieced, qs, margin) == motion_clear(whole, qs, margin)
            a, b = check_motion(pieced, qs, margin), check_motion(whole, qs, margin)
            assert a.ok == b.ok
            if b.worst.distance >= 0.0:  # in contact: a depth, of the first triangle pair coal meets
                assert a.worst.distance == pytest.approx(b.worst.distance, abs=1e-6)
            else:
                assert a.worst.distance < 0.0
            blocked += not b.ok
    assert 0 < blocked < 18
