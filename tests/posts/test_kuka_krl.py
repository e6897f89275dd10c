"""The KUKA KRL post on the sample's plan: the programs pass the grammar-level check
(tests/krl_checker.py), every E6POS is where a KUKA-convention forward kinematics
(written here from KUKA's axis definitions and the URDF's link lengths, not from the
post's mapping) puts the TCP for the planned joint solution, with the Status and Turn
that kinematics gives, and the interlock handshake is safe and deadlock-free over
every interleaving of the two controllers."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from conftest import IRB2400_URDF, SAMPLE_CELL, run_weldop
from krl_checker import KrlError, check_program
from postprocessors import kuka_krl
from weldop.report import plan_from_json


@pytest.fixture(scope="module")
def krl_dir(sample_plan_dir, tmp_path_factory):
    plan = plan_from_json(json.loads((sample_plan_dir / "plan.json").read_text()))
    out = tmp_path_factory.mktemp("krl")
    kuka_krl.write(plan, out)
    return plan, out


def src_of(out: Path, task: str) -> Path:
    return out / task / f"{kuka_krl.program_name(task)}.src"


def rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


def ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1.0, 0], [-s, 0, c]])


def rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])


def pose_of(fields) -> np.ndarray:
    """A KRL FRAME/E6POS as a 4x4 pose (m): Rz(A) Ry(B) Rx(C)."""
    t = np.eye(4)
    t[:3, :3] = rz(math.radians(fields["A"])) @ ry(math.radians(fields["B"])) @ rx(math.radians(fields["C"]))
    t[:3, 3] = [fields["X"] / 1000.0, fields["Y"] / 1000.0, fields["Z"] / 1000.0]
    return t


def arm_lengths(path=IRB2400_URDF):
    """Shoulder, elbow, wrist and flange of the URDF at its zero (m, yourdfpy)."""
    import yourdfpy

    urdf = yourdfpy.URDF.load(str(path))
    p = {f: urdf.get_transform(f, "base_link")[:3, 3] for f in ("link_2", "link_3", "link_5", "tool0")}
    return dict(a1=p["link_2"][0], c1=p["link_2"][2], c2=p["link_3"][2] - p["link_2"][2],
                d4=p["link_5"][0] - p["link_3"][0], c3=p["link_5"][2] - p["link_3"][2],
                d6=p["tool0"][0] - p["link_5"][0])


def kuka_fk(axes_deg, g):
    """KUKA's flange frame (x out of the flange) in $ROBROOT, and the wrist root point.
    KUKA: A1 turns clockwise seen from above; A2 = 0 has the lower arm horizontal
    forward, -90 vertical; A3 = 0 has the upper arm in line with the lower arm, so
    A2 = -90, A3 = 90 holds it horizontal; A4 and A6 turn clockwise looking out of the
    flange, A5 about the wrist's y."""
    a = [math.radians(v) for v in axes_deg]
    r1 = rz(-a[0])
    shoulder = r1 @ np.array([g["a1"], 0.0, g["c1"]])
    elbow = shoulder + g["c2"] * (r1 @ ry(a[1]) @ np.array([1.0, 0, 0]))
    upper = r1 @ ry(a[1] + a[2])
    wrist = elbow + upper @ np.array([g["d4"], 0.0, g["c3"]])
    rot = upper @ rx(-a[3]) @ ry(a[4]) @ rx(-a[5])
    t = np.eye(4)
    t[:3, :3], t[:3, 3] = rot, wrist + rot @ np.array([g["d6"], 0.0, 0.0])
    return t, wrist


def kuka_status_turn(axes_deg, g):
    _, wrist = kuka_fk(axes_deg, g)
    overhead = (rz(-math.radians(axes_deg[0])).T @ wrist)[0] < 0.0
    phi = math.degrees(math.atan2(g["c3"], g["d4"]))  # A3 with the wrist root in line with A2 and A3
    status = int(overhead) | int(axes_deg[2] >= phi) << 1 | int(round(axes_deg[4], 6) < 0.0) << 2
    return status, sum(1 << k for k, v in enumerate(axes_deg) if round(v, 6) < 0.0)  # as written: 6 decimals


@pytest.mark.parametrize("task", ["T_ROB1", "T_ROB2"])
def test_programs_pass_the_krl_check(krl_dir, task):
    plan, out = krl_dir
    prog = check_program(src_of(out, task))
    rp = next(r for r in plan.robots if r.task == task)
    targets = [s.target for s in rp.steps if s.kind != "home"]
    assert [m[1] for m in prog.motions if m[1] != "XHOME_W"] == targets
    welds = [s for s in rp.steps if s.kind == "weld"]
    assert [c for c in prog.calls if c[0] == "WELD_SPOT"] == [("WELD_SPOT", f"{s.weld_time:.3f}") for s in welds]
    assert prog.signals["SYNC_OUT"] == ("$OUT", 9, 16) and prog.signals["GUN_CLOSE"] == ("$OUT", 1, 1)


def test_the_check_finds_broken_programs(krl_dir, tmp_path):
    """The checker itself: an undeclared point, a missing ENDIF, a long name, and a
    signal declared in the main program (its own) but used in a subprogram are found."""
    _, out = krl_dir
    src = src_of(out, "T_ROB1")
    dat = src.with_suffix(".dat")
    signal = next(ln for ln in dat.read_bytes().decode("latin-1").split("\r\n") if ln.startswith("SIGNAL GUN_CLOSE"))
    cases = [({src: ("PTP pA028", "PTP pA999")}, "pA999 is not declared"),
             ({src: ("  ENDIF\r\n", "")}, "END with IF of line"),
             ({src: ("DECL BOOL AT_HOME", "DECL BOOL AT_HOME_AND_A_NAME_TOO_LONG")}, "not a KRL name"),
             ({dat: (signal + "\r\n", ""), src: ("  DECL INT AXIS_NR\r\n", f"  DECL INT AXIS_NR\r\n  {signal}\r\n")},
              "GUN_CLOSE is not declared")]
    for edits, message in cases:
        for path in (src, dat):
            text = path.read_bytes().decode("latin-1")
            if path in edits:
                old, new = edits[path]
                assert old in text, old
                text = text.replace(old, new, 1)
            (tmp_path / path.name).write_bytes(text.encode("latin-1"))
        with pytest.raises(KrlError, match=message):
            check_program(tmp_path / src.name)


@pytest.mark.parametrize("task", ["T_ROB1", "T_ROB2"])
def test_every_point_is_the_planned_pose_by_kuka_kinematics(krl_dir, task):
    plan, out = krl_dir
    g = arm_lengths()
    prog = check_program(src_of(out, task))
    rp = next(r for r in plan.robots if r.task == task)
    base, tool = pose_of(prog.points["BASE_W"][1]), pose_of(prog.points["TOOL_W"][1])
    assert np.allclose(base, plan.wobj, atol=1e-6)
    checked = 0
    for step in rp.steps:
        axes = kuka_krl.kuka_axes(step.q)
        tcp = np.linalg.inv(base) @ rp.base @ kuka_fk(axes, g)[0] @ tool
        assert np.allclose(tcp[:3, 3], step.pose[:3, 3], atol=1e-6), step.target  # Pinocchio's (the plan's) pose
        assert np.allclose(tcp[:3, :3], step.pose[:3, :3], atol=1e-6), step.target
        if step.kind == "home":
            home = prog.points["XHOME_W"][1]
            assert np.allclose([home[f"A{k}"] for k in range(1, 7)], axes, atol=1e-6)
            continue
        kind, fields = prog.points[step.target]
        written = pose_of(fields)
        assert np.abs(written[:3, 3] - tcp[:3, 3]).max() < 1e-6, step.target  # 4 decimals of mm
        assert np.abs(written[:3, :3] - tcp[:3, :3]).max() < 1e-6, step.target
        assert (fields["S"], fields["T"]) == kuka_status_turn(axes, g), step.target
        checked += 1
    assert checked == len([s for s in rp.steps if s.kind != "home"])


def test_kuka_home_is_the_candle_pose():
    """KUKA's {0, -90, 90, 0, 0, 0} is the ABB model's zero (lower arm up, upper arm
    forward), with KUKA's flange frame x forward and z up."""
    g = arm_lengths()
    flange, _ = kuka_fk(kuka_krl.kuka_axes(np.zeros(6)), g)
    assert np.allclose(kuka_krl.kuka_axes(np.zeros(6)), [0, -90, 90, 0, 0, 0])
    assert np.allclose(flange[:3, :3], np.eye(3), atol=1e-12)
    assert np.allclose(flange[:3, 3], [g["a1"] + g["d4"] + g["d6"], 0, g["c1"] + g["c2"] + g["c3"]], atol=1e-12)


def handshake_is_safe(last: int, cycles: int = 2, frozen: int | None = None) -> bool:
    """Model check of MEET: two controllers, each showing the rendezvous number it has
    reached and waiting for the partner's to be the same or the next (1 after ``last``),
    and before showing the start waiting for the partner not to show 2; over every
    interleaving, nobody passes rendezvous k of cycle c before the partner has reached
    it, and nobody waits forever. ``frozen``: the partner's program was cancelled and it
    shows that number, standing still: the robot starting again must not pass the start."""
    nxt = lambda k: 1 if k == last else k + 1  # noqa: E731
    # per robot: index into its sequence of (cycle, k) and phase 0 = about to show, 1 = waiting
    start = ((0, 0), (0, 0), (0, 0 if frozen is None else frozen))  # (index, phase) per robot, shown numbers
    seq = [(c, k) for c in range(cycles) for k in range(1, last + 1)]
    seen, todo = {start}, [start]
    while todo:
        (i0, p0), (i1, p1), shown = todo.pop()
        robots = [(i0, p0), (i1, p1)]
        moves = []
        for r in (0, 1) if frozen is None else (0,):
            i, p = robots[r]
            if i == len(seq):
                continue
            if p == 0:
                if seq[i][1] == 1 and shown[1 - r] == 2:
                    continue  # WAIT FOR SYNC_IN <> 2 before showing the start
                new_shown = list(shown)
                new_shown[r] = seq[i][1]
                moves.append((r, (i, 1), tuple(new_shown)))
            elif shown[1 - r] in (seq[i][1], nxt(seq[i][1])):
                partner = robots[1 - r]
                if partner[0] < i or (partner[0] == i and partner[1] == 0):  # the partner has not reached it
                    return False
                moves.append((r, (i + 1, 0), shown))
        if not moves and not (i0 == i1 == len(seq)) and frozen is None:
            return False  # a deadlock
        for r, state, new_shown in moves:
            robots2 = list(robots)
            robots2[r] = state
            nxt_state = (robots2[0], robots2[1], new_shown)
            if nxt_state not in seen:
                seen.add(nxt_state)
                todo.append(nxt_state)
    return True


@pytest.mark.parametrize("last", [3, 4, 6])
def test_the_interlock_handshake_holds_at_any_timing(krl_dir, last):
    assert handshake_is_safe(last, cycles=3)
    plan, out = krl_dir
    meets = []
    for rp in plan.robots:
        prog = check_program(src_of(out, rp.task))
        assert prog.ints["SYNC_LAST"] >= kuka_krl.MIN_RENDEZVOUS
        meets.append([int(arg) for name, arg in prog.calls if name == "MEET"])
        assert meets[-1] == list(range(1, prog.ints["SYNC_LAST"] + 1))  # every number once, in order
    assert meets[0] == meets[1]
    text = src_of(out, "T_ROB1").read_bytes().decode("latin-1")
    assert "WAIT FOR (SYNC_IN == NR) OR (SYNC_IN == NEXT_NR)" in text and "NEXT_NR = 1" in text


def test_a_number_left_from_an_unfinished_cycle_does_not_let_a_robot_start(krl_dir):
    """The partner's program was cancelled in stretch 2 (it still shows 2): the robot that
    starts again waits before the start instead of passing it (with 2 accepted there it
    would run stretch 1 beside the partner's stretch 2, a pair never checked); once the
    partner's program starts again (showing 0, then 1) both go on."""
    plan, out = krl_dir
    text = src_of(out, "T_ROB1").read_bytes().decode("latin-1")
    body = [ln.split(";")[0].strip() for ln in text.split("\r\n")]
    assert body.index("WAIT FOR SYNC_IN <> 2") + 1 == body.index("MEET(1)")
    assert body.index("IF SYNC_OUT <> SYNC_LAST THEN") + 1 == body.index("SYNC_OUT = 0")
    assert body.index("SYNC_OUT = 0") < body.index("WAIT FOR SYNC_IN <> 2")
    for stale in (2, 3, 5):
        assert handshake_is_safe(6, frozen=stale)
    import inspect  # without the wait before the start, the stale 2 would let it pass

    source = inspect.getsource(handshake_is_safe).replace("shown[1 - r] == 2", "False")
    namespace: dict = {}
    exec(compile(source, "variant", "exec"), namespace)
    assert not namespace["handshake_is_safe"](6, frozen=2)


def test_two_rendezvous_a_cycle_would_not_hold():
    """Why a cycle meets at least three times: with two numbers, the partner's previous
    number is also its next, and a robot could pass the start while the partner still
    waits at the end of the cycle before."""
    assert not handshake_is_safe(2, cycles=2)


def test_a_wait_for_the_same_number_only_would_deadlock():
    """The model check can fail: accepting only the same number misses a partner that
    already moved on to the next rendezvous."""
    import inspect

    source = inspect.getsource(handshake_is_safe).replace("(seq[i][1], nxt(seq[i][1]))", "(seq[i][1],)")
    namespace: dict = {}
    exec(compile(source, "variant", "exec"), namespace)
    assert not namespace["handshake_is_safe"](3, cycles=2)


@pytest.mark.slow
def test_cli_writes_krl_with_the_postprocessor_option(tmp_path):
    out = tmp_path / "out"
    res = run_weldop("plan", SAMPLE_CELL, "--out", out, "--quiet", "--no-report", "--postprocessor", "kuka_krl")
    assert res.returncode == 0, res.stderr
    assert sorted(p.name for p in (out / "T_ROB1").iterdir()) == ["sequence.csv", "weld_t_rob1.dat",
                                                                    "weld_t_rob1.src"]
    assert json.loads((out / "plan.json").read_text())["postprocessor"] == "kuka_krl"
    check_program(src_of(out, "T_ROB2"))


def test_hand_built_plan_interlocks_cycle_signals_and_io_numbers(tmp_path):
    """Without planning: an interlock before T_ROB1's approach meets T_ROB2's at its end,
    both as rendezvous 2 of 3; the first robot runs the cycle handshake; the cell's
    process.krl_io numbers are the signals'."""
    import dataclasses

    from test_abb_rapid import hand_plan

    plan = hand_plan()
    plan = dataclasses.replace(plan, process=dataclasses.replace(plan.process, krl_io={"close_output": 33,
                                                                                         "sync_input": 101}))
    kuka_krl.write(plan, tmp_path)
    first, second = (check_program(src_of(tmp_path, t)) for t in ("T_ROB1", "T_ROB2"))
    for prog in (first, second):
        assert [int(a) for n, a in prog.calls if n == "MEET"] == [1, 2, 3] and prog.ints["SYNC_LAST"] == 3
        assert prog.signals["GUN_CLOSE"] == ("$OUT", 33, 33) and prog.signals["SYNC_IN"] == ("$IN", 101, 108)
        assert prog.signals["GUN_CLOSED"] == ("$IN", 1, 1)
    assert first.lines.index("MEET(2)") < first.lines.index("PTP pA012")
    assert second.lines.index("MEET(2)") > second.lines.index("LIN pR007 C_DIS")
    assert {"PART_PRESENT", "CYCLE_START", "CYCLE_DONE"} <= set(first.signals)
    assert not {"PART_PRESENT", "CYCLE_START", "CYCLE_DONE"} & set(second.signals)
    assert first.lines.index("WAIT FOR CYCLE_START") < first.lines.index("MEET(1)")
    assert first.lines[-1] == "CYCLE_DONE = TRUE"


def test_weldop_diff_reads_krl_output(krl_dir, sample_plan_dir, tmp_path):
    """The same KRL output is equal; a point moved 2 mm in the data list, another Status,
    an interlock moved and a changed statement are each reported."""
    import shutil

    plan, out = krl_dir
    base = tmp_path / "old"
    shutil.copytree(out, base)
    shutil.copy(sample_plan_dir / "plan.json", base / "plan.json")
    for rp in plan.robots:
        shutil.copy(sample_plan_dir / rp.task / "sequence.csv", base / rp.task / "sequence.csv")
    assert run_weldop("diff", base, base).returncode == 0
    dat = base / "T_ROB1" / "weld_t_rob1.dat"
    src = base / "T_ROB1" / "weld_t_rob1.src"
    text = dat.read_bytes().decode("latin-1")
    line = next(ln for ln in text.split("\r\n") if ln.startswith("DECL E6POS pW027="))
    x = float(line.split("X ")[1].split(",")[0])
    meet = "  MEET(1) ; rendezvous START\r\n"
    after = src.read_bytes().decode("latin-1").split(meet)[1].split("\r\n")
    k = next(i for i, ln in enumerate(after) if not ln.strip().startswith(";"))
    first = "\r\n".join(after[:k + 1])  # up to the first statement after the rendezvous
    cases = [(dat, line, line.replace(f"X {x:.4f}", f"X {x + 2.0:.4f}"), "target pW027 moved 2.000 mm (dx +2.000"),
             (dat, line, line.replace(",S 6,", ",S 2,"), "target pW027 confdata [6,50] -> [2,50]"),
             (src, meet + first, first + "\r\n" + meet[:-2], "program flow: 2 statement lines differ"),
             (src, "WELD_SPOT(0.500)", "WELD_SPOT(0.600)", "WELD_SPOT(0.600)")]
    for path, old, new, expected in cases:
        new_dir = tmp_path / "new"
        shutil.rmtree(new_dir, ignore_errors=True)
        shutil.copytree(base, new_dir)
        target = new_dir / path.relative_to(base)
        content = target.read_bytes().decode("latin-1")
        assert old in content, old
        target.write_bytes(content.replace(old, new, 1).encode("latin-1"))
        res = run_weldop("diff", base, new_dir)
        assert res.returncode == 1 and expected in res.stdout, (expected, res.stdout)


def test_krl_io_numbers_that_overlap_are_refused(tmp_path):
    """The rendezvous number's eight outputs over a gun output: refused at load naming
    both, and by the post for a Plan built by hand."""
    import copy
    import dataclasses

    import yaml

    from conftest import BASE, write_cell
    from test_abb_rapid import hand_plan
    from weldop.cell import load_cell
    from weldop.errors import InputError

    doc = copy.deepcopy(BASE)
    doc["process"]["krl_io"] = {"sync_output": 1}
    with pytest.raises(InputError) as exc:
        load_cell(write_cell(tmp_path, text=yaml.safe_dump({**doc, "robots": [
            {**r, "urdf": str(IRB2400_URDF)} for r in doc["robots"]]}, sort_keys=False)))
    assert exc.value.key == "process.krl_io.sync_output" and "overlaps close_output (1..1" in exc.value.expected
    doc["process"]["krl_io"] = {"sync_input": 100, "part_present_input": 107}
    with pytest.raises(InputError, match="part_present_input 107 overlaps sync_input"):
        load_cell(write_cell(tmp_path, text=yaml.safe_dump({**doc, "robots": [
            {**r, "urdf": str(IRB2400_URDF)} for r in doc["robots"]]}, sort_keys=False)))
    plan = hand_plan()
    plan = dataclasses.replace(plan, process=dataclasses.replace(plan.process, krl_io={"done_output": 12}))
    with pytest.raises(ValueError, match=r"share \$OUT\[12\]"):
        kuka_krl.write(plan, tmp_path / "out")
