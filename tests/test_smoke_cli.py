import subprocess
import sys

from conftest import SAMPLE_CELL


def test_check_sample_cell_exits_zero():
    res = subprocess.run([sys.executable, "-m", "weldop", "check", str(SAMPLE_CELL)], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    assert "all 31 joints reachable" in res.stdout
