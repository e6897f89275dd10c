from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SAMPLE_CELL = ROOT / "cells" / "whitebody_dual_irb2400" / "cell.yaml"
IRB2400_URDF = ROOT / "cells" / "abb_irb2400" / "irb2400.urdf"


@pytest.fixture(scope="session")
def sample_cell():
    from weldop.cell import load_cell

    return load_cell(SAMPLE_CELL)


@pytest.fixture(scope="session")
def sample_robots(sample_cell):
    from weldop.kinematics import load_robot

    return [load_robot(s) for s in sample_cell.robots]
