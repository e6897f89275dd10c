"""Post-processors: one module per robot controller, the same small interface for all.

A post-processor module defines::

    NAME: str                                    # how cells and the CLI choose it
    def write(plan: Plan, out_dir: Path) -> list[Path]   # write out_dir/<task>/...
    def cell_refusal(cell) -> tuple[str, str] | None   # optional: (key, expected) it cannot write, before planning

abb_rapid (RAPID modules, MultiMove) and kuka_krl (KRL .src/.dat) are the two; a Fanuc TP
writer would be one new module here.
"""

from __future__ import annotations

import importlib
import pkgutil
from types import ModuleType

from weldop.errors import InputError


def available() -> list[str]:
    return sorted(m.name for m in pkgutil.iter_modules(__path__) if not m.name.startswith("_"))


def get(name: str, *, source: str = "--postprocessor", key: str = "") -> ModuleType:
    """The post-processor module called ``name``; ``InputError`` naming ``source`` if there is none."""
    if name not in available():
        raise InputError(source, key, f"expected a post-processor name, one of: {', '.join(available())}; got {name!r}")
    module = importlib.import_module(f"{__name__}.{name}")
    if not callable(getattr(module, "write", None)):
        raise InputError(source, key, f"post-processor {name!r} has no write(plan, out_dir)")
    return module
