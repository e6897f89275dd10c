"""The compiled kernels of the planning stages: the cost matrices' shortlist of quick
candidate pairs (``costs``) and the rendezvous' dynamic programme (``interlock``).
Apart from those modules so the install can compile them without the planner's imports
(``weldop.compiled``)."""

from __future__ import annotations

import numpy as np

from weldop.compiled import helper, kernel

SHORTLIST = 1e-9  # relative: candidate pairs this close to the quickest are timed exactly


@kernel("b1[:, :, :](f8[:, :, ::1], i8, i8[::1], f8[::1], f8[::1], f8[::1])")
def quickest_pairs(big_q, i, ks, v, a, j):
    """(len(ks), width, width) bool: per joint ks[m], the candidate pairs (big_q[i, ca],
    big_q[ks[m], cb]) whose ``rest_to_rest_time`` (the same closed form, axis by axis, the
    slowest axis) is within SHORTLIST of the quickest pair's."""
    width, axes = big_q.shape[1], big_q.shape[2]
    times = np.empty((width, width))
    out = np.zeros((len(ks), width, width), dtype=np.bool_)
    for m in range(len(ks)):
        best = np.inf
        for ca in range(width):
            for cb in range(width):
                worst = 0.0
                for x in range(axes):
                    d = abs(big_q[ks[m], cb, x] - big_q[i, ca, x])
                    a_v = min(a[x], np.sqrt(v[x] * j[x]))
                    ramp = v[x] / a_v + a_v / j[x]
                    if d >= v[x] * ramp:
                        t = d / v[x] + ramp
                    else:
                        r = a[x] * a[x] / j[x]
                        vp = 0.5 * (-r + np.sqrt(r * r + 4.0 * a[x] * d))
                        t = 2.0 * (vp / a[x] + a[x] / j[x]) if vp >= r else 4.0 * np.cbrt(d / (2.0 * j[x]))
                    worst = max(worst, t)
                times[ca, cb] = worst
                best = min(best, worst)
        limit = best * (1.0 + SHORTLIST) + 1e-12
        for ca in range(width):
            for cb in range(width):
                out[m, ca, cb] = times[ca, cb] <= limit
    return out


@helper
def _least(table, i, lo, hi):
    """The least value of row i over columns lo..hi (lo <= hi) from its sparse table."""
    level = 0
    while (2 << level) <= hi - lo + 1:
        level += 1
    return min(table[level, i, lo], table[level, i, hi - (1 << level) + 1])


@helper
def _fill_table(table, i, values):
    """Row i of a sparse table: its minima over runs of 2^level columns."""
    n = len(values)
    for j in range(n):
        table[0, i, j] = values[j]
    for level in range(1, table.shape[0]):
        for j in range(n + 1 - (1 << level)):
            table[level, i, j] = min(table[level - 1, i, j], table[level - 1, i, j + (1 << (level - 1))])


@kernel("void(i8[:, ::1], i8[:, ::1], i8[:, ::1], f8[::1], f8[::1], f8, b1[:, ::1], f8[:, ::1], "
        "i8[:, :, ::1], f8[:, :, ::1], f8[:, :, ::1], i8[::1], f8[::1])")
def rendezvous_dp(first_in_row, first_a, first_b, pa, pb, sync_cost, allowed, f, nxt, least_f, least_g, reach, g):
    """Fills f (inf) and nxt (-1), which the caller makes with the scratch arrays least_f,
    least_g (levels, Ua + 1, Ub + 1), reach (Ua + 1) and g (Ub + 1) (numba would compile
    each numpy allocation in the kernel). f[i, j]: the shortest rest of the plan from the rendezvous
    (i, j) (inf where ``allowed`` is False: a rendezvous that would close a cycle with
    other robots'); nxt: the next one.
    Blocks from (i, j) to (i2, j2): both run (every unit pair in the block conflict-free:
    j2 <= the first conflict of each of a's rows i..i2-1 from j), or one stands while the
    other runs (its standing pose conflict-free with the other's units). Ties: the first
    in the order both-run (rows, then columns), a stands, b stands.
    A both-run block into row i2 costs its a side plus f where b's side is shorter, else
    b's side plus f: the columns of each kind are skipped where the least f (``least_f``,
    sparse tables of the finished rows), or the least pb + f (``least_g``, less a rounding
    allowance), cannot beat the best so far; the largest blocks are looked at first. The
    same result as looking at every block."""
    ua, ub = first_in_row.shape
    f[ua, ub] = 0.0
    for i in range(ua, -1, -1):
        for j in range(ub, -1, -1):
            if i == ua and j == ub:
                continue
            best, bi, bj = np.inf, -1, -1
            if i < ua and j < ub:  # both run: units i..i2-1 and j..j2-1
                rows, r = 0, ub
                for i2 in range(i + 1, ua + 1):
                    r = min(r, first_in_row[i2 - 1, j])
                    if r <= j:
                        break
                    reach[rows] = r
                    rows += 1
                for k in range(rows - 1, -1, -1):
                    i2, r = i + 1 + k, reach[k]
                    da = pa[i2] - pa[i]
                    lo, hi = j + 1, r  # the last column where b's side is at most a's: a's side counts
                    while lo <= hi:
                        mid = (lo + hi) // 2
                        if pb[mid] - pb[j] <= da:
                            lo = mid + 1
                        else:
                            hi = mid - 1
                    split = hi  # columns j + 1 .. split: a's side; split + 1 .. r: b's
                    if split < r:
                        low = _least(least_g, i2, split + 1, r)
                        slack = 1e-12 * (abs(low) + pb[ub] + 1.0)
                        if low - pb[j] - slack + sync_cost <= best:
                            for j2 in range(r, split, -1):
                                c = max(da, pb[j2] - pb[j]) + f[i2, j2] + sync_cost
                                if c < best or (c == best and (i2 < bi or (i2 == bi and j2 < bj))):
                                    best, bi, bj = c, i2, j2
                    if split > j and da + _least(least_f, i2, j + 1, split) + sync_cost <= best:
                        for j2 in range(split, j, -1):
                            c = max(da, pb[j2] - pb[j]) + f[i2, j2] + sync_cost
                            if c < best or (c == best and (i2 < bi or (i2 == bi and j2 < bj))):
                                best, bi, bj = c, i2, j2
            if j < ub:  # a stands at the start of unit i, b runs j..j2-1
                for j2 in range(j + 1, first_a[i, j] + 1):
                    c = pb[j2] - pb[j] + f[i, j2] + sync_cost
                    if c < best:
                        best, bi, bj = c, i, j2
            if i < ua:  # b stands, a runs
                for i2 in range(i + 1, first_b[j, i] + 1):
                    c = pa[i2] - pa[i] + f[i2, j] + sync_cost
                    if c < best:
                        best, bi, bj = c, i2, j
            f[i, j] = best if allowed[i, j] or (i == 0 and j == 0) else np.inf
            nxt[i, j, 0] = bi
            nxt[i, j, 1] = bj
        _fill_table(least_f, i, f[i])  # row i is final
        for j in range(ub + 1):
            g[j] = pb[j] + f[i, j]
        _fill_table(least_g, i, g)
