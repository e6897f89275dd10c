"""Builds part.stl and cell.yaml: a car roof section (1.4 x 1.0 m) with side flanges and a
front header flange, welded by an IRB 2400 mounted upside down on a gantry beam above it
(robot 1, the beam is a fixture its base is bolted to) and one on the floor beside it
(robot 2).

Robot 1 welds the roof from above; robot 2 the +y side flange and the header; the roof joints
near the +y edge are reachable by both.
Run ``python make_cell.py`` to rebuild; the output is deterministic.
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from cellkit import Joints, T, box, robot, write  # noqa: E402

HERE = Path(__file__).resolve().parent


def parts():
    return [
        box(-700, 700, -500, 500, -T, 0),  # roof skin, top face z = 0
        box(-700, 700, 500, 500 + T, -70, 0),  # side flange, +y, outer face y = 502
        box(-700, 700, -500 - T, -500, -70, 0),  # side flange, -y
        box(700, 700 + T, -500, 500, -70, 0),  # header flange, +x, outer face x = 702
        box(-300, -300 + 60, -500, 500, -60, -T),  # roof bow under the skin
        box(300, 300 + 60, -500, 500, -60, -T),  # roof bow under the skin
    ]


def joints():
    out = Joints()
    add = out.add

    for x in (-270, 330):  # skin onto the roof bows, from above
        for y in (-350, -100, 150, 400):
            add([x, y, 0], [0, 0, 1], 0)
    for x in (-550, 0, 550):  # skin edge, from above
        add([x, -440, 0], [0, 0, 1], 1)
        add([x, 440, 0], [0, 0, 1], 0)
    for x in (-400, 0, 400):  # side flange, +y
        add([x, 500 + T, -35], [0, 1, 0], -1)
    for y in (-300, 0, 300):  # header flange
        add([700 + T, y, -35], [1, 0, 0], 0)
    return out.rows


def cell():
    return {
        "name": "roof_gantry_inverted_irb2400",
        "seed": 1,
        "process": {"approach_distance_mm": 50, "clearance_margin_mm": 10},
        "robots": [robot("T_ROB1", [-200, 0, 2600], [180, 0, 0], "tGun1", home=(0, 40, 40, 0, 60, 0)),
                   robot("T_ROB2", [900, 1100, 0], [0, 0, -120], "tGun2")],
        "workpiece": {"mesh": "part.stl", "mesh_units": "mm", "pose": {"xyz_mm": [0, 0, 900]}},
        "fixtures": [
            {"name": "gantry_beam", "box": {"size_mm": [3000, 300, 300]}, "pose": {"xyz_mm": [-200, 0, 2750]}},
            {"name": "gantry_post_a", "box": {"size_mm": [300, 300, 2600]}, "pose": {"xyz_mm": [-1550, 0, 1300]}},
            {"name": "roof_support_a", "box": {"size_mm": [100, 100, 838]}, "pose": {"xyz_mm": [-270, -200, 419]}},
            {"name": "roof_support_b", "box": {"size_mm": [100, 100, 838]}, "pose": {"xyz_mm": [330, 200, 419]}},
        ],
        "weld_joints": joints(),
    }


if __name__ == "__main__":
    write(HERE, __doc__, cell(), parts())
