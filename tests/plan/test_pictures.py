"""The report pictures: the GLB loads back with a marker per weld joint, the PNGs decode."""

import numpy as np
import pytest
import trimesh
from PIL import Image

from conftest import run_weldop, small_doc, write_cell
from conftest import SMALL_JOINTS


@pytest.mark.slow
def test_pictures_written_and_readable(tmp_path):
    cell = write_cell(tmp_path, small_doc())
    out = tmp_path / "out"
    res = run_weldop("plan", cell, "--out", out, "--quiet")
    assert res.returncode == 0, res.stderr
    report = out / "report"
    scene = trimesh.load(report / "cell.glb")
    names = list(scene.geometry)
    markers = [n for n in names if n.startswith("weld_")]
    assert sorted(int(n.split("_")[1]) for n in markers) == sorted(SMALL_JOINTS)
    assert "workpiece" in names and any(n.startswith("fixture_") for n in names)
    assert any(n.startswith("T_ROB1_link_") for n in names) and any(n.startswith("T_ROB2_tool_") for n in names)
    assert "T_ROB1_tcp_path" in names and "T_ROB2_tcp_path" in names
    part = scene.geometry["workpiece"]
    assert np.allclose(part.extents, [1.2, 0.72, 0.15], atol=1e-3)
    for name, size in (("paths.png", (1200, 1100)), ("timeline.png", (1300, 360)), ("convergence.png", (800, 450))):
        with Image.open(report / name) as im:
            im.load()
            assert im.size == size, (name, im.size)


@pytest.mark.slow
def test_no_report_skips_pictures(tmp_path):
    cell = write_cell(tmp_path, small_doc())
    out = tmp_path / "out"
    assert run_weldop("plan", cell, "--out", out, "--quiet", "--no-report").returncode == 0
    assert not (out / "report").exists()
