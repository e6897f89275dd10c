"""Builds part.stl and cell.yaml: a car floor pan (1.4 x 0.9 m) with a centre tunnel and
side sills, welded by two IRB 2400 at opposite corners with rotated bases: robot 1 on the
floor, robot 2 on a 500 mm riser (a fixture its base stands on).

Welds on the floor (normal up), on the tunnel top and on its sloped walls (normals
tilted 45 degrees from vertical), and on the outer faces of the sills. The tunnel joints
are reachable by both robots (pose 0: either tong pose).
Run ``python make_cell.py`` to rebuild; the output is deterministic.
"""

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from cellkit import Joints, T, box, plate, robot, write  # noqa: E402

HERE = Path(__file__).resolve().parent
WALL = np.array([0.0, 150.0, -150.0])  # tunnel wall, from its top edge down to the floor


def parts():
    return [
        box(-700, 700, -450, -250, -T, 0),  # floor, robot 1's side of the tunnel
        box(-700, 700, 250, 450, -T, 0),  # floor, robot 2's side
        box(-700, 700, -100, 100, 150 - T, 150),  # tunnel top
        plate([-700, 100, 150], [1400, 0, 0], WALL),  # tunnel wall, +y side (outer face up and to +y)
        plate([-700, -100, 150], [1400, 0, 0], WALL * [1, -1, 1], thickness=-T),  # tunnel wall, -y side
        box(-700, 700, 450, 450 + T, -T, 120),  # sill, +y
        box(-700, 700, -450 - T, -450, -T, 120),  # sill, -y
    ]


def joints():
    out = Joints()
    add = out.add

    for x in (-550, -300, -50, 200, 450):  # floor, robot 1's side
        add([x, -320, 0], [0, 0, 1], 1)
    for x in (-450, -200, 50, 300, 550):  # floor, robot 2's side
        add([x, 320, 0], [0, 0, 1], -1)
    for x in (-500, -250, 0, 250, 500):  # tunnel top, shared
        add([x, 0, 150], [0, 0, 1], 0)
    n = np.array([0.0, 1.0, 1.0]) / np.sqrt(2.0)  # outward normal of the +y wall
    for x in (-400, -100, 200, 500):  # tunnel walls, at half height
        add([x, 100 + WALL[1] / 2, 150 + WALL[2] / 2], n, 0)
        add([x, -100 - WALL[1] / 2, 150 + WALL[2] / 2], n * [1, -1, 1], 0)
    for x in (-150, 250):  # sill outer faces
        add([x, -450 - T, 60], [0, -1, 0], 1)
        add([-x, 450 + T, 60], [0, 1, 0], -1)
    return out.rows


def cell():
    return {
        "name": "floorpan_rotated_riser_irb2400",
        "seed": 1,
        "process": {"approach_distance_mm": 50, "clearance_margin_mm": 10},
        "robots": [robot("T_ROB1", [-750, -1000, 0], [0, 0, 60], "tGun1"),
                   robot("T_ROB2", [750, 1000, 500], [0, 0, -120], "tGun2")],
        "workpiece": {"mesh": "part.stl", "mesh_units": "mm", "pose": {"xyz_mm": [0, 0, 700]}},
        "fixtures": [
            {"name": "riser_rob2", "box": {"size_mm": [800, 700, 500]}, "pose": {"xyz_mm": [750, 1000, 250]}},
            {"name": "locator_front", "box": {"size_mm": [120, 120, 698]}, "pose": {"xyz_mm": [-600, 0, 349]}},
            {"name": "locator_rear", "box": {"size_mm": [120, 120, 698]}, "pose": {"xyz_mm": [600, 0, 349]}},
        ],
        "weld_joints": joints(),
    }


if __name__ == "__main__":
    write(HERE, __doc__, cell(), parts())
