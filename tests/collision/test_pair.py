"""The oriented-box bounds the robot-robot distance searches cull with, against coal's
exact box distances on random boxes: the separating-axis test never calls boxes apart
that are nearer, and the projection gap never exceeds the distance; the sample and
chunk kernels against array code; the robot-robot distance against coal on every part
pair."""

import copy

import coal
import numpy as np
import pinocchio as pin

from conftest import BASE, write_cell
from weldop.cell import load_cell
from weldop.collision.arm import build_arm_collision
from weldop.kinematics import load_robot
from weldop.collision.pair import PairDistance
from weldop.collision.pair_kernels import _obb_gap


def obb_gap(ca, ra, ha, cb, rb, hb):
    """The kernels' oriented-box gap (``_obb_gap``) of box pairs k (centres (N, 3), axes as
    the columns of (N, 3, 3), half extents (N, 3)), one pair at a time."""
    r, ar, t = np.empty((3, 3)), np.empty((3, 3)), np.empty(3)
    return np.array([_obb_gap(0, 0, 0, 0, ca[k][None, None], ra[k][None, None], ha[k][None], cb[k][None, None],
                              rb[k][None, None], hb[k][None], r, ar, t, np.inf) for k in range(len(ca))])


def random_rotations(rng, n):
    q, _ = np.linalg.qr(rng.normal(size=(n, 3, 3)))
    return q * np.sign(np.linalg.det(q))[:, None, None]  # proper rotations


def test_oriented_box_bounds_against_exact_distances():
    rng = np.random.default_rng(3)
    n = 3000
    ca, cb = rng.uniform(-0.4, 0.4, (n, 3)), rng.uniform(-0.4, 0.4, (n, 3))
    ra, rb = random_rotations(rng, n), random_rotations(rng, n)
    ra[:300] = rb[:300] = np.eye(3)  # parallel boxes: the edge axes vanish
    ha, hb = rng.uniform(0.01, 0.3, (n, 3)), rng.uniform(0.01, 0.3, (n, 3))
    req = coal.DistanceRequest()
    exact = np.array([coal.distance(coal.Box(*(2 * ha[k])), coal.Transform3s(ra[k], ca[k]),
                                    coal.Box(*(2 * hb[k])), coal.Transform3s(rb[k], cb[k]), req,
                                    coal.DistanceResult()) for k in range(n)])
    gap = obb_gap(ca, ra, ha, cb, rb, hb)
    assert np.all(gap <= np.maximum(exact, 0.0) + 1e-9)
    apart = exact > 0
    assert 0.2 < apart.mean() < 0.8  # both cases occur
    assert np.all(gap[~apart] == 0.0)
    assert np.median(gap[apart] / exact[apart]) > 0.5  # a useful bound, not just zero


def rotation(axis, angle):
    """Rodrigues: the rotation by ``angle`` (rad) about ``axis``."""
    k = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * kx + (1 - np.cos(angle)) * kx @ kx


def test_the_gap_bound_holds_for_nearly_parallel_edges():
    # boxes edge to edge, turned 1e-7..1e-4 rad against each other, rotations with
    # rounding noise as forward kinematics leaves them: the edge axes' normalisation
    # must not inflate the gap (1 - r^2 cancels; the computed cross product does not)
    rng = np.random.default_rng(5)
    req = coal.DistanceRequest()
    worst = -np.inf
    for _ in range(1500):
        ha, hb = rng.uniform(0.005, 0.3, 3), rng.uniform(0.005, 0.3, 3)
        base = random_rotations(rng, 1)[0]
        tilt = rotation([0, 1, 1], 10 ** rng.uniform(-7, -4))
        ra, rb = base, base @ tilt
        diag = np.array([0, 1, 1]) / np.sqrt(2)
        local = np.array([0, ha[1], ha[2]]) + rng.uniform(0.01, 1.0) * diag + tilt @ np.array([0, hb[1], hb[2]])
        ca = rng.uniform(-2, 2, 3)
        cb = ca + ra @ local
        noisy = [m + rng.normal(0, 1e-15, (3, 3)) for m in (ra, rb)]
        gap = obb_gap(ca[None], noisy[0][None], ha[None], cb[None], noisy[1][None], hb[None])[0]
        exact = coal.distance(coal.Box(*(2 * ha)), coal.Transform3s(ra, ca), coal.Box(*(2 * hb)),
                              coal.Transform3s(rb, cb), req, coal.DistanceResult())
        worst = max(worst, gap - exact)
    assert worst < 1e-6


def test_the_sample_kernel_gives_the_array_tests_answers():
    """``near_sample_pairs`` (one pass per sample pair) against ``box_gap`` (array passes)
    on random placements and chunks: the same rows in row order (a's samples outer) and
    gaps to the bit; each bound the larger of the gap and the oriented boxes' gap, never
    above coal's distance of the two boxes."""
    from weldop.collision.pair import box_gap
    from weldop.collision.pair_kernels import near_sample_pairs

    rng = np.random.default_rng(11)
    s, parts, margin = 64, 3, 0.05
    centre = [rng.uniform(-0.3, 0.3, (s, parts, 3)) for _ in range(2)]
    rot = [random_rotations(rng, s * parts).reshape(s, parts, 3, 3) for _ in range(2)]
    half = [rng.uniform(0.01, 0.2, (parts, 3)) for _ in range(2)]
    ext = [np.einsum("spij,pj->spi", np.abs(r), h) for r, h in zip(rot, half)]
    lo = [c - e for c, e in zip(centre, ext)]
    hi = [c + e for c, e in zip(centre, ext)]
    first = np.arange(0, s, 8)  # chunks of 8 samples, the last ones shorter
    count = np.minimum(8, s - first) - np.array([0] * 6 + [3, 5])
    cand = np.stack([rng.integers(0, 8, 40), rng.integers(0, parts, 40), rng.integers(0, 8, 40),
                     rng.integers(0, parts, 40)], axis=1)
    want = np.array([(first[ka] + x, first[kb] + y, p, q) for ka, p, kb, q in cand[3:30]
                     for x in range(count[ka]) for y in range(count[kb])])
    gap = box_gap(lo[0][want[:, 0], want[:, 2]], hi[0][want[:, 0], want[:, 2]], lo[1][want[:, 1], want[:, 3]],
                  hi[1][want[:, 1], want[:, 3]])
    want, gap = want[gap < margin], gap[gap < margin]
    rows, gaps, bounds = near_sample_pairs(cand, 3, 30, first, count, first, count, lo[0], hi[0], centre[0], rot[0],
                                           half[0], lo[1], hi[1], centre[1], rot[1], half[1], margin, np.inf)
    np.testing.assert_array_equal(rows, want)
    np.testing.assert_array_equal(gaps, gap)
    i, j, p, q = want.T
    np.testing.assert_array_equal(bounds, np.maximum(gap, obb_gap(centre[0][i, p], rot[0][i, p], half[0][p],
                                                                 centre[1][j, q], rot[1][j, q], half[1][q])))
    assert 0.1 < (bounds < margin).mean() < 0.9 and len(rows) < sum(count[c[0]] * count[c[2]] for c in cand[3:30])
    _, _, enough = near_sample_pairs(cand, 3, 30, first, count, first, count, lo[0], hi[0], centre[0], rot[0], half[0],
                                     lo[1], hi[1], centre[1], rot[1], half[1], margin, margin)
    np.testing.assert_array_equal(enough < margin, bounds < margin)  # stopped at the margin: the same pairs kept
    np.testing.assert_array_equal(enough[bounds < margin], bounds[bounds < margin])
    req = coal.DistanceRequest()
    for (i, j, p, q), g in zip(rows[:300], bounds[:300]):
        exact = coal.distance(coal.Box(*(2 * half[0][p])), coal.Transform3s(rot[0][i, p], centre[0][i, p]),
                              coal.Box(*(2 * half[1][q])), coal.Transform3s(rot[1][j, q], centre[1][j, q]), req,
                              coal.DistanceResult())
        assert g <= max(exact, 0.0) + 1e-9


def test_the_nearest_part_boxes_are_the_minimum_over_every_part_pair():
    """``nearest_part_boxes`` (one part pair at a time) against ``box_gap`` over every part
    pair at once: the same gaps to the bit."""
    from weldop.collision.pair import box_gap, nearest_part_boxes

    rng = np.random.default_rng(14)
    lo_a, lo_b = rng.uniform(-1, 1, (9, 3, 3)), rng.uniform(-1, 1, (7, 4, 3))
    hi_a, hi_b = lo_a + rng.uniform(0, 0.5, lo_a.shape), lo_b + rng.uniform(0, 0.5, lo_b.shape)
    want = box_gap(lo_a[:, None, :, None], hi_a[:, None, :, None], lo_b[None, :, None], hi_b[None, :, None])
    got = nearest_part_boxes(lo_a, hi_a, lo_b, hi_b)
    np.testing.assert_array_equal(got, want.min(axis=(2, 3)))
    assert (got == 0).any() and (got > 0).any()


def test_the_chunk_kernel_gives_the_array_gaps():
    """``nearest_chunks`` (the kernel's rows, sorted) against ``box_gap`` over every (chunk,
    part, chunk, part): the same rows below the margin, nearest first and ties in row
    order, with the same gaps to the bit; only the part pairs asked for."""
    from weldop.collision.pair import box_gap, nearest_chunks

    rng = np.random.default_rng(12)
    for parts_a, parts_b in ((3, 4), (1, 2)):
        lo_a, lo_b = rng.uniform(-1, 1, (30, parts_a, 3)), rng.uniform(-1, 1, (25, parts_b, 3))
        hi_a, hi_b = lo_a + rng.uniform(0, 0.4, lo_a.shape), lo_b + rng.uniform(0, 0.4, lo_b.shape)
        lo_a[3], hi_a[3] = lo_a[2], hi_a[2]  # equal gaps: ties
        gap = box_gap(lo_a[:, :, None, None], hi_a[:, :, None, None], lo_b[None, None], hi_b[None, None])
        want = np.argwhere(gap < 0.3)  # (ka, pa, kb, pb), in row order
        want = want[np.argsort(gap[tuple(want.T)], kind="stable")]
        pairs = np.argwhere(np.ones((parts_a, parts_b), dtype=bool))
        rows, gaps = nearest_chunks(lo_a, hi_a, lo_b, hi_b, pairs[:, 0].copy(), pairs[:, 1].copy(), 0.3)
        np.testing.assert_array_equal(rows, want)
        np.testing.assert_array_equal(gaps, gap[tuple(want.T)])
        assert 0 < len(rows) < gap.size
        some = pairs[::2]  # only some part pairs
        rows2, _ = nearest_chunks(lo_a, hi_a, lo_b, hi_b, some[:, 0].copy(), some[:, 1].copy(), 0.3)
        kept = [tuple(r) for r in rows if any((r[1], r[3]) == tuple(p) for p in some)]
        assert [tuple(r) for r in rows2] == kept


def test_robot_distance_equals_every_part_pair_computed(tmp_path):
    """distance_and_bound against coal on every part pair, placed as base x the robot's
    own (base-frame) placements: the same nearest pair and distance; the sphere bound
    never above it; with a cutoff, the exact distance when it is under the cutoff (and
    one above the cutoff when the true one is)."""
    doc = copy.deepcopy(BASE)
    doc["robots"][1]["base_frame"]["xyz_mm"] = [0, -200, 0]  # 1.2 m from the first, facing it
    cell = load_cell(write_cell(tmp_path, doc))
    robots = [load_robot(s) for s in cell.robots]
    arms = [build_arm_collision(cell, r) for r in robots]
    pair = PairDistance(*arms)
    rng = np.random.default_rng(3)
    req = coal.DistanceRequest()
    checked = 0
    for _ in range(40):
        qs = [r.spec.home + rng.uniform(-0.8, 0.8, 6) for r in robots]
        placed = []
        for r, ac, q in zip(robots, arms, qs):
            pin.updateGeometryPlacements(r.model, r.data, ac.gmodel, ac.gdata, q)
            base = pin.SE3(r.spec.base[:3, :3], r.spec.base[:3, 3])
            placed.append([base * ac.gdata.oMg[k] for k in range(len(ac.robot_names))])
        best = (np.inf, "", "")
        for ka, ta in enumerate(placed[0]):
            for kb, tb in enumerate(placed[1]):
                d = coal.distance(arms[0].gmodel.geometryObjects[ka].geometry,
                                  coal.Transform3s(ta.rotation, ta.translation),
                                  arms[1].gmodel.geometryObjects[kb].geometry,
                                  coal.Transform3s(tb.rotation, tb.translation), req, coal.DistanceResult())
                if d < best[0]:
                    best = (d, arms[0].robot_names[ka], arms[1].robot_names[kb])
        d, part_a, part_b, bound = pair.distance_and_bound(qs[0], qs[1], np.inf)
        assert abs(d - best[0]) < 1e-9 and (part_a, part_b) == best[1:]
        assert bound <= d + 1e-12
        cut = pair.distance_and_bound(qs[0], qs[1], 0.25)[0]
        assert abs(cut - d) < 1e-12 if d <= 0.25 else cut > 0.25
        checked += d <= 0.25
    assert checked >= 5  # the cutoff case was met
