"""Weld routine variants, cell text in the programs, and post-processor selection from the cell."""

import copy

from conftest import BASE, run_weldop, small_doc, write_cell
from rapid_checker import check_module


def plan_variant(tmp_path, mutate):
    doc = small_doc()
    mutate(doc)
    cell = write_cell(tmp_path, doc)
    out = tmp_path / "out"
    res = run_weldop("plan", cell, "--out", out, "--quiet")
    assert res.returncode == 0, res.stderr
    return out


def test_generic_without_io_only_waits(tmp_path):
    out = plan_variant(tmp_path, lambda d: d["process"].pop("io"))
    text = (out / "T_ROB1" / "Weld_T_ROB1.mod").read_text()
    check_module(text)  # no external signals needed
    assert "SetDO" not in text and "WaitTime weldTime;" in text and "no tong outputs configured" in text


def test_spotware_uses_spotl(tmp_path):
    def spot(d):
        d["process"]["weld_routine"] = "spotware"
        d["process"]["io"] = {"spotdata": "spot1", "gundata": "gun1"}

    out = plan_variant(tmp_path, spot)
    for task in ("T_ROB1", "T_ROB2"):
        text = (out / task / f"Weld_{task}.mod").read_text()
        mod = check_module(text, {"spot1": "spotdata", "gun1": "gundata"})
        calls = [c.routine for c in mod.routine("main").body]
        assert "SpotL" in calls and "WeldSpot" not in calls and mod.routine("WeldSpot") is None
        assert "SpotL pW0" in text and "spot1, gun1" in text


def test_cell_free_text_never_lands_in_code(tmp_path):
    out = plan_variant(tmp_path, lambda d: d.update(name='body "A"\nENDMODULE\r\x07 ü'))
    text = (out / "T_ROB1" / "Weld_T_ROB1.mod").read_text(encoding="latin-1")
    mod = check_module(text, {"doGunClose": "signaldo", "doGunOpen": "signaldo"})
    assert mod.name == "Weld_T_ROB1"
    header = text.splitlines()[1]
    assert header.startswith("    ! weldop") and 'body "A"?ENDMODULE' in header
    assert all(32 <= ord(c) < 127 for c in text.replace("\n", ""))


def test_identifier_names_from_cell_are_checked(tmp_path):
    doc = copy.deepcopy(BASE)
    doc["robots"][0]["tool"]["name"] = "tool0"
    res = run_weldop("plan", write_cell(tmp_path, doc), "--out", tmp_path / "o")
    assert res.returncode == 2 and "robots[0].tool.name" in res.stderr and "predefined" in res.stderr
    doc = copy.deepcopy(BASE)
    doc["robots"][1]["tool"]["name"] = "tGun1"
    res = run_weldop("plan", write_cell(tmp_path, doc), "--out", tmp_path / "o")
    assert res.returncode == 2 and "robots[1].tool.name" in res.stderr and "unique" in res.stderr


def test_unreachable_joint_fails_the_plan(tmp_path):
    doc = copy.deepcopy(BASE)
    doc["weld_joints"].append({"id": 77, "position_mm": [0, 0, 3000], "normal": [0, 0, 1], "pose": 1})
    res = run_weldop("plan", write_cell(tmp_path, doc), "--out", tmp_path / "o")
    assert res.returncode == 2 and "77" in res.stderr and "weld_joints[31]" in res.stderr
    assert "Traceback" not in res.stderr and not (tmp_path / "o").exists()
