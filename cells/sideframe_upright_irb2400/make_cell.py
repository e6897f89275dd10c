"""Builds part.stl and cell.yaml: an upright car body-side section (1.6 x 0.9 m) with a
door opening, welded from both sides by two IRB 2400 facing each other across it.

The opening has a vertical flange (A-pillar side), a 45-degree bent flange (B-pillar
side) and a header flange bent down by 45 degrees; the roof rail on top is held by two
clamps that block straight moves along it. Moves between face welds (tong along y)
and flange welds (tong along x or up) turn the tong by 90 degrees near the part.
Run ``python make_cell.py`` to rebuild; the output is deterministic.
"""

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from cellkit import Joints, T, box, plate, robot, write  # noqa: E402

HERE = Path(__file__).resolve().parent
S = np.sqrt(0.5)


def parts():
    return [
        box(-800, 800, -T / 2, T / 2, 0, 200),  # sill strip below the opening
        box(-800, 800, -T / 2, T / 2, 700, 900),  # roof-rail strip above it
        box(-800, -350, -T / 2, T / 2, 200, 700),  # A-pillar side
        box(250, 800, -T / 2, T / 2, 200, 700),  # B-pillar side
        box(-350, -350 + T, T / 2, 61, 200, 700),  # vertical flange of the opening (A side)
        plate([250, T / 2, 200], [42.43, 42.43, 0], [0, 0, 500]),  # 45-degree bent flange (B side)
        plate([-350, T / 2, 700], [600, 0, 0], [0, 42.43, -42.43]),  # header flange, bent down 45 degrees
        box(-800, 800, -60, 60, 900, 900 + T),  # roof rail flange, welded from above
    ]


def joints():
    out = Joints()
    add = out.add

    for z in (280, 360, 440):  # vertical flange, inner face, from the opening
        add([-350 + T, 31, z], [1, 0, 0], 0)
    for z in (300, 450, 600):  # bent flange, inner face (normal into the opening and to +y)
        add([250 + 21.2 - S * T / 2, T / 2 + 21.2 + S * T / 2, z], [-1, 1, 0], 0)
    for x in (-200, -50, 100):  # header flange, upper face (normal up and to +y)
        add([x, T / 2 + 21.2 + S * T, 700 - 21.2 + S * T], [0, 1, 1], 0)
    for x in (-600, -200, 200, 600):  # roof rail, robot 2's half
        add([x, 35, 900 + T], [0, 0, 1], -1)
    for x in (-600, -300, 0, 400, 650):  # face welds above the opening, robot 2's side
        add([x, T / 2, 800], [0, 1, 0], 0)
    for x in (-600, -200, 200, 600):  # roof rail, robot 1's half
        add([x, -35, 900 + T], [0, 0, 1], 1)
    for x in (-600, -300, 0, 300, 600):  # face welds on the sill strip, robot 1's side
        add([x, -T / 2, 100], [0, -1, 0], 0)
    for z in (300, 450, 600):  # face welds on the B-pillar, robot 1's side
        add([500, -T / 2, z], [0, -1, 0], 1)
    return out.rows


def cell():
    return {
        "name": "sideframe_upright_irb2400",
        "seed": 1,
        "process": {"approach_distance_mm": 50, "clearance_margin_mm": 10, "safety_distance_mm": 20},
        "robots": [robot("T_ROB1", [0, -1150, 0], [0, 0, 90], "tGun1"),
                   robot("T_ROB2", [0, 1150, 0], [0, 0, -90], "tGun2")],
        "workpiece": {"mesh": "part.stl", "mesh_units": "mm", "pose": {"xyz_mm": [0, 0, 100]}},
        "fixtures": [
            {"name": "roof_clamp_a", "box": {"size_mm": [60, 160, 150]}, "pose": {"xyz_mm": [-400, 0, 1078]}},
            {"name": "roof_clamp_b", "box": {"size_mm": [60, 160, 150]}, "pose": {"xyz_mm": [400, 0, 1078]}},
            {"name": "sill_locator_a", "box": {"size_mm": [100, 100, 99]}, "pose": {"xyz_mm": [-650, 0, 49.5]}},
            {"name": "sill_locator_b", "box": {"size_mm": [100, 100, 99]}, "pose": {"xyz_mm": [650, 0, 49.5]}},
        ],
        "weld_joints": joints(),
    }


if __name__ == "__main__":
    write(HERE, __doc__, cell(), parts())
