"""The build of weldop's one extension: its numba kernels compiled ahead of time.

Everything else is in pyproject.toml. ``weldop._kernels`` is compiled by numba.pycc
from the kernels' Python source (``weldop.compiled.build``), so a first plan compiles
nothing. Where that cannot be done (no C compiler, a numba without pycc, or
``WELDOP_AOT=0`` set for the install) the install goes on without it and numba compiles
the kernels on their first call, as it caches them for later runs.
"""

import os
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext


class BuildKernels(build_ext):
    def build_extension(self, ext):
        target = Path(self.get_ext_fullpath(ext.name)).resolve()
        if os.environ.get("WELDOP_AOT", "1") == "0":
            print("weldop: WELDOP_AOT=0: the kernels are left for numba to compile on first use")
            return
        saved = os.environ.get("WELDOP_AOT")
        os.environ["WELDOP_AOT"] = "0"  # the kernel modules as numba's functions, to compile
        sys.path.insert(0, str(Path(__file__).resolve().parent))
        try:
            from weldop import compiled

            compiled.build(target)
        except Exception as exc:  # noqa: BLE001 - any failure leaves the JIT, which works everywhere
            print(f"weldop: the kernels were not compiled ahead of time ({type(exc).__name__}: {exc}); "
                  "numba compiles them on the first plan instead", file=sys.stderr)
        finally:
            if saved is None:
                del os.environ["WELDOP_AOT"]
            else:
                os.environ["WELDOP_AOT"] = saved


setup(ext_modules=[Extension("weldop._kernels", sources=[], optional=True)], cmdclass={"build_ext": BuildKernels})
