"""The CSV sequence report (one per robot) and plan.json: the output contract of
docs/DESIGN.md. plan.json holds the whole Plan (every step, the tool, gun and process
data the post-processors read), so ``plan_from_json`` gives back the Plan a
post-processor writes the same programs from."""

from __future__ import annotations

import csv
import dataclasses
import io
import json
import math
from pathlib import Path

import numpy as np

from weldop import __version__
from weldop.cell.model import Gun, ProcessSettings
from weldop.geometry import matrix_to_quat, pose_to_mm_quat, quat_to_matrix
from weldop.plan.model import Plan, RobotPlan, Step, ToolLoad
from weldop.units import deg, mm, quat

CSV_COLUMNS = [
    "step", "kind", "joint_id", "target", "x_mm", "y_mm", "z_mm", "qw", "qx", "qy", "qz",
    "q1_deg", "q2_deg", "q3_deg", "q4_deg", "q5_deg", "q6_deg", "cf1", "cf4", "cf6", "cfx",
    "pose", "t_start_s", "t_end_s", "clearance_mm", "quadrant_boundary", "joint_label",
]
BOUNDARY = math.radians(0.01)  # an axis 1/4/6 this close to a multiple of 90 deg: its confdata digit may flip


def quadrant_boundary(q) -> str:
    """Axes 1, 4 and 6 whose value lies within 0.01 deg of a multiple of 90 deg (e.g. "4"):
    the controller's own IK may land in the neighbouring quadrant, so ConfJ/ConfL could stop."""
    near = [k + 1 for k in (0, 3, 5) if abs(q[k] - round(q[k] / (math.pi / 2)) * (math.pi / 2)) < BOUNDARY]
    return " ".join(map(str, near))


def sequence_csv(rp: RobotPlan) -> str:
    """One row per programmed target in program order; x..qz exactly as written in RAPID."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(CSV_COLUMNS)
    for i, s in enumerate(rp.steps):
        q = matrix_to_quat(s.pose[:3, :3])
        w.writerow(
            [i, s.kind, "" if s.joint_id is None else s.joint_id, s.target]
            + [mm(v) for v in s.pose[:3, 3]]
            + [quat(v) for v in q]
            + [deg(v) for v in s.q]
            + list(s.conf)
            + ["" if s.tong_pose is None else s.tong_pose, f"{s.t_start:.3f}", f"{s.t_end:.3f}",
               f"{s.clearance * 1000.0:.1f}", "" if s.kind == "home" else quadrant_boundary(s.q), s.label]
        )
    return buf.getvalue()


def _frame(t) -> dict:
    xyz, q = pose_to_mm_quat(t)
    return {"xyz_mm": [round(v, 6) + 0.0 for v in xyz], "quat_wxyz": [round(v, 9) + 0.0 for v in q]}


def _exact_frame(t) -> dict:
    """A pose at full float precision (mm, quaternion), so the programs come back byte for byte."""
    xyz, q = pose_to_mm_quat(t)
    return {"xyz_mm": xyz, "quat_wxyz": q}


def _pose(frame: dict) -> np.ndarray:
    t = np.eye(4)
    t[:3, :3] = quat_to_matrix(np.asarray(frame["quat_wxyz"], dtype=float))
    t[:3, 3] = np.asarray(frame["xyz_mm"], dtype=float) / 1000.0
    return t


def _rounded_mm(metres: float) -> float | None:
    return None if math.isinf(metres) else round(metres * 1000.0, 3)


def _mm_or_none(metres: float) -> float | None:
    return None if math.isinf(metres) else metres * 1000.0


# ProcessSettings fields in SI written in mm, mm/s or deg: field -> (plan.json key, factor); others as they are
PROCESS_UNITS = {name: (f"{name}_mm", 1000.0) for name in (
    "air_zone", "approach_zone", "approach_distance", "safety_distance", "clearance_margin", "floor_z",
    "grid_pitch", "obstacle_threshold")}
PROCESS_UNITS.update({name: (f"{name}_mm_s", 1000.0) for name in ("tcp_speed", "approach_speed", "home_speed")})
PROCESS_UNITS["home_tolerance"] = ("home_tolerance_deg", 180.0 / math.pi)


def _process(proc: ProcessSettings) -> dict:
    out = {}
    for f in dataclasses.fields(proc):
        key, factor = PROCESS_UNITS.get(f.name, (f.name, None))
        out[key] = getattr(proc, f.name) * factor if factor else getattr(proc, f.name)
    return out


def _step(s: Step) -> dict:
    return {"kind": s.kind, "target": s.target, "joint_id": s.joint_id, **_exact_frame(s.pose),
            "q_deg": [math.degrees(v) for v in s.q], "conf": list(s.conf), "move": s.move, "speed": s.speed,
            "zone": s.zone, "t_start_s": s.t_start, "t_end_s": s.t_end, "weld_time_s": s.weld_time,
            "tong_pose": s.tong_pose, "length_mm": s.length * 1000.0, "clearance_mm": _mm_or_none(s.clearance),
            "reversal": s.reversal, "interlocks": list(s.interlocks), "label": s.label}


def plan_summary(plan: Plan, postprocessor: str) -> dict:
    return {
        "cell": plan.cell_name,
        "weldop_version": __version__,
        "seed": plan.seed,
        "makespan_s": round(plan.makespan, 6),
        "paper_makespan_s": round(plan.paper_makespan, 6),
        "timing_model": plan.timing_model,
        "input_sha256": plan.input_hash,
        "postprocessor": postprocessor,
        "robots": [
            {
                "task": rp.task,
                "joints": list(rp.joints),
                "path_length_mm": round(rp.path_length * 1000.0, 6),
                "end_time_s": round(rp.end_time, 6),
                "paper_time_s": round(rp.paper_time, 6),
                "weld_time_s": round(rp.weld_time, 6),
                "waits_s": round(rp.waits, 6),
                "min_clearance_mm": round(rp.min_clearance * 1000.0, 3),
                "base_frame": _frame(rp.base),
                "wobj_uframe": _frame(plan.wobj),
                "tool_tcp": _frame(rp.tool.tcp),
            }
            for rp in plan.robots
        ],
        "robot_clearance_mm": _rounded_mm(plan.robot_clearance),
        "robot_clearance_any_timing_mm": _rounded_mm(plan.robot_clearance_any_timing),
        "interlocks": list(plan.interlocks),
        "unreached": list(plan.unreached),
        "assignment_trace": list(plan.assignment_trace),
        "notes": list(plan.notes),
        "plan": plan_data(plan),
    }


def plan_data(plan: Plan) -> dict:
    """The Plan at full precision (mm, degrees, seconds): what ``plan_from_json`` reads."""
    return {
        "cell": plan.cell_name, "seed": plan.seed, "timing_model": plan.timing_model,
        "input_sha256": plan.input_hash, "wobj_uframe": _exact_frame(plan.wobj), "process": _process(plan.process),
        "unreached": list(plan.unreached), "notes": list(plan.notes), "interlocks": list(plan.interlocks),
        "robot_clearance_mm": _mm_or_none(plan.robot_clearance), "assignment_trace": list(plan.assignment_trace),
        "robot_clearance_any_timing_mm": _mm_or_none(plan.robot_clearance_any_timing),
        "robots": [{
            "task": rp.task, "base_frame": _exact_frame(rp.base), "home_deg": [math.degrees(v) for v in rp.home],
            "tool": {"name": rp.tool.name, **_exact_frame(rp.tool.tcp), "mass_kg": rp.tool.mass_kg,
                     "cog_mm": [c * 1000.0 for c in rp.tool.cog], "inertia_kgm2": list(rp.tool.inertia)},
            "gun": dataclasses.asdict(rp.gun), "joints": list(rp.joints),
            "path_length_mm": rp.path_length * 1000.0, "end_time_s": rp.end_time, "paper_time_s": rp.paper_time,
            "weld_time_s": rp.weld_time, "waits_s": rp.waits, "min_clearance_mm": _mm_or_none(rp.min_clearance),
            "end_interlocks": list(rp.end_interlocks), "steps": [_step(s) for s in rp.steps],
        } for rp in plan.robots],
    }


def _metres(value: float | None) -> float:
    return float("inf") if value is None else value / 1000.0


def plan_from_json(data: dict) -> Plan:
    """The Plan of a plan.json (its ``plan`` key): the post-processors write the same bytes from it.
    Raises KeyError/TypeError/ValueError on a file that is not weldop's."""
    d = data["plan"]
    proc = {}
    for f in dataclasses.fields(ProcessSettings):
        key, factor = PROCESS_UNITS.get(f.name, (f.name, None))
        proc[f.name] = d["process"][key] / factor if factor else d["process"][key]
    robots = []
    for r in d["robots"]:
        t = r["tool"]
        tool = ToolLoad(t["name"], _pose(t), float(t["mass_kg"]), tuple(c / 1000.0 for c in t["cog_mm"]),
                        tuple(float(v) for v in t["inertia_kgm2"]))
        steps = tuple(Step(s["kind"], s["target"], s["joint_id"], _pose(s), np.radians(np.asarray(s["q_deg"], float)),
                           tuple(int(c) for c in s["conf"]), s["move"], s["speed"], s["zone"], float(s["t_start_s"]),
                           float(s["t_end_s"]), float(s["weld_time_s"]), s["tong_pose"], s["length_mm"] / 1000.0,
                           _metres(s["clearance_mm"]), bool(s["reversal"]), tuple(s["interlocks"]),
                           str(s.get("label", "")))
                      for s in r["steps"])
        robots.append(RobotPlan(r["task"], _pose(r["base_frame"]), np.radians(np.asarray(r["home_deg"], float)), tool,
                                Gun(**r["gun"]), tuple(r["joints"]), steps, r["path_length_mm"] / 1000.0,
                                float(r["end_time_s"]), float(r["paper_time_s"]), float(r["weld_time_s"]),
                                waits=float(r["waits_s"]), min_clearance=_metres(r["min_clearance_mm"]),
                                end_interlocks=tuple(r["end_interlocks"])))
    return Plan(d["cell"], _pose(d["wobj_uframe"]), ProcessSettings(**proc), int(d["seed"]), tuple(robots),
                d["timing_model"], d["input_sha256"], tuple(d["unreached"]), tuple(d["notes"]),
                tuple(d["interlocks"]), _metres(d["robot_clearance_mm"]), tuple(d["assignment_trace"]),
                _metres(d["robot_clearance_any_timing_mm"]))


def plan_json(plan: Plan, postprocessor: str) -> str:
    """plan.json's text: the summary keys indented, each step of the full plan on one line."""
    summary = plan_summary(plan, postprocessor)
    steps = {}
    for k, r in enumerate(summary["plan"]["robots"]):
        steps[f"@steps{k}@"] = r["steps"]
        r["steps"] = f"@steps{k}@"
    text = json.dumps(summary, indent=2)
    for mark, rows in steps.items():
        pad = " " * 10
        body = (",\n" + pad).join(json.dumps(row, separators=(", ", ": ")) for row in rows)
        text = text.replace(f'"{mark}"', "[\n" + pad + body + "\n" + " " * 8 + "]" if rows else "[]")
    return text + "\n"


def write_reports(plan: Plan, out_dir: Path, postprocessor: str) -> list[Path]:
    written = []
    for rp in plan.robots:
        p = out_dir / rp.task / "sequence.csv"
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(sequence_csv(rp), encoding="utf-8", newline="")
        written.append(p)
    p = out_dir / "plan.json"
    p.write_text(plan_json(plan, postprocessor), encoding="utf-8")
    written.append(p)
    return written
