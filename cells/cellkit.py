"""Shared pieces of the bundled cells' generator scripts (``make_cell.py`` next to each
cell): sheet-metal boxes, an IRB 2400 with a spot-welding gun, and a writer that keeps
the output deterministic (binary STL of concatenated boxes, YAML in a fixed key order).

Units: millimetres and degrees, as in the cell file. Robot data: the ABB IRB 2400/16
product specification (reach 1.55 m, axis ranges as in ``abb_irb2400/irb2400.urdf``);
gun: a 12 kg servo gun modelled as a 140 mm body and a 40 mm electrode arm.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import trimesh
import yaml

T = 2.0  # sheet thickness, mm
URDF = "../abb_irb2400/irb2400.urdf"


def box(x0: float, x1: float, y0: float, y1: float, z0: float, z1: float) -> trimesh.Trimesh:
    """An axis-aligned box between the given bounds (mm)."""
    ext = [x1 - x0, y1 - y0, z1 - z0]
    centre = [(x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2]
    return trimesh.creation.box(extents=ext, transform=trimesh.transformations.translation_matrix(centre))


def plate(corner: np.ndarray, u: np.ndarray, v: np.ndarray, thickness: float = T) -> trimesh.Trimesh:
    """A sheet spanned by edge vectors u and v from ``corner`` (mm), ``thickness`` along u x v."""
    corner, u, v = (np.asarray(a, dtype=float) for a in (corner, u, v))
    n = np.cross(u, v)
    n = n / np.linalg.norm(n) * thickness
    pts = np.array([corner + a * u + b * v + c * n for a in (0, 1) for b in (0, 1) for c in (0, 1)])
    return trimesh.convex.convex_hull(pts)


def robot(task: str, xyz, rpy, tool: str, home=(0, -30, 0, 0, 60, 0), **extra) -> dict:
    doc = {
        "task": task, "urdf": URDF, "flange_frame": "tool0",
        "base_frame": {"xyz_mm": list(xyz), "rpy_deg": list(rpy)},
        "tool": {"name": tool, "tcp": {"xyz_mm": [0, 0, 250]}, "mass_kg": 12, "cog_mm": [0, 0, 100],
                 "geometry": [{"cylinder": {"radius_mm": 70, "length_mm": 150}, "pose": {"xyz_mm": [0, 0, 75]}},
                              {"box": {"size_mm": [40, 40, 90]}, "pose": {"xyz_mm": [0, 0, 195]}}]},
        "home_deg": list(home),
        "accel_limits_deg_s2": [600, 600, 600, 1500, 1500, 2000],
        "jerk_limits_deg_s3": [3000, 3000, 3000, 8000, 8000, 10000],
    }
    doc.update(extra)
    return doc


def joint(jid: int, xyz, normal, pose: int, **extra) -> dict:
    n = np.asarray(normal, dtype=float)
    n = n / np.linalg.norm(n)
    return {"id": jid, "position_mm": [round(float(c), 3) for c in xyz],
            "normal": [round(float(c), 6) for c in n], "pose": pose, **extra}


def write(folder: Path, header: str, doc: dict, parts: list[trimesh.Trimesh], mesh_name: str = "part.stl") -> None:
    """part mesh and cell.yaml into ``folder``; ``header`` becomes the file's leading comment."""
    mesh = trimesh.util.concatenate(parts)
    mesh.vertices = np.round(mesh.vertices, 6)
    mesh.export(folder / mesh_name, file_type="stl")
    text = "".join(f"# {line}\n" if line else "#\n" for line in header.strip().splitlines())
    text += yaml.safe_dump(doc, sort_keys=False, default_flow_style=None, width=120)
    (folder / "cell.yaml").write_text(text)
    print(f"wrote {folder / 'cell.yaml'} and {folder / mesh_name}")
