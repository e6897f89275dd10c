"""`weldop plan` end to end on the sample cell: the output contract of DESIGN.md."""

import json

import pytest

from conftest import SAMPLE_CELL, SAMPLE_OUTPUT, run_weldop, tree_bytes
from output_checks import check_linkage, check_motions, check_rows, read_csv

PLAN_KEYS = {"cell", "weldop_version", "seed", "makespan_s", "paper_makespan_s", "robots", "unreached"}
ROBOT_KEYS = {"task", "joints", "path_length_mm", "end_time_s", "paper_time_s", "weld_time_s", "waits_s",
              "base_frame", "wobj_uframe", "tool_tcp"}


def test_layout(sample_plan_dir):
    files = set(tree_bytes(sample_plan_dir))
    assert files == {
        "plan.json", "EIO_weldop.cfg",
        "T_ROB1/T_ROB1.pgf", "T_ROB1/Weld_T_ROB1.mod", "T_ROB1/sequence.csv",
        "T_ROB2/T_ROB2.pgf", "T_ROB2/Weld_T_ROB2.mod", "T_ROB2/sequence.csv",
    }
    pgf = (sample_plan_dir / "T_ROB1" / "T_ROB1.pgf").read_text()
    assert "<Module>Weld_T_ROB1.mod</Module>" in pgf and pgf.startswith("<?xml")


def test_plan_json_contract(sample_plan_dir, sample_cell):
    s = json.loads((sample_plan_dir / "plan.json").read_text())
    assert PLAN_KEYS <= set(s)
    assert s["cell"] == "whitebody_dual_irb2400" and s["seed"] == 1 and s["unreached"] == []
    assert [r["task"] for r in s["robots"]] == ["T_ROB1", "T_ROB2"]
    for r in s["robots"]:
        assert ROBOT_KEYS <= set(r)
    assert s["makespan_s"] == pytest.approx(max(r["end_time_s"] for r in s["robots"]))
    assert s["paper_makespan_s"] == pytest.approx(max(r["paper_time_s"] for r in s["robots"]))
    # every joint welded exactly once, by some robot
    welded = sorted(j for r in s["robots"] for j in r["joints"])
    assert welded == sorted(j.id for j in sample_cell.joints)
    assert s["timing_model"] == "ruckig" and "Ruckig" in s["notes"][0] and "paper" in s["notes"][0]
    assert s["robot_clearance_mm"] >= 10.0 and s["interlocks"] == []
    assert 10.0 <= s["robot_clearance_any_timing_mm"] <= s["robot_clearance_mm"]
    for r in s["robots"]:
        assert r["end_time_s"] > r["weld_time_s"] and r["min_clearance_mm"] >= 0.0


def test_csv_rows_match_rapid_and_kinematics(sample_plan_dir, sample_cell, sample_robots):
    check_rows(sample_plan_dir, sample_cell, sample_robots)
    check_linkage(sample_plan_dir, sample_cell, sample_robots)


def test_rapid_shape(sample_plan_dir):
    text = (sample_plan_dir / "T_ROB2" / "Weld_T_ROB2.mod").read_text()
    lines = text.splitlines()
    assert lines[0] == "MODULE Weld_T_ROB2" and lines[-1] == "ENDMODULE"
    assert "%%%" not in text and "\t" not in text
    header = "\n".join(lines[1:6])
    assert "whitebody_dual_irb2400" in header and "seed 1" in header and "sha256" in header
    assert "weldop 0." in header
    for needed in ("ConfJ \\On;", "ConfL \\On;", 'PERS tasks taskList{2} := [["T_ROB1"],["T_ROB2"]];',
                   "VAR syncident syncStart;", "WaitSyncTask syncStart, taskList;",
                   "WaitSyncTask syncEnd, taskList \\TimeOut:=syncTimeout;", "IF NOT AtHome() THEN",
                   "TASK PERS tooldata tGun2 :=", "TASK PERS wobjdata wobjPart :=", "CONST jointtarget jHome :=",
                   "MoveAbsJ jHome, vHome, fine, tGun2;", "MoveAbsJ jHome, vAir, fine, tGun2;", "SetDO doGun2Close, 1;",
                   "WaitTime weldTime;"):
        assert needed in text, needed
    assert all((len(ln) - len(ln.lstrip(" "))) % 4 == 0 for ln in lines)


@pytest.mark.slow
def test_one_process_plans_the_same_bytes(tmp_path, sample_plan_dir):
    import os

    # one process (WELDOP_JOBS=1) gives the same bytes as the two robots side by side
    again = tmp_path / "again"
    res = run_weldop("plan", SAMPLE_CELL, "--out", again, "--quiet", "--no-report",
                     env={**os.environ, "WELDOP_JOBS": "1"})
    assert res.returncode == 0, res.stderr
    assert tree_bytes(again) == tree_bytes(sample_plan_dir)


def test_golden(tmp_path, sample_plan_dir):
    # the committed golden output: regenerate with
    #   weldop plan cells/whitebody_dual_irb2400/cell.yaml --out samples/whitebody_dual_irb2400 --force --no-report
    # plan.json's full-precision "plan" key is compared to 1e-9: its last bits follow the
    # machine's libm and SIMD paths; everything the controller and engineers read is exact
    new, old = tree_bytes(sample_plan_dir), tree_bytes(SAMPLE_OUTPUT)
    new_json, old_json = json.loads(new.pop("plan.json")), json.loads(old.pop("plan.json"))
    assert new == old
    assert new_json.pop("plan") == approx_tree(old_json.pop("plan"))
    assert new_json == old_json
    res = run_weldop("diff", SAMPLE_OUTPUT, sample_plan_dir)
    assert res.returncode == 0 and "no differences" in res.stdout


def approx_tree(value):
    """``value`` with every float wrapped in pytest.approx (relative and absolute 1e-9)."""
    if isinstance(value, dict):
        return {k: approx_tree(v) for k, v in value.items()}
    if isinstance(value, list):
        return [approx_tree(v) for v in value]
    if isinstance(value, float):
        return pytest.approx(value, rel=1e-9, abs=1e-9)
    return value


def test_plan_json_round_trips_the_programs(tmp_path, sample_plan_dir):
    """plan.json -> Plan -> post-processor and report: the same bytes as the planner's own run."""
    from postprocessors import abb_rapid
    from weldop.report import plan_from_json, write_reports

    plan = plan_from_json(json.loads((sample_plan_dir / "plan.json").read_text()))
    abb_rapid.write(plan, tmp_path)
    write_reports(plan, tmp_path, abb_rapid.NAME)
    again, first = tree_bytes(tmp_path), tree_bytes(sample_plan_dir)
    assert json.loads(again.pop("plan.json")) == approx_tree(json.loads(first.pop("plan.json")))  # mm/deg: last ulp
    assert again == first  # the RAPID modules, the pgf, the EIO fragment and the CSV


@pytest.mark.slow
def test_seed_is_recorded(tmp_path, small_cell):
    out = tmp_path / "s7"
    assert run_weldop("plan", small_cell, "--out", out, "--seed", "7", "--quiet").returncode == 0
    assert json.loads((out / "plan.json").read_text())["seed"] == 7
    assert "! seed 7 -" in (out / "T_ROB1" / "Weld_T_ROB1.mod").read_text()


@pytest.mark.slow
def test_progress_on_stderr_and_quiet(tmp_path, small_cell):
    loud = run_weldop("plan", small_cell, "--out", tmp_path / "a")
    quiet = run_weldop("plan", small_cell, "--out", tmp_path / "b", "--quiet")
    assert loud.returncode == quiet.returncode == 0
    assert "reach" in loud.stderr and "done" in loud.stderr
    assert quiet.stderr == "" and quiet.stdout == ""


def test_every_written_motion_passes_the_whole_arm_check(sample_plan_dir, sample_cell, sample_robots):
    check_motions(sample_plan_dir, sample_cell, sample_robots)
    margin = sample_cell.process.clearance_margin
    for robot in sample_robots:
        for row in read_csv(sample_plan_dir / robot.task / "sequence.csv"):
            assert float(row["clearance_mm"]) >= margin * 1000 - 0.05 or row["kind"] in ("weld", "retract")


@pytest.mark.slow
def test_advanced_options_change_how_the_plan_is_made(tmp_path):
    """process.advanced.sequencing.exact_up_to: the small cell's robots (3 joints) are ordered
    exactly by default and by the cell's swarm when it is 0; both orders are optimal here."""
    from conftest import small_doc, write_cell
    from weldop.cell import load_cell
    from weldop.kinematics import load_robot
    from weldop.plan.pipeline import plan_cell

    made = {}
    for exact in (8, 0):
        doc = small_doc()
        doc["process"]["advanced"] = {"sequencing": {"exact_up_to": exact}}
        folder = tmp_path / str(exact)
        folder.mkdir()
        cell = load_cell(write_cell(folder, doc))
        said = []
        plan = plan_cell(cell, [load_robot(r) for r in cell.robots], progress=said.append)
        made[exact] = plan
        assert any(m.endswith("3 joints, " + ("exact" if exact else "gcpso-ls")) for m in said), said
    assert [r.joints for r in made[8].robots] == [r.joints for r in made[0].robots]


@pytest.mark.slow
def test_the_paper_time_model_plans_end_to_end(tmp_path):
    """time_model: paper: the sequencer and the assignment minimise the paper's objective; the
    plan is still timed jerk-limited, and its rows pass the same re-checks."""
    from conftest import small_doc, write_cell
    from weldop.cell import load_cell
    from weldop.kinematics import load_robot

    doc = small_doc()
    doc["process"]["time_model"] = "paper"
    path = write_cell(tmp_path, doc)
    out = tmp_path / "out"
    res = run_weldop("plan", path, "--out", out, "--quiet", "--no-report")
    assert res.returncode == 0, res.stderr
    cell = load_cell(path)
    robots = [load_robot(r) for r in cell.robots]
    check_rows(out, cell, robots)
    check_linkage(out, cell, robots)
    s = json.loads((out / "plan.json").read_text())
    assert s["timing_model"] == "ruckig" and s["plan"]["process"]["time_model"] == "paper"
    assert 0.0 < s["paper_makespan_s"] < s["makespan_s"]
