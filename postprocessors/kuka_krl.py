"""KUKA KRL (KR C4 / KR C5, KSS 8) post-processor: per robot a program ``<name>.src``
and its data list ``<name>.dat``, each robot on its own controller.

The plan's joint values follow the ABB convention (the model's URDF); KUKA counts
axes 1, 4 and 6 the other way round and has axis 2 at 0 deg with the lower arm
horizontal and axis 3 at 0 deg with the arm stretched, so ``kuka_axes`` maps
A = sign * q + offset per axis (``AXIS_SIGN``, ``AXIS_OFFSET_DEG``). KUKA's flange
frame has x out of the flange where the URDF's tool0 has z: ``$TOOL`` and ``$LOAD``
are given in KUKA's flange frame (``FLANGE_IN_TOOL0``). A target is an E6POS (the TCP
in ``$BASE``, the work object, with Z-Y-X Euler angles A, B, C) with Status and Turn
of the joint solution the plan checked; home is an E6AXIS.

Motions: PTP for the joint moves, LIN for the approach, weld and retract moves. KRL's
PTP approximation (C_PTP) is a percentage of an axis angle in the machine data, which
no TCP distance converts to: every PTP stops exactly at its point (the controller's
cycle is then longer than the plan's); a LIN passes its point within ``$APO.CDIS`` mm
where the ABB program has the approach zone. Outputs are set after an advance-run
stop (``WAIT SEC 0``), so with the robot at the point.

Interlocks are an I/O handshake between two controllers: each robot shows the
number of the rendezvous it has reached on an 8-bit output group (``SYNC_OUT``),
wired to the partner's input group (``SYNC_IN``), and waits until the partner shows
the same number or the next one; rendezvous 1 is the start, the last the end of the
cycle, the same sequence as the ABB program's WaitSyncTask. In a station of three or
four robots every robot has one such pair of groups per partner (``SYNC_OUT_3``,
``SYNC_IN_3``, ``MEET_3``: towards robot 3), the k-th partner's (in task order) at
``sync_output`` / ``sync_input`` + 8 k, numbered by that pair's own rendezvous; a robot
meets its partners at the start and at the end in task order, so the pairs' start and
end rendezvous follow one order and cannot wait for each other in a circle.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from weldop import __version__
from weldop.cell.schema import KEYS, KRL_IO_DEFAULTS, MAX_KRL_IO, first_overlap, krl_io_overlap
from weldop.plan.model import Plan, RobotPlan, Step
from weldop.units import fixed

NAME = "kuka_krl"
INDENT = "  "
AXIS_SIGN = (-1, 1, 1, -1, 1, -1)  # KUKA axis value per ABB axis value
AXIS_OFFSET_DEG = (0.0, -90.0, 90.0, 0.0, 0.0, 0.0)
# KUKA's flange frame in the URDF's tool0 (z out of the flange): x_kuka = z_tool0, z_kuka = -x_tool0
FLANGE_IN_TOOL0 = np.array([[0.0, 0.0, -1.0, 0.0], [0.0, 1.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]])
SYNC_BITS = 8
# a partner may show the number before or after ours: with two numbers a cycle those are the same, so a cycle has
# at least three rendezvous (a cycle with no interlock meets twice at the end)
MIN_RENDEZVOUS = 3
# I/O numbers on each robot's controller (process.krl_io overrides any of them)
DEFAULT_IO = KRL_IO_DEFAULTS
assert set(DEFAULT_IO) == set(KEYS["krl_io"][1])  # the cell file's process.krl_io
MAX_NAME = 24  # KRL identifiers: at most 24 characters
HOME_AXIS_PERCENT = 10  # the first move home, from wherever the robot stands: % of every axis's speed
EXT = "E1 0.0,E2 0.0,E3 0.0,E4 0.0,E5 0.0,E6 0.0"


def program_name(task: str) -> str:
    return f"weld_{task}".lower()[:MAX_NAME]


def io_numbers(plan: Plan) -> dict[str, int]:
    return {**DEFAULT_IO, **plan.process.krl_io}


def kuka_axes(q: np.ndarray) -> np.ndarray:
    """KUKA axis values (deg) of a joint solution in the ABB convention (rad)."""
    return np.array(AXIS_SIGN) * np.degrees(np.asarray(q, dtype=float)) + np.array(AXIS_OFFSET_DEG)


def abc_deg(rot: np.ndarray) -> tuple[float, float, float]:
    """KUKA A, B, C (deg): rot = Rz(A) Ry(B) Rx(C)."""
    b = math.atan2(-rot[2, 0], math.hypot(rot[0, 0], rot[1, 0]))
    if math.hypot(rot[0, 0], rot[1, 0]) < 1e-12:  # B = +-90: A and C share one rotation; C = 0
        return math.degrees(math.atan2(-rot[0, 1], rot[1, 1])), math.degrees(b), 0.0
    return (math.degrees(math.atan2(rot[1, 0], rot[0, 0])), math.degrees(b),
            math.degrees(math.atan2(rot[2, 1], rot[2, 2])))


def frame(t: np.ndarray) -> str:
    """``X, Y, Z`` (mm), ``A, B, C`` (deg) of a 4x4 pose (m)."""
    a, b, c = abc_deg(t[:3, :3])
    x, y, z = (fixed(v * 1000.0, 4) for v in t[:3, 3])
    return f"X {x},Y {y},Z {z},A {fixed(a, 6)},B {fixed(b, 6)},C {fixed(c, 6)}"


def status_turn(step: Step) -> tuple[int, int]:
    """KUKA Status and Turn of the step's joint solution. Status bit 0: wrist root point
    behind axis 1 (ABB cfx bit 2); bit 1: A3 at or beyond the stretched arm's angle,
    i.e. the wrist centre in front of the lower arm (not ABB cfx bit 1, within KUKA's
    A3 range of less than 180 deg either side); bit 2: A5 < 0 (cfx bit 0). Turn bit k:
    axis k+1 < 0."""
    axes = kuka_axes(step.q)
    if abs(axes[2]) >= 180.0:
        raise ValueError(f"{step.target}: A3 {axes[2]:.1f} deg is outside what Status bit 1 describes")
    cfx = step.conf[3]
    status = (cfx >> 2 & 1) | (1 - (cfx >> 1 & 1)) << 1 | (cfx & 1) << 2
    turn = sum(1 << k for k, a in enumerate(axes) if round(a, 6) < 0.0)
    return status, turn


def e6axis(axes: np.ndarray) -> str:
    return "{" + ",".join(f"A{k + 1} {fixed(a, 6)}" for k, a in enumerate(axes)) + "," + EXT + "}"


def e6pos(step: Step) -> str:
    status, turn = status_turn(step)
    return "{" + frame(step.pose) + f",S {status},T {turn}," + EXT + "}"


def tool_frame(rp: RobotPlan) -> np.ndarray:
    """$TOOL: the TCP in KUKA's flange frame."""
    return np.linalg.inv(FLANGE_IN_TOOL0) @ rp.tool.tcp


def load(rp: RobotPlan) -> str:
    """$LOAD: mass (kg), centre of mass and its principal axes (the URDF tool0's) in KUKA's
    flange frame, inertia about them (kg m^2)."""
    tool = rp.tool
    cog = np.eye(4)
    cog[:3, 3] = tool.cog
    cm = frame(np.linalg.inv(FLANGE_IN_TOOL0) @ cog)
    ix, iy, iz = tool.inertia
    return f"{{M {fixed(tool.mass_kg, 3)},CM {{{cm}}},J {{X {fixed(ix, 6)},Y {fixed(iy, 6)},Z {fixed(iz, 6)}}}}}"


def comment(text: str) -> str:
    """Free text for a KRL comment: printable ASCII."""
    return "".join(c if 32 <= ord(c) < 127 else "?" for c in str(text))


def point_names(rp: RobotPlan) -> dict[str, str]:
    """KRL name per ABB target (the same where it fits KRL's 24 characters)."""
    out = {}
    for k, step in enumerate(rp.steps):
        if step.kind != "home" and step.target not in out:
            out[step.target] = step.target if len(step.target) <= MAX_NAME else f"P{k:05d}"
    return out


def partners(plan: Plan, rp: RobotPlan) -> list[tuple[RobotPlan, str]]:
    """The robot's partners in task order, with the suffix of their handshake's names
    ("" with two robots: SYNC_OUT; else the partner's robot number: SYNC_OUT_3)."""
    others = [(k, o) for k, o in enumerate(plan.robots) if o is not rp]
    return [(o, "" if len(plan.robots) == 2 else f"_{k + 1}") for k, o in others]


def _interlocks(rp: RobotPlan) -> list[str]:
    return [n for s in rp.steps for n in s.interlocks] + list(rp.end_interlocks)


def rendezvous(plan: Plan, rp: RobotPlan, other: RobotPlan | None = None) -> dict[str, int]:
    """Number of every rendezvous of the cycle of ``rp`` and ``other`` (default: its only
    partner): 1 the start, their interlocks in program order, the last the end; the
    same sequence for both robots."""
    if other is None:
        other = partners(plan, rp)[0][0]
    theirs = set(_interlocks(other))
    seq = [n for n in _interlocks(rp) if n in theirs]
    if [n for n in _interlocks(other) if n in set(seq)] != seq:
        raise ValueError(f"{rp.task} and {other.task} pass their interlocks in different orders")
    numbers = {"START": 1, **{n: k + 2 for k, n in enumerate(seq)}, "END": max(len(seq) + 2, MIN_RENDEZVOUS)}
    if numbers["END"] >= 2 ** SYNC_BITS:
        raise ValueError(f"{len(seq)} interlocks do not fit the {SYNC_BITS}-bit rendezvous numbers")
    return numbers


def signals(plan: Plan, rp: RobotPlan) -> list[tuple[str, str, int, int]]:
    """(name, $IN or $OUT, first, last) of every signal the robot's program uses,
    declared in its data list so that the main program and its subprograms see them."""
    io = io_numbers(plan)
    gun, proc = rp.gun, plan.process
    out = [("GUN_CLOSE", "$OUT", io["close_output"], io["close_output"]),
           ("GUN_OPEN", "$OUT", io["open_output"], io["open_output"])]
    if gun.closed_input:
        out.append(("GUN_CLOSED", "$IN", io["closed_input"], io["closed_input"]))
    if gun.opened_input:
        out.append(("GUN_OPENED", "$IN", io["opened_input"], io["opened_input"]))
    for k, (_, suffix) in enumerate(partners(plan, rp)):
        first_out, first_in = io["sync_output"] + SYNC_BITS * k, io["sync_input"] + SYNC_BITS * k
        out += [(f"SYNC_OUT{suffix}", "$OUT", first_out, first_out + SYNC_BITS - 1),
                (f"SYNC_IN{suffix}", "$IN", first_in, first_in + SYNC_BITS - 1)]
    if rp is plan.robots[0]:  # the cycle handshake with the cell's PLC
        for given, name, kind, key in ((proc.part_present_input, "PART_PRESENT", "$IN", "part_present_input"),
                                       (proc.cycle_start_input, "CYCLE_START", "$IN", "start_input"),
                                       (proc.cycle_done_output, "CYCLE_DONE", "$OUT", "done_output")):
            if given:
                out.append((name, kind, io[key], io[key]))
    for kind in ("$IN", "$OUT"):  # the loader refuses overlaps; a hand-made Plan must not drive a gun output
        found = first_overlap((a, b, n) for n, k, a, b in out if k == kind)
        if found is not None:
            raise ValueError(f"{found[0][2]} and {found[1][2]} share {kind}[{found[1][0]}]")
    return out


def cell_refusal(cell) -> tuple[str, str] | None:
    """(key path, what is expected) when the I/O numbers the programs use cannot hold the
    robots' handshakes (one group of 8 per partner), checked before planning; else None."""
    io = {**DEFAULT_IO, **cell.process.krl_io}
    proc, guns = cell.process, [r.gun for r in cell.robots]
    optional = (("closed_input", any(g.closed_input for g in guns)),
                ("opened_input", any(g.opened_input for g in guns)),
                ("part_present_input", proc.part_present_input), ("start_input", proc.cycle_start_input),
                ("done_output", proc.cycle_done_output))
    used = {"close_output", "open_output", "sync_output", "sync_input"} | {k for k, given in optional if given}
    groups = SYNC_BITS * (len(cell.robots) - 1)
    for key in ("sync_output", "sync_input"):  # every other number is within range by the loader
        if io[key] + groups - 1 > MAX_KRL_IO:
            return (f"process.krl_io.{key}", f"{key} {io[key]}..{io[key] + groups - 1} for {len(cell.robots)} robots "
                    f"(8 per partner) past {MAX_KRL_IO}; expected a lower first number")
    found = krl_io_overlap(io, used, groups)
    if found is not None:
        (a0, b0, k0), (a1, b1, k1) = found
        return (f"process.krl_io.{k1}", f"{k1} {a1} overlaps {k0} ({a0}..{b0} and {a1}..{b1}, with "
                f"{len(cell.robots)} robots each robot's handshakes take 8 per partner); expected numbers "
                "of their own")
    return None


def signal_line(name: str, kind: str, first: int, last: int) -> str:
    return f"SIGNAL {name} {kind}[{first}]" + (f" TO {kind}[{last}]" if last > first else "")


def write_dat(plan: Plan, rp: RobotPlan) -> str:
    name = program_name(rp.task)
    names = point_names(rp)
    proc = plan.process
    lines = ["&ACCESS RVP", "&REL 1", f"DEFDAT {name}",
             f"; weldop {__version__} - cell {comment(plan.cell_name)} - robot {rp.task}",
             f"; seed {plan.seed} - inputs sha256 {plan.input_hash}",
             "; E6POS: the TCP in $BASE (the work object), mm and deg; S, T: the planned joint solution's",
             f"DECL E6AXIS XHOME_W={e6axis(kuka_axes(rp.home))}",
             f"DECL REAL HOME_TOL={fixed(math.degrees(proc.home_tolerance), 4)}",
             f"DECL FRAME TOOL_W={{{frame(tool_frame(rp))}}}",
             f"DECL LOAD LOAD_W={load(rp)}",
             f"DECL FRAME BASE_W={{{frame(plan.wobj)}}}"]
    lines += [f"DECL INT SYNC_LAST{suffix}={rendezvous(plan, rp, other)['END']}"
              for other, suffix in partners(plan, rp)]
    lines += [signal_line(*sig) for sig in signals(plan, rp)]
    declared = set()
    for step in rp.steps:
        if step.kind == "home" or step.target in declared:
            continue
        declared.add(step.target)
        if step.kind == "approach":
            lines.append(f"; joint {step.joint_id}, tong pose {step.tong_pose}")
        lines.append(f"DECL E6POS {names[step.target]}={e6pos(step)}")
    lines.append("ENDDAT")
    return "\n".join(lines) + "\n"


def write_src(plan: Plan, rp: RobotPlan) -> str:
    name = program_name(rp.task)
    names = point_names(rp)
    proc = plan.process
    io = io_numbers(plan)
    gun = rp.gun
    mates = partners(plan, rp)
    numbers = {suffix: rendezvous(plan, rp, other) for other, suffix in mates}
    meet_of = {n: suffix for suffix, nums in numbers.items() for n in nums if n not in ("START", "END")}
    lines = ["&ACCESS RVP", "&REL 1", f"DEF {name}( )"]
    add = lambda text, level=1: lines.append(INDENT * level + text)  # noqa: E731
    add(f"; weldop {__version__} - cell {comment(plan.cell_name)} - robot {rp.task} (KR C4/C5, KSS 8)")
    add(f"; seed {plan.seed} - inputs sha256 {plan.input_hash}")
    add(f"; planned cycle {rp.end_time:.3f} s on the ABB timing model; every PTP stops exactly at its point here")
    add("; weld order: " + (" ".join(str(j) for j in rp.joints) if rp.joints else "none"))
    add(f"; gun: $OUT[{io['close_output']}] close, $OUT[{io['open_output']}] open"
        + (f", $IN[{io['closed_input']}] closed" if gun.closed_input else "")
        + (f", $IN[{io['opened_input']}] opened" if gun.opened_input else ""))
    for k, (other, suffix) in enumerate(mates):
        o, i = io["sync_output"] + SYNC_BITS * k, io["sync_input"] + SYNC_BITS * k
        if not suffix:
            add(f"; interlocks: rendezvous number on $OUT[{o}..{o + SYNC_BITS - 1}], the partner's on "
                f"$IN[{i}..{i + SYNC_BITS - 1}] (wired crosswise)")
            continue
        mine = [m for m, _ in partners(plan, other)].index(rp)  # this robot's slot on the partner's controller
        po, pi = io["sync_output"] + SYNC_BITS * mine, io["sync_input"] + SYNC_BITS * mine
        add(f"; interlocks with {other.task}: rendezvous number on $OUT[{o}..{o + SYNC_BITS - 1}] (wired to its "
            f"$IN[{pi}..{pi + SYNC_BITS - 1}]), its number on $IN[{i}..{i + SYNC_BITS - 1}] (from its "
            f"$OUT[{po}..{po + SYNC_BITS - 1}])")
    add("; generated: change the cell file and plan again rather than editing this program")
    add("DECL BOOL AT_HOME")
    add("DECL INT AXIS_NR")
    used = {sig[0] for sig in signals(plan, rp)}
    add("; initialisation: tool, load, work object, speeds")
    add("$BWDSTART = FALSE")
    add("$TOOL = TOOL_W")
    add("$LOAD = LOAD_W")
    add("$BASE = BASE_W")
    add("$IPO_MODE = #BASE")
    add("$ORI_TYPE = #VAR")
    add("$ADVANCE = 3")
    add("FOR AXIS_NR = 1 TO 6")
    add("$ACC_AXIS[AXIS_NR] = 100", 2)
    add("ENDFOR")
    add("$ACC.CP = $ACC_MA.CP")
    add("$ACC.ORI1 = $ACC_MA.ORI1")
    add("$ACC.ORI2 = $ACC_MA.ORI2")
    add("$VEL.ORI1 = $VEL_MA.ORI1")
    add("$VEL.ORI2 = $VEL_MA.ORI2")
    add(f"$APO.CDIS = {fixed(proc.approach_zone * 1000.0, 3)}")
    if "CYCLE_DONE" in used:
        add("CYCLE_DONE = FALSE")
    for _, suffix in mates:  # a number left from a cycle that did not end is withdrawn; a finished cycle's stays
        add(f"IF SYNC_OUT{suffix} <> SYNC_LAST{suffix} THEN")
        add(f"SYNC_OUT{suffix} = 0", 2)
        add("ENDIF")
    add("; start: every axis within HOME_TOL deg of XHOME_W, else stop; then home at reduced speed")
    add("AT_HOME = TRUE")
    for k in range(1, 7):
        add(f"IF ABS($AXIS_ACT.A{k} - XHOME_W.A{k}) > HOME_TOL THEN")
        add("AT_HOME = FALSE", 2)
        add("ENDIF")
    add("IF NOT AT_HOME THEN")
    add("HALT ; not at home: start again to move home at reduced speed", 2)
    add("ENDIF")
    add("FOR AXIS_NR = 1 TO 6")
    add(f"$VEL_AXIS[AXIS_NR] = {HOME_AXIS_PERCENT} ; % of each axis's speed", 2)
    add("ENDFOR")
    add("PTP XHOME_W")
    add("FOR AXIS_NR = 1 TO 6")
    add("$VEL_AXIS[AXIS_NR] = 100", 2)
    add("ENDFOR")
    for name in ("PART_PRESENT", "CYCLE_START"):
        if name in used:
            add(f"WAIT FOR {name}")
    for other, suffix in mates:  # the partners in task order: every robot meets them in one order
        # before this robot shows 1 the partner cannot have passed the start: a 2 is left from a cycle it did not end
        add(f"WAIT FOR SYNC_IN{suffix} <> 2 ; not a number left from the partner's unfinished cycle")
        add(f"MEET{suffix}(1) ; rendezvous START" + (f" with {other.task}" if suffix else ""))
    speed = None
    for step in rp.steps[1:]:
        for n in step.interlocks:
            suffix = meet_of[n]
            add(f"MEET{suffix}({numbers[suffix][n]}) ; rendezvous {n}")
        if step.kind == "home":
            add("PTP XHOME_W")
            continue
        if step.kind == "approach":
            add(f"; joint {step.joint_id}")
        if step.move == "linear":
            if speed != step.speed:
                v = proc.tcp_speed if step.speed == "air" else proc.approach_speed
                add(f"$VEL.CP = {fixed(v, 4)}")
                speed = step.speed
            approx = " C_DIS" if step.zone == "approach" else ""
            add(f"LIN {names[step.target]}{approx}")
        else:
            add(f"PTP {names[step.target]}")
        if step.kind == "weld":
            add(f"WELD_SPOT({fixed(step.weld_time, 3)})")
    for n in rp.end_interlocks:
        suffix = meet_of[n]
        add(f"MEET{suffix}({numbers[suffix][n]}) ; rendezvous {n}")
    for other, suffix in mates:
        nums = numbers[suffix]
        for k in range(len(nums) - 1, nums["END"]):  # the end, and the extra ones of a short cycle
            add(f"MEET{suffix}({k + 1}) ; rendezvous END" + (f" with {other.task}" if suffix else "")
                + ("" if k + 1 == nums["END"] else " (short cycle: one more)"))
    if "CYCLE_DONE" in used:
        add("WAIT SEC 0")
        add("CYCLE_DONE = TRUE")
    lines.append("END")
    lines += ["", "DEF WELD_SPOT(WELD_T:IN)"]
    add("; close the gun, hold for the weld time (s), open the gun")
    add("DECL REAL WELD_T")
    add("WAIT SEC 0 ; advance-run stop: the robot is at the weld point")
    add("GUN_OPEN = FALSE")
    add("GUN_CLOSE = TRUE")
    if gun.closed_input:
        add("WAIT FOR GUN_CLOSED")
    add("WAIT SEC WELD_T")
    add("GUN_CLOSE = FALSE")
    add("GUN_OPEN = TRUE")
    if gun.opened_input:
        add("WAIT FOR GUN_OPENED")
    lines.append("END")
    for other, suffix in mates:
        lines += ["", f"DEF MEET{suffix}(NR:IN)"]
        add("; show rendezvous NR, wait until the partner shows NR or the next one"
            + (f" (the partner: {other.task})" if suffix else ""))
        add("DECL INT NR")
        add("DECL INT NEXT_NR")
        add("WAIT SEC 0 ; advance-run stop: the robot is at the point before the rendezvous")
        add(f"SYNC_OUT{suffix} = NR")
        add("NEXT_NR = NR + 1")
        add(f"IF NEXT_NR > SYNC_LAST{suffix} THEN")
        add("NEXT_NR = 1", 2)
        add("ENDIF")
        add(f"WAIT FOR (SYNC_IN{suffix} == NR) OR (SYNC_IN{suffix} == NEXT_NR)")
        lines.append("END")
    return "\n".join(lines) + "\n"


def write(plan: Plan, out_dir: Path) -> list[Path]:
    """Write ``out_dir/<task>/weld_<task>.src`` and ``.dat`` for every robot."""
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for rp in plan.robots:
        task_dir = out_dir / rp.task
        task_dir.mkdir(parents=True, exist_ok=True)
        for suffix, text in ((".dat", write_dat(plan, rp)), (".src", write_src(plan, rp))):
            path = task_dir / f"{program_name(rp.task)}{suffix}"
            path.write_text(text, encoding="latin-1", newline="\r\n")  # the controller's own files are CRLF
            written.append(path)
    return written
