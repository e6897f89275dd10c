"""Neighbour-list local search and iterated local search (ILS) on closed tours.

Why: the full first-improvement 2-opt/Or-opt of ``kernels.local_search`` scans every
pair of positions (O(n^2) per pass), which is fine for a robot's tens of joints but
takes seconds per call at 1000 nodes. Here each node only looks at its ``K`` cheapest
neighbours, a queue of "active" nodes replaces full passes (don't-look bits: a node
whose surroundings did not change is not looked at again), and Or-opt moves segments
of at most 3 nodes. The tour is a cyclic array with a position index; a 2-opt move
reverses the shorter side, a segment move shifts the shorter side.

ILS perturbs the local optimum with a local double bridge (two adjacent segments of
1 .. ``segment`` nodes swap places: A B C D -> A C B D; with both segments longer than
3 nodes, no single 2-opt or Or-opt move undoes it), re-optimises only around the six
nodes the kick touched, and keeps the result when it is not longer. Kick positions and lengths are drawn by the caller
from a seeded generator, so a run is deterministic.

Gains assume a cost symmetric between nodes (a reversed path costs the same); callers
re-cost the result exactly. A move is taken only when it gains more than ``eps``
(``tolerance``: relative to the costs), so rounding cannot make two moves of equal
cost undo each other for ever.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from weldop.compiled import helper, kernel


@dataclass(frozen=True)
class ILSOptions:
    neighbours: int = 10  # K: candidate nodes per node (the K cheapest)
    kicks_per_node: float = 300.0  # double-bridge kicks per node of the problem
    segment: int = 100  # longest segment a kick moves (nodes)


def tolerance(c: np.ndarray) -> float:
    """The least gain a move must make: 1e-12 of the largest finite |cost| (a delta of four
    costs rounds by a few 1e-16 of it), and at least 1e-300."""
    finite = np.abs(c[np.isfinite(c)])
    return max(1e-12 * float(finite.max()) if finite.size else 0.0, 1e-300)


def neighbour_lists(c: np.ndarray, k: int) -> np.ndarray:
    """(n, min(k, n - 1)) the cheapest other nodes of every node, cheapest first; ties by
    index (a stable sort), so the lists are deterministic. ``c`` is made symmetric by
    taking the cheaper direction."""
    n = c.shape[0]
    k = max(1, min(k, n - 1))
    s = np.minimum(c, c.T).astype(np.float64)
    np.fill_diagonal(s, np.inf)
    return np.ascontiguousarray(np.argsort(s, axis=1, kind="stable")[:, :k], dtype=np.int64)


@helper
def _push(queue, inq, head, size, city):
    """Append ``city`` to the circular queue if it is not queued; returns the new size."""
    if inq[city]:
        return size
    n = queue.shape[0]
    queue[(head + size) % n] = city
    inq[city] = True
    return size + 1


@helper
def _push6(queue, inq, head, size, c1, c2, c3, c4, c5, c6):
    """_push of six nodes (explicit calls: a loop over a tuple compiles slowly)."""
    size = _push(queue, inq, head, size, c1)
    size = _push(queue, inq, head, size, c2)
    size = _push(queue, inq, head, size, c3)
    size = _push(queue, inq, head, size, c4)
    size = _push(queue, inq, head, size, c5)
    return _push(queue, inq, head, size, c6)


@helper
def _reverse(t, pos, i, j):
    """Reverse the cyclic positions i .. j (forward, inclusive), or the complement when
    that is shorter (the same cyclic tour, walked the other way)."""
    n = t.shape[0]
    length = (j - i) % n + 1
    if 2 * length > n:
        i, j = (j + 1) % n, (i - 1) % n
        length = n - length
    for _ in range(length // 2):
        a = t[i]
        b = t[j]
        t[i] = b
        pos[b] = i
        t[j] = a
        pos[a] = j
        i += 1
        if i == n:
            i = 0
        j -= 1
        if j < 0:
            j = n - 1


@helper
def _move_segment(t, pos, i, seg, x, rev, buf):
    """Move the segment at cyclic positions i .. i + seg - 1 (reversed if ``rev``) to
    between node ``x`` (outside it) and x's successor, shifting the shorter side."""
    n = t.shape[0]
    for k in range(seg):
        buf[k] = t[(i + seg - 1 - k) % n] if rev else t[(i + k) % n]
    j = pos[x]
    fwd = (j - (i + seg - 1)) % n  # nodes after the segment up to x
    back = n - seg - fwd  # nodes after x up to the segment
    if fwd <= back:
        for k in range(fwd):
            city = t[(i + seg + k) % n]
            p = (i + k) % n
            t[p] = city
            pos[city] = p
        base = (i + fwd) % n
    else:
        for k in range(back):
            city = t[(i - 1 - k) % n]
            p = (i - 1 - k + seg) % n
            t[p] = city
            pos[city] = p
        base = (j + 1) % n
    for k in range(seg):
        p = (base + k) % n
        t[p] = buf[k]
        pos[buf[k]] = p


@helper
def _try_two_opt(a, t, pos, c, neigh, queue, inq, head, size, eps):
    """The first improving 2-opt move with a new edge (a, neighbour); returns (delta, size).
    Edges (a, b) and (cc, d) with b, d both successors or both predecessors become
    (a, cc) and (b, d)."""
    n = t.shape[0]
    for side in range(2):
        step = 1 - 2 * side
        b = t[(pos[a] + step) % n]
        ab = c[a, b]
        for q in range(neigh.shape[1]):
            cc = neigh[a, q]
            if ab - c[a, cc] <= eps:
                break
            d = t[(pos[cc] + step) % n]
            if cc == b or d == a:
                continue
            delta = c[a, cc] + c[b, d] - ab - c[cc, d]
            if delta < -eps:
                if step == 1:
                    _reverse(t, pos, pos[b], pos[cc])
                else:
                    _reverse(t, pos, pos[a], pos[d])
                size = _push(queue, inq, head, size, a)
                size = _push(queue, inq, head, size, b)
                size = _push(queue, inq, head, size, cc)
                size = _push(queue, inq, head, size, d)
                return delta, size
    return 0.0, size


@helper
def _try_or_opt(a, t, pos, c, neigh, queue, inq, head, size, buf, eps):
    """The first improving move of a segment of 1-3 nodes starting or ending at ``a`` to
    beside one of its end nodes' neighbours, either way round; returns (delta, size)."""
    n = t.shape[0]
    for seg in range(1, 4):
        if seg + 3 > n:
            break
        for kind in range(2):
            if seg == 1 and kind == 1:
                continue
            i = pos[a] if kind == 0 else (pos[a] - seg + 1) % n
            f = t[i]
            last = t[(i + seg - 1) % n]
            p = t[(i - 1) % n]
            nx = t[(i + seg) % n]
            removed = c[p, f] + c[last, nx] - c[p, nx]
            if removed <= eps:
                continue
            for end in range(2):
                if seg == 1 and end == 1:
                    break
                s = f if end == 0 else last
                other = last if end == 0 else f
                for q in range(neigh.shape[1]):
                    cc = neigh[s, q]
                    if c[s, cc] >= removed:
                        break
                    if (pos[cc] - i) % n < seg:
                        continue  # inside the segment
                    # cc, s .. other, e   (e the successor of cc)
                    e = t[(pos[cc] + 1) % n]
                    if (pos[e] - i) % n >= seg:
                        delta = c[cc, s] + c[other, e] - c[cc, e] - removed
                        if delta < -eps:
                            _move_segment(t, pos, i, seg, cc, s != f, buf)
                            return delta, _push6(queue, inq, head, size, p, nx, f, last, cc, e)
                    # e, other .. s, cc   (e the predecessor of cc)
                    e = t[(pos[cc] - 1) % n]
                    if (pos[e] - i) % n >= seg:
                        delta = c[e, other] + c[s, cc] - c[e, cc] - removed
                        if delta < -eps:
                            _move_segment(t, pos, i, seg, e, s == f, buf)
                            return delta, _push6(queue, inq, head, size, p, nx, f, last, cc, e)
    return 0.0, size


@kernel("f8(i8[::1], f8[:, ::1])")
def tour_length(t, c):
    n = t.shape[0]
    if n == 0:
        return 0.0
    s = c[t[n - 1], t[0]]
    for k in range(n - 1):
        s += c[t[k], t[k + 1]]
    return s


_NO_KICKS = np.zeros(0, dtype=np.int64)


def local_optimum(t: np.ndarray, c: np.ndarray, neigh: np.ndarray, eps: float | None = None) -> float:
    """2-opt + Or-opt with neighbour lists from every node, in place; returns the length.
    (The ILS kernel without kicks: one kernel to compile, not two.)"""
    eps = tolerance(c) if eps is None else eps
    return iterated_local_search(t, c, neigh, _NO_KICKS, _NO_KICKS, _NO_KICKS, eps)


@kernel("f8(i8[::1], f8[:, ::1], i8[:, ::1], i8[::1], i8[::1], i8[::1], f8)")
def iterated_local_search(t, c, neigh, at, len1, len2, eps):
    """ILS from tour ``t`` (in place): first a local optimum, then kick k swaps the
    segments of len1[k] and len2[k] nodes that follow position at[k] and re-optimises
    around the kick; a result that is not longer is kept. Tours of fewer than 8 nodes get
    no kicks. Returns the final length."""
    n = t.shape[0]
    if n < 4:  # every tour of 3 nodes is the same cycle
        return tour_length(t, c)
    pos = np.empty(n, dtype=np.int64)
    for k in range(n):
        pos[t[k]] = k
    queue = t.copy()  # every node queued for the first local optimum
    inq = np.ones(n, dtype=np.bool_)
    buf = np.empty(3, dtype=np.int64)
    saved_t = t.copy()
    saved_pos = pos.copy()
    kick = np.empty(n, dtype=np.int64)
    zero = np.int64(0)  # not the literal 0: each literal argument compiles the callee again
    size = np.int64(n)
    kicks = at.shape[0] if n >= 8 else 0
    for k in range(-1, kicks):  # k = -1: the local optimum of the given tour
        delta = 0.0
        if k >= 0:
            l1 = len1[k]
            l2 = len2[k]
            if l1 + l2 > n - 2:
                continue
            p0 = at[k] % n
            a = t[p0]
            b1 = t[(p0 + 1) % n]
            b2 = t[(p0 + l1) % n]
            c1 = t[(p0 + l1 + 1) % n]
            c2 = t[(p0 + l1 + l2) % n]
            d = t[(p0 + l1 + l2 + 1) % n]
            delta = c[a, c1] + c[c2, b1] + c[b2, d] - c[a, b1] - c[b2, c1] - c[c2, d]
            for q in range(l2):
                kick[q] = t[(p0 + l1 + 1 + q) % n]
            for q in range(l1):
                kick[l2 + q] = t[(p0 + 1 + q) % n]
            for q in range(l1 + l2):
                pp = (p0 + 1 + q) % n
                t[pp] = kick[q]
                pos[kick[q]] = pp
            size = _push6(queue, inq, zero, zero, a, b1, b2, c1, c2, d)
        head = zero
        gains = 0.0  # summed apart from the kick's delta (the not-longer test of a near-zero sum depends on the order)
        while size > 0:  # improve until no queued node has an improving move
            node = queue[head]
            head = (head + 1) % n
            size -= 1
            inq[node] = False
            gain, size = _try_two_opt(node, t, pos, c, neigh, queue, inq, head, size, eps)
            if gain == 0.0:
                gain, size = _try_or_opt(node, t, pos, c, neigh, queue, inq, head, size, buf, eps)
            gains += gain
        delta += gains
        if delta <= 0.0:
            for q in range(n):
                saved_t[q] = t[q]
                saved_pos[q] = pos[q]
        else:
            for q in range(n):
                t[q] = saved_t[q]
                pos[q] = saved_pos[q]
    return tour_length(t, c)


def compile_bottom_up() -> None:
    """Compile the kernel's callees first, each once, with the argument types the search
    passes them (numba compiling them on demand from the top took 4.9 s on the 2-core
    machine, this 2.5-2.7 s: the first run's warm-up calls it)."""
    n = 8
    t = np.arange(n, dtype=np.int64)
    pos, queue, buf = t.copy(), t.copy(), np.zeros(3, dtype=np.int64)
    inq = np.zeros(n, dtype=np.bool_)
    c = np.ones((n, n)) - np.eye(n)
    neigh = neighbour_lists(c, 3)
    z = np.int64(0)
    _reverse(t, pos, z, z)
    _move_segment(t, pos, z, z, t[6], False, buf)
    _push(queue, inq, z, z, t[3])
    _push6(queue, inq, z, z, t[0], t[1], t[2], t[3], t[4], t[5])
    _try_two_opt(t[0], t, pos, c, neigh, queue, inq, z, z, 1e-12)
    _try_or_opt(t[0], t, pos, c, neigh, queue, inq, z, z, buf, 1e-12)
    local_optimum(t, c, neigh)
