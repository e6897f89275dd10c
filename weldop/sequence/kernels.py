"""Compiled (numba) kernels of the sequencers: swap algebra and tour costs (local search: ``ils``).

The optimisers update a whole population per iteration; these loops are sequential
integer code, which numba compiles to machine code (pure numpy would need a Python
loop per position). Random numbers are drawn by the caller from a seeded
``numpy.random.Generator`` and passed in, so results are deterministic.
Semantics match ``weldop.sequence.swaps`` exactly (tested).
"""

from __future__ import annotations

import numpy as np

from weldop.compiled import helper, kernel


@kernel("i8(i8[::1], i8[::1], i8[::1], i8[::1], i8[::1], i8[::1])")
def minus_into(a, b, out_i, out_j, cur, pos):
    """Basic swap sequence turning b into a; returns its length. ``cur``/``pos`` are scratch."""
    n = a.shape[0]
    for k in range(n):
        cur[k] = b[k]
        pos[b[k]] = k
    m = 0
    for i in range(n):
        want = a[i]
        if cur[i] != want:
            j = pos[want]
            out_i[m] = i
            out_j[m] = j
            m += 1
            other = cur[i]
            pos[other] = j
            pos[want] = i
            cur[i] = want
            cur[j] = other
    return m


@kernel("void(i8[::1], i8[::1], i8[::1], i8)")
def apply_swaps(x, vi, vj, m):
    for k in range(m):
        i = vi[k]
        j = vj[k]
        t = x[i]
        x[i] = x[j]
        x[j] = t


@kernel("i8(i8[::1], i8[::1], i8, i8[::1], i8[::1], i8, f8, f8[::1], b1[:, ::1], i8)")
def union_scaled(dst_i, dst_j, dlen, src_i, src_j, slen, c, u, mark, cap):
    """Append to dst the swaps of src kept with probability c (u: one draw per swap) that
    dst does not hold yet; ``mark`` (n x n bool) records dst's swaps. Returns the new length."""
    for k in range(slen):
        if dlen >= cap:
            break
        if u[k] < c:
            i = src_i[k]
            j = src_j[k]
            a = i if i < j else j
            b = j if i < j else i
            if not mark[a, b]:
                mark[a, b] = True
                dst_i[dlen] = i
                dst_j[dlen] = j
                dlen += 1
    return dlen


@kernel("void(b1[:, ::1], i8[::1], i8[::1], i8)")
def clear_marks(mark, vi, vj, m):
    for k in range(m):
        i = vi[k]
        j = vj[k]
        if i < j:
            mark[i, j] = False
        else:
            mark[j, i] = False


@kernel("f8(i8[::1], f8[:, ::1], f8[::1], f8[::1], b1)")
def path_cost(x, cost, start, end, closed):
    n = x.shape[0]
    s = 0.0
    for k in range(n - 1):
        s += cost[x[k], x[k + 1]]
    if closed:
        s += cost[x[n - 1], x[0]]
    else:
        s += start[x[0]] + end[x[n - 1]]
    return s


@kernel("f8[:](i8[:, ::1], f8[:, ::1], f8[::1], f8[::1], b1)")
def population_cost(xs, cost, start, end, closed):
    out = np.empty(xs.shape[0])
    for p in range(xs.shape[0]):
        out[p] = path_cost(xs[p], cost, start, end, closed)
    return out


@kernel("void(i8[:, ::1], i8[:, ::1], i8[::1], i8[::1], i8[:, :, ::1])")
def random_velocities(vi, vj, vlen, lengths, picks):
    """Initial velocities: lengths[p] random swaps, positions from picks (P, n, 2)."""
    for p in range(vi.shape[0]):
        m = lengths[p]
        for k in range(m):
            vi[p, k] = picks[p, k, 0]
            vj[p, k] = picks[p, k, 1]
        vlen[p] = m


@kernel("void(i8[:, ::1], i8[:, ::1], i8[:, ::1], i8[::1], i8[:, ::1], f8[:, ::1], f8[::1], "
        "f8[:, :, ::1], b1[:, ::1], i8[::1], i8[::1], i8[::1], i8[::1], i8[::1], i8[::1])")
def move_particles(xs, vi, vj, vlen, attract, coeff, keep_w, u, mark, ti, tj, cur, pos, nvi, nvj):
    """One discrete PSO move for every particle p:
        v <- keep_w[p] (x) v  +  coeff[p, k] (x) (attract[p, k] - x)   for k = 0, 1
        x <- x (+) v
    ``attract[p, k]`` is a row of the snapshot ``xs`` (before any particle moved) or -1
    for none; for k < 0 rows use -1. ``u`` (P, 3, n) are the uniform draws for keeping
    swaps. A velocity is capped at n swaps (a permutation needs at most n - 1)."""
    P, n = xs.shape
    snap = xs.copy()
    for p in range(P):
        m = union_scaled(nvi, nvj, 0, vi[p], vj[p], vlen[p], keep_w[p], u[p, 0], mark, n)
        for k in range(attract.shape[1]):
            a = attract[p, k]
            if a < 0:
                continue
            t = minus_into(snap[a], snap[p], ti, tj, cur, pos)
            m = union_scaled(nvi, nvj, m, ti, tj, t, coeff[p, k], u[p, 1 + k], mark, n)
        _commit(xs, p, vi, vj, vlen, nvi, nvj, m, mark)


@helper
def _commit(xs, p, vi, vj, vlen, nvi, nvj, m, mark):
    """Store the new velocity of particle p and move it: x <- x (+) v."""
    clear_marks(mark, nvi, nvj, m)
    for k in range(m):
        vi[p, k] = nvi[k]
        vj[p, k] = nvj[k]
    vlen[p] = m
    apply_swaps(xs[p], vi[p], vj[p], m)


@kernel("void(i8[:, ::1], i8, i8[:, ::1], i8[:, ::1], i8[::1], f8, f8, f8, i8[::1], i8[::1], f8[:, ::1], "
        "b1[:, ::1], i8[::1], i8[::1], i8[::1], i8[::1], i8[::1], i8[::1])")
def move_toward(xs, p, vi, vj, vlen, keep_w, c1, c2, t1, t2, u, mark, ti, tj, cur, pos, nvi, nvj):
    """PSO move of particle p toward two given permutations t1, t2 (pbest, gbest)."""
    n = xs.shape[1]
    m = union_scaled(nvi, nvj, 0, vi[p], vj[p], vlen[p], keep_w, u[0], mark, n)
    t = minus_into(t1, xs[p], ti, tj, cur, pos)
    m = union_scaled(nvi, nvj, m, ti, tj, t, c1, u[1], mark, n)
    t = minus_into(t2, xs[p], ti, tj, cur, pos)
    m = union_scaled(nvi, nvj, m, ti, tj, t, c2, u[2], mark, n)
    _commit(xs, p, vi, vj, vlen, nvi, nvj, m, mark)


@kernel("void(i8[::1], i8[::1], i8, i8, i8[::1], b1[::1])")
def order_crossover(p1, p2, a, b, child, used):
    """OX: child keeps p1[a:b] in place, the other positions take p2's remaining
    elements in p2's order starting after b."""
    n = p1.shape[0]
    for k in range(n):
        used[k] = False
    for k in range(a, b):
        child[k] = p1[k]
        used[p1[k]] = True
    pos = b % n
    for k in range(n):
        g = p2[(b + k) % n]
        if not used[g]:
            child[pos] = g
            used[g] = True
            pos = (pos + 1) % n

