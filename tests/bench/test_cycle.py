"""The cycle bound: air moves replaced by direct jerk-limited rest-to-rest moves (or the
straight TCP distance at the TCP speed, if longer), the rest of the program as planned."""

import numpy as np
import pytest

from weldop.bench.cycle import robot_bound
from weldop.plan.jerk import rest_to_rest_time
from weldop.plan.model import Step


def step(kind, q, t0, t1, xyz=(0.0, 0.0, 0.0)):
    pose = np.eye(4)
    pose[:3, 3] = xyz
    return Step(kind, "x", None, pose, np.radians(q), (0, 0, 0, 0), "joint", "air", "fine", t0, t1)


def test_direct_air_moves_meet_the_bound_and_vias_are_cut_out(sample_robots):
    robot = sample_robots[0]
    home, app, weld = [0, -30, 0, 0, 60, 0], [20, 10, 5, 0, 50, 10], [20, 12, 6, 0, 48, 10]

    def r2r(a, b):
        return float(np.max(rest_to_rest_time(np.abs(np.radians(b) - np.radians(a)), robot.velocity,
                                              robot.spec.accel_limits, robot.spec.jerk_limits)))
    t1 = r2r(home, app)
    steps = [step("home", home, 0, 0), step("approach", app, t1, t1), step("weld", weld, t1 + 0.2, t1 + 0.7),
             step("retract", app, t1 + 0.9, t1 + 0.9)]
    t2 = t1 + 0.9 + r2r(app, home)
    steps.append(step("home", home, t2, t2))
    bound, air_plan, air_bound = robot_bound(steps, robot)
    assert bound == pytest.approx(t2) and air_plan == pytest.approx(air_bound)
    # the same program with a detour through a via point: the bound is the direct move's
    via = [60, 0, 0, 0, 60, 0]
    slow = steps[:1] + [step("via", via, 1.0, 1.0)] + [
        step(s.kind, np.degrees(s.q), s.t_start + 3.0, s.t_end + 3.0) for s in steps[1:]]
    bound2, air_plan2, air_bound2 = robot_bound(slow, robot)
    assert bound2 == pytest.approx(bound) and air_plan2 == pytest.approx(air_plan + 3.0)


def test_the_tcp_speed_bounds_a_long_air_move(sample_robots):
    """A move whose TCP must travel 3 m at 1 m/s takes at least 3 s (less the 0.1 % the
    timing tolerates) however fast the joints are; a short one keeps its joint bound."""
    robot = sample_robots[0]
    home, app = [0, -30, 0, 0, 60, 0], [20, 10, 5, 0, 50, 10]
    joint_time = float(np.max(rest_to_rest_time(np.abs(np.radians(app) - np.radians(home)), robot.velocity,
                                                robot.spec.accel_limits, robot.spec.jerk_limits)))
    assert joint_time < 3.0
    steps = [step("home", home, 0, 0), step("approach", app, 4.0, 4.0, (3.0, 0.0, 0.0))]
    assert robot_bound(steps, robot, 1.0)[2] == pytest.approx(3.0 / 1.001)  # the timing's TCP tolerance
    assert robot_bound(steps, robot)[2] == pytest.approx(joint_time)  # no TCP limit given
    near = [step("home", home, 0, 0), step("approach", app, 4.0, 4.0, (0.1, 0.0, 0.0))]
    assert robot_bound(near, robot, 1.0)[2] == pytest.approx(joint_time)


def test_the_movej_reference_is_the_direct_move_timed_as_the_plan_times_it(sample_robots):
    from weldop.plan.jerk import time_segment

    robot = sample_robots[0]
    home, app = [0, -30, 0, 0, 60, 0], [60, 10, 5, 0, 50, 10]
    steps = [step("home", home, 0, 0), step("approach", app, 4.0, 4.0)]
    for speed in (0.3, 5.0):  # stretched to the TCP limit, or the joint limits' time
        want = time_segment(robot, np.radians(home), np.radians(app), speed).duration
        assert robot_bound(steps, robot, speed, movej=True)[2] == pytest.approx(want, abs=1e-12)
    assert robot_bound(steps, robot, 0.3, movej=True)[2] > robot_bound(steps, robot, 5.0, movej=True)[2]


@pytest.mark.slow
def test_bench_cycle_rows_of_a_three_robot_station():
    """``weldop bench cycle`` on the three-robot underbody: a row per robot whose planned
    time is at least its bound (a lower bound of any plan with that order) and at least
    its waits, the ratios being planned / bound and planned / movej."""
    from conftest import ROOT
    from weldop.bench.cycle import run

    lines = run([str(ROOT / "cells" / "underbody_triple_irb2400" / "cell.yaml")]).splitlines()
    assert "waits s" in lines[1]
    rows = [line.split() for line in lines[2:-1]]
    assert [r[1] for r in rows] == ["T_ROB1", "T_ROB2", "T_ROB3"]
    for r in rows:
        planned, bound, ratio, movej, ratio_movej, waits = map(float, (r[2], r[3], r[4], r[7], r[8], r[9]))
        assert planned >= bound - 1e-9 and planned >= waits >= 0.0
        assert ratio == pytest.approx(planned / bound, abs=6e-4)
        assert ratio_movej == pytest.approx(planned / movej, abs=6e-4)
