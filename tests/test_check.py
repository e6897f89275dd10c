"""`weldop check` on the sample cell and on a cell with a joint out of reach."""

import copy

import yaml

from conftest import SAMPLE_CELL, run_weldop, write_cell
from weldop.check import check_cell


def run_check(path):
    return run_weldop("check", path)  # the CLI's main in this process: the kernels and imports are the suite's


def test_sample_cell_every_joint_reachable_by_its_side(sample_cell, sample_robots):
    reports = check_cell(sample_cell, sample_robots)
    assert all(r.reachable for r in reports)
    by_id = {r.joint.id: r for r in reports}
    for jid in range(1, 19):  # robot 2's side
        assert any(p.reachable for p in by_id[jid].poses if p.task == "T_ROB2"), jid
    for jid in range(19, 32):  # robot 1's side
        assert any(p.reachable for p in by_id[jid].poses if p.task == "T_ROB1"), jid
    poses = {r.joint.pose for r in reports}
    assert poses == {1, -1, 0}
    # every weld point keeps the safety distance to the fixtures
    assert all(r.fixture_clearance >= sample_cell.process.safety_distance for r in reports)
    # pose-0 joints are checked in both tong poses, others in their own only
    assert all(len(r.poses) == (4 if r.joint.pose == 0 else 2) for r in reports)


def test_check_cli_exit_0_on_sample():
    res = run_check(SAMPLE_CELL)
    assert res.returncode == 0, res.stderr
    assert "all 31 joints reachable" in res.stdout
    assert "joint  10" in res.stdout and "confdata [" in res.stdout


def test_check_cli_exit_1_when_a_joint_is_out_of_reach(tmp_path):
    doc = copy.deepcopy(yaml.safe_load(SAMPLE_CELL.read_text()))
    doc["weld_joints"].append({"id": 99, "position_mm": [0, 0, 3000], "normal": [0, 0, 1], "pose": 1})
    doc["workpiece"]["joint_tolerance_mm"] = 3500  # let it load: this is about reach, not about lying on the part
    res = run_check(write_cell(tmp_path, doc))
    assert res.returncode == 1
    assert "UNREACHABLE by any robot in an allowed pose: 99" in res.stdout
