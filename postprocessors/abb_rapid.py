"""ABB RAPID (IRC5 / OmniCore, RobotWare 6/7) post-processor: per task one program
module and a RobotStudio ``.pgf`` program file.

Shape: header comment (cell, weldop version, seed, input hash; no timestamp), tool,
work object, speed and zone data named for their use, ``CONST robtarget`` for every
target and a home ``jointtarget``, ``PROC main()`` with MultiMove synchronisation,
and the weld routine (``generic`` tong I/O routine or SpotWare ``SpotL``).
Interlocks are ``WaitSyncTask \\InPos``: the robot has come to a standstill at the
point before it meets the other task, whatever the zone of the move before (the
planner's interlocks assume it is there, not still in the corner zone).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from weldop import __version__
from weldop.geometry import matrix_to_quat
from weldop.plan.model import Plan, RobotPlan, Step
from weldop.rapid.names import EMITTED_NAMES
from weldop.units import deg, mm, num, quat

NAME = "abb_rapid"
INDENT = "    "
EAX = "[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]"
WOBJ = "wobjPart"
TASK_LIST = "taskList"
SPEEDS = {"air": "vAir", "approach": "vApproach"}
ZONES = {"air": "zAir", "approach": "zApproach", "fine": "fine"}
WELD_PROC = "WeldSpot"
assert {WOBJ, TASK_LIST, WELD_PROC, "jHome", "weldTime", *SPEEDS.values()} <= EMITTED_NAMES  # the loader refuses these


def module_name(task: str) -> str:
    return f"Weld_{task}"[:32]


def comment(text: str) -> str:
    """Free text made safe for a RAPID comment: printable ASCII on one line."""
    return "".join(c if 32 <= ord(c) < 127 else "?" for c in str(text))


def pose_fields(t: np.ndarray) -> str:
    """``[[x,y,z],[q1,q2,q3,q4]]`` in mm and a normalised quaternion [w,x,y,z]."""
    q = matrix_to_quat(t[:3, :3])
    return "[[" + ",".join(mm(v) for v in t[:3, 3]) + "],[" + ",".join(quat(v) for v in q) + "]]"


def robtarget(step: Step) -> str:
    p = pose_fields(step.pose)[1:-1]  # "[x,y,z],[q]"
    return f"[{p},[{','.join(str(c) for c in step.conf)}],{EAX}]"


def jointtarget(q: np.ndarray) -> str:
    return "[[" + ",".join(deg(v) for v in q) + "]," + EAX + "]"


def tooldata(plan: Plan, rp: RobotPlan) -> str:
    tool = rp.tool
    cog = ",".join(mm(c) for c in tool.cog)
    ix, iy, iz = tool.inertia
    inertia = ",".join(num(v, 5) for v in (ix, iy, iz))
    return f"[TRUE,{pose_fields(tool.tcp)},[{num(tool.mass_kg)},[{cog}],[1,0,0,0],{inertia}]]"


def wobjdata(plan: Plan) -> str:
    return f'[FALSE,TRUE,"",{pose_fields(plan.wobj)},[[0,0,0],[1,0,0,0]]]'


def speeddata(tcp_speed: float) -> str:
    """[v_tcp mm/s, v_ori deg/s, v_leax mm/s, v_reax deg/s]."""
    return f"[{num(tcp_speed * 1000.0)},500,5000,1000]"


def zonedata(zone: float) -> str:
    """[finep, pzone_tcp, pzone_ori, pzone_eax, zone_ori, zone_leax, zone_reax], scaled like ABB's z10..z200."""
    z = zone * 1000.0
    return f"[FALSE,{num(z)},{num(1.5 * z)},{num(1.5 * z)},{num(0.15 * z)},{num(1.5 * z)},{num(0.15 * z)}]"


def zone_name(zone: str) -> str:
    """RAPID zonedata of a step's zone: zAir, zApproach, fine, or zAir<mm> for an air
    zone made smaller where the clearance is short ("air5" -> zAir5)."""
    return ZONES.get(zone) or f"zAir{zone[3:]}"


def _move(step: Step, tool: str) -> str:
    instr = {"joint": "MoveJ", "linear": "MoveL"}[step.move]
    return f"{instr} {step.target}, {SPEEDS[step.speed]}, {zone_name(step.zone)}, {tool} \\WObj:={WOBJ};"


def partners(plan: Plan, rp: RobotPlan) -> dict[str, str]:
    """Per interlock name, where the other robot meets this one: 'T_ROB2 before pA012'."""
    out = {}
    for other in plan.robots:
        if other is rp:
            continue
        for step in other.steps:
            for name in step.interlocks:
                out[name] = f"{other.task} before {'jHome' if step.kind == 'home' else step.target}"
        for name in other.end_interlocks:
            out[name] = f"{other.task} at the end of its program"
    return out


def meeting_lists(plan: Plan) -> dict[str, str]:
    """Per interlock name, the task list its WaitSyncTask names: the cell's taskList when
    every task meets there (two robots), else the pair's own (taskList13: the first and
    the third task), declared in both tasks of the pair."""
    index = {}
    for k, rp in enumerate(plan.robots):
        for name in [n for s in rp.steps for n in s.interlocks] + list(rp.end_interlocks):
            index.setdefault(name, []).append(k + 1)
    return {name: TASK_LIST if len(ks) == len(plan.robots) else f"{TASK_LIST}{''.join(map(str, ks))}"
            for name, ks in index.items()}


def schedules(plan: Plan) -> dict[float, int]:
    """SpotWare weld schedules: each distinct weld time of the plan (s) -> its number, 1 up
    in order of time, the same in every task."""
    times = sorted({s.weld_time for rp in plan.robots for s in rp.steps if s.kind == "weld"})
    return {t: k + 1 for k, t in enumerate(times)}


def spotdata_name(gun, schedule: int) -> str:
    return f"{gun.spotdata}_{schedule}"


def sync_timeout(plan: Plan) -> float:
    """The rendezvous timeout (s): the cell's, or twice the longest wait the plan has at a
    rendezvous plus 10 s if that is longer (a speed override stretches the waits too)."""
    longest = 0.0
    for rp in plan.robots:
        for k, step in enumerate(rp.steps[:-1]):
            if rp.steps[k + 1].interlocks:  # waits before moving on: counted to this step's time
                longest = max(longest, step.t_end - step.t_start)
        longest = max(longest, plan.makespan - rp.end_time)  # at syncEnd
    return max(plan.process.sync_timeout_s, math.ceil(2.0 * longest + 10.0))


def home_check(rp: RobotPlan) -> list[str]:
    """FUNC AtHome: every axis within homeTolerance (deg) of jHome."""
    axes = [f"Abs(jNow.robax.rax_{k} - jHome.robax.rax_{k}) <= homeTolerance" for k in range(1, 7)]
    return (["FUNC bool AtHome()", INDENT + "VAR jointtarget jNow;", INDENT + "jNow := CJointT();",
             INDENT + "RETURN " + axes[0] + " AND"]
            + [INDENT * 2 + a + (" AND" if k < 5 else ";") for k, a in enumerate(axes[1:], start=1)]
            + ["ENDFUNC"])


def write_module(plan: Plan, rp: RobotPlan) -> str:
    """The program module of one robot task, as text."""
    proc = plan.process
    tool = rp.tool.name
    gun = rp.gun
    tasks = [r.task for r in plan.robots]
    multimove = len(tasks) > 1
    leader = rp is plan.robots[0]  # runs the cell's cycle handshake, if any
    spot = proc.weld_routine == "spotware"
    meets = partners(plan, rp)
    lists = meeting_lists(plan)
    mine = [n for s in rp.steps for n in s.interlocks] + list(rp.end_interlocks)
    numbers = schedules(plan)
    used = sorted({numbers[s.weld_time] for s in rp.steps if s.kind == "weld"})
    timeout = num(sync_timeout(plan))
    lines = [f"MODULE {module_name(rp.task)}"]
    add = lambda text="", level=1: lines.append(INDENT * level + text if text else "")  # noqa: E731
    add(f"! weldop {__version__} - cell {comment(plan.cell_name)} - task {rp.task}")
    add(f"! seed {plan.seed} - inputs sha256 {plan.input_hash}")
    add(f"! timing model: {plan.timing_model}; cycle time {rp.end_time:.3f} s, interlock waits {rp.waits:.3f} s")
    add("! weld order: " + (" ".join(str(j) for j in rp.joints) if rp.joints else "none"))
    add("! targets: pA approach, pW weld, pR retract (joint id), pV via and pT transition points of the air move "
        "between two joints (H: home)")
    add("! interlocks: " + (", ".join(f"{n} ({meets.get(n, '?')})" for n in mine) if mine else "none"))
    if spot:
        add(f"! gun: SpotWare gundata {gun.gundata}; spotdata {gun.spotdata}_<schedule>, the schedule (weld timer "
            "program) per weld time: " + ", ".join(f"{k}: {num(t)} s" for t, k in numbers.items()))
    else:
        add(f"! gun I/O: {gun.close_output}, {gun.open_output}" + "".join(f", {n}" for n in (gun.closed_input,
                                                                                        gun.opened_input) if n)
            + f" ({EIO_FILE})")
    add(f"! start: not within {num(math.degrees(proc.home_tolerance))} deg of jHome on every axis: message and "
        f"stop; then home at {num(proc.home_speed * 1000.0)} mm/s")
    if multimove:
        add(f"! a partner task missing at an interlock or at the end for {timeout} s: message and stop; "
            "start again to wait once more")
    add("! generated: change the cell file and plan again rather than editing this module")
    add()
    if multimove:
        add(f"PERS tasks {TASK_LIST}{{{len(tasks)}}} := [" + ",".join(f'["{t}"]' for t in tasks) + "];")
        for pair in sorted({lists[n] for n in mine} - {TASK_LIST}):
            members = [tasks[int(k) - 1] for k in pair[len(TASK_LIST):]]
            add(f"PERS tasks {pair}{{{len(members)}}} := [" + ",".join(f'["{t}"]' for t in members) + "];")
        add("VAR syncident syncStart;")
        add("VAR syncident syncEnd;")
        for name in plan.interlocks:
            if name in mine:
                add(f"VAR syncident {name};")
        add(f"CONST num syncTimeout := {timeout};")
        add('VAR string syncPoint := "";')
    add(f"TASK PERS tooldata {tool} := {tooldata(plan, rp)};")
    add(f"TASK PERS wobjdata {WOBJ} := {wobjdata(plan)};")
    if spot:
        add(f"TASK PERS gundata {gun.gundata} := {gun.gundata_value};")
        for k in used:
            add(f"TASK PERS spotdata {spotdata_name(gun, k)} := {gun.spotdata_value.replace('{schedule}', str(k))};")
    add(f"CONST speeddata vAir := {speeddata(proc.tcp_speed)};")
    add(f"CONST speeddata vApproach := {speeddata(proc.approach_speed)};")
    add(f"CONST speeddata vHome := {speeddata(proc.home_speed)};")
    add(f"CONST zonedata zAir := {zonedata(proc.air_zone)};")
    add(f"CONST zonedata zApproach := {zonedata(proc.approach_zone)};")
    for zone in sorted({s.zone for s in rp.steps if s.zone.startswith("air") and s.zone != "air"},
                       key=lambda z: int(z[3:])):
        add(f"CONST zonedata {zone_name(zone)} := {zonedata(int(zone[3:]) / 1000.0)};"
            "  ! air zone cut: clearance less the margin")
    add(f"CONST jointtarget jHome := {jointtarget(rp.home)};")
    add(f"CONST num homeTolerance := {num(math.degrees(proc.home_tolerance), 4)};")
    declared = set()
    for step in rp.steps:
        if step.kind == "home" or step.target in declared:  # home is the jointtarget jHome
            continue
        declared.add(step.target)
        if step.kind == "approach":
            add(f"! joint {step.joint_id}, tong pose {step.tong_pose}")
        add(f"CONST robtarget {step.target} := {robtarget(step)};")
    add()

    def meet(name: str, where: str, inpos: bool = True) -> None:
        if multimove:
            add(f'syncPoint := "{comment(where)[:80]}";', 2)
            switch = "\\InPos, " if inpos else ""
            add(f"WaitSyncTask {switch}{name}, {lists.get(name, TASK_LIST)} \\TimeOut:=syncTimeout;", 2)

    first, rest = rp.steps[0], rp.steps[1:]
    assert first.kind == "home" and not first.interlocks, "a program starts at home"
    add("PROC main()")
    add("ConfJ \\On;", 2)
    add("ConfL \\On;", 2)
    if leader and proc.cycle_done_output:
        add(f"SetDO {proc.cycle_done_output}, 0;", 2)
    add("IF NOT AtHome() THEN", 2)
    add(f'ErrWrite "weldop: not at home", "{rp.task}: an axis is off jHome by > homeTolerance" '
        '\\RL2:="start again to move home at reduced speed (vHome)";', 3)
    add("Stop;", 3)
    add("ENDIF", 2)
    add(f"MoveAbsJ jHome, vHome, fine, {tool};", 2)
    if leader and proc.part_present_input:
        add(f"WaitDI {proc.part_present_input}, 1;", 2)
    if leader and proc.cycle_start_input:
        add(f"WaitDI {proc.cycle_start_input}, 1;", 2)
    if multimove:
        add(f"WaitSyncTask syncStart, {TASK_LIST};", 2)
    for step in rest:
        for name in step.interlocks:
            add(f"! interlock: meets {meets.get(name, '?')}", 2)
            meet(name, f"{name}: {meets.get(name, '?')}")
        if step.kind == "home":
            add("MoveAbsJ jHome, vAir, fine, " + tool + ";", 2)
            continue
        if step.kind == "approach":
            add(f"! joint {step.joint_id}", 2)
        if step.kind == "weld" and spot:
            add(f"SpotL {step.target}, {SPEEDS[step.speed]}, {spotdata_name(gun, numbers[step.weld_time])}, "
                f"{gun.gundata}, {tool} \\WObj:={WOBJ};", 2)
            continue
        add(_move(step, tool), 2)
        if step.kind == "weld":
            add(f"{WELD_PROC} {num(step.weld_time)};", 2)
    for name in rp.end_interlocks:
        waiting = "the other robot" if len(tasks) == 2 else meets.get(name, "?").split(" ")[0]
        add(f"! interlock: {waiting} waits for this task's end", 2)
        meet(name, f"{name}: the end of {rp.task}")
    if multimove:
        meet("syncEnd", "syncEnd: every task at home", inpos=False)
    if leader and proc.cycle_done_output:
        add(f"SetDO {proc.cycle_done_output}, 1;", 2)
    if multimove:
        add("ERROR", 1)
        add("IF ERRNO = ERR_WAITSYNCTASK THEN", 2)
        add(f'ErrWrite "weldop: interlock timeout", "{rp.task}: no partner task for {timeout} s at" '
            "\\RL2:=syncPoint;", 3)
        add("Stop;", 3)
        add("ResetRetryCount;", 3)  # the operator may restart any number of times
        add("RETRY;", 3)
        add("ENDIF", 2)
    add("ENDPROC")
    add()
    lines += [INDENT + ln for ln in home_check(rp)]
    if not spot:
        add()
        add(f"PROC {WELD_PROC}(num weldTime)")
        add("! close the gun, hold for the weld time (s)" + (" once it is closed" if gun.closed_input else "")
            + ", open the gun", 2)
        wait = num(gun.feedback_time_s)
        add(f"SetDO {gun.open_output}, 0;", 2)
        add(f"SetDO {gun.close_output}, 1;", 2)
        if gun.closed_input:
            add(f"WaitDI {gun.closed_input}, 1 \\MaxTime:={wait};  ! stops with ERR_WAIT_MAXTIME: gun not closed", 2)
        add("WaitTime weldTime;", 2)
        add(f"SetDO {gun.close_output}, 0;", 2)
        add(f"SetDO {gun.open_output}, 1;", 2)
        if gun.opened_input:
            add(f"WaitDI {gun.opened_input}, 1 \\MaxTime:={wait};  ! stops with ERR_WAIT_MAXTIME: gun not open", 2)
        add("ENDPROC")
    lines.append("ENDMODULE")
    return "\n".join(lines) + "\n"


def write_pgf(modules: list[str]) -> str:
    body = "".join(f"{INDENT}<Module>{m}</Module>\n" for m in modules)
    return f'<?xml version="1.0" encoding="ISO-8859-1" ?>\n<Program>\n{body}</Program>\n'


def eio_fragment(plan: Plan) -> str:
    """The gun signals of every robot as an EIO configuration fragment (RobotWare 6
    ``EIO.cfg`` syntax): load it into the controller's I/O configuration. Without
    ``-Device`` the signals are simulated; the real I/O unit's ``-Device`` and
    ``-DeviceMap`` are added at the cell. With SpotWare (SpotL drives the gun from its
    own configuration) the fragment lists no signal."""
    out = ["EIO:CFG_1.0:6:1::", "#", "EIO_SIGNAL:", ""]
    if plan.process.weld_routine != "spotware":
        for rp in plan.robots:
            gun = rp.gun
            signals = [(gun.close_output, "DO"), (gun.open_output, "DO")]
            signals += [(n, "DI") for n in (gun.closed_input, gun.opened_input) if n]
            for name, kind in signals:
                out += [f'      -Name "{name}" -SignalType "{kind}" -Access "Default"', ""]
    proc = plan.process
    cycle = [(proc.part_present_input, "DI"), (proc.cycle_start_input, "DI"), (proc.cycle_done_output, "DO")]
    for name, kind in cycle:
        if name:
            out += [f'      -Name "{name}" -SignalType "{kind}" -Access "Default"', ""]
    return "\n".join(out) + "\n"


EIO_FILE = "EIO_weldop.cfg"


def write(plan: Plan, out_dir: Path) -> list[Path]:
    """Write ``out_dir/<task>/<task>.pgf`` and ``out_dir/<task>/Weld_<task>.mod`` for every
    robot, and the gun signals' I/O configuration fragment ``out_dir/EIO_weldop.cfg``."""
    out_dir.mkdir(parents=True, exist_ok=True)
    eio = out_dir / EIO_FILE
    eio.write_text(eio_fragment(plan), encoding="latin-1", newline="\n")
    written = [eio]
    for rp in plan.robots:
        task_dir = out_dir / rp.task
        task_dir.mkdir(parents=True, exist_ok=True)
        mod = task_dir / f"{module_name(rp.task)}.mod"
        mod.write_text(write_module(plan, rp), encoding="latin-1", newline="\n")
        pgf = task_dir / f"{rp.task}.pgf"
        pgf.write_text(write_pgf([mod.name]), encoding="latin-1", newline="\n")
        written += [mod, pgf]
    return written
