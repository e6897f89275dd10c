"""`weldop diff`: equal within tolerance, and the changes a cell edit makes."""

import shutil

from conftest import SAMPLE_OUTPUT, run_weldop, small_doc, write_cell


def plan(tmp_path, name, mutate=None):
    doc = small_doc()
    if mutate:
        mutate(doc)
    sub = tmp_path / f"cell_{name}"
    sub.mkdir()
    out = tmp_path / name
    res = run_weldop("plan", write_cell(sub, doc), "--out", out, "--quiet")
    assert res.returncode == 0, res.stderr
    return out


def test_same_cell_no_differences(sample_plan_dir):
    res = run_weldop("diff", SAMPLE_OUTPUT, sample_plan_dir)
    assert res.returncode == 0, res.stdout
    assert "no differences within tolerance" in res.stdout


def test_moved_joint_and_speed_change_reported(tmp_path):
    a = plan(tmp_path, "a")

    def edit(d):
        j = next(j for j in d["weld_joints"] if j["id"] == 20)
        j["position_mm"][0] += 5.0
        d["process"]["tcp_speed_mm_s"] = 1500

    b = plan(tmp_path, "b", edit)
    res = run_weldop("diff", a, b)
    assert res.returncode == 1
    out = res.stdout
    assert "T_ROB1:" in out
    assert "target pW020 moved 5.000 mm" in out and "target pA020 moved 5.000 mm" in out
    assert "speeddata vAir: [2000,500,5000,1000] -> [1500,500,5000,1000]" in out
    assert "makespan_s" in out
    # a tolerance larger than the move hides it
    res = run_weldop("diff", a, b, "--tol-mm", "6")
    assert "pW020 moved" not in res.stdout and res.returncode == 1  # the speed change remains


def test_order_confdata_and_tool_changes(tmp_path):
    a = plan(tmp_path, "a")

    def edit(d):
        d["robots"][0]["tool"]["tcp"] = {"xyz_mm": [0, 0, 260]}
        d["weld_joints"] = [j for j in d["weld_joints"] if j["id"] != 19]

    b = plan(tmp_path, "b", edit)
    res = run_weldop("diff", a, b)
    assert res.returncode == 1
    assert "weld order:" in res.stdout and "joints lost: 19" in res.stdout
    removed = next(ln for ln in res.stdout.splitlines() if "targets removed:" in ln).split(":")[1].split()
    assert {"pA019", "pR019", "pW019"} <= set(removed)
    assert "tooldata tGun1: frame moved 10.000 mm" in res.stdout
    assert "tool_tcp moved 10.000 mm" in res.stdout


def test_hand_edited_module(tmp_path):
    b = tmp_path / "b"
    shutil.copytree(SAMPLE_OUTPUT, b)
    mod = b / "T_ROB2" / "Weld_T_ROB2.mod"
    text = mod.read_text()
    first = next(ln for ln in text.splitlines() if "CONST robtarget pW" in ln)
    name = first.split()[2]
    conf_start = first.index("],[", first.index("],[") + 3)
    edited = first[: conf_start + 3] + "9," + first[first.index(",", conf_start + 3) + 1:]
    mod.write_text(text.replace(first, edited))
    res = run_weldop("diff", SAMPLE_OUTPUT, b)
    assert res.returncode == 1 and f"target {name} confdata" in res.stdout and "-> [9," in res.stdout


def test_bad_input(tmp_path):
    res = run_weldop("diff", SAMPLE_OUTPUT, tmp_path / "missing")
    assert res.returncode == 2 and "plan.json" in res.stderr and "Traceback" not in res.stderr
    b = tmp_path / "b"
    shutil.copytree(SAMPLE_OUTPUT, b)
    (b / "T_ROB1" / "Weld_T_ROB1.mod").write_text("MODULE broken\n    PROC main(\nENDMODULE\n")
    res = run_weldop("diff", SAMPLE_OUTPUT, b)
    assert res.returncode == 2 and "Weld_T_ROB1.mod" in res.stderr and "line" in res.stderr


def test_gun_signal_rename_and_weld_routine_switch_are_reported(tmp_path):
    a = plan(tmp_path, "a")

    def rename(d):
        d["robots"][0]["gun"]["close_output"] = "doGunA_Close"

    b = plan(tmp_path, "b", rename)
    res = run_weldop("diff", a, b)
    assert res.returncode == 1
    assert "SetDO doGunA_Close, 1" in res.stdout and 'signal added: EIO_weldop.cfg: -Name "doGunA_Close"' in res.stdout

    def spot(d):
        d["process"]["weld_routine"] = "spotware"
        for k, r in enumerate(d["robots"]):
            r["gun"].update(spotdata=f"spot{k + 1}", gundata=f"gun{k + 1}")

    c = plan(tmp_path, "c", spot)
    res = run_weldop("diff", a, c)
    assert res.returncode == 1 and "SpotL" in res.stdout and "WeldSpot" in res.stdout


def test_malformed_outputs_end_in_one_line_not_a_traceback(tmp_path, sample_plan_dir):
    cases = {
        "extra_field": lambda d: (d / "T_ROB1" / "Weld_T_ROB1.mod").write_text(_extra_field(
            (d / "T_ROB1" / "Weld_T_ROB1.mod").read_text())),
        "nested": lambda d: (d / "T_ROB1" / "Weld_T_ROB1.mod").write_text(
            "MODULE X\n    CONST num a := " + "[" * 5000 + "1" + "]" * 5000 + ";\nENDMODULE\n"),
        "folder_module": lambda d: (d / "T_ROB1" / "Extra.mod").mkdir(),
        "latin1_csv": lambda d: (d / "T_ROB1" / "sequence.csv").write_bytes(b"step,target\n0,\xff\xfe\n"),
        "missing_columns": lambda d: (d / "T_ROB1" / "sequence.csv").write_text("step,kind\n0,home\n"),
    }
    for name, mutate in cases.items():
        bad = tmp_path / name
        shutil.copytree(sample_plan_dir, bad)
        mutate(bad)
        res = run_weldop("diff", sample_plan_dir, bad)
        assert res.returncode in ((0, 1, 2) if name == "folder_module" else (1, 2)), (name, res.stdout, res.stderr)
        assert "Traceback" not in res.stderr, (name, res.stderr)
        assert len(res.stderr.strip().splitlines()) <= 1, (name, res.stderr)
    res = run_weldop("diff", sample_plan_dir, sample_plan_dir, "--tol-mm", "nan")
    assert res.returncode == 2 and "finite" in res.stderr


def _extra_field(text):
    """The first robtarget with a fifth field."""
    a = text.index("CONST robtarget")
    b = text.index("];", a)
    return text[:b] + ",[1]" + text[b:]
