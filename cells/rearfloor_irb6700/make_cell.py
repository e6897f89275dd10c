"""Builds part.stl and cell.yaml: a car rear floor (1.8 x 1.2 m) with three hat-section
cross members and two side rails, welded by two IRB 6700-200/2.60 with 110 kg servo X-guns
standing 1.75 m either side of it.

The heavy-payload robot and gun of a body-shop spot-welding line (the other bundled cells
use the IRB 2400 with a 12 kg gun): 2.6 m reach, axes at 110-210 deg/s, and a 450 mm gun
whose body is 220 mm across. Welds: the cross members' feet on the floor (normal up),
their top plates (shared, pose 0) and the side rails' outer flanges.
Run ``python make_cell.py`` to rebuild; the output is deterministic.
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from cellkit import Joints, T, box, write, xgun_robot  # noqa: E402

HERE = Path(__file__).resolve().parent
MEMBERS = (-600.0, 0.0, 600.0)  # cross members' centre lines (x, mm)


def parts():
    out = [box(-900, 900, -600, 600, -T, 0)]  # floor sheet
    for xc in MEMBERS:  # hat sections across the floor: two walls and a top plate
        out += [box(xc - 60 - T, xc - 60, -550, 550, 0, 120), box(xc + 60, xc + 60 + T, -550, 550, 0, 120),
                box(xc - 60, xc + 60, -550, 550, 120 - T, 120)]
    out += [box(-900, 900, -600 - T, -600, -T, 150), box(-900, 900, 600, 600 + T, -T, 150)]  # side rails' walls
    out += [box(-900, 900, -650, -600 - T, 150 - T, 150), box(-900, 900, 600 + T, 650, 150 - T, 150)]  # their flanges
    return out


def joints():
    out = Joints()
    add = out.add
    for xc in MEMBERS:  # the members' feet: robot 1 on its half, robot 2 on the other side of each member
        for y in (-420, -140):
            add([xc - 115, y, 0], [0, 0, 1], 1)
        for y in (140, 420):
            add([xc + 115, y, 0], [0, 0, 1], -1)
    for xc in MEMBERS:  # top plates, shared
        for y in (-300, 0, 300):
            add([xc, y, 120], [0, 0, 1], 0)
    for x in (-500, 0, 500):  # side rails' outer flanges
        add([x, -626, 150], [0, 0, 1], 1)
        add([-x, 626, 150], [0, 0, 1], -1)
    return out.rows


def cell():
    return {
        "name": "rearfloor_irb6700",
        "seed": 1,
        "process": {"approach_distance_mm": 60, "clearance_margin_mm": 15},
        "robots": [xgun_robot("T_ROB1", [0, -1750, 0], 90, "tXGun1"),
                   xgun_robot("T_ROB2", [0, 1750, 0], -90, "tXGun2")],
        "workpiece": {"mesh": "part.stl", "mesh_units": "mm", "pose": {"xyz_mm": [0, 0, 800]}},
        "fixtures": [{"name": f"locator_{i + 1}", "box": {"size_mm": [100, 100, 798]},
                      "pose": {"xyz_mm": [x, y, 399]}}
                     for i, (x, y) in enumerate(((-850, -280), (850, -280), (-850, 280), (850, 280)))],
        "weld_joints": joints(),
    }


if __name__ == "__main__":
    write(HERE, __doc__, cell(), parts())
