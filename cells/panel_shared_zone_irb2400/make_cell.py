"""Builds part.stl and cell.yaml: a reinforcement panel (1.0 x 0.5 m) between two IRB 2400
facing each other, every weld joint in the middle band that both robots reach: a tong
pose 1 group on the left half, a pose -1 group on the right half and either-pose
joints on the centre line, symmetric about both robots.

The cell where the assignment decides the cycle: the two pose groups are equally near
both robots, and the either-pose joints can be split left/right or by side.
Run ``python make_cell.py`` to rebuild; the output is deterministic.
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from cellkit import Joints, T, box, robot, write  # noqa: E402

HERE = Path(__file__).resolve().parent


def parts():
    return [
        box(-500, 500, -250, 250, -T, 0),  # panel, top face z = 0
        box(-500, 500, -250, -250 + T, 0, 40),  # stiffening flanges along the long edges
        box(-500, 500, 250 - T, 250, 0, 40),
    ]


def joints():
    out = Joints()

    def add(xyz, pose):  # every joint on the top face
        out.add(xyz, [0, 0, 1], pose)

    xs = (-420, -300, -180, -60, 60, 180, 300, 420)
    for y in (-110, 110):  # two rows across the panel: pose 1 on the left half, pose -1 on the right
        for x in xs:
            add([x, y, 0], 1 if x < 0 else -1)
    for x in xs:  # either-pose row on the centre line
        add([x + (30 if x < 0 else -30), 0, 0], 0)
    return out.rows


def cell():
    return {
        "name": "panel_shared_zone_irb2400",
        "seed": 1,
        "process": {"approach_distance_mm": 50, "clearance_margin_mm": 10},
        "robots": [robot("T_ROB1", [0, -1100, 0], [0, 0, 90], "tGun1"),
                   robot("T_ROB2", [0, 1100, 0], [0, 0, -90], "tGun2")],
        "workpiece": {"mesh": "part.stl", "mesh_units": "mm", "pose": {"xyz_mm": [0, 0, 700]}},
        "fixtures": [
            {"name": "support_a", "box": {"size_mm": [120, 300, 698]}, "pose": {"xyz_mm": [-560, 0, 349]}},
            {"name": "support_b", "box": {"size_mm": [120, 300, 698]}, "pose": {"xyz_mm": [560, 0, 349]}},
        ],
        "weld_joints": joints(),
    }


if __name__ == "__main__":
    write(HERE, __doc__, cell(), parts())
