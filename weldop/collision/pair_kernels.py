"""The compiled kernels of the robot-robot distance search (``pair``): the boxes of
chunks and samples near each other, and a lower bound of oriented boxes' distance.
Apart from ``pair`` so the install can compile them without coal or pinocchio (``weldop.compiled``)."""

from __future__ import annotations

import math

import numpy as np

from weldop.compiled import helper, kernel


@helper
def _box_gap(lo_a, hi_a, i, p, lo_b, hi_b, j, q):
    """``box_gap`` of box (i, p) of a and box (j, q) of b ((boxes, parts, 3) bounds), the
    same arithmetic."""
    acc = 0.0
    for x in range(3):
        d = max(0.0, max(lo_b[j, q, x] - hi_a[i, p, x], lo_a[i, p, x] - hi_b[j, q, x]))
        acc += d * d
    return np.sqrt(acc)


@kernel("Tuple((i8[:, :], f8[:]))(f8[:, :, ::1], f8[:, :, ::1], f8[:, :, ::1], f8[:, :, ::1], i8[::1], "
        "i8[::1], f8)")
def near_chunks(lo_a, hi_a, lo_b, hi_b, pa, pb, margin):
    """The (chunk of a, part, chunk of b, part) rows, parts from the pairs (pa[k], pb[k]),
    whose boxes (lo, hi: (chunks, parts, 3)) are nearer than ``margin`` (m), and their
    gaps (``box_gap``'s arithmetic); ``nearest_chunks`` puts them in order."""
    rows = np.empty((lo_a.shape[0] * lo_b.shape[0] * len(pa), 4), dtype=np.int64)
    gaps = np.empty(len(rows))
    n = 0
    for ka in range(lo_a.shape[0]):
        for kb in range(lo_b.shape[0]):
            for k in range(len(pa)):
                p, q = pa[k], pb[k]
                g = _box_gap(lo_a, hi_a, ka, p, lo_b, hi_b, kb, q)
                if g < margin:
                    rows[n, 0], rows[n, 1], rows[n, 2], rows[n, 3] = ka, p, kb, q
                    gaps[n] = g
                    n += 1
    return rows[:n].copy(), gaps[:n].copy()


@kernel("f8(i8, i8, i8, i8, f8[:, :, ::1], f8[:, :, :, ::1], f8[:, ::1], f8[:, :, ::1], f8[:, :, :, ::1], "
        "f8[:, ::1], f8[:, ::1], f8[:, ::1], f8[::1], f8)")
def _obb_gap(i, p, j, q, centre_a, rot_a, half_a, centre_b, rot_b, half_b, r, ar, t, enough):
    """A lower bound (m) of the distance between the oriented boxes of part p of a at
    sample i and part q of b at sample j (r, ar (3, 3) and t (3): scratch): the largest
    gap between their projections on the 15 separating axes (the 3 face normals of each,
    the 9 cross products of an edge of each; |a_i . b_j| carries 1e-9 more, so rounding
    is counted against a gap; 0 where none parts them; edge axes of nearly parallel
    edges, under 1e-6 long, left out: there the computed cross product is mostly rounding).
    Once an axis gives at least ``enough`` (m) the rest are not looked at: the bound is
    then only known to be at least that."""
    for x in range(3):
        for y in range(3):
            r[x, y] = rot_a[i, p, 0, x] * rot_b[j, q, 0, y] + rot_a[i, p, 1, x] * rot_b[j, q, 1, y] \
                + rot_a[i, p, 2, x] * rot_b[j, q, 2, y]
            ar[x, y] = abs(r[x, y]) + 1e-9
    for x in range(3):
        t[x] = rot_a[i, p, 0, x] * (centre_b[j, q, 0] - centre_a[i, p, 0]) \
            + rot_a[i, p, 1, x] * (centre_b[j, q, 1] - centre_a[i, p, 1]) \
            + rot_a[i, p, 2, x] * (centre_b[j, q, 2] - centre_a[i, p, 2])
    gap = 0.0
    for x in range(3):  # a's faces
        gap = max(gap, abs(t[x]) - (half_a[p, x] + (ar[x, 0] * half_b[q, 0] + ar[x, 1] * half_b[q, 1]
                                                     + ar[x, 2] * half_b[q, 2])))
        if gap >= enough:
            return gap
    for y in range(3):  # b's faces
        tb = t[0] * r[0, y] + t[1] * r[1, y] + t[2] * r[2, y]
        rb = half_a[p, 0] * ar[0, y] + half_a[p, 1] * ar[1, y] + half_a[p, 2] * ar[2, y]
        gap = max(gap, abs(tb) - (rb + half_b[q, y]))
        if gap >= enough:
            return gap
    for x in range(3):  # edge pairs
        x1, x2 = (x + 1) % 3, (x + 2) % 3
        for y in range(3):
            y1, y2 = (y + 1) % 3, (y + 2) % 3
            length = math.hypot(r[x1, y], r[x2, y])
            if length > 1e-6:
                lhs = abs(t[x2] * r[x1, y] - t[x1] * r[x2, y])
                rhs = half_a[p, x1] * ar[x2, y] + half_a[p, x2] * ar[x1, y] + half_b[q, y1] * ar[x, y2] \
                    + half_b[q, y2] * ar[x, y1]
                gap = max(gap, (lhs - rhs) / length)
                if gap >= enough:
                    return gap
    return gap


@kernel("Tuple((i8[:, :], f8[:], f8[:]))(i8[:, ::1], i8, i8, i8[::1], i8[::1], i8[::1], i8[::1], "
        "f8[:, :, ::1], f8[:, :, ::1], f8[:, :, ::1], f8[:, :, :, ::1], f8[:, ::1], f8[:, :, ::1], "
        "f8[:, :, ::1], f8[:, :, ::1], f8[:, :, :, ::1], f8[:, ::1], f8, f8)")
def near_sample_pairs(cand, start, stop, first_a, count_a, first_b, count_b, lo_a, hi_a, centre_a, rot_a, half_a,
                      lo_b, hi_b, centre_b, rot_b, half_b, below, enough):
    """The (sample of a, sample of b, part of a, part of b) rows of the candidate (chunk of
    a, part, chunk of b, part) rows ``cand[start:stop]`` (chunks: first sample and number
    of samples) whose boxes (``box_gap``) are nearer than ``below`` (m), in row order with
    a's samples outer; their gaps; and a lower bound of their distance: the larger of
    the gap and the oriented boxes' (``_obb_gap``; where it reaches ``enough``, only
    known to be at least that). Both run in row order, where the
    samples lie together in memory (on the 240-joint cell a third quicker than in the
    nearest-first order); one kernel serves the conflict search and the any-timing
    minimum (each its own: 2 s more to compile on a first run)."""
    total = 0
    for r in range(start, stop):
        total += count_a[cand[r, 0]] * count_b[cand[r, 2]]
    rows = np.empty((total, 4), dtype=np.int64)
    gaps, bounds = np.empty(total), np.empty(total)
    m, ar, t = np.empty((3, 3)), np.empty((3, 3)), np.empty(3)
    n = 0
    for r in range(start, stop):
        ka, p, kb, q = cand[r, 0], cand[r, 1], cand[r, 2], cand[r, 3]
        for x in range(count_a[ka]):
            for y in range(count_b[kb]):
                i, j = first_a[ka] + x, first_b[kb] + y
                g = _box_gap(lo_a, hi_a, i, p, lo_b, hi_b, j, q)
                if g < below:
                    rows[n, 0], rows[n, 1], rows[n, 2], rows[n, 3] = i, j, p, q
                    gaps[n] = g
                    bounds[n] = max(g, _obb_gap(i, p, j, q, centre_a, rot_a, half_a, centre_b, rot_b, half_b, m, ar,
                                                t, enough))
                    n += 1
    return rows[:n], gaps[:n], bounds[:n]
