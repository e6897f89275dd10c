"""Swap-sequence algebra on permutations: the discrete form of PSO's vector algebra.

A *velocity* is a sequence of swaps (i, j) of positions.

- ``minus(a, b)``: the basic swap sequence that turns b into a (at most n - 1 swaps:
  for each position i in turn, swap the element a[i] into place);
- ``plus(v, w)``: the union of the two swap sets, v's swaps first, then w's swaps
  that v does not already hold (a swap (i, j) equals (j, i));
- ``scale(c, v, u)``: keep each swap of v with probability c (clipped to [0, 1]);
  ``u`` are the uniform draws, one per swap, so the caller owns the randomness;
- ``apply(x, v)`` (x ⊕ v): apply the swaps in order.

This is the readable reference; ``weldop.sequence.kernels`` holds the compiled
versions the optimisers run, tested against these.
"""

from __future__ import annotations

from collections.abc import Sequence

Swap = tuple[int, int]


def minus(a: Sequence[int], b: Sequence[int]) -> list[Swap]:
    cur = list(b)
    pos = {v: i for i, v in enumerate(cur)}
    out = []
    for i, want in enumerate(a):
        if cur[i] != want:
            j = pos[want]
            out.append((i, j))
            pos[cur[i]], pos[want] = j, i
            cur[i], cur[j] = want, cur[i]
    return out


def _key(s: Swap) -> Swap:
    return (s[0], s[1]) if s[0] <= s[1] else (s[1], s[0])


def plus(v: Sequence[Swap], w: Sequence[Swap]) -> list[Swap]:
    out, seen = [], set()
    for s in list(v) + list(w):
        k = _key(s)
        if k not in seen:
            seen.add(k)
            out.append(tuple(s))
    return out


def scale(c: float, v: Sequence[Swap], u: Sequence[float]) -> list[Swap]:
    c = min(1.0, max(0.0, c))
    return [tuple(s) for s, r in zip(v, u) if r < c]


def apply(x: Sequence[int], v: Sequence[Swap]) -> list[int]:
    out = list(x)
    for i, j in v:
        out[i], out[j] = out[j], out[i]
    return out
