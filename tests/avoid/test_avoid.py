"""The paper's avoidance: grid rule on hand-counted cubes, ant paths and shortcutting,
transition points, and the sample cell's pillar."""

from pathlib import Path

import numpy as np
import pytest
import trimesh

from weldop.avoid.aco import aco_path
from weldop.collision.points import fixture_distance
from weldop.avoid.grid import ball_offsets, build_grid, dilate, sample_segment
from weldop.avoid.route import (air_path, grid_route, make_context, path_length, segment_clear, shortcut,
                                transition_point)
from weldop.cell.model import Cell, Fixture, Primitive, ProcessSettings, Workpiece


def test_single_triangle_grid_matches_hand_count():
    # right triangle with legs of 20 mm in z = 0; 5 mm cubes, 6 mm threshold:
    # centres at multiples of 5 mm; in-plane (i, j) with i, j >= 0 and i + j <= 4 -> 15;
    # |z| < 6 mm -> z in {-5, 0, 5} mm: 3 layers -> 45 cubes
    mesh = trimesh.Trimesh(vertices=[[0, 0, 0], [0.02, 0, 0], [0, 0.02, 0]], faces=[[0, 1, 2]], process=False)
    g = build_grid(mesh, 0.005, 0.006)
    assert int(g.occupied.sum()) == 45
    idx = np.argwhere(g.occupied)
    centres = g.centre(idx)
    assert set(np.round(centres[:, 2] * 1000).astype(int)) == {-5, 0, 5}
    assert np.all(np.round((centres[:, 0] + centres[:, 1]) * 1000) <= 20)
    # the 6 mm threshold is strict: a triangle 6 mm below a layer does not reach it
    assert not g.blocked(np.array([[0.005, 0.005, 0.010]]))[0]


def _within_a_micrometre(corners, x, y):
    """The oracle: (x, y) inside the flat triangle or at most 1 um from one of its sides."""
    a, b, c = (np.asarray(k[:2], dtype=float) for k in corners)
    p = np.array([x, y])
    signs = [(q - o)[0] * (p - o)[1] - (q - o)[1] * (p - o)[0] for o, q in ((a, b), (b, c), (c, a))]
    if all(s >= 0 for s in signs) or all(s <= 0 for s in signs):
        return True
    for o, q in ((a, b), (b, c), (c, a)):
        t = min(1.0, max(0.0, float(np.dot(p - o, q - o) / np.dot(q - o, q - o))))
        if np.linalg.norm(p - o - t * (q - o)) <= 1e-6:
            return True
    return False


@pytest.mark.parametrize("inset", [0.0, 0.9e-6, 1.1e-6, 5e-6])
def test_cube_centres_on_a_side_count_to_a_micrometre(inset):
    """A scalene triangle in z = 0 whose sides pass through cube centres, its sides moved
    inwards by ``inset`` (m): a cube is an obstacle where its centre projects inside
    the triangle or within 1 um of a side (a part read from STEP, its corners off by
    float rounding, grids like its STL), as a point-by-point oracle says; the centres
    on the sides stay up to 1 um and go beyond, and a corner grows no tip (a line-based
    tolerance would keep the corners at 0.9 um)."""
    corners = np.array([[0, 0, 0], [0.03, 0, 0], [0, 0.02, 0]], dtype=float)
    sides = np.linalg.norm(corners[[1, 2, 0]] - corners[[2, 0, 1]], axis=1)  # opposite each corner
    incentre = sides @ corners / sides.sum()
    inradius = 0.5 * 0.03 * 0.02 / (0.5 * sides.sum())
    shrunk = incentre + (corners - incentre) * (1.0 - inset / inradius)
    g = build_grid(trimesh.Trimesh(vertices=shrunk, faces=[[0, 1, 2]], process=False), 0.005, 0.006)
    layer = [tuple(np.round(c[:2] * 1000).astype(int)) for c in g.centre(np.argwhere(g.occupied)) if abs(c[2]) < 1e-9]
    expected = [(i, j) for i in range(-10, 45, 5) for j in range(-10, 35, 5)
                if _within_a_micrometre(shrunk, i / 1000, j / 1000)]
    assert sorted(layer) == sorted(expected)
    assert int(g.occupied.sum()) == 3 * len(expected)  # the layers at -5, 0 and 5 mm (6 mm threshold)
    # 19 centres on or in the triangle, 12 of them on its sides; inset, the corners move
    # farther than the sides (1.27 um at the right angle for 0.9 um) and go first
    assert len(expected) == {0.0: 19, 0.9e-6: 16}.get(inset, 7)


def _rule_per_cube(tris, centres, threshold):
    """The oracle: per cube centre, whether some triangle's plane is nearer than the
    threshold and the centre's projection lies inside it (same-sign edge tests) or within
    1 um of one of its sides."""
    hit = np.zeros(len(centres), dtype=bool)
    for a, b, c in tris:
        n = np.cross(b - a, c - a)
        n = n / np.linalg.norm(n)
        d = (centres - a) @ n
        p = centres - d[:, None] * n
        signs = np.stack([np.cross(q - o, p - o) @ n for o, q in ((a, b), (b, c), (c, a))], axis=1)
        inside = np.all(signs >= 0, axis=1) | np.all(signs <= 0, axis=1)
        for o, q in ((a, b), (b, c), (c, a)):
            t = np.clip((p - o) @ (q - o) / ((q - o) @ (q - o)), 0.0, 1.0)
            inside |= np.linalg.norm(p - o - t[:, None] * (q - o), axis=1) <= 1e-6
        hit |= (np.abs(d) < threshold) & inside
    return hit


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_tilted_mesh_grid_matches_the_rule_cube_by_cube(seed):
    """A rotated, shifted icosphere (80 tilted triangles): the compiled grid marks exactly
    the cubes the per-cube oracle does."""
    rng = np.random.default_rng(seed)
    mesh = trimesh.creation.icosphere(subdivisions=1, radius=0.03)
    mesh.apply_transform(trimesh.transformations.random_rotation_matrix(rng.random(3)))
    mesh.apply_translation(rng.uniform(-0.01, 0.01, 3))
    g = build_grid(mesh, 0.005, 0.006)
    idx = np.argwhere(np.ones(g.occupied.shape, dtype=bool))
    expected = _rule_per_cube(np.asarray(mesh.triangles), g.centre(idx), 0.006)
    assert expected.sum() > 500
    assert np.array_equal(g.occupied[tuple(idx.T)], expected)


def wall_cell(tmp_path, fixtures=()):
    """A cell whose part is a 300 x 10 x 200 mm wall (x in [-5, 5] mm)."""
    mesh = trimesh.creation.box(extents=[0.01, 0.3, 0.2],
                                transform=trimesh.transformations.translation_matrix([0, 0, 0.1]))
    proc = ProcessSettings(safety_distance=0.02, clearance_margin=0.0)
    return Cell("wall", Path(tmp_path) / "cell.yaml", 1, proc, (), Workpiece(Path("wall.stl"), np.eye(4), mesh),
                tuple(fixtures), ())


def _stamped(occupied, radius_cells):
    """The oracle: every ball offset stamped around every occupied cube."""
    out = occupied.copy()
    for x, y, z in np.argwhere(occupied):
        for dx, dy, dz in ball_offsets(radius_cells):
            if 0 <= x + dx < out.shape[0] and 0 <= y + dy < out.shape[1] and 0 <= z + dz < out.shape[2]:
                out[x + dx, y + dy, z + dz] = True
    return out


def test_dilation_grows_by_exactly_the_ball():
    rng = np.random.default_rng(7)
    for _ in range(60):
        occupied = rng.random(rng.integers(1, 12, 3)) < rng.random() * 0.08
        radius = float(rng.choice([0.0, 0.5, 1.0, 1.5, np.sqrt(2.0), np.sqrt(3.0), 2.0, rng.random() * 5.0]))
        assert np.array_equal(dilate(occupied, radius), _stamped(occupied, radius))
    # a column too long for 16-bit sums (the 64-bit path), with a few cubes
    column = np.zeros((2, 3, 16400), dtype=bool)
    column[0, 1, [5, 9000, 16399]] = True
    assert np.array_equal(dilate(column, 2.5), _stamped(column, 2.5))
    # one cube grown by sqrt(2): its 6 faces and 12 edges, not the 8 corners
    one = np.zeros((5, 5, 5), dtype=bool)
    one[2, 2, 2] = True
    assert int(dilate(one, np.sqrt(2.0)).sum()) == 19
    assert ball_offsets(np.sqrt(2.0)).shape == (19, 3)


def test_blocked_segment_gets_an_ant_path_shortened_by_the_second_optimisation(tmp_path):
    ctx = make_context(wall_cell(tmp_path))
    s, e = np.array([-0.1, 0.0, 0.1]), np.array([0.1, 0.0, 0.1])
    assert not segment_clear(ctx, s, e)
    ants = grid_route(ctx, s, e, seed=3)
    assert ants is not None and len(ants) > 2
    for p, q in zip(ants[:-1], ants[1:]):  # the ant path itself is clear step by step
        assert segment_clear(ctx, p, q)
    short = shortcut(ctx, ants)
    assert len(short) < len(ants)
    assert path_length(short) <= path_length(ants) + 1e-12
    for p, q in zip(short[:-1], short[1:]):
        assert segment_clear(ctx, p, q)
    # the detour goes over the wall (top at 200 mm + threshold)
    assert max(p[2] for p in short) > 0.2
    res = air_path(ctx, s, e, seed=3)
    assert res.method == "aco" and res.length == pytest.approx(path_length(short))


def test_a_walled_in_end_is_refused_as_the_searches_would_refuse_it():
    """``_opens`` says whether a free cube neighbours a cube (brute force over the 26
    offsets, at the box's faces too); wherever an end does not open, A* finds no path
    (so the grid route refuses it at once), and where both open the test does not
    refuse what A* finds, on random grids."""
    from weldop.avoid.aco import OFFSETS, shortest_grid_path
    from weldop.avoid.route import _opens

    rng = np.random.default_rng(8)
    shape = np.array([7, 6, 5])
    for _ in range(40):
        free = rng.random(tuple(shape)) > rng.choice([0.5, 0.8, 0.95])
        s, e = (rng.integers(0, shape) for _ in range(2))
        free[tuple(s)] = free[tuple(e)] = True
        for c in (s, e):
            brute = any(np.all(c + o >= 0) and np.all(c + o < shape) and free[tuple(c + o)] for o in OFFSETS)
            assert _opens(free, c) == brute
        if not np.array_equal(s, e) and not (_opens(free, s) and _opens(free, e)):
            assert len(shortest_grid_path(free, s, e)) == 0


def test_aco_is_seeded():
    free = np.ones((30, 20, 20), dtype=bool)
    free[15, :, :12] = False
    a = aco_path(free, np.array([3, 10, 3]), np.array([27, 10, 3]), 5)
    b = aco_path(free, np.array([3, 10, 3]), np.array([27, 10, 3]), 5)
    assert np.array_equal(a, b) and len(a) > 0
    assert not any(not free[tuple(p)] for p in a)
    # from the start to the goal in 26-neighbour steps, and never shorter than the shortest grid path
    assert np.array_equal(a[0], [3, 10, 3]) and np.array_equal(a[-1], [27, 10, 3])
    steps = np.diff(a, axis=0)
    assert np.all(np.abs(steps) <= 1) and np.all(np.any(steps != 0, axis=1))
    from weldop.avoid.aco import shortest_grid_path

    def length(path):
        return float(np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1)))
    best = shortest_grid_path(free, np.array([3, 10, 3]), np.array([27, 10, 3]))
    assert length(a) >= length(best) - 1e-9 and length(best) > 24.0  # the wall forces a detour


def _colony(free, start, goal, seed, options):
    from weldop.avoid.aco import OFFSETS, _aco

    d = np.linalg.norm(np.indices(free.shape).reshape(3, -1).T - goal, axis=1).reshape(free.shape)
    attract = np.pad(np.where(free, np.maximum(d, 1e-3) ** -options.beta, 0.0), 1)
    return _aco(attract, start + 1, goal + 1, OFFSETS, options.alpha, options.rho, options.q, options.iterations,
                options.ants, options.tau0, 200, seed, options.give_up_iterations)


def test_a_colony_with_no_arrival_gives_up_and_one_with_arrivals_runs_on():
    from weldop.avoid.aco import ACOOptions

    free = np.ones((30, 20, 20), dtype=bool)
    free[15, :, :12] = False
    start, goal = np.array([3, 10, 3]), np.array([27, 10, 3])
    runs = [_colony(free, start, goal, 5, ACOOptions(give_up_iterations=k)) for k in (1, 3, 50)]
    for path, curve, ran in runs:  # ants arrive in the first iteration: every colony runs all 50, the same
        assert ran == 50 and curve[0] < 1e300
        assert np.array_equal(path, runs[0][0]) and np.array_equal(curve, runs[0][1])
    shut = free.copy()  # the goal walled in on all sides: no ant can arrive
    shut[26:29, 9:12, 2:5] = False
    shut[27, 10, 3] = True
    for k, runs_for in ((3, 3), (25, 25), (60, 50)):
        path, curve, ran = _colony(shut, start, goal, 5, ACOOptions(give_up_iterations=k))
        assert len(path) == 0 and ran == runs_for and np.all(curve == 1e300)
    assert len(aco_path(shut, start, goal, 5)) == 0


def test_transition_point_on_a_thin_plate(tmp_path):
    # part far away; a plate 10 mm thick (x), 200 mm wide (y), top edge at z = 100 mm,
    # standing between s and e: Line 1 (bisector plane x = 0) meets the plate's top
    # edges (x = -5 and +5 mm); the point is pushed up until both legs keep 20 mm
    plate = Fixture("plate", np.eye(4) @ trimesh.transformations.translation_matrix([0, 0, 0.05]),
                    primitive=Primitive("box", np.eye(4), size=(0.01, 0.2, 0.1)))
    cell = wall_cell(tmp_path, [plate])
    cell = Cell("plate", cell.path, 1, cell.process, (),
                Workpiece(Path("x"), trimesh.transformations.translation_matrix([5.0, 5.0, 0.0]),
                          cell.workpiece.mesh), (plate,), ())
    ctx = make_context(cell)
    away = 5.0 * np.array([1, 1, 0])
    s, e = np.array([-0.1, 0.0, 0.05]) - away, np.array([0.1, 0.0, 0.05]) - away
    t = transition_point(ctx, s, e)
    assert t is not None
    tw = t + np.array([5.0, 5.0, 0.0])
    assert abs(tw[0]) == pytest.approx(0.005, abs=1e-9)  # on a top edge's line
    assert tw[1] == pytest.approx(0.0, abs=1e-9)  # where Line 1 meets it
    assert tw[2] > 0.1 + 0.02  # above the edge by more than the safety distance
    for a, b in ((s, t), (t, e)):
        pts = sample_segment(a, b, 0.001) + np.array([5.0, 5.0, 0.0])
        assert fixture_distance(plate, pts).min() >= 0.02 - 1e-9
    # hand check of the construction: one 5 mm step lower fails the safety distance
    lower = t - np.array([0, 0, 0.005])
    assert not (segment_clear(ctx, s, lower) and segment_clear(ctx, lower, e))


def test_sample_pillar_move_uses_a_transition_point_and_passes_the_arm_check(sample_cell, sample_robots):
    from weldop.collision.arm import build_arm_collision
    from weldop.plan.reach import joint_reach
    from weldop.plan.program import Raw, air_move, seed_for
    from weldop.kinematics import weld_tcp_pose

    ctx = make_context(sample_cell)
    d = sample_cell.process.approach_distance
    j10, j11 = sample_cell.joint(10), sample_cell.joint(11)
    s, e = j10.position + d * j10.normal, j11.position + d * j11.normal
    assert ctx.grid.segment_free(s, e) and not segment_clear(ctx, s, e)  # only the pillar is in the way
    route = air_path(ctx, s, e, seed_for(1, 10, 11))
    assert route.method == "transition" and route.kinds == ("transition",)
    t = route.points[0]
    pillar = next(f for f in sample_cell.fixtures if f.name == "clamp_pillar")
    world = lambda p: sample_cell.workpiece.pose[:3, :3] @ p + sample_cell.workpiece.pose[:3, 3]  # noqa: E731
    for a, b in ((s, t), (t, e)):
        pts = np.array([world(p) for p in sample_segment(a, b, 0.002)])
        assert fixture_distance(pillar, pts).min() >= sample_cell.process.safety_distance
    # the whole arm follows it without coming closer than the margin
    robot = sample_robots[1]
    ac = build_arm_collision(sample_cell, robot)
    ca, cb = (joint_reach(sample_cell, robot, ac, j)[0].candidates[0] for j in (j10, j11))
    a = Raw("retract", "pR010", 10, weld_tcp_pose(j10, -1, d), ca.approach_q, "linear", "approach", "approach")
    b = Raw("approach", "pA011", 11, weld_tcp_pose(j11, -1, d), cb.approach_q, "joint", "air", "approach")
    vias, tried = air_move(sample_cell, robot, ac, ctx, a, b, seed_for(1, 10, 11), False)
    assert tried == ["TCP route (transition, tong turned with the joints): clear"]  # the first attempt passes
    assert [v.kind for v in vias] == ["transition"] and vias[0].target == "pT010_011_1"
    assert b.clearance >= sample_cell.process.clearance_margin


def test_fixture_distance_matches_the_meshes_signed_distance():
    """The analytic point-to-box and point-to-cylinder distances against trimesh's signed
    distance to the primitives' meshes (exact for the box, within the 64-gon's flattening
    for the cylinder), inside and outside, and the nearest fixture by name."""
    import trimesh

    from weldop.cell.model import Fixture, Primitive
    from weldop.collision.points import nearest_fixture

    rng = np.random.default_rng(3)
    pose = trimesh.transformations.euler_matrix(0.3, -0.2, 0.9)
    pose[:3, 3] = (0.2, -0.1, 0.4)
    box = Fixture("box", pose, Primitive("box", np.eye(4), size=(0.3, 0.1, 0.5)))
    cyl = Fixture("cyl", pose, Primitive("cylinder", np.eye(4), radius=0.08, length=0.4))
    pts = pose[:3, 3] + rng.uniform(-0.4, 0.4, (400, 3))
    for f, tol in ((box, 1e-9), (cyl, 0.08 * (1 - np.cos(np.pi / 64)) + 1e-9)):
        mesh = trimesh.creation.box(extents=f.primitive.size) if f.primitive.kind == "box" else \
            trimesh.creation.cylinder(radius=0.08, height=0.4, sections=64)
        mesh.apply_transform(f.pose)
        want = -trimesh.proximity.signed_distance(mesh, pts)
        np.testing.assert_allclose(fixture_distance(f, pts), want, atol=tol)
    d, name = nearest_fixture([box, cyl], pts[0])
    assert d == min(fixture_distance(box, pts[:1])[0], fixture_distance(cyl, pts[:1])[0])
    assert name == ("box" if fixture_distance(box, pts[:1])[0] <= fixture_distance(cyl, pts[:1])[0] else "cyl")


def test_a_mesh_fixture_measures_like_the_primitive_it_was_made_from(tmp_path):
    """A fixture given as a mesh file (trimesh's signed distance) against the same box given
    as a primitive (analytic), through the loader."""
    import copy

    import trimesh
    import yaml

    from conftest import BASE, IRB2400_URDF, write_cell
    from weldop.cell import load_cell

    trimesh.creation.box(extents=[20, 120, 810]).export(tmp_path / "pillar.stl")
    doc = copy.deepcopy(BASE)
    for r in doc["robots"]:
        r["urdf"] = str(IRB2400_URDF)
    pose = {"xyz_mm": [175, 370, 405]}
    doc["fixtures"] = [{"name": "prim", "box": {"size_mm": [20, 120, 810]}, "pose": pose},
                       {"name": "mesh", "mesh": "pillar.stl", "pose": pose}]
    cell = load_cell(write_cell(tmp_path, text=yaml.safe_dump(doc, sort_keys=False)))
    prim, mesh = cell.fixtures
    pts = np.array([0.175, 0.37, 0.405]) + np.random.default_rng(1).uniform(-0.3, 0.3, (200, 3))
    np.testing.assert_allclose(fixture_distance(mesh, pts), fixture_distance(prim, pts), atol=1e-9)


def test_no_route_into_the_part(tmp_path):
    """An air move ending inside the part has no route: method "none", and the cost it
    carries is prohibitive (100 x the straight length)."""
    ctx = make_context(wall_cell(tmp_path))
    s, e = np.array([-0.1, 0.0, 0.1]), np.array([0.0, 0.0, 0.1])
    res = air_path(ctx, s, e, seed=3)
    assert res.method == "none" and res.points == () and res.length == pytest.approx(100.0, rel=1e-9)
    assert grid_route(ctx, s, e, seed=3) is None


def test_an_end_inside_the_grown_clearance_only_gets_the_direct_move(tmp_path, monkeypatch):
    """With a 30 mm tool clearance grown round the wall, an end 15 mm from its face is
    walled in on the grid but outside the part: the route is "direct" (the straight
    length, the arm's check decides), for the estimate and the ants alike; an end inside
    the wall is still "none"."""
    from weldop.avoid import route

    monkeypatch.setattr(route, "tool_clearance", lambda cell: 0.03)
    ctx = make_context(wall_cell(tmp_path))
    s, e = np.array([-0.1, 0.0, 0.1]), np.array([-0.02, 0.0, 0.1])  # e: 15 mm from the face at x = -5 mm
    assert not route._inside(ctx, e[None]) and not segment_clear(ctx, s, e)
    for seed in (None, 3):
        res = air_path(ctx, s, e, seed=seed)
        assert res.method == "direct" and res.points == () and res.length == pytest.approx(0.08, rel=1e-12)
    assert grid_route(ctx, s, e, seed=3) == ()
    inside = np.array([0.0, 0.0, 0.1])
    assert route._inside(ctx, inside[None]) and air_path(ctx, s, inside, seed=3).method == "none"


def test_the_gun_body_context_is_made_once_and_keeps_the_wider_clearance(sample_cell):
    """wide_context: the free space with the fixtures kept at the gun body's clearance, a
    subset of the normal one, made once per context."""
    from weldop.avoid.route import tool_radius, wide_context

    ctx = make_context(sample_cell)
    wide = wide_context(ctx)
    assert wide is wide_context(ctx) and ctx.wide is wide
    radius = tool_radius(sample_cell)
    assert radius > sample_cell.process.safety_distance  # the gun body is wider than the electrode's margin
    assert wide.free.shape == ctx.free.shape and not np.any(wide.free & ~ctx.free)
    assert wide.free.sum() < ctx.free.sum()
