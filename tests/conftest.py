import copy
import shutil
from pathlib import Path

import pytest
import yaml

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


BASE = yaml.safe_load(SAMPLE_CELL.read_text())  # the sample cell as a dict, for mutated copies


def write_cell(tmp_path, doc=None, text=None):
    """A copy of the sample cell in tmp_path (mesh copied, URDF by absolute path)."""
    shutil.copy(SAMPLE_CELL.parent / "part.stl", tmp_path / "part.stl")
    path = tmp_path / "cell.yaml"
    if text is None:
        doc = copy.deepcopy(BASE if doc is None else doc)
        for r in doc["robots"]:
            r["urdf"] = str(IRB2400_URDF)
        text = yaml.safe_dump(doc, sort_keys=False)
    path.write_text(text)
    return path


