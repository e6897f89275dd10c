"""The kernels compiled at install (``weldop._kernels``): the install compiled every kernel
module, the guards send arguments off a kernel's signature (dtype, dimensions, C order)
to numba (the same answers), a kernel of any layout reads strided arrays as such, and a
module edited since the install runs numba's compile instead of the stale extension."""

import importlib
import os
import sys

import numpy as np
import pytest

from weldop import compiled

AOT = os.environ.get("WELDOP_AOT", "1") != "0"


def test_the_signatures_argument_types_are_parsed():
    parse = compiled.parse_arguments
    assert parse("f8(i8[::1], f8[:, :], f8)") == [("i8", 1, True), ("f8", 2, False), ("f8", 0, False)]
    assert parse("UniTuple(i8, 2)(f8[:], b1, u1[:, :, ::1])") == [("f8", 1, False), ("b1", 0, False), ("u1", 3, True)]
    assert parse("Tuple((i8[:, :], f8[:]))(f8[:, :, :, ::1], i4[:])") == [("f8", 4, True), ("i4", 1, False)]
    assert parse("void()") == []


def test_every_kernels_signature_names_each_argument():
    for module in compiled.KERNEL_MODULES:
        importlib.import_module(module)
    assert len(compiled._kernels) >= 20
    for entry in compiled._kernels.values():
        assert len(compiled.parse_arguments(entry.signature)) == entry.py_func.__code__.co_argcount, entry.export


@pytest.mark.skipif(not AOT, reason="WELDOP_AOT=0: numba compiles every kernel")
def test_the_install_compiled_every_kernel_module_ahead_of_time():
    """The README's install builds the extension (a C compiler is on the machine); each
    module's kernels are the extension's, as their source is now."""
    if sys.platform == "win32" and compiled._load_extension() is None:
        pytest.skip("Windows without the MSVC build tools: numba compiles the kernels (docs/windows.md)")
    for module in compiled.KERNEL_MODULES:
        importlib.import_module(module)
        assert compiled.ahead_of_time(module), f"{module}: edited since the install? pip install -e . compiles it"


def tour_length_oracle(t, c):
    return sum(float(c[t[k], t[(k + 1) % len(t)]]) for k in range(len(t)))


def test_arguments_off_the_signature_go_to_numba_with_the_same_answer():
    from weldop.sequence import ils, kernels

    rng = np.random.default_rng(3)
    c = rng.random((9, 9))
    t = rng.permutation(9).astype(np.int64)
    before = compiled.fallbacks["tour_length"]
    assert ils.tour_length(t, c) == pytest.approx(tour_length_oracle(t, c), rel=1e-15)
    assert compiled.fallbacks["tour_length"] == before
    # int32 tours (the signature has i8[::1]), a strided view, Fortran order: numba
    # compiles them, to the same answer
    big = np.zeros(18, dtype=np.int64)
    big[::2] = t
    for tour, cost in ((t.astype(np.int32), c), (big[::2], c), (t, np.asfortranarray(c))):
        assert ils.tour_length(tour, cost) == ils.tour_length(t, c)
    assert compiled.fallbacks["tour_length"] == before + 3 * AOT
    # a scalar of another type: an int where the signature has a bool
    start, end = rng.random(9), rng.random(9)
    before = compiled.fallbacks["path_cost"]
    assert kernels.path_cost(t, c, start, end, 1) == kernels.path_cost(t, c, start, end, True)
    assert compiled.fallbacks["path_cost"] == before + AOT
    from numba.core.errors import TypingError

    with pytest.raises(TypingError):  # a list is no array: numba refuses it (pycc would read it as one)
        ils.tour_length(list(t), c)


def test_a_kernel_of_any_layout_reads_a_strided_view_as_such():
    """``segment_mask_check`` takes arrays of any layout: a view of every other cube of a
    larger mask gives the answer of the same mask copied, without numba."""
    from weldop.avoid.aco import segment_mask_check

    rng = np.random.default_rng(5)
    free = rng.random((16, 16, 16)) < 0.97
    view = np.repeat(free, 2, axis=2)[:, :, ::2]
    lo, origin = np.zeros(3, dtype=np.int64), np.zeros(3)
    before = compiled.fallbacks["segment_mask_check"]
    answers = set()
    for _ in range(30):
        a, b = rng.uniform(0.0, 0.08, 3), rng.uniform(0.0, 0.08, 3)
        want = segment_mask_check(np.ascontiguousarray(view), lo, origin, 0.005, a, b, 0.0025)
        assert segment_mask_check(view, lo, origin, 0.005, a, b, 0.0025) == want
        answers.add(want)
    assert compiled.fallbacks["segment_mask_check"] == before
    assert len(answers) >= 2  # blocked and free segments both seen


def test_a_module_edited_since_the_install_is_compiled_by_numba(monkeypatch):
    """The extension holds a digest of each kernel module's source; another digest (the
    file edited after the install) leaves that module to numba."""
    importlib.import_module("weldop.sequence.bound")
    monkeypatch.setattr(compiled, "_fresh", {})
    monkeypatch.setattr(compiled, "_source_digest", lambda module: -1)
    assert compiled._compiled_for("weldop.sequence.bound") is None
    assert not compiled.ahead_of_time("weldop.sequence.bound")
    if AOT:  # --profile says which modules numba compiles, and why
        assert "weldop.sequence.bound (edited since the install" in compiled.status()


@pytest.mark.skipif(not AOT, reason="WELDOP_AOT=0: numba compiles every kernel")
def test_the_profile_names_who_compiled_the_kernels():
    for module in compiled.KERNEL_MODULES:
        importlib.import_module(module)
    assert compiled.status() == "compiled at install (weldop._kernels)"
