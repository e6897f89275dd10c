"""Independent re-checks of a `weldop plan` output folder, from the files alone plus the
cell: the contract's frame identity (base_frame . FK(q) . tool_tcp = wobj_uframe .
target) of every CSV row, joint limits and confdata, the RAPID targets, the program
order, and a whole-arm collision check of every programmed motion."""

import csv
import json

import numpy as np
import pytest

from rapid_checker import check_module
from weldop.geometry import quat_to_matrix, rotation_error
from weldop.kinematics import confdata, fk_flange, fk_tcp, ik_all
from weldop.report import CSV_COLUMNS


def calls(routine):
    """The instruction calls of a routine in program order, those in IF branches included."""
    from weldop.rapid.syntax import Call, statements

    return [st for st in statements(routine.body) if isinstance(st, Call)]


def first_name(call) -> str:
    """The name of a RAPID call's first positional argument."""
    return next(a.value.name for a in call.args if a.name is None)


def read_csv(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def frame(d):
    t = np.eye(4)
    t[:3, :3] = quat_to_matrix(d["quat_wxyz"])
    t[:3, 3] = np.array(d["xyz_mm"]) / 1000.0
    return t


def eio_signals(out_dir):
    """The signals of the output's I/O configuration fragment (EIO syntax), name -> RAPID type."""
    import re

    text = (out_dir / "EIO_weldop.cfg").read_text()
    assert text.startswith("EIO:CFG_1.0:") and "EIO_SIGNAL:" in text
    kinds = {"DO": "signaldo", "DI": "signaldi"}
    return {m[1]: kinds[m[2]] for m in re.finditer(r'-Name "([A-Za-z][A-Za-z0-9_]*)" -SignalType "(DO|DI)"', text)}


def check_linkage(out_dir, cell, robots):
    """Per task: every identifier is declared in the module or is a signal of the EIO
    fragment (rapid_checker), tool and work object are TASK PERS, and the task writes only
    its own robot's gun outputs."""
    signals = eio_signals(out_dir)
    for spec in cell.robots:
        mod = check_module((out_dir / spec.task / f"Weld_{spec.task}.mod").read_text(), signals)
        by_type = {d.type: d for d in mod.data}
        for t in ("tooldata", "wobjdata"):
            assert by_type[t].storage == "PERS" and by_type[t].task, (spec.task, t)
        gun = spec.gun_io
        own = {gun.close_output, gun.open_output}
        written = {c.args[0].value.name for r in mod.routines for c in calls(r) if c.routine == "SetDO"}
        if spec is cell.robots[0] and cell.process.cycle_done_output:  # the first task runs the cycle handshake
            written.discard(cell.process.cycle_done_output)
        assert written <= own, (spec.task, written - own)
        if cell.process.weld_routine == "generic":
            assert written == own


def check_rows(out_dir, cell, robots):
    """Every row of every robot's sequence.csv against kinematics, RAPID and plan.json."""
    s = json.loads((out_dir / "plan.json").read_text())
    signals = eio_signals(out_dir)
    for r_sum, robot in zip(s["robots"], robots):
        task = r_sum["task"]
        rows = read_csv(out_dir / task / "sequence.csv")
        with open(out_dir / task / "sequence.csv") as fh:
            assert fh.readline().strip().split(",")[: len(CSV_COLUMNS)] == CSV_COLUMNS
        mod = check_module((out_dir / task / f"Weld_{task}.mod").read_text(), signals)
        robtargets = {d.name: d.value for d in mod.data if d.type == "robtarget"}
        (tool,) = [d.value for d in mod.data if d.type == "tooldata"]  # the gun's tool frame, as the cell has it
        spec_tcp = robot.spec.tool.tcp
        assert tool[0] is True and np.allclose(np.array(tool[1][0]) / 1000.0, spec_tcp[:3, 3], atol=1e-6)
        assert rotation_error(quat_to_matrix(np.array(tool[1][1])), spec_tcp[:3, :3]) < 2e-6
        main = mod.routine("main")
        moved = [c.args[0].value.name for c in calls(main) if c.routine in ("MoveJ", "MoveL", "MoveAbsJ", "SpotL")]
        assert moved == ["jHome" if row["kind"] == "home" else row["target"] for row in rows]
        assert rows[0]["kind"] == rows[-1]["kind"] == "home"
        base, wobj, tcp = frame(r_sum["base_frame"]), frame(r_sum["wobj_uframe"]), frame(r_sum["tool_tcp"])
        assert np.allclose(tcp, spec_tcp, atol=1e-9)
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
                assert t1 - t0 == pytest.approx(cell.joint(int(row["joint_id"])).weld_time_s, abs=2e-3)
        assert weld_ids == r_sum["joints"]
        assert float(rows[-1]["t_end_s"]) == pytest.approx(r_sum["end_time_s"], abs=1e-3)
    welded = sorted(j for r in s["robots"] for j in r["joints"])
    assert welded == sorted(j.id for j in cell.joints)


def check_motions(out_dir, cell, robots):
    """Every programmed motion, re-planned from the rows alone, keeps the clearance margin
    whole-arm: MoveJ/MoveAbsJ as joint interpolation, MoveL along the TCP line (IK at
    5 mm, nearest solution), where only the electrode may come closer to the part; the
    joint moves keep the TCP above the floor."""
    from weldop.collision.arm import build_arm_collision
    from weldop.collision.motion import check_motion

    margin = cell.process.clearance_margin
    for robot in robots:
        ac = build_arm_collision(cell, robot)
        rows = read_csv(out_dir / robot.task / "sequence.csv")
        qs = [np.radians([float(r[f"q{k}_deg"]) for k in range(1, 7)]) for r in rows]
        for i in range(1, len(rows)):
            kind = rows[i]["kind"]
            if kind in ("weld", "retract"):
                a, b = rows[i - 1], rows[i]
                pa = np.array([float(a[c]) for c in ("x_mm", "y_mm", "z_mm")]) / 1000
                pb = np.array([float(b[c]) for c in ("x_mm", "y_mm", "z_mm")]) / 1000
                rot = quat_to_matrix([float(b[c]) for c in ("qw", "qx", "qy", "qz")])
                n = max(1, int(np.ceil(np.linalg.norm(pb - pa) / 0.005)))
                path, q = [qs[i - 1]], qs[i - 1]
                for t in np.linspace(0, 1, n + 1)[1:]:
                    pose = np.eye(4)
                    pose[:3, :3], pose[:3, 3] = rot, pa + t * (pb - pa)
                    q = min(ik_all(robot, cell.workpiece.pose @ pose), key=lambda s: np.abs(s.q - q).max()).q
                    path.append(q)
                assert np.abs(path[-1] - qs[i]).max() < 1e-4, (robot.task, rows[i]["target"])  # same configuration
                res = check_motion(ac, path, margin, tip_contact_allowed=True)
            else:
                res = check_motion(ac, [qs[i - 1], qs[i]], margin)
                # the air moves keep the TCP above the floor (docs/cell-file.md, floor_z_mm)
                line = qs[i - 1] + np.linspace(0.0, 1.0, 101)[:, None] * (qs[i] - qs[i - 1])
                lowest = min(fk_tcp(robot, q)[2, 3] for q in line)
                assert lowest >= cell.process.floor_z, (robot.task, rows[i]["target"], lowest)
            assert res.ok, (robot.task, rows[i]["target"], res.worst)


class LinearMove:
    """A programmed move as a joint-space line run at constant speed (one timing among
    all those the interlocks must hold for)."""

    def __init__(self, qa, qb, duration):
        self.qa, self.qb, self.duration = np.asarray(qa), np.asarray(qb), max(float(duration), 0.0)

    def at(self, t):
        if self.duration <= 0.0 or t >= self.duration:
            return self.qb
        return self.qa + (self.qb - self.qa) * max(t, 0.0) / self.duration

    @property
    def peak_velocity(self):
        return np.abs(self.qb - self.qa) / self.duration if self.duration > 0.0 else np.zeros(len(self.qa))


def controller_meets(plan):
    """The written rendezvous as the controllers run them, found independently of the
    planner: every task passes its WaitSyncTask names in program order, and a name
    fires when both tasks that have it are waiting at it (they fire in the order found).
    Returns meets (robot x, step of x, robot y, step of y); fails on a deadlock."""
    programs = []
    for rp in plan.robots:
        names = [(k, n) for k, s in enumerate(rp.steps) for n in s.interlocks]
        programs.append(names + [(len(rp.steps), n) for n in rp.end_interlocks])
    members = {}
    for r, prog in enumerate(programs):
        for k, n in prog:
            members.setdefault(n, []).append((r, k))
    assert all(len(m) == 2 for m in members.values()), members  # every rendezvous in two programs
    nxt = [0] * len(programs)
    out = []
    while any(i < len(p) for i, p in zip(nxt, programs)):
        fired = False
        for name, ((x, kx), (y, ky)) in members.items():
            if (nxt[x] < len(programs[x]) and programs[x][nxt[x]] == (kx, name)
                    and nxt[y] < len(programs[y]) and programs[y][nxt[y]] == (ky, name)):
                out.append((x, kx, y, ky))
                nxt[x] += 1
                nxt[y] += 1
                fired = True
        assert fired, "deadlock: every waiting task waits for a task that waits elsewhere"
    return out


def replayed_clearances(plan, arms, factors=((1.0, 1.0), (0.5, 1.0), (1.0, 0.5)), rendezvous=True, exact=False):
    """The robots' smallest distance (m, over every pair) with each robot's moves and
    dwells stretched by a factor (a speed override) along the programmed (straight joint)
    paths, the rendezvous of the written programs run as the controller runs
    WaitSyncTask (``controller_meets``; or ignored, ``rendezvous`` False): one figure per
    factor tuple (one factor per robot: the first two given, 1.0 for the others); exact
    below the margin (a bound above it), or ``exact`` everywhere."""
    from weldop.collision.pair import PairDistance
    from weldop.plan.schedule import Timeline, apply_meets, clock_clearance, clock_minimum

    n = len(plan.robots)
    meets = controller_meets(plan) if rendezvous else []
    out = []
    for factor in factors:
        factor = tuple(factor) + (1.0,) * (n - len(factor))
        tls = []
        for rp, f in zip(plan.robots, factor):
            steps = rp.steps
            segs = [LinearMove(steps[0].q, steps[0].q, 0.0)]
            segs += [LinearMove(a.q, b.q, f * (b.t_start - a.t_end)) for a, b in zip(steps[:-1], steps[1:])]
            tls.append(Timeline(segs, [f * (s.t_end - s.t_start) for s in steps], [0.0] * len(steps)))
        apply_meets(tls, meets)
        worst = float("inf")
        for x in range(n):
            for y in range(x + 1, n):
                pair = PairDistance(arms[x], arms[y])
                worst = min(worst, clock_minimum(tls[x], tls[y], pair) if exact
                            else clock_clearance(tls[x], tls[y], pair, plan.process.clearance_margin))
        out.append(worst)
    return out
