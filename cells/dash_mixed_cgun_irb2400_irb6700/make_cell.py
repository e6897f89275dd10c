"""Builds part.stl and cell.yaml: a car dash panel (firewall, 1.4 x 0.6 m, standing upright)
with a cowl flange along its top and a reinforcement bracket on each face, welded by an
IRB 2400 with an angled C-gun in front of it and an IRB 6700 with an X-gun behind it.

Two robot models in one station, each with its own axis limits, and a tool whose TCP
is not on the flange axis: the C-gun's electrode sits 120 mm off the flange axis and
leans 25 deg, so its tool frame is turned (ABB tooldata with a rotation). The panel's
fixture holds it leaning 3 deg forward and turned 90 deg in the cell (the workpiece frame,
RAPID's user frame, turned and tilted; the robots and stands placed round it), its
middle clamp an STL mesh. Welds: the
front bracket and the panel's front face (normal -x, robot 1), the back bracket and
back face (normal +x, robot 2), the cowl flange from above (shared, pose 0).
Run ``python make_cell.py`` to rebuild; the output is deterministic.
"""

import sys
from pathlib import Path

import numpy as np
import trimesh

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from cellkit import Joints, T, box, robot, write, xgun_robot  # noqa: E402

HERE = Path(__file__).resolve().parent
PART_RPY = [0, -3, 90]  # deg: leaning 3 deg about the panel's long axis (its top towards robot 1), then turned 90 deg


def in_cell(x: float, y: float) -> list[float]:
    """A floor point (mm) given in the part's unturned layout, turned 90 deg with it."""
    return [-y, x]


def cgun_robot(task: str, xyz, yaw: float, tool: str) -> dict:
    """``cellkit.robot`` with a 14 kg C-gun: body along the flange axis, the electrode arm
    reaching 120 mm to the side, its TCP leaning 25 deg about the flange x axis."""
    doc = robot(task, xyz, [0, 0, yaw], tool)
    doc["tool"] = {"name": tool, "tcp": {"xyz_mm": [0, -120, 300], "rpy_deg": [25, 0, 0]}, "mass_kg": 14,
                   "cog_mm": [0, -40, 110],
                   "geometry": [{"cylinder": {"radius_mm": 70, "length_mm": 160}, "pose": {"xyz_mm": [0, 0, 80]}},
                                {"box": {"size_mm": [40, 150, 40]}, "pose": {"xyz_mm": [0, -65, 180]}},
                                {"box": {"size_mm": [40, 40, 100]}, "pose": {"xyz_mm": [0, -120, 230]}}]}
    return doc


def clamp_mesh() -> trimesh.Trimesh:
    """The middle clamp as a mesh fixture (the others are boxes): an L-shaped post, 60 mm
    square and 590 mm high on a 200 mm foot 30 mm thick, the L drawn in x-z and 60 mm
    deep in y (watertight: its distances are signed)."""
    outline = [(-30, 0), (170, 0), (170, 30), (30, 30), (30, 590), (-30, 590)]  # mm, x-z
    vertices = [(x, y, z) for y in (-30, 30) for x, z in outline]
    caps = [(0, 1, 2), (0, 2, 3), (0, 3, 4), (0, 4, 5)]
    faces = [c[::-1] for c in caps] + [tuple(6 + k for k in c) for c in caps]
    for k in range(6):  # the sides, two triangles each
        a, b = k, (k + 1) % 6
        faces += [(a, b, 6 + b), (a, 6 + b, 6 + a)]
    mesh = trimesh.Trimesh(np.array(vertices, dtype=float), np.array(faces), process=True)
    mesh.fix_normals()
    assert mesh.is_watertight and mesh.volume > 0
    return mesh


def parts():
    return [
        box(-T, 0, -700, 700, 0, 600),  # the panel, standing in the y-z plane
        box(0, 110, -700, 700, 600 - T, 600),  # cowl flange along its top, towards +x
        box(-90, -T, -450, -150, 300, 300 + T),  # front bracket: a shelf on the front face
        box(-90 - T, -90, -450, -150, 200, 300 + T),  # and its lip hanging down
        box(0, 80, 150, 450, 250, 250 + T),  # back bracket: a shelf on the back face
        box(80, 80 + T, 150, 450, 150, 250 + T),  # and its lip
    ]


def joints():
    out = Joints()
    add = out.add
    for y in (-600, -350, -100, 150, 400, 600):  # panel's front face, upper row
        add([-T, y, 450], [-1, 0, 0], 1)
    for y in (-420, -300, -180):  # front bracket's lip
        add([-90 - T, y, 250], [-1, 0, 0], 1)
    for y in (-550, 0, 550):  # front face, lower row
        add([-T, y, 120], [-1, 0, 0], 1)
    for y in (-600, -250, 100, 600):  # back face, upper row
        add([0, y, 450], [1, 0, 0], 1)
    for y in (180, 300, 420):  # back bracket's lip
        add([80 + T, y, 200], [1, 0, 0], 1)
    for y in (-450, 50, 550):  # back face, lower row
        add([0, y, 120], [1, 0, 0], 1)
    for y in (-650, -400, -150, 150, 400, 650):  # cowl flange from above, shared
        add([60, y, 600], [0, 0, 1], 0)
    return out.rows


def cell():
    return {
        "name": "dash_mixed_cgun_irb2400_irb6700",
        "seed": 1,
        "process": {"approach_distance_mm": 50, "clearance_margin_mm": 12},
        "robots": [cgun_robot("T_ROB1", in_cell(-1000, 0) + [0], 90, "tCGun1"),
                   xgun_robot("T_ROB2", in_cell(1800, 0) + [0], -90, "tXGun2")],
        "workpiece": {"mesh": "part.stl", "mesh_units": "mm", "pose": {"xyz_mm": [0, 0, 600], "rpy_deg": PART_RPY}},
        "fixtures": [
            *({"name": name, "box": {"size_mm": [120, 120, 590]},
               "pose": {"xyz_mm": in_cell(40, y) + [295], "rpy_deg": [0, 0, 90]}}
              for name, y in (("panel_stand_left", -620), ("panel_stand_right", 620))),
            {"name": "panel_clamp_mid", "mesh": "clamp_mid.stl", "mesh_units": "mm",
             "pose": {"xyz_mm": in_cell(30, 0) + [0], "rpy_deg": [0, 0, 90]}},
        ],
        "weld_joints": joints(),
    }


if __name__ == "__main__":
    write(HERE, __doc__, cell(), parts())
    clamp = clamp_mesh()
    clamp.vertices = np.round(clamp.vertices, 6)
    clamp.export(HERE / "clamp_mid.stl", file_type="stl")
    print(f"wrote {HERE / 'clamp_mid.stl'}")
