"""Weld routine variants, cell text in the programs, and post-processor selection from the cell."""

import copy

import pytest

from conftest import BASE, run_weldop, small_doc, write_cell
from output_checks import calls
from rapid_checker import check_module


def plan_variant(tmp_path, mutate):
    doc = small_doc()
    mutate(doc)
    cell = write_cell(tmp_path, doc)
    out = tmp_path / "out"
    res = run_weldop("plan", cell, "--out", out, "--quiet")
    assert res.returncode == 0, res.stderr
    return out


@pytest.mark.slow
def test_default_gun_signals_are_each_robots_own(tmp_path):
    def no_gun(d):
        for r in d["robots"]:
            r.pop("gun", None)

    out = plan_variant(tmp_path, no_gun)
    eio = (out / "EIO_weldop.cfg").read_text()
    for task in ("T_ROB1", "T_ROB2"):
        text = (out / task / f"Weld_{task}.mod").read_text()
        check_module(text, {f"doGunClose_{task}": "signaldo", f"doGunOpen_{task}": "signaldo"})
        assert f"SetDO doGunClose_{task}, 1;" in text and f'-Name "doGunClose_{task}" -SignalType "DO"' in eio
        other = "T_ROB2" if task == "T_ROB1" else "T_ROB1"
        assert other not in text.split("PROC WeldSpot")[1]


@pytest.mark.slow
def test_gun_feedback_inputs_are_waited_for(tmp_path):
    def feedback(d):
        d["robots"][0]["gun"].update(closed_input="diGun1Closed", opened_input="diGun1Opened", feedback_time_s=1.5)

    out = plan_variant(tmp_path, feedback)
    text = (out / "T_ROB1" / "Weld_T_ROB1.mod").read_text()
    check_module(text, {"doGun1Close": "signaldo", "doGun1Open": "signaldo", "diGun1Closed": "signaldi",
                        "diGun1Opened": "signaldi"})
    weld = text.split("PROC WeldSpot")[1]
    assert weld.index("SetDO doGun1Close, 1;") < weld.index("WaitDI diGun1Closed, 1 \\MaxTime:=1.5;") \
        < weld.index("WaitTime weldTime;")  # the weld time starts once the gun is closed
    assert '-Name "diGun1Closed" -SignalType "DI"' in (out / "EIO_weldop.cfg").read_text()


@pytest.mark.slow
def test_spotware_uses_spotl_with_declared_data_per_weld_schedule(tmp_path):
    def spot(d):
        d["process"]["weld_routine"] = "spotware"
        for k, r in enumerate(d["robots"]):
            r["gun"].update(spotdata=f"spot{k + 1}", gundata=f"gun{k + 1}", spotdata_value="[{schedule},3500,1.5,0.2]",
                            gundata_value='["gun",0.05,0.05,0,1000,0,10,2]')
        for j in d["weld_joints"]:
            if j["id"] % 3 == 0:
                j["weld_time_s"] = 0.8

    out = plan_variant(tmp_path, spot)
    for k, task in enumerate(("T_ROB1", "T_ROB2")):
        text = (out / task / f"Weld_{task}.mod").read_text()
        mod = check_module(text, {})  # SpotWare's data are declared in the task itself
        names = [c.routine for c in calls(mod.routine("main"))]
        assert "SpotL" in names and "WeldSpot" not in names and mod.routine("WeldSpot") is None
        declared = {d.name: d for d in mod.data}
        assert declared[f"gun{k + 1}"].type == "gundata" and declared[f"gun{k + 1}"].task
        # schedule 1 is 0.5 s, 2 is 0.8 s, in every task; each weld uses its joint's
        for c in calls(mod.routine("main")):
            if c.routine == "SpotL":
                joint = int(c.args[0].value.name[2:])
                schedule = 2 if joint % 3 == 0 else 1
                assert c.args[2].value.name == f"spot{k + 1}_{schedule}"
                assert declared[f"spot{k + 1}_{schedule}"].value[0] == schedule
        assert "1: 0.5 s, 2: 0.8 s" in text


def test_spotware_needs_the_data_values(tmp_path):
    doc = copy.deepcopy(BASE)
    doc["process"]["weld_routine"] = "spotware"
    for k, r in enumerate(doc["robots"]):
        r["gun"].update(spotdata=f"spot{k + 1}", gundata=f"gun{k + 1}", spotdata_value="[1,1,1,1]",
                        gundata_value="[1]")
    res = run_weldop("plan", write_cell(tmp_path, doc), "--out", tmp_path / "o")
    assert res.returncode == 2 and "robots[0].gun.spotdata_value" in res.stderr and "{schedule}" in res.stderr
    for r in doc["robots"]:
        r["gun"]["spotdata_value"] = "[{schedule},1,1,1]"
    doc["robots"][1]["gun"]["gundata_value"] = "[1,2]; Stop"
    res = run_weldop("plan", write_cell(tmp_path, doc), "--out", tmp_path / "o")
    assert res.returncode == 2 and "robots[1].gun.gundata_value" in res.stderr and "Traceback" not in res.stderr
    assert len([ln for ln in res.stderr.splitlines() if ln.startswith("weldop:")]) == 1


@pytest.mark.slow
def test_cell_free_text_never_lands_in_code(tmp_path):
    out = plan_variant(tmp_path, lambda d: d.update(name='body "A"\nENDMODULE\r\x07 ü'))
    text = (out / "T_ROB1" / "Weld_T_ROB1.mod").read_text(encoding="latin-1")
    mod = check_module(text, {"doGun1Close": "signaldo", "doGun1Open": "signaldo"})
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
    doc["workpiece"]["joint_tolerance_mm"] = 3500  # it loads: the planner refuses it for its reach
    res = run_weldop("plan", write_cell(tmp_path, doc), "--out", tmp_path / "o")
    assert res.returncode == 2 and "77" in res.stderr and "weld_joints[31]" in res.stderr and "reach" in res.stderr
    assert "Traceback" not in res.stderr and not (tmp_path / "o").exists()
