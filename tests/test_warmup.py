"""The first-run warm-up compiles the signatures the planner then looks up: in a fresh
numba cache, after ``compile_kernels`` a plan of a cell with interlocks compiles no
kernel signature of its own, and a first plan (the warm-up beside it) writes the same
bytes as a plan with every kernel cached."""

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
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "numba"))
    cell = ROOT / "cells" / "rocker_same_side_irb2400" / "cell.yaml"
    res = subprocess.run([sys.executable, "-c", PROBE % cell], capture_output=True, text=True, env=env,
                         cwd=ROOT, timeout=600)
    assert res.returncode == 0, res.stderr
    assert res.stdout.strip() == "{}"


@pytest.mark.slow
def test_a_first_plan_is_the_same_bytes_as_a_warm_one(tmp_path, small_cell):
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "numba"))
    env.pop("WELDOP_JOBS", None)  # the warm-up runs beside a plan of two processes
    first = run_weldop_process("plan", small_cell, "--out", tmp_path / "first", "--quiet", "--no-report", env=env)
    assert first.returncode == 0, first.stderr
    assert len(list((tmp_path / "numba").rglob("*.nbi"))) >= 9  # every kernel compiled into the fresh cache
    warm = run_weldop_process("plan", small_cell, "--out", tmp_path / "warm", "--quiet", "--no-report", env=env)
    assert warm.returncode == 0
    assert tree_bytes(tmp_path / "first") == tree_bytes(tmp_path / "warm")
