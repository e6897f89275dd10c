"""The numba kernels: compiled ahead of time when weldop is installed, else by numba on first call.

A kernel is a Python function in its concern's module, written for numba's nopython
mode and marked ``@kernel(signature)`` (called from Python: the signature is the one
type every caller passes, in numba's notation) or ``@helper`` (called only from
kernels). Installing weldop (``setup.py``) compiles every kernel with ``numba.pycc``
into the extension ``weldop._kernels``; a first plan then compiles nothing (numba's
compiling took 16-17 s of a first plan on the 2-core machine) and numba is not even
imported. Where the extension is missing (no C compiler at install, a numba without
pycc, ``WELDOP_AOT=0``) or older than a kernel module's source (an editable install
edited since), numba compiles the kernels on their first call and caches them
(``cache=True``), as it did before.

pycc's functions do not check their arguments (an array of the wrong dtype is read as
that dtype: a segfault), so each is called through a guard that checks every argument
against the signature's type, dtype, number of dimensions and, where the signature
says C order (``f8[:, ::1]``), contiguity. Other arguments go to numba's compile of the
same function, and are counted in ``fallbacks``: the same code, so the same results,
only slower on its first call. The kernels take C-ordered arrays, as every caller
passes them (the compiled code is 5-15 % quicker than for any layout, measured call by
call on the sample's recorded calls), but for ``segment_mask_check``, 35 000 calls a
plan and no quicker in C order, which takes any layout without the contiguity checks.

The extension is compiled for the CPU of the machine installing it (``host``, as numba's
own compile is: the same code as the JIT's; the ant colony took 15-20 % longer compiled
for the generic x86-64 CPU). ``WELDOP_AOT_CPU`` (an LLVM CPU name such as ``generic`` or
``x86-64-v2``) builds a wheel for other machines."""

from __future__ import annotations

import hashlib
import importlib.util
import os
import sys
import types
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

import numpy as np

EXTENSION = "weldop._kernels"
# every module holding kernels, loaded by path at build time (their packages' __init__s
# import pinocchio and coal, which the build environment does not have)
KERNEL_MODULES = ("weldop.kinematics.batch", "weldop.collision.bounds", "weldop.collision.pair_kernels",
                  "weldop.avoid.aco", "weldop.avoid.grid_kernels", "weldop.plan.kernels", "weldop.sequence.kernels",
                  "weldop.sequence.ils", "weldop.sequence.bound")
# numba's scalar and element types the signatures use
_DTYPES = {"b1": np.dtype(np.bool_), "u1": np.dtype(np.uint8), "i4": np.dtype(np.int32), "i8": np.dtype(np.int64),
           "f4": np.dtype(np.float32), "f8": np.dtype(np.float64)}
# the Python values numba types as these scalars (np.float64 is a float, bool an int: excluded)
_SCALAR_TEST = {"i8": "({a}.__class__ is int or {a}.__class__ is int64)", "f8": "isinstance({a}, float)",
                "b1": "({a}.__class__ is bool or {a}.__class__ is bool_)"}

fallbacks: Counter = Counter()  # kernel name -> calls numba compiled for (arguments off the signature)


@dataclass
class Kernel:
    module: str
    name: str
    signature: str  # numba's notation, e.g. "f8(i8[:], f8[:, :])"
    py_func: object

    @property
    def export(self) -> str:
        """The kernel's name in the extension (a C identifier)."""
        return _export_name(self.module, self.name)


def _export_name(module: str, name: str) -> str:
    """A module's function's name in the extension (a C identifier)."""
    return f"{module.replace('.', '_')}__{name}"


_kernels: dict[str, Kernel] = {}  # export name -> kernel
_functions: dict[str, dict[str, object]] = {}  # module -> name -> Python function (kernels and helpers)
_extension = None  # the extension module, once looked for (False: none)


def _load_extension():
    global _extension
    if _extension is None:
        _extension = False
        if os.environ.get("WELDOP_AOT", "1") != "0":
            try:
                from weldop import _kernels as ext
                _extension = ext
            except Exception:  # noqa: BLE001 - absent, or built for another numpy or Python: numba compiles
                pass
    return _extension or None


def _source_digest(module: str) -> int:
    """63 bits of the SHA-256 of the module's source file (the extension holds the one it was built from)."""
    path = sys.modules[module].__file__
    return int.from_bytes(hashlib.sha256(Path(path).read_bytes()).digest()[:8], "little") >> 1


_fresh: dict[str, bool] = {}


def _compiled_for(module: str):
    """The extension when it holds this module's kernels as its source is now, else None."""
    ext = _load_extension()
    if ext is None:
        return None
    if module not in _fresh:
        built = getattr(ext, _export_name(module, "digest"), None)
        _fresh[module] = built is not None and built() == _source_digest(module)
    return ext if _fresh[module] else None


def ahead_of_time(module: str) -> bool:
    """Whether this kernel module runs compiled ahead of time (nothing for numba to compile)."""
    return _compiled_for(module) is not None


def status() -> str:
    """Who compiled the kernels this process has loaded, for ``--profile``: the install,
    or numba (and why: a first run then compiles for some seconds)."""
    loaded = [m for m in KERNEL_MODULES if m in sys.modules]
    if os.environ.get("WELDOP_AOT", "1") == "0":
        return "numba's JIT (WELDOP_AOT=0)"
    if _load_extension() is None:
        return "numba's JIT (no compiled extension: the install had no C compiler, or WELDOP_AOT=0 was set then)"
    stale = [m for m in loaded if not ahead_of_time(m)]
    if stale:
        return f"numba's JIT for {', '.join(stale)} (edited since the install: pip install -e . compiles them)"
    return f"compiled at install ({EXTENSION})"


def helper(fn):
    """A function only kernels call: numba's (cached) when kernels are compiled by numba,
    the plain function when the extension holds them (numba compiles the module's
    functions only if a guard falls back)."""
    _functions.setdefault(fn.__module__, {})[fn.__name__] = fn
    if _compiled_for(fn.__module__) is not None:
        return fn
    from numba import njit

    return njit(cache=True)(fn)


def kernel(signature: str):
    """A kernel called from Python with the types of ``signature``: the extension's
    compiled function behind a guard of those types, or numba's (cached) compile."""
    def decorate(fn):
        if len(parse_arguments(signature)) != fn.__code__.co_argcount:
            raise TypeError(f"{fn.__module__}.{fn.__name__}: the signature {signature!r} does not give every argument")
        entry = Kernel(fn.__module__, fn.__name__, signature, fn)
        _kernels[entry.export] = entry
        _functions.setdefault(fn.__module__, {})[fn.__name__] = fn
        ext = _compiled_for(fn.__module__)
        if ext is None:
            from numba import njit

            return njit(cache=True)(fn)
        return _guarded(entry, getattr(ext, entry.export))
    return decorate


def _jit(entry: Kernel):
    """numba's compile of ``entry`` for arguments off its signature. Its module's
    functions are compiled in a copy of the module's namespace (a kernel's callees must
    be numba's), so the module keeps its guards for Python's calls."""
    from numba import njit

    scope = dict(sys.modules[entry.module].__dict__)
    for name, fn in _functions[entry.module].items():
        scope[name] = njit(cache=True)(types.FunctionType(fn.__code__, scope, name, fn.__defaults__, fn.__closure__))
    return scope[entry.name]


def parse_arguments(signature: str) -> list[tuple[str, int, bool]]:
    """The (element type, dimensions, C-contiguous) of each argument of a signature in
    numba's notation: "f8(i8[::1], f8[:, :], f8)" -> [("i8", 1, True), ("f8", 2, False),
    ("f8", 0, False)]."""
    depth, start = 0, None
    for k in range(len(signature) - 1, -1, -1):  # the argument list: the last top-level parentheses
        ch = signature[k]
        depth += ch == ")"
        depth -= ch == "("
        if depth == 0:
            start = k
            break
    body = signature[start + 1:-1]
    args, depth, token = [], 0, ""
    for ch in body + ",":
        if ch == "," and depth == 0:
            token = token.strip()
            if token:
                base, _, dims = token.partition("[")
                ndim = dims.count(",") + 1 if ":" in dims else 0
                args.append((base.strip(), ndim, dims.rstrip("] ").endswith("::1")))
            token = ""
            continue
        depth += ch in "[("
        depth -= ch in "])"
        token += ch
    return args


def _guarded(entry: Kernel, compiled):
    """The extension's function behind a guard written out for the signature (a loop
    over the arguments would cost microseconds a call; some kernels run 35 000 times a plan)."""
    args = parse_arguments(entry.signature)
    names = ", ".join(f"a{k}" for k in range(len(args)))
    tests, scope = [], {"ndarray": np.ndarray, "int64": np.int64, "bool_": np.bool_, "compiled": compiled}
    for k, (base, ndim, contiguous) in enumerate(args):
        a = f"a{k}"
        if ndim:
            scope[f"d{k}"] = _DTYPES[base]
            tests.append(f"{a}.__class__ is ndarray and ({a}.dtype is d{k} or {a}.dtype == d{k})"
                         f" and {a}.ndim == {ndim}" + (f" and {a}.flags.c_contiguous" if contiguous else ""))
        else:
            tests.append(_SCALAR_TEST[base].format(a=a))
    source = (f"def {entry.name}({names}):\n"
              f"    if {' and '.join(tests) or 'True'}:\n"
              f"        return compiled({names})\n"
              f"    return fallback({names})\n")
    state: dict = {}

    def fallback(*values):
        fallbacks[entry.name] += 1
        if "jit" not in state:
            state["jit"] = _jit(entry)
        return state["jit"](*values)
    scope["fallback"] = fallback
    exec(compile(source, f"<guard of {entry.export}>", "exec"), scope)  # the guard, generated from the signature
    guard = scope[entry.name]
    guard.__doc__, guard.__module__, guard.__qualname__ = entry.py_func.__doc__, entry.module, entry.name
    guard.py_func, guard.aot, guard.signature = entry.py_func, compiled, entry.signature
    return guard


def _load_by_path(module: str) -> None:
    """Import a kernel module from its file without its package's __init__."""
    if module in sys.modules:
        return
    path = Path(__file__).parent.joinpath(*module.split(".")[1:]).with_suffix(".py")
    spec = importlib.util.spec_from_file_location(module, path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[module] = mod
    spec.loader.exec_module(mod)


def build(target: Path) -> None:
    """Compile every kernel with numba.pycc into the extension file ``target`` (named as
    ``build_ext`` names ``weldop._kernels``), with one digest function per kernel module.
    Run with WELDOP_AOT=0, so the modules' kernels are numba's to compile."""
    from numba.pycc import CC

    if _load_extension() is not None:
        raise RuntimeError("build() needs WELDOP_AOT=0: the kernel modules must be numba's")
    for module in KERNEL_MODULES:
        _load_by_path(module)
    cc = CC(EXTENSION.rpartition(".")[2])
    cc.output_dir, cc.output_file = str(target.parent), target.name
    cc.verbose = False
    cc.target_cpu = os.environ.get("WELDOP_AOT_CPU", "host")
    for entry in _kernels.values():
        cc.export(entry.export, entry.signature)(entry.py_func)
    for module in KERNEL_MODULES:
        scope: dict = {}
        exec(f"def digest():\n    return {_source_digest(module)}\n", scope)
        cc.export(_export_name(module, "digest"), "i8()")(scope["digest"])
    target.parent.mkdir(parents=True, exist_ok=True)
    cc.compile()
