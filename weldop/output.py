"""Safe output: everything is written into a temporary folder beside DIR and moved
into place only when complete, so a failure never leaves DIR half-written and an
existing DIR is replaced only when asked (``force``)."""

from __future__ import annotations

import os
import shutil
import tempfile
from contextlib import contextmanager
from pathlib import Path
from collections.abc import Iterator

from weldop.errors import InputError


def check_target(out_dir: Path, force: bool) -> None:
    """Refuse an output folder that replacing could destroy something (``""``, ``/``, a
    folder that is or holds the current or the home folder: ``.``, ``..``), one that
    cannot be written, or an existing one without ``force``."""
    if str(out_dir).strip() == "":
        raise InputError("--out", "--out", "expected an output folder name, got an empty string")
    real = Path(os.path.realpath(out_dir))
    cwd, home = Path(os.path.realpath(os.getcwd())), Path.home().resolve()
    if real == Path(real.anchor) or cwd.is_relative_to(real) or home.is_relative_to(real):
        raise InputError(str(out_dir), "--out", "refusing to write over the root, the current or the home folder or "
                         "one that holds them; expected a new folder of its own, e.g. --out out")
    probe_writable(out_dir)
    if out_dir.exists() and not force:
        raise InputError(str(out_dir), "--out", "output folder exists; expected a new folder, or --force to replace it")
    if out_dir.exists() and not out_dir.is_dir():
        raise InputError(str(out_dir), "--out", "expected a folder, found a file")


def check_inputs(out_dir: Path, inputs: list[Path]) -> None:
    """Refuse an output folder that is or contains the folder of one of ``inputs`` (the
    cell file, URDFs, meshes): replacing DIR removes everything in it. A DIR inside an
    input folder (``cells/my_cell/out``) is allowed: replacing it touches nothing else."""
    real = Path(os.path.realpath(out_dir))
    for f in inputs:
        if Path(os.path.realpath(f)).parent.is_relative_to(real):
            raise InputError(str(out_dir), "--out", f"the output folder is or contains the folder of the input file "
                             f"{f}, which replacing it would delete; expected a folder of its own, e.g. --out out")


def probe_writable(out_dir: Path) -> None:
    """Refuse, before any planning, a destination that cannot be written: the nearest
    existing folder of DIR's parent gets a probe folder made and removed."""
    here = Path(os.path.realpath(out_dir)).parent
    while not here.exists() and here != here.parent:
        here = here.parent
    try:
        os.rmdir(tempfile.mkdtemp(prefix=".weldop-probe-", dir=here))
    except OSError as exc:
        raise InputError(str(out_dir), "--out", f"cannot write into {here}: {exc.strerror or exc}; expected a "
                         "writable folder") from None


def recover_leftovers(out_dir: Path, note=lambda message: None) -> bool:
    """A run that was killed may have left its temporary folder or the previous output's
    backup beside DIR: a backup is moved back when DIR is missing (the kill came between
    the two renames), otherwise removed, and so is a temporary folder; each is noted.
    True if DIR was restored."""
    real = Path(os.path.realpath(out_dir))
    parent = real.parent
    restored = False
    if not parent.is_dir():
        return restored
    for old in sorted(parent.glob(f".{real.name}.old-*")):
        if not real.exists():
            os.replace(old, real)
            restored = True
            note(f"restored the previous output {out_dir} from {old.name} (an earlier run was interrupted)")
        else:
            shutil.rmtree(old, ignore_errors=True)
            note(f"removed {old.name}, a backup an interrupted run left beside {out_dir}")
    for tmp in sorted(parent.glob(f".{real.name}.tmp-*")):
        shutil.rmtree(tmp, ignore_errors=True)
        note(f"removed {tmp.name}, a temporary folder an interrupted run left beside {out_dir}")
    return restored


@contextmanager
def staged_output(out_dir: Path, force: bool) -> Iterator[Path]:
    """Yield a fresh temporary folder; on success it replaces ``out_dir`` atomically
    (one rename, after moving any old DIR aside); on any exception it is removed. An
    ``out_dir`` that is (or lies under) a symlink is staged beside its real target, on
    the target's file system, and the link is left as it is."""
    check_target(Path(out_dir), force)
    out_dir = Path(os.path.realpath(out_dir))
    parent = out_dir.parent
    parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out_dir.name}.tmp-", dir=parent))
    try:
        yield tmp
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    old = None
    if out_dir.exists():
        old = Path(tempfile.mkdtemp(prefix=f".{out_dir.name}.old-", dir=parent))
        os.rmdir(old)
        os.replace(out_dir, old)
    try:
        os.replace(tmp, out_dir)
    except BaseException:
        if old is not None:
            os.replace(old, out_dir)
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    os.chmod(out_dir, 0o755)
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)
