"""Where numba compiles the kernels (``WELDOP_AOT=0``, or an install without a C
compiler), the first-run warm-up compiles the signatures the planner then looks up: in a
fresh numba cache, after ``compile_kernels`` a plan of a cell with interlocks compiles no
kernel signature of its own, and a first plan (the warm-up beside it) writes the same
bytes as a plan with every kernel cached. With the kernels compiled at install a plan
imports no numba, sends no call to numba's compile, and writes those bytes too."""

import os
import subprocess
import sys

import pytest

from conftest import ROOT, run_weldop_process, tree_bytes

PROBE = """
import os
os.environ["WELDOP_JOBS"] = "1"
from weldop import warmup
warmup.compile_kernels()
seen = {k.py_func.__name__: set(map(str, k.signatures)) for k in warmup._kernels()}
from weldop.cell import load_cell
from weldop.kinematics import load_robot
from weldop.plan.pipeline import plan_cell
cell = load_cell(r"%s")
plan = plan_cell(cell, [load_robot(s) for s in cell.robots])
assert plan.interlocks
extra = {k.py_func.__name__: set(map(str, k.signatures)) - seen[k.py_func.__name__] for k in warmup._kernels()}
print({k: v for k, v in extra.items() if v})
"""


@pytest.mark.slow
def test_the_warm_up_compiles_every_signature_a_plan_uses(tmp_path):
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "numba"), WELDOP_AOT="0")
    cell = ROOT / "cells" / "rocker_same_side_irb2400" / "cell.yaml"
    res = subprocess.run([sys.executable, "-c", PROBE % cell], capture_output=True, text=True, env=env,
                         cwd=ROOT, timeout=600)
    assert res.returncode == 0, res.stderr
    assert res.stdout.strip() == "{}"


@pytest.mark.slow
def test_a_first_plan_is_the_same_bytes_as_a_warm_one(tmp_path, small_cell):
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "numba"), WELDOP_AOT="0")
    env.pop("WELDOP_JOBS", None)  # the warm-up runs beside a plan of two processes
    first = run_weldop_process("plan", small_cell, "--out", tmp_path / "first", "--quiet", "--no-report", env=env)
    assert first.returncode == 0, first.stderr
    assert len(list((tmp_path / "numba").rglob("*.nbi"))) >= 9  # every kernel compiled into the fresh cache
    warm = run_weldop_process("plan", small_cell, "--out", tmp_path / "warm", "--quiet", "--no-report", env=env)
    assert warm.returncode == 0
    assert tree_bytes(tmp_path / "first") == tree_bytes(tmp_path / "warm")
    if os.environ.get("WELDOP_AOT", "1") != "0":  # the kernels compiled at install: the same bytes
        env.pop("WELDOP_AOT")
        aot = run_weldop_process("plan", small_cell, "--out", tmp_path / "aot", "--quiet", "--no-report", env=env)
        assert aot.returncode == 0, aot.stderr
        assert tree_bytes(tmp_path / "aot") == tree_bytes(tmp_path / "warm")


AOT_PROBE = """
import os, sys
os.environ["WELDOP_JOBS"] = "1"
from weldop import compiled
from weldop.cell import load_cell
from weldop.kinematics import load_robot
from weldop.plan.pipeline import plan_cell
cell = load_cell(r"%s")
plan = plan_cell(cell, [load_robot(s) for s in cell.robots])
assert plan.interlocks
print(dict(compiled.fallbacks), "numba" in sys.modules)
"""


@pytest.mark.slow
@pytest.mark.skipif(os.environ.get("WELDOP_AOT", "1") == "0", reason="WELDOP_AOT=0: numba compiles every kernel")
def test_a_plan_with_the_installed_kernels_compiles_nothing():
    """Every kernel a plan calls (one process, interlocks included) is called with its
    signature's types: no call goes to numba's compile, and numba is never imported."""
    cell = ROOT / "cells" / "rocker_same_side_irb2400" / "cell.yaml"
    res = subprocess.run([sys.executable, "-c", AOT_PROBE % cell], capture_output=True, text=True, cwd=ROOT,
                         timeout=600)
    assert res.returncode == 0, res.stderr
    assert res.stdout.strip() == "{} False"
