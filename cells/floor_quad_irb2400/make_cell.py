"""Builds part.stl and cell.yaml: a long floor (2.4 x 0.8 m, side sills, a centre
tunnel) welded by four IRB 2400, two on each side: robots 1 and 3 at -y, robots 2 and 4
at +y, each pair 1.3 m apart along the floor.

Every joint is either-pose (0): the floor rows are shared by the two robots of a side
in the middle, the tunnel top by robots across it, so neighbours and opposite robots
both need rendezvous (six pairs of robots).
Run ``python make_cell.py`` to rebuild; the output is deterministic.
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from cellkit import Joints, T, box, robot, write  # noqa: E402

HERE = Path(__file__).resolve().parent


def parts():
    return [
        box(-1200, 1200, -400, 400, -T, 0),  # floor, top face z = 0
        box(-1200, 1200, -400 - T, -400, -T, 100),  # sill, -y
        box(-1200, 1200, 400, 400 + T, -T, 100),  # sill, +y
        box(-1200, 1200, -80, 80, 120 - T, 120),  # tunnel top
        box(-1200, 1200, -80, -80 + T, 0, 120),  # tunnel walls
        box(-1200, 1200, 80 - T, 80, 0, 120),
    ]


def joints():
    out = Joints()
    up = [0, 0, 1]
    for x in range(-1050, 1051, 300):  # floor rows either side of the tunnel
        out.add([x, -250, 0], up, 0)
        out.add([x + 50, 250, 0], up, 0)
    for x in (-900, -450, 0, 450, 900):  # tunnel top
        out.add([x, 0, 120], up, 0)
    return out.rows


def cell():
    return {
        "name": "floor_quad_irb2400",
        "seed": 1,
        "process": {"approach_distance_mm": 50, "clearance_margin_mm": 10},
        "robots": [robot("T_ROB1", [-650, -1150, 0], [0, 0, 90], "tGun1"),
                   robot("T_ROB2", [-650, 1150, 0], [0, 0, -90], "tGun2"),
                   robot("T_ROB3", [650, -1150, 0], [0, 0, 90], "tGun3"),
                   robot("T_ROB4", [650, 1150, 0], [0, 0, -90], "tGun4")],
        "workpiece": {"mesh": "part.stl", "mesh_units": "mm", "pose": {"xyz_mm": [0, 0, 700]}},
        "fixtures": [
            {"name": "support_front", "box": {"size_mm": [120, 300, 698]}, "pose": {"xyz_mm": [-1100, 0, 349]}},
            {"name": "support_middle", "box": {"size_mm": [120, 300, 698]}, "pose": {"xyz_mm": [0, 0, 349]}},
            {"name": "support_rear", "box": {"size_mm": [120, 300, 698]}, "pose": {"xyz_mm": [1100, 0, 349]}},
        ],
        "weld_joints": joints(),
    }


if __name__ == "__main__":
    write(HERE, __doc__, cell(), parts())
