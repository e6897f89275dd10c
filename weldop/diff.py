"""``weldop diff OLD NEW``: what a change of cell or planner did to the programs.

Compares two output folders of ``weldop plan`` semantically, per task: weld order,
added/removed targets, target moves beyond the tolerances, confdata and joint
solution changes, tool, work object, speed/zone and home data, program flow and
cycle times. Reads plan.json, every task's sequence.csv and its RAPID modules.
"""

from __future__ import annotations

import csv
import difflib
import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from weldop.errors import InputError
from weldop.geometry import quat_to_matrix, rotation_error
from weldop.rapid.syntax import Call, RapidSyntaxError, Ref, parse_module


@dataclass
class TaskOutput:
    csv_rows: list[dict]
    data: dict  # name -> DataDecl across the task's modules
    flow: list[str]  # statements of every routine, as "routine: statement" text


@dataclass
class Output:
    summary: dict
    tasks: dict[str, TaskOutput]
    signals: list[str]  # the I/O configuration fragment's signal lines

def _read_output(folder: str | Path) -> Output:
    root = Path(folder)
    plan_file = root / "plan.json"
    if not plan_file.is_file():
        raise InputError(str(root), "plan.json", "expected a weldop plan output folder (plan.json not found)")
    try:
        summary = json.loads(plan_file.read_text(encoding="utf-8"))
        task_names = [str(r["task"]) for r in summary["robots"]]
    except (ValueError, KeyError, TypeError) as exc:
        raise InputError(str(plan_file), "robots", f"expected the plan.json of weldop plan ({exc})") from None
    tasks = {}
    for task in task_names:
        tdir = root / task
        csv_file = tdir / "sequence.csv"
        if not csv_file.is_file():
            raise InputError(str(csv_file), "", "expected the task's sequence.csv")
        try:
            with csv_file.open(newline="", encoding="utf-8") as fh:
                rows = list(csv.DictReader(fh))
        except (UnicodeDecodeError, csv.Error) as exc:
            raise InputError(str(csv_file), "", f"expected a UTF-8 CSV sequence report: {exc}") from None
        need = {"target", *(f"q{i}_deg" for i in range(1, 7))}
        if rows and not need <= set(rows[0]):
            raise InputError(str(csv_file), "", "expected the sequence.csv columns, missing "
                             + ", ".join(sorted(need - set(rows[0]))))
        data, flow = {}, []
        for mod_file in sorted(p for p in tdir.glob("*.mod") if p.is_file()):
            try:
                mod = parse_module(mod_file.read_text(encoding="latin-1"))
            except RapidSyntaxError as exc:
                raise InputError(str(mod_file), f"line {exc.line}", f"expected a RAPID module: {exc}") from None
            except RecursionError:
                raise InputError(str(mod_file), "", "expected a RAPID module (brackets nested too deeply)") from None
            data.update({d.name: d for d in mod.data})
            for routine in mod.routines:
                flow += [f"{routine.name}: {_statement_text(st)}" for st in routine.body]
        tasks[task] = TaskOutput(rows, data, flow)
    signals = []
    for cfg in sorted(root.glob("*.cfg")):
        signals += [f"{cfg.name}: {ln.strip()}" for ln in cfg.read_text(encoding="latin-1").splitlines()
                    if ln.strip().startswith("-Name")]
    return Output(summary, tasks, signals)


def _value_text(v) -> str:
    if isinstance(v, list):
        return "[" + ",".join(_value_text(x) for x in v) + "]"
    if isinstance(v, Ref):
        return v.name
    if isinstance(v, bool):
        return "TRUE" if v else "FALSE"
    if isinstance(v, float):
        return f"{v:g}"
    return f'"{v}"'


def _statement_text(st) -> str:
    if isinstance(st, Call):
        parts = []
        for a in st.args:
            if a.name is None:
                parts.append(_value_text(a.value))
            else:
                parts.append(f"\\{a.name}" + ("" if a.value is None else ":=" + _value_text(a.value)))
        return f"{st.routine} " + ", ".join(parts)
    return f"{st.target} := {_value_text(st.value)}"


def _frame_delta(a, b) -> tuple[float, float]:
    """(position mm, angle deg) between two [[x,y,z],[q1..q4]] frames."""
    dp = float(np.linalg.norm(np.subtract(a[0], b[0])))
    da = math.degrees(rotation_error(quat_to_matrix(a[1]), quat_to_matrix(b[1])))
    return dp, da


def _frames_in(value, path=()):
    """Paths of the [[x,y,z],[q1,q2,q3,q4]] frames inside a RAPID value."""
    if isinstance(value, list):
        if (len(value) == 2 and isinstance(value[0], list) and isinstance(value[1], list)
                and len(value[0]) == 3 and len(value[1]) == 4
                and all(isinstance(x, float) for x in value[0] + value[1])):
            yield path
            return
        for i, v in enumerate(value):
            yield from _frames_in(v, path + (i,))


def _get(value, path):
    for i in path:
        value = value[i]
    return value


def _scalars_outside_frames(value, frames, path=()):
    if path in frames:
        return
    if isinstance(value, list):
        for i, v in enumerate(value):
            yield from _scalars_outside_frames(v, frames, path + (i,))
    else:
        yield path, value


def _compare_data(name: str, old, new, tol_mm: float, tol_deg: float) -> list[str]:
    """Data other than robtargets: frames within the tolerances, everything else exact."""
    if old.type != new.type:
        return [f"{name}: type {old.type} -> {new.type}"]
    if old.type == "jointtarget":
        dq = np.max(np.abs(np.subtract(old.value[0], new.value[0])))
        return [f"{name}: joint values changed by up to {dq:.4f} deg"] if dq > tol_deg else []
    frames = set(_frames_in(old.value)) if isinstance(old.value, list) else set()
    if frames != (set(_frames_in(new.value)) if isinstance(new.value, list) else set()):
        return [f"{name}: {_value_text(old.value)} -> {_value_text(new.value)}"]
    out = []
    for p in sorted(frames):
        dp, da = _frame_delta(_get(old.value, p), _get(new.value, p))
        if dp > tol_mm or da > tol_deg:
            out.append(f"{name}: frame moved {dp:.3f} mm, turned {da:.3f} deg")
    old_s, new_s = list(_scalars_outside_frames(old.value, frames)), list(_scalars_outside_frames(new.value, frames))
    if [p for p, _ in old_s] != [p for p, _ in new_s] or any(
        (a != b) if not (isinstance(a, float) and isinstance(b, float)) else abs(a - b) > 1e-9
        for (_, a), (_, b) in zip(old_s, new_s)
    ):
        out.append(f"{name}: {_value_text(old.value)} -> {_value_text(new.value)}")
    return out


def _changed_lines(old: list[str], new: list[str]) -> list[str]:
    """The lines removed ("-...") and added ("+...") between two line lists."""
    return [ln for ln in difflib.unified_diff(old, new, lineterm="", n=0)
            if ln[:1] in "+-" and not ln.startswith(("+++", "---"))]


def _compare_task(task: str, old: TaskOutput, new: TaskOutput, tol_mm: float, tol_deg: float) -> list[str]:
    out = []
    old_t = {n: d for n, d in old.data.items() if d.type == "robtarget"}
    new_t = {n: d for n, d in new.data.items() if d.type == "robtarget"}
    added, removed = sorted(set(new_t) - set(old_t)), sorted(set(old_t) - set(new_t))
    if added:
        out.append("targets added: " + " ".join(added))
    if removed:
        out.append("targets removed: " + " ".join(removed))
    for name in sorted(set(old_t) & set(new_t)):
        a, b = old_t[name].value, new_t[name].value
        if not (isinstance(a, list) and isinstance(b, list) and len(a) == len(b) == 4):
            out.append(f"target {name}: value {_value_text(a)} -> {_value_text(b)}")
            continue
        if a[3] != b[3]:
            out.append(f"target {name} external axes {_value_text(a[3])} -> {_value_text(b[3])}")
        dp, da = _frame_delta(a, b)
        if dp > tol_mm or da > tol_deg:
            out.append(f"target {name} moved {dp:.3f} mm, turned {da:.3f} deg")
        if a[2] != b[2]:
            fmt = lambda c: "[" + ",".join(str(int(x)) for x in c) + "]"  # noqa: E731
            out.append(f"target {name} confdata {fmt(a[2])} -> {fmt(b[2])}")
    old_q = {r["target"]: r for r in old.csv_rows}
    new_q = {r["target"]: r for r in new.csv_rows}
    cols = [f"q{i}_deg" for i in range(1, 7)]
    for name in sorted(set(old_q) & set(new_q)):
        dq = max(abs(float(old_q[name][c]) - float(new_q[name][c])) for c in cols)
        if dq > tol_deg:
            out.append(f"target {name} joint solution changed by up to {dq:.3f} deg")
    for name in sorted(set(old.data) | set(new.data)):
        a, b = old.data.get(name), new.data.get(name)
        if (a is not None and a.type == "robtarget") or (b is not None and b.type == "robtarget"):
            continue
        if a is None or b is None:
            d = a or b
            out.append(f"{d.type} {name} {'added' if a is None else 'removed'}")
            continue
        out += _compare_data(f"{a.type} {name}", a, b, tol_mm, tol_deg)
    if old.flow != new.flow:
        delta = _changed_lines(old.flow, new.flow)
        out.append(f"program flow: {len(delta)} statement lines differ")
        out += ["  " + ln for ln in delta[:12]]
        if len(delta) > 12:
            out.append(f"  ... {len(delta) - 12} more")
    return out


def diff_outputs(old_dir, new_dir, *, tol_mm: float = 0.01, tol_deg: float = 0.01,
                 tol_s: float = 0.001) -> list[tuple[str, str]]:
    """Differences as (section, message); empty when equal within the tolerances."""
    old, new = _read_output(old_dir), _read_output(new_dir)
    changes: list[tuple[str, str]] = []
    so, sn = old.summary, new.summary
    for key in ("cell", "seed", "timing_model", "postprocessor", "input_sha256"):
        if so.get(key) != sn.get(key):
            changes.append(("plan", f"{key}: {so.get(key)} -> {sn.get(key)}"))
    a, b = so.get("robot_clearance_mm"), sn.get("robot_clearance_mm")
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and abs(a - b) > tol_mm:
        changes.append(("plan", f"robot_clearance_mm: {a:.1f} -> {b:.1f}"))
    for ln in _changed_lines(old.signals, new.signals):
        changes.append(("I/O", f"signal {'added' if ln[0] == '+' else 'removed'}: {ln[1:]}"))
    for key in ("makespan_s", "paper_makespan_s"):
        a, b = so.get(key, 0.0), sn.get(key, 0.0)
        if abs(a - b) > tol_s:
            changes.append(("plan", f"{key}: {a:.3f} -> {b:.3f} ({b - a:+.3f} s)"))
    ro = {r["task"]: r for r in so["robots"]}
    rn = {r["task"]: r for r in sn["robots"]}
    for task in sorted(set(ro) - set(rn)):
        changes.append((task, "task removed"))
    for task in sorted(set(rn) - set(ro)):
        changes.append((task, "task added"))
    for task in [t for t in ro if t in rn]:
        a, b = ro[task], rn[task]
        if a["joints"] != b["joints"]:
            moved_in = [j for j in b["joints"] if j not in a["joints"]]
            moved_out = [j for j in a["joints"] if j not in b["joints"]]
            changes.append((task, "weld order: " + " ".join(map(str, a["joints"])) + " -> "
                            + " ".join(map(str, b["joints"]))))
            if moved_in:
                changes.append((task, "joints gained: " + " ".join(map(str, moved_in))))
            if moved_out:
                changes.append((task, "joints lost: " + " ".join(map(str, moved_out))))
        for key in ("end_time_s", "paper_time_s", "weld_time_s", "waits_s"):
            if abs(a.get(key, 0.0) - b.get(key, 0.0)) > tol_s:
                changes.append((task, f"{key}: {a.get(key, 0.0):.3f} -> {b.get(key, 0.0):.3f}"))
        if abs(a.get("path_length_mm", 0.0) - b.get("path_length_mm", 0.0)) > tol_mm:
            changes.append((task, f"path_length_mm: {a['path_length_mm']:.3f} -> {b['path_length_mm']:.3f}"))
        for key in ("base_frame", "wobj_uframe", "tool_tcp"):
            fa, fb = a.get(key), b.get(key)
            if fa and fb:
                dp, da = _frame_delta([fa["xyz_mm"], fa["quat_wxyz"]], [fb["xyz_mm"], fb["quat_wxyz"]])
                if dp > tol_mm or da > tol_deg:
                    changes.append((task, f"{key} moved {dp:.3f} mm, turned {da:.3f} deg"))
        changes += [(task, m) for m in _compare_task(task, old.tasks[task], new.tasks[task], tol_mm, tol_deg)]
    return changes


def format_diff(old_dir, new_dir, changes: list[tuple[str, str]]) -> str:
    lines = [f"weldop diff {old_dir} {new_dir}"]
    section = None
    for sec, msg in changes:
        if sec != section:
            lines.append(f"{sec}:")
            section = sec
        lines.append(f"  {msg}")
    lines.append(f"{len(changes)} difference(s)" if changes else "no differences within tolerance")
    return "\n".join(lines)
