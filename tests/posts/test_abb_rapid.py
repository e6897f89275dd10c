"""The ABB RAPID post-processor as a pure function of a hand-built Plan (no planning):
interlocks, the start and end of a MultiMove cycle, the cell's handshake signals, a
robot without joints, and the plan.json round trip."""

import json

import numpy as np

from output_checks import calls, eio_signals, first_name
from postprocessors import abb_rapid
from rapid_checker import check_module
from weldop.cell.model import Gun, ProcessSettings
from weldop.plan.model import Plan, RobotPlan, Step, ToolLoad
from weldop.rapid.syntax import If, Ref, parse_module
from weldop.report import plan_data, plan_from_json


def pose(x, y, z):
    t = np.eye(4)
    t[:3, :3] = np.diag([1.0, -1.0, -1.0])  # tong pointing down
    t[:3, 3] = (x, y, z)
    return t


def step(kind, target, joint, z, t, interlocks=(), move="joint"):
    q = np.radians([10.0, 5.0, -5.0, 0.0, 40.0, 10.0]) if kind != "home" else np.radians([0, -30, 0, 0, 60, 0])
    return Step(kind, target, joint, pose(0.4, 0.1 * (joint or 0), z), q, (0, 0, 0, 0), move,
                "approach" if move == "linear" else "air", "fine" if kind == "weld" else "approach", t, t + 0.1,
                weld_time=0.5 if kind == "weld" else 0.0, tong_pose=1 if joint else None, interlocks=interlocks)


def robot_plan(task, joint, interlock_at=None):
    steps = [step("home", "jHome", None, 1.0, 0.0, move="abs_joint")]
    if joint is not None:
        j = f"{joint:03d}"
        steps += [step("approach", f"pA{j}", joint, 0.25, 1.0, ("syncI1",) if interlock_at == "approach" else ()),
                  step("weld", f"pW{j}", joint, 0.2, 1.5, move="linear"),
                  step("retract", f"pR{j}", joint, 0.25, 2.5, move="linear")]
    steps.append(step("home", "jHome", None, 1.0, 4.0, move="abs_joint"))
    tool = ToolLoad(f"tGun_{task}", pose(0, 0, 0.25) @ np.diag([1.0, -1.0, -1.0, 1.0]), 12.0, (0.0, 0.0, 0.1),
                    (0.05, 0.05, 0.03))
    return RobotPlan(task, np.eye(4), np.radians([0.0, -30.0, 0.0, 0.0, 60.0, 0.0]), tool,
                     Gun(f"doClose_{task}", f"doOpen_{task}", closed_input=f"diClosed_{task}"),
                     (joint,) if joint is not None else (), tuple(steps), 1.0, 4.1, 3.0, 0.5 if joint else 0.0,
                     end_interlocks=("syncI1",) if interlock_at == "end" else ())


def hand_plan(process=None):
    return Plan("hand_built", pose(0, 0, 0.7) @ np.diag([1.0, -1.0, -1.0, 1.0]), process or ProcessSettings(
        cycle_start_input="diCycleStart", part_present_input="diPartPresent", cycle_done_output="doCycleDone"),
        3, (robot_plan("T_ROB1", 12, "approach"), robot_plan("T_ROB2", 7, "end")), "ruckig", "0" * 64,
        interlocks=("syncI1",))


def write(plan, tmp_path):
    abb_rapid.write(plan, tmp_path)
    signals = eio_signals(tmp_path)
    return {rp.task: check_module((tmp_path / rp.task / f"Weld_{rp.task}.mod").read_text(), signals)
            for rp in plan.robots}, signals


def test_interlocks_wait_with_a_timeout_and_name_the_partner(tmp_path):
    mods, _ = write(hand_plan(), tmp_path)
    one = calls(mods["T_ROB1"].routine("main"))
    wait = next(k for k, c in enumerate(one) if c.routine == "WaitSyncTask" and first_name(c) == "syncI1")
    assert one[wait + 1].args[0].value.name == "pA012"  # waits before moving into the approach point
    assert any(a.name == "InPos" for a in one[wait].args)
    assert [a.value.name for a in one[wait].args if a.name == "TimeOut"] == ["syncTimeout"]
    text = (tmp_path / "T_ROB1" / "Weld_T_ROB1.mod").read_text()
    assert 'syncPoint := "syncI1: T_ROB2 at the end of its program";' in text
    two = calls(mods["T_ROB2"].routine("main"))
    names = [first_name(c) for c in two if c.routine == "WaitSyncTask"]
    assert names == ["syncStart", "syncI1", "syncEnd"]  # T_ROB2 meets T_ROB1 after its last move home
    for mod in mods.values():  # a timeout stops the program with the interlock's name, start retries
        handler = mod.routine("main").error
        assert len(handler) == 1 and isinstance(handler[0], If)
        assert [c.routine for c in handler[0].then] == ["ErrWrite", "Stop", "ResetRetryCount", "RETRY"]
        assert handler[0].then[0].args[2].value == Ref("syncPoint", handler[0].then[0].line)


def test_start_checks_home_then_the_handshake_of_the_first_task(tmp_path):
    mods, signals = write(hand_plan(), tmp_path)
    assert {"diCycleStart": "signaldi", "diPartPresent": "signaldi", "doCycleDone": "signaldo"}.items() \
        <= signals.items()
    for task, mod in mods.items():
        main = mod.routine("main")
        first_if = next(k for k, st in enumerate(main.body) if isinstance(st, If))
        assert main.body[first_if].cond.op == "NOT" and main.body[first_if].cond.args[0].name == "AtHome"
        seq = calls(main)
        home = next(c for c in seq if c.routine == "MoveAbsJ")
        assert home.args[1].value.name == "vHome"  # the first move home is slow
        order = [c.routine + "".join(f" {a.value.name}" for a in c.args[:1] if isinstance(a.value, Ref)) for c in seq]
        start = order.index("WaitSyncTask syncStart")
        if task == "T_ROB1":
            assert order.index("MoveAbsJ jHome") < order.index("WaitDI diPartPresent") \
                < order.index("WaitDI diCycleStart") < start
            assert order[0:3] == ["ConfJ", "ConfL", "SetDO doCycleDone"] and order[-1] == "SetDO doCycleDone"
        else:
            assert not any("Cycle" in o or "PartPresent" in o for o in order)
        assert mod.routine("AtHome").returns == "bool"
    speeds = {d.name: d.value for d in mods["T_ROB1"].data if d.type == "speeddata"}
    assert speeds["vHome"][0] == 250.0 and speeds["vAir"][0] == 2000.0


def test_robot_without_joints_and_a_single_robot(tmp_path):
    plan = hand_plan(ProcessSettings())
    plan = Plan(plan.cell_name, plan.wobj, plan.process, plan.seed, (robot_plan("T_ROB1", None),), "ruckig", "0" * 64)
    mods, signals = write(plan, tmp_path)
    text = (tmp_path / "T_ROB1" / "Weld_T_ROB1.mod").read_text()
    assert "! weld order: none" in text and not any(ln.endswith(" ") for ln in text.splitlines())
    assert "WaitSyncTask" not in text and "taskList" not in text and "ERROR" not in text
    assert [c.routine for c in calls(mods["T_ROB1"].routine("main"))].count("MoveAbsJ") == 2


def test_plan_json_round_trip_gives_the_same_bytes(tmp_path):
    plan = hand_plan()
    abb_rapid.write(plan, tmp_path / "a")
    again = plan_from_json({"plan": json.loads(json.dumps(plan_data(plan)))})
    abb_rapid.write(again, tmp_path / "b")
    for f in sorted(p.relative_to(tmp_path / "a") for p in (tmp_path / "a").rglob("*") if p.is_file()):
        assert (tmp_path / "a" / f).read_bytes() == (tmp_path / "b" / f).read_bytes(), f
    parse_module((tmp_path / "b" / "T_ROB2" / "Weld_T_ROB2.mod").read_text())
