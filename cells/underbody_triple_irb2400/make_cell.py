"""Builds part.stl and cell.yaml: a rear underbody (1.6 x 0.8 m floor with side sills and
a cross member at the rear end) welded by three IRB 2400: robots 1 and 2 facing each
other across the floor, robot 3 at the rear end, over the cross member's top flange.

Every joint is either-pose (0), most reached by two or three robots: the assignment
balances three robots, and the floor's centre line and rear corners are where the
robots' units conflict, so every pair of robots gets its own rendezvous.
Run ``python make_cell.py`` to rebuild; the output is deterministic.
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from cellkit import Joints, T, box, robot, write  # noqa: E402

HERE = Path(__file__).resolve().parent


def parts():
    return [
        box(-800, 800, -400, 400, -T, 0),  # floor, top face z = 0
        box(-800, 800, -400 - T, -400, -T, 100),  # sill, -y
        box(-800, 800, 400, 400 + T, -T, 100),  # sill, +y
        box(600, 600 + T, -400, 400, 0, 150),  # cross member at the rear end (x = +600): a wall ...
        box(600, 690, -400, 400, 150 - T, 150),  # ... and its top flange, towards robot 3
    ]


def joints():
    out = Joints()
    up = [0, 0, 1]
    for x in (-650, -400, -150, 100, 350):  # floor rows either side of the centre line
        out.add([x, -250, 0], up, 0)
        out.add([x + 60, 250, 0], up, 0)
    for x in (-500, -200, 100, 400):  # floor centre line: robots 1 and 2 from either side, 3 from the end
        out.add([x, 0, 0], up, 0)
    for y in (-250, -80, 80, 250):  # the cross member's top flange
        out.add([650, y, 150], up, 0)
    return out.rows


def cell():
    return {
        "name": "underbody_triple_irb2400",
        "seed": 1,
        "process": {"approach_distance_mm": 50, "clearance_margin_mm": 10},
        "robots": [robot("T_ROB1", [-250, -1150, 0], [0, 0, 90], "tGun1"),
                   robot("T_ROB2", [-250, 1150, 0], [0, 0, -90], "tGun2"),
                   robot("T_ROB3", [1450, 0, 0], [0, 0, 180], "tGun3")],
        "workpiece": {"mesh": "part.stl", "mesh_units": "mm", "pose": {"xyz_mm": [0, 0, 700]}},
        "fixtures": [
            {"name": "support_front", "box": {"size_mm": [120, 300, 698]}, "pose": {"xyz_mm": [-650, 0, 349]}},
            {"name": "support_rear", "box": {"size_mm": [120, 300, 698]}, "pose": {"xyz_mm": [450, 0, 349]}},
        ],
        "weld_joints": joints(),
    }


if __name__ == "__main__":
    write(HERE, __doc__, cell(), parts())
