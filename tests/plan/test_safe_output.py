"""Output is staged: an existing folder is refused without --force, replaced whole with
it, and left untouched when a stage fails in the middle."""

import json

import pytest

import postprocessors.abb_rapid as abb_rapid
from conftest import run_weldop, tree_bytes
from weldop import cli


def test_existing_folder_refused_without_force(tmp_path, small_cell):
    out = tmp_path / "run" / "out"
    out.mkdir(parents=True)
    (out / "keep.txt").write_text("mine")
    res = run_weldop("plan", small_cell, "--out", out, "--quiet")
    assert res.returncode == 2 and "--force" in res.stderr and "Traceback" not in res.stderr
    assert tree_bytes(out) == {"keep.txt": b"mine"}


@pytest.mark.slow
def test_force_replaces_whole_folder(tmp_path, small_cell):
    out = tmp_path / "run" / "out"
    out.mkdir(parents=True)
    (out / "stale.mod").write_text("old")
    assert run_weldop("plan", small_cell, "--out", out, "--quiet", "--force").returncode == 0
    files = tree_bytes(out)
    assert "stale.mod" not in files and "plan.json" in files
    assert [p.name for p in out.parent.iterdir()] == ["out"]  # no temporary folders left


@pytest.mark.slow
def test_failure_mid_stage_leaves_previous_output(tmp_path, monkeypatch, small_cell):
    out = tmp_path / "run" / "out"
    assert cli.main(["plan", str(small_cell), "--out", str(out), "--quiet"]) == 0
    before = tree_bytes(out)

    def broken_write(plan, out_dir):
        (out_dir / "T_ROB1").mkdir(parents=True)
        (out_dir / "T_ROB1" / "half.mod").write_text("MODULE half")
        raise RuntimeError("disk full")

    monkeypatch.setattr(abb_rapid, "write", broken_write)
    with pytest.raises(RuntimeError, match="disk full"):
        cli.main(["plan", str(small_cell), "--out", str(out), "--quiet", "--force"])
    assert tree_bytes(out) == before
    assert [p.name for p in out.parent.iterdir()] == ["out"]


def test_unknown_postprocessor(tmp_path, small_cell):
    res = run_weldop("plan", small_cell, "--out", tmp_path / "o", "--postprocessor", "kuka_krl9")
    assert res.returncode == 2 and "abb_rapid" in res.stderr and "Traceback" not in res.stderr
    assert not (tmp_path / "o").exists()


def test_krl_io_too_small_for_a_station_is_refused_before_planning(tmp_path):
    import yaml

    from conftest import ROOT

    src = ROOT / "cells" / "underbody_triple_irb2400"
    doc = yaml.safe_load((src / "cell.yaml").read_text())
    for r in doc["robots"]:
        r["urdf"] = str((src / r["urdf"]).resolve())
    doc["workpiece"]["mesh"] = str(src / "part.stl")
    doc["process"]["krl_io"] = {"close_output": 20}  # clear of two robots' 9..16, not of three robots' 9..24
    cell = tmp_path / "cell.yaml"
    cell.write_text(yaml.safe_dump(doc, sort_keys=False))
    res = run_weldop("plan", cell, "--out", tmp_path / "o", "--postprocessor", "kuka_krl")
    assert res.returncode == 2 and "Traceback" not in res.stderr
    errors = [x for x in res.stderr.splitlines() if x.startswith("weldop: error:")]
    assert len(errors) == 1 and "cell.yaml: process.krl_io.close_output: the kuka_krl post-processor: " \
        "close_output 20 overlaps sync_output (9..24" in errors[0]
    assert "reach:" not in res.stderr  # refused before any planning
    assert not (tmp_path / "o").exists()


@pytest.mark.slow
def test_postprocessor_by_name(tmp_path, small_cell):
    res = run_weldop("plan", small_cell, "--out", tmp_path / "o", "--postprocessor", "abb_rapid", "--quiet")
    assert res.returncode == 0
    assert json.loads((tmp_path / "o" / "plan.json").read_text())["postprocessor"] == "abb_rapid"



@pytest.mark.parametrize("where", ["cell_folder", "parent", "dot", "empty"])
def test_out_that_would_delete_inputs_is_refused(tmp_path, small_cell, where, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    out = {"cell_folder": small_cell.parent, "parent": tmp_path.parent, "dot": ".", "empty": ""}[where]
    before = tree_bytes(tmp_path)
    assert cli.main(["plan", str(small_cell), "--out", str(out), "--quiet", "--force"]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1
    assert tree_bytes(tmp_path) == before  # cell.yaml and part.stl still there, nothing added


@pytest.mark.slow
@pytest.mark.parametrize("stage", ["avoid and reach:", "assign:", "sequence T_ROB2", "program T_ROB2", "write "])
def test_sigterm_removes_the_staged_output_and_ends_in_one_line(tmp_path, small_cell, stage):
    import signal
    import subprocess
    import sys

    out = tmp_path / "run" / "out"
    proc = subprocess.Popen([sys.executable, "-m", "weldop", "plan", str(small_cell), "--out", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    seen = []
    for line in proc.stderr:  # progress lines: terminate once planning is under way
        seen.append(line)
        if stage in line:
            proc.send_signal(signal.SIGTERM)
            break
    rest = proc.stderr.read()
    proc.wait(timeout=60)
    assert proc.returncode == 143, "".join(seen) + rest
    assert [ln for ln in rest.splitlines() if not ln.startswith("[")] == ["weldop: terminated"]
    assert not out.exists() and (not out.parent.exists() or list(out.parent.iterdir()) == [])


def test_leftovers_of_a_killed_run_are_restored_or_removed_and_noted(tmp_path, small_cell, capsys):
    run = tmp_path / "run"
    (run / ".out.old-abc").mkdir(parents=True)
    (run / ".out.old-abc" / "plan.json").write_text("{}")  # killed between the renames: out missing
    (run / ".out.tmp-xyz").mkdir()
    from weldop.output import recover_leftovers

    notes = []
    recover_leftovers(run / "out", notes.append)
    assert (run / "out" / "plan.json").read_text() == "{}" and sorted(p.name for p in run.iterdir()) == ["out"]
    assert len(notes) == 2 and "restored" in notes[0] and "removed" in notes[1]


def test_unwritable_destination_is_refused_before_planning(tmp_path, small_cell, capsys):
    import os

    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o500)
    try:
        if os.access(locked, os.W_OK) and os.geteuid() == 0:
            # root ignores the mode bits: a file where the parent folder should be instead
            (tmp_path / "afile").write_text("x")
            target = tmp_path / "afile" / "out"
        else:
            target = locked / "out"
        assert cli.main(["plan", str(small_cell), "--out", str(target), "--quiet"]) == 2
        err = capsys.readouterr().err
        assert "cannot write into" in err and len(err.strip().splitlines()) == 1
    finally:
        locked.chmod(0o700)


def test_out_through_a_symlink_is_staged_beside_the_real_target(tmp_path, monkeypatch):
    """Every rename stays in the real target's folder (on its file system: no EXDEV when
    the link lives on another one), the link is kept, and leftovers are found there."""
    import os

    from weldop import output

    real = tmp_path / "other_fs" / "results"
    real.mkdir(parents=True)
    (real / "old.txt").write_text("old")
    link = tmp_path / "here" / "out"
    link.parent.mkdir()
    link.symlink_to(real)
    renames = []
    replace = os.replace

    def same_folder_only(src, dst):
        renames.append((src, dst))
        assert os.path.dirname(os.path.realpath(src)) == os.path.dirname(os.path.realpath(dst)) \
            == str(real.parent), (src, dst)
        return replace(src, dst)

    monkeypatch.setattr(output.os, "replace", same_folder_only)
    with output.staged_output(link, force=True) as tmp:
        assert tmp.parent == real.parent
        (tmp / "new.txt").write_text("new")
    assert len(renames) == 2 and link.is_symlink() and os.path.realpath(link) == str(real)
    assert sorted(p.name for p in real.iterdir()) == ["new.txt"]
    assert [p.name for p in real.parent.iterdir()] == ["results"]  # no temporary or backup left
    # a killed run's temporary folder beside the real target is found through the link
    (real.parent / ".results.tmp-x").mkdir()
    notes = []
    output.recover_leftovers(link, notes.append)
    assert not (real.parent / ".results.tmp-x").exists() and len(notes) == 1
