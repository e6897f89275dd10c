"""Swap-sequence algebra: properties (hypothesis) and the compiled kernels against the reference."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from weldop.sequence import kernels as K
from weldop.sequence.swaps import apply, minus, plus, scale

perm_pairs = st.integers(min_value=1, max_value=40).flatmap(
    lambda n: st.tuples(st.permutations(list(range(n))), st.permutations(list(range(n))))
)


@given(perm_pairs)
def test_b_plus_a_minus_b_is_a(pair):
    a, b = pair
    assert apply(b, minus(a, b)) == list(a)


@given(perm_pairs)
def test_basic_swap_sequence_is_short(pair):
    a, b = pair
    assert len(minus(a, b)) <= max(0, len(a) - 1)
    assert minus(a, a) == []


@given(perm_pairs)
def test_empty_velocity_is_identity(pair):
    a, _ = pair
    assert apply(a, []) == list(a)


@given(perm_pairs, st.lists(st.floats(0, 1), min_size=80, max_size=80), st.floats(0, 1))
def test_results_are_permutations(pair, draws, c):
    a, b = pair
    v = plus(scale(c, minus(a, b), draws), minus(b, a))
    x = apply(a, v)
    assert sorted(x) == sorted(a)


def test_scale_keeps_with_probability():
    v = [(0, 1), (1, 2), (2, 3)]
    assert scale(0.5, v, [0.1, 0.9, 0.4]) == [(0, 1), (2, 3)]
    assert scale(0.0, v, [0.0, 0.0, 0.0]) == []
    assert scale(7.0, v, [0.99, 0.99, 0.99]) == v  # clipped to 1


def test_plus_is_a_union():
    assert plus([(0, 1), (2, 3)], [(1, 0), (4, 5)]) == [(0, 1), (2, 3), (4, 5)]


@settings(max_examples=200)
@given(perm_pairs, st.integers(0, 2**32 - 1))
def test_kernels_match_reference(pair, seed):
    a, b = pair
    n = len(a)
    a_arr, b_arr = np.array(a, dtype=np.int64), np.array(b, dtype=np.int64)
    ti, tj, cur, pos = (np.zeros(n, dtype=np.int64) for _ in range(4))
    m = K.minus_into(a_arr, b_arr, ti, tj, cur, pos)
    ref = minus(a, b)
    assert list(zip(ti[:m].tolist(), tj[:m].tolist())) == ref
    rng = np.random.default_rng(seed)
    u, c = rng.random(n), rng.random()
    # union of a scaled first velocity and a second one, as the optimisers build it
    v2 = minus(b, a)
    di, dj = np.zeros(n, dtype=np.int64), np.zeros(n, dtype=np.int64)
    mark = np.zeros((n, n), dtype=np.bool_)
    k = K.union_scaled(di, dj, 0, ti, tj, m, c, u, mark, n)
    v2i = np.array([s[0] for s in v2] + [0], dtype=np.int64)
    v2j = np.array([s[1] for s in v2] + [0], dtype=np.int64)
    k = K.union_scaled(di, dj, k, v2i, v2j, len(v2), 1.0, np.zeros(n + 1), mark, n)
    K.clear_marks(mark, di, dj, k)
    assert not mark.any()
    expected = plus(scale(c, ref, u.tolist()), v2)[:n]
    assert list(zip(di[:k].tolist(), dj[:k].tolist())) == expected
    x = b_arr.copy()
    K.apply_swaps(x, di, dj, k)
    assert x.tolist() == apply(b, expected)
