"""Builds part.stl and cell.yaml: a 2.2 m side-sill (rocker) section welded by two IRB 2400
standing side by side on the same side of it, facing it; the middle third is reachable
by both, so the split along the sill and the interlocks decide the cycle.

The sill is a C-profile: an outer face (welded from the robots' side, normal -y), an
upper pinch flange welded from above and a lower one welded from the side.
Run ``python make_cell.py`` to rebuild; the output is deterministic.
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from cellkit import Joints, T, box, robot, write  # noqa: E402

HERE = Path(__file__).resolve().parent


def parts():
    return [
        box(-1100, 1100, -T, 0, 0, 220),  # outer face, y = -2 .. 0
        box(-1100, 1100, 0, 120, 220 - T, 220),  # top of the C, back towards +y
        box(-1100, 1100, 0, 120, 0, T),  # bottom of the C
        box(-1100, 1100, 120, 120 + T, 220, 340),  # upper pinch flange, standing up
        box(-1100, 1100, 120, 120 + T, -50, 0),  # lower pinch flange, hanging down
    ]


def joints():
    out = Joints()
    add = out.add

    for x in range(-1000, 1001, 200):  # outer face, mid height
        add([x, -T, 110], [0, -1, 0], 0)
    for x in range(-900, 901, 300):  # upper pinch flange, robots' side of it
        add([x, 120, 315], [0, -1, 0], 1)
    for x in range(-750, 751, 500):  # top of the C, from above
        add([x, 30, 220], [0, 0, 1], 0)
    return out.rows


def cell():
    return {
        "name": "rocker_same_side_irb2400",
        "seed": 1,
        "process": {"approach_distance_mm": 50, "clearance_margin_mm": 10},
        "robots": [robot("T_ROB1", [-650, -1050, 0], [0, 0, 90], "tGun1"),
                   robot("T_ROB2", [650, -1050, 0], [0, 0, 90], "tGun2")],
        "workpiece": {"mesh": "part.stl", "mesh_units": "mm", "pose": {"xyz_mm": [0, 0, 650]}},
        "fixtures": [
            {"name": "sill_clamp_left", "box": {"size_mm": [80, 200, 597]}, "pose": {"xyz_mm": [-1000, 150, 298.5]}},
            {"name": "sill_clamp_mid", "box": {"size_mm": [80, 200, 597]}, "pose": {"xyz_mm": [0, 150, 298.5]}},
            {"name": "sill_clamp_right", "box": {"size_mm": [80, 200, 597]}, "pose": {"xyz_mm": [1000, 150, 298.5]}},
        ],
        "weld_joints": joints(),
    }


if __name__ == "__main__":
    write(HERE, __doc__, cell(), parts())
