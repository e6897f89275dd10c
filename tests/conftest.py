import copy
import shutil
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
SAMPLE_CELL = ROOT / "cells" / "whitebody_dual_irb2400" / "cell.yaml"
IRB2400_URDF = ROOT / "cells" / "abb_irb2400" / "irb2400.urdf"


@pytest.fixture(scope="session")
def sample_cell():
    from weldop.cell import load_cell

    return load_cell(SAMPLE_CELL)


@pytest.fixture(scope="session")
def sample_robots(sample_cell):
    from weldop.kinematics import load_robot

    return [load_robot(s) for s in sample_cell.robots]


BASE = yaml.safe_load(SAMPLE_CELL.read_text())  # the sample cell as a dict, for mutated copies


def write_cell(tmp_path, doc=None, text=None):
    """A copy of the sample cell in tmp_path (mesh copied, URDF by absolute path)."""
    shutil.copy(SAMPLE_CELL.parent / "part.stl", tmp_path / "part.stl")
    path = tmp_path / "cell.yaml"
    if text is None:
        doc = copy.deepcopy(BASE if doc is None else doc)
        for r in doc["robots"]:
            r["urdf"] = str(IRB2400_URDF)
        text = yaml.safe_dump(doc, sort_keys=False)
    path.write_text(text)
    return path




SAMPLE_OUTPUT = ROOT / "samples" / "whitebody_dual_irb2400"


def run_weldop(*args, env=None):
    """``weldop ARGS`` in this process (the CLI's own main; imports and compiled kernels are
    shared by the tests): a CompletedProcess with the exit status and what was printed.
    ``env``: environment variables set for the call."""
    import contextlib
    import io
    import os
    import subprocess

    from weldop import cli

    out, err = io.StringIO(), io.StringIO()
    saved = dict(os.environ)
    try:
        if env is not None:
            os.environ.clear()
            os.environ.update(env)
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                status = cli.main([str(a) for a in args])
            except SystemExit as exc:  # argparse
                status = exc.code if isinstance(exc.code, int) else 2
    finally:
        os.environ.clear()
        os.environ.update(saved)
    return subprocess.CompletedProcess(["weldop", *map(str, args)], status, out.getvalue(), err.getvalue())


def run_weldop_process(*args, **kw):
    """``python -m weldop ARGS`` in a new process: for the end-to-end tests of what only a
    process shows (signals, the exit status, stderr from C libraries)."""
    import subprocess
    import sys

    return subprocess.run([sys.executable, "-m", "weldop", *map(str, args)], capture_output=True, text=True, **kw)


def pytest_collection_modifyitems(config, items):
    """With pytest-xdist (``-n``, ``--dist loadgroup``), every test of the session's sample
    plan runs on one worker, so the sample is planned once, not once per worker."""
    for item in items:
        if "sample_plan_dir" in item.fixturenames:
            item.add_marker(pytest.mark.xdist_group("sample_plan"))


@pytest.fixture(scope="session")
def sample_plan_dir(tmp_path_factory):
    """The sample cell planned once for the session (read-only for the tests)."""
    out = tmp_path_factory.mktemp("plan") / "out"
    res = run_weldop("plan", SAMPLE_CELL, "--out", out, "--quiet", "--no-report")
    assert res.returncode == 0, res.stderr
    return out


def tree_bytes(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


SMALL_JOINTS = (1, 2, 6, 19, 20, 29)  # a few joints of each robot: quick plans for variant tests


def small_doc():
    """The sample cell as a dict with only SMALL_JOINTS, for tests that plan many variants."""
    doc = copy.deepcopy(BASE)
    doc["weld_joints"] = [j for j in doc["weld_joints"] if j["id"] in SMALL_JOINTS]
    return doc


@pytest.fixture()
def small_cell(tmp_path):
    return write_cell(tmp_path, small_doc())
