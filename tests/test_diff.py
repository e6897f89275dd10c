"""`weldop diff`: equal within tolerance, and the changes a cell edit makes."""

import shutil

import pytest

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


@pytest.mark.slow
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


@pytest.mark.slow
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


@pytest.mark.slow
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
            r["gun"].update(spotdata=f"spot{k + 1}", gundata=f"gun{k + 1}", spotdata_value="[{schedule},3500,1,1]",
                            gundata_value='["gun",0.05,0.05,0,1000,0,10,2]')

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


def _edit(path, old, new, count=1):
    text = path.read_text()
    assert old in text, old
    path.write_text(text.replace(old, new, count))


def _edit_csv(path, row, column, value):
    """Change one cell of a sequence.csv: ``row`` counts data rows from 0, or names the row's target."""
    import csv

    with path.open(newline="") as fh:
        rows = list(csv.reader(fh))
    col = rows[0].index(column)
    if isinstance(row, str):
        row = next(i for i, r in enumerate(rows[1:]) if r[rows[0].index("target")] == row)
    rows[row + 1][col] = value(rows[row + 1][col]) if callable(value) else value
    with path.open("w", newline="") as fh:
        csv.writer(fh, lineterminator="\n").writerows(rows)


def _edit_json(path, change):
    import json

    data = json.loads(path.read_text())
    change(data)
    path.write_text(json.dumps(data))


T1 = "T_ROB1/Weld_T_ROB1.mod"
T1_CSV = "T_ROB1/sequence.csv"
MUTATIONS = {  # name: (mutation of a copy of the golden output, what the diff must say)
    "weld target moved": (lambda d: _edit(d / T1, "pW027 := [[150.000,", "pW027 := [[155.000,"),
                          ["joint 27: target pW027 moved 5.000 mm (dx +5.000 dy +0.000 dz +0.000)"]),
    "confdata": (lambda d: _edit(d / T1, "pR027 := [[150.000,-350.000,75.000],[0.500000,-0.500000,0.500000,0.500000],"
                                 "[-1,-1,0,1]", "pR027 := [[150.000,-350.000,75.000],[0.500000,-0.500000,0.500000,"
                                 "0.500000],[-1,-1,0,0]"),
                 ["joint 27: target pR027 confdata [-1,-1,0,1] -> [-1,-1,0,0]"]),
    "wrist flip": (lambda d: (_edit_csv(d / T1_CSV, "pR028", "q4_deg", lambda v: f"{float(v) + 180:.4f}"),
                              _edit_csv(d / T1_CSV, "pR028", "q6_deg", lambda v: f"{float(v) - 180:.4f}")),
                   ["joint 28: wrist flip at pR028"]),
    "interlock added": (lambda d: (_edit(d / T1, "VAR syncident syncEnd;",
                                         "VAR syncident syncEnd;\n    VAR syncident syncI9;"),
                                   _edit(d / T1, "        MoveJ pA027,",
                                         "        WaitSyncTask \\InPos, syncI9, taskList;\n        MoveJ pA027,")),
                        ["interlock syncI9: added, waits before pA027", "syncident syncI9 added"]),
    "gun signal renamed": (lambda d: _edit(d / "EIO_weldop.cfg", '"doGun1Open"', '"doGun1Opens"'),
                           ['signal removed: EIO_weldop.cfg: -Name "doGun1Open"', "signal added"]),
    "csv emptied": (lambda d: (d / "T_ROB1/sequence.csv").write_text((d / "T_ROB1/sequence.csv").read_text()
                                                                    .splitlines()[0] + "\n"), ["rows"]),
    "csv nan": (lambda d: _edit_csv(d / "T_ROB2/sequence.csv", 3, "z_mm", "nan"), ["z_mm: 'nan' is not a number"]),
    "csv row moved": (lambda d: _edit_csv(d / "T_ROB2/sequence.csv", 3, "y_mm", lambda v: f"{float(v) + 5:.3f}"),
                      ["position moved 5.000 mm"]),
    "csv time": (lambda d: _edit_csv(d / "T_ROB2/sequence.csv", 3, "t_end_s", lambda v: f"{float(v) + 0.5:.3f}"),
                 ["t_end_s"]),
    "input hash": (lambda d: _edit_json(d / "plan.json", lambda j: j.update(input_sha256="0" * 64)), ["input_sha256"]),
    "robot clearance": (lambda d: _edit_json(d / "plan.json", lambda j: j.update(robot_clearance_mm=12.5)),
                        ["robot_clearance_mm: ", " -> 12.5"]),
    "error handler": (lambda d: _edit(d / T1, "            RETRY;", "            EXIT;"),
                      ["-main ERROR:   RETRY", "+main ERROR:   EXIT"]),
    "home check": (lambda d: _edit(d / T1, "CONST num homeTolerance := 2;", "CONST num homeTolerance := 20;"),
                   ["num homeTolerance: 2 -> 20"]),
}


@pytest.mark.parametrize("name", MUTATIONS)
def test_every_kind_of_change_is_reported(tmp_path, name):
    """Mutation tests on the golden output: each change shows up in the report."""
    from weldop.diff import diff_outputs, format_diff

    mutate, expected = MUTATIONS[name]
    changed = tmp_path / "changed"
    shutil.copytree(SAMPLE_OUTPUT, changed)
    mutate(changed)
    changes = diff_outputs(SAMPLE_OUTPUT, changed)
    text = format_diff(SAMPLE_OUTPUT, changed, changes)
    assert changes, name
    for want in expected:
        assert want in text, (name, want, text)


def test_full_prints_every_changed_statement(tmp_path):
    from weldop.diff import diff_outputs, format_diff

    changed = tmp_path / "changed"
    shutil.copytree(SAMPLE_OUTPUT, changed)
    _edit(changed / T1, "WeldSpot 0.5;", "WeldSpot 0.7;", count=-1)
    short = format_diff(SAMPLE_OUTPUT, changed, diff_outputs(SAMPLE_OUTPUT, changed))
    full = format_diff(SAMPLE_OUTPUT, changed, diff_outputs(SAMPLE_OUTPUT, changed, full=True))
    assert "(--full shows them)" in short and "--full" not in full
    assert full.count("+main: WeldSpot 0.7") == 13 and short.count("+main: WeldSpot 0.7") < 13


def test_an_output_of_an_older_weldop_differs_only_in_what_it_has(tmp_path):
    """An older output lacks the CSV's joint_label column and plan.json's any-timing clearance:
    nothing is reported for what only the newer one has."""
    import csv
    import json

    from weldop.diff import diff_outputs

    old = tmp_path / "old"
    shutil.copytree(SAMPLE_OUTPUT, old)
    for task in ("T_ROB1", "T_ROB2"):
        f = old / task / "sequence.csv"
        with f.open(newline="") as fh:
            rows = list(csv.reader(fh))
        assert rows[0][-1] == "joint_label"
        with f.open("w", newline="") as fh:
            csv.writer(fh, lineterminator="\n").writerows([r[:-1] for r in rows])
    summary = json.loads((old / "plan.json").read_text())
    summary.pop("robot_clearance_any_timing_mm")
    (old / "plan.json").write_text(json.dumps(summary))
    assert diff_outputs(old, SAMPLE_OUTPUT) == []
