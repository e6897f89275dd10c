"""The CSV sequence report (one per robot) and plan.json: the output contract of DESIGN.md."""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path

from weldop import __version__
from weldop.geometry import matrix_to_quat, pose_to_mm_quat
from weldop.plan.model import Plan, RobotPlan
from weldop.units import deg, mm, quat

CSV_COLUMNS = [
    "step", "kind", "joint_id", "target", "x_mm", "y_mm", "z_mm", "qw", "qx", "qy", "qz",
    "q1_deg", "q2_deg", "q3_deg", "q4_deg", "q5_deg", "q6_deg", "cf1", "cf4", "cf6", "cfx",
    "pose", "t_start_s", "t_end_s", "clearance_mm", "quadrant_boundary",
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
               f"{s.clearance * 1000.0:.1f}", "" if s.kind == "home" else quadrant_boundary(s.q)]
        )
    return buf.getvalue()


def _frame(t) -> dict:
    xyz, q = pose_to_mm_quat(t)
    return {"xyz_mm": [round(v, 6) + 0.0 for v in xyz], "quat_wxyz": [round(v, 9) + 0.0 for v in q]}


def plan_summary(plan: Plan, postprocessor: str) -> dict:
    return {
        "cell": plan.cell.name,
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
                "base_frame": _frame(rp.robot.spec.base),
                "wobj_uframe": _frame(plan.cell.workpiece.pose),
                "tool_tcp": _frame(rp.robot.spec.tool.tcp),
            }
            for rp in plan.robots
        ],
        "robot_clearance_mm": round(plan.robot_clearance * 1000.0, 3) if plan.robot_clearance != float("inf") else None,
        "interlocks": list(plan.interlocks),
        "unreached": list(plan.unreached),
        "assignment_trace": list(plan.assignment_trace),
        "notes": list(plan.notes),
    }


def write_reports(plan: Plan, out_dir: Path, postprocessor: str) -> list[Path]:
    written = []
    for rp in plan.robots:
        p = out_dir / rp.task / "sequence.csv"
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(sequence_csv(rp), encoding="utf-8", newline="")
        written.append(p)
    p = out_dir / "plan.json"
    p.write_text(json.dumps(plan_summary(plan, postprocessor), indent=2) + "\n", encoding="utf-8")
    written.append(p)
    return written
