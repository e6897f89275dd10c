"""`weldop plan` end to end on the sample cell: the output contract of DESIGN.md."""

import csv
import json

import numpy as np
import pytest

from conftest import SAMPLE_CELL, SAMPLE_OUTPUT, run_weldop, tree_bytes
from rapid_checker import check_module
from weldop.geometry import quat_to_matrix, rotation_error
from weldop.kinematics import confdata, fk_flange
from weldop.report import CSV_COLUMNS

SIGNALS = {"doGunClose": "signaldo", "doGunOpen": "signaldo"}
PLAN_KEYS = {"cell", "weldop_version", "seed", "makespan_s", "paper_makespan_s", "robots", "unreached"}
ROBOT_KEYS = {"task", "joints", "path_length_mm", "end_time_s", "paper_time_s", "weld_time_s", "waits_s",
              "base_frame", "wobj_uframe", "tool_tcp"}


def read_csv(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def frame(d):
    t = np.eye(4)
    t[:3, :3] = quat_to_matrix(d["quat_wxyz"])
    t[:3, 3] = np.array(d["xyz_mm"]) / 1000.0
    return t


def test_layout(sample_plan_dir):
    files = set(tree_bytes(sample_plan_dir))
    assert files == {
        "plan.json",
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
    for r in s["robots"]:
        assert r["end_time_s"] > r["weld_time_s"] and r["min_clearance_mm"] >= 0.0


def test_csv_rows_match_rapid_and_kinematics(sample_plan_dir, sample_cell, sample_robots):
    s = json.loads((sample_plan_dir / "plan.json").read_text())
    for r_sum, robot in zip(s["robots"], sample_robots):
        task = r_sum["task"]
        rows = read_csv(sample_plan_dir / task / "sequence.csv")
        with open(sample_plan_dir / task / "sequence.csv") as fh:
            assert fh.readline().strip().split(",")[: len(CSV_COLUMNS)] == CSV_COLUMNS
        mod = check_module((sample_plan_dir / task / f"Weld_{task}.mod").read_text(), SIGNALS)
        robtargets = {d.name: d.value for d in mod.data if d.type == "robtarget"}
        # program order: the targets of main's moves are the CSV's rows
        main = mod.routine("main")
        moved = [c.args[0].value.name for c in main.body if c.routine in ("MoveJ", "MoveL", "MoveAbsJ")]
        assert moved == ["jHome" if row["kind"] == "home" else row["target"] for row in rows]
        assert rows[0]["kind"] == rows[-1]["kind"] == "home"
        base, wobj, tcp = frame(r_sum["base_frame"]), frame(r_sum["wobj_uframe"]), frame(r_sum["tool_tcp"])
        last_end = 0.0
        weld_ids = []
        for i, row in enumerate(rows):
            assert int(row["step"]) == i
            assert row["kind"] in ("home", "approach", "weld", "retract", "via", "transition")
            assert (row["joint_id"] != "") == (row["kind"] in ("approach", "weld", "retract"))
            q = np.radians([float(row[f"q{k}_deg"]) for k in range(1, 7)])
            assert np.all(q >= robot.lower - 1e-6) and np.all(q <= robot.upper + 1e-6)
            conf = tuple(int(row[c]) for c in ("cf1", "cf4", "cf6", "cfx"))
            assert conf == confdata(robot, q)
            target = np.eye(4)
            target[:3, :3] = quat_to_matrix([float(row[c]) for c in ("qw", "qx", "qy", "qz")])
            target[:3, 3] = np.array([float(row[c]) for c in ("x_mm", "y_mm", "z_mm")]) / 1000.0
            # the contract's check: base_frame . FK(q) . tool_tcp = wobj_uframe . target
            lhs = base @ fk_flange(robot, q) @ tcp
            rhs = wobj @ target
            assert np.linalg.norm(lhs[:3, 3] - rhs[:3, 3]) < 1e-5, row["target"]
            assert rotation_error(lhs[:3, :3], rhs[:3, :3]) < 1e-5, row["target"]
            if row["kind"] != "home":
                rt = robtargets[row["target"]]
                assert [f"{v:.3f}" for v in rt[0]] == [row["x_mm"], row["y_mm"], row["z_mm"]]
                assert [f"{v:.6f}" for v in rt[1]] == [row["qw"], row["qx"], row["qy"], row["qz"]]
                assert tuple(int(v) for v in rt[2]) == conf
            t0, t1 = float(row["t_start_s"]), float(row["t_end_s"])
            assert last_end - 1e-9 <= t0 <= t1
            last_end = t1
            if row["kind"] == "weld":
                weld_ids.append(int(row["joint_id"]))
                assert t1 - t0 == pytest.approx(sample_cell.joint(int(row["joint_id"])).weld_time_s, abs=2e-3)
        assert weld_ids == r_sum["joints"]
        assert float(rows[-1]["t_end_s"]) == pytest.approx(r_sum["end_time_s"], abs=1e-3)


def test_rapid_shape(sample_plan_dir):
    text = (sample_plan_dir / "T_ROB2" / "Weld_T_ROB2.mod").read_text()
    lines = text.splitlines()
    assert lines[0] == "MODULE Weld_T_ROB2" and lines[-1] == "ENDMODULE"
    assert "%%%" not in text and "\t" not in text
    header = "\n".join(lines[1:6])
    assert "whitebody_dual_irb2400" in header and "seed 1" in header and "sha256" in header
    assert "weldop 0." in header
    for needed in ("ConfJ \\On;", "ConfL \\On;", 'PERS tasks taskList{2} := [["T_ROB1"],["T_ROB2"]];',
                   "VAR syncident syncStart;", "WaitSyncTask syncStart, taskList;", "WaitSyncTask syncEnd, taskList;",
                   "PERS tooldata tGun2 :=", "PERS wobjdata wobjPart :=", "CONST jointtarget jHome :=",
                   "MoveAbsJ jHome, vAir, fine, tGun2;", "SetDO doGunClose, 1;", "WaitTime weldTime;"):
        assert needed in text, needed
    assert all((len(ln) - len(ln.lstrip(" "))) % 4 == 0 for ln in lines)


def test_deterministic_and_golden(tmp_path, sample_plan_dir):
    import os

    # one process (WELDOP_JOBS=1) gives the same bytes as the two robots side by side
    again = tmp_path / "again"
    res = run_weldop("plan", SAMPLE_CELL, "--out", again, "--quiet", "--no-report", env={**os.environ, "WELDOP_JOBS": "1"})
    assert res.returncode == 0, res.stderr
    assert tree_bytes(again) == tree_bytes(sample_plan_dir)
    # the committed golden output: regenerate with
    #   weldop plan cells/whitebody_dual_irb2400/cell.yaml --out samples/whitebody_dual_irb2400 --force --no-report
    assert tree_bytes(sample_plan_dir) == tree_bytes(SAMPLE_OUTPUT)
    res = run_weldop("diff", SAMPLE_OUTPUT, sample_plan_dir)
    assert res.returncode == 0 and "no differences" in res.stdout


def test_seed_is_recorded(tmp_path, small_cell):
    out = tmp_path / "s7"
    assert run_weldop("plan", small_cell, "--out", out, "--seed", "7", "--quiet").returncode == 0
    assert json.loads((out / "plan.json").read_text())["seed"] == 7
    assert "! seed 7 -" in (out / "T_ROB1" / "Weld_T_ROB1.mod").read_text()


def test_progress_on_stderr_and_quiet(tmp_path, small_cell):
    loud = run_weldop("plan", small_cell, "--out", tmp_path / "a")
    quiet = run_weldop("plan", small_cell, "--out", tmp_path / "b", "--quiet")
    assert loud.returncode == quiet.returncode == 0
    assert "reach" in loud.stderr and "done" in loud.stderr
    assert quiet.stderr == "" and quiet.stdout == ""


def test_every_written_motion_passes_the_whole_arm_check(sample_plan_dir, sample_cell, sample_robots):
    from weldop.collision.arm import build_arm_collision
    from weldop.collision.motion import check_motion
    from weldop.kinematics import ik_all

    margin = sample_cell.process.clearance_margin
    for robot in sample_robots:
        ac = build_arm_collision(sample_cell, robot)
        rows = read_csv(sample_plan_dir / robot.task / "sequence.csv")
        qs = [np.radians([float(r[f"q{k}_deg"]) for k in range(1, 7)]) for r in rows]
        for i in range(1, len(rows)):
            kind = rows[i]["kind"]
            if kind in ("weld", "retract"):  # MoveL: follow the line, only the tip may come close
                a, b = rows[i - 1], rows[i]
                pa = np.array([float(a[c]) for c in ("x_mm", "y_mm", "z_mm")]) / 1000
                pb = np.array([float(b[c]) for c in ("x_mm", "y_mm", "z_mm")]) / 1000
                rot = quat_to_matrix([float(b[c]) for c in ("qw", "qx", "qy", "qz")])
                path, q = [qs[i - 1]], qs[i - 1]
                for t in np.linspace(0, 1, 11)[1:]:
                    pose = np.eye(4)
                    pose[:3, :3], pose[:3, 3] = rot, pa + t * (pb - pa)
                    q = min(ik_all(robot, sample_cell.workpiece.pose @ pose),
                            key=lambda s: np.abs(s.q - q).max()).q
                    path.append(q)
                res = check_motion(ac, path, margin, tip_contact_allowed=True)
            else:  # MoveJ / MoveAbsJ: joint interpolation
                res = check_motion(ac, [qs[i - 1], qs[i]], margin)
            assert res.ok, (robot.task, rows[i]["target"], res.worst)
            assert float(rows[i]["clearance_mm"]) >= margin * 1000 - 0.05 or kind in ("weld", "retract")
