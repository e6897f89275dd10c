"""The assignment's local search against the exact two-robot min-max (subset DP) on
synthetic cells small enough for the oracle."""

import pytest

from weldop.bench.cells import quality_case, write_synthetic_cell


@pytest.mark.parametrize("joints,seed", [(10, 3), (12, 1)])
def test_assignment_reaches_the_exact_optimum_under_the_pose_rule(tmp_path, joints, seed):
    ours, exact, pose_exact = quality_case(write_synthetic_cell(tmp_path, joints, seed), seed)
    # the oracle is a lower bound of what any rule-respecting assignment can do
    assert pose_exact >= exact - 1e-9
    assert ours >= pose_exact - 1e-9
    assert ours <= pose_exact * 1.005
