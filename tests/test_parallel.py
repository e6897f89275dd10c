"""The helper process: jobs run side by side, forked or spawned, with the same results
as in one process; errors come back; a plan gives the same bytes either way."""

import os

import pytest

from weldop.errors import InputError
from weldop.parallel import Helper, side_by_side, start_method


def _pid_job(state, i):
    return i, state["name"], os.getpid()


def _failing_job(state, i):
    if i == 0:  # in the helper process
        raise InputError("cell.yaml", "robots[0]", "the air move from joint 1 to joint 2 collides")
    return i


def _build(name):
    return {"name": name}


@pytest.mark.parametrize("method", ["fork", "spawn"])
def test_jobs_run_in_the_helper_and_here_and_errors_come_back(monkeypatch, method):
    monkeypatch.delenv("WELDOP_JOBS", raising=False)
    monkeypatch.setenv("WELDOP_START", method)
    assert start_method() == method
    with Helper(_build, ("built",)) as helper:
        helper.ready({"name": "built"})
        res = helper.side_by_side(_pid_job, [(0,), (1,)])
        assert [r[:2] for r in res] == [(0, "built"), (1, "built")]
        assert res[1][2] == os.getpid() and res[0][2] != os.getpid()  # the first job in the helper
        with pytest.raises(InputError) as err:
            helper.side_by_side(_failing_job, [(0,), (1,)])
        assert (err.value.file, err.value.key) == ("cell.yaml", "robots[0]") and "collides" in err.value.expected
    # a one-off batch: without a build function the spawned helper gets the state pickled
    assert [r[:2] for r in side_by_side(_pid_job, [(0,), (1,)], state={"name": "s"})] == [(0, "s"), (1, "s")]


def test_one_process_with_weldop_jobs_1(monkeypatch):
    monkeypatch.setenv("WELDOP_JOBS", "1")
    assert start_method() is None
    res = side_by_side(_pid_job, [(0,), (1,)], state={"name": "one"})
    assert res == [(0, "one", os.getpid()), (1, "one", os.getpid())]


@pytest.mark.slow
def test_a_spawned_helper_plans_the_same_bytes(tmp_path, monkeypatch):
    """The small cell planned with a forked helper, a spawned one (what macOS and Windows
    get) and in one process: the same programs and reports."""
    from conftest import run_weldop, small_doc, tree_bytes, write_cell

    cell = write_cell(tmp_path, small_doc())
    outputs = []
    base = {k: v for k, v in os.environ.items() if k not in ("WELDOP_JOBS", "WELDOP_START")}
    for env in ({"WELDOP_START": "fork"}, {"WELDOP_START": "spawn"}, {"WELDOP_JOBS": "1"}):
        out = tmp_path / "_".join(env.values())
        res = run_weldop("plan", cell, "--out", out, "--quiet", "--no-report", env={**base, **env})
        assert res.returncode == 0, res.stderr
        outputs.append(tree_bytes(out))
    assert outputs[0] == outputs[1] == outputs[2]
