"""All-solutions IK against oracles: FK round trips, a numerical multi-start IK,
yourdfpy's FK, and hand-computed confdata."""

import math

import numpy as np
import pytest

from conftest import IRB2400_URDF
from weldop.bench.ik import bench_robot
from weldop.kinematics import confdata, fk_flange, fk_tcp, ik_all, tcp_orientation
from weldop.geometry import rotation_error


@pytest.fixture(scope="module")
def robot():
    return bench_robot(IRB2400_URDF)


def random_q(robot, rng):
    return rng.uniform(robot.lower, robot.upper)


def test_zero_pose_matches_abb_geometry(robot):
    f = fk_flange(robot, np.zeros(6))
    # ABB IRB 2400 at zero: flange at x = 100 + 755 + 85, z = 615 + 705 + 135; tool0 z along base x, x down
    np.testing.assert_allclose(f[:3, 3], [0.940, 0.0, 1.455], atol=1e-12)
    np.testing.assert_allclose(f[:3, 2], [1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(f[:3, 0], [0, 0, -1], atol=1e-12)


def test_joint_directions_follow_abb(robot):
    # axis 2 positive tilts the arm forward (wrist moves to +x), axis 3 positive tilts the upper arm down
    base = fk_flange(robot, np.zeros(6))[:3, 3]
    q2 = fk_flange(robot, np.radians([0, 10, 0, 0, 0, 0]))[:3, 3]
    q3 = fk_flange(robot, np.radians([0, 0, 10, 0, 0, 0]))[:3, 3]
    q1 = fk_flange(robot, np.radians([10, 0, 0, 0, 0, 0]))[:3, 3]
    assert q2[0] > base[0] - 0.2 and q2[2] < base[2]  # forward lean lowers the wrist
    assert q3[2] < base[2] - 0.1
    assert q1[1] > 0.1  # axis 1 positive turns counter-clockwise seen from above


def test_limits_from_the_urdf(robot):
    np.testing.assert_allclose(np.degrees(robot.lower), [-180, -100, -60, -200, -120, -400])
    np.testing.assert_allclose(np.degrees(robot.upper), [180, 110, 65, 200, 120, 400])
    np.testing.assert_allclose(np.degrees(robot.velocity), [150, 150, 150, 360, 360, 450])


def test_round_trip_hundreds_of_poses(robot):
    rng = np.random.default_rng(7)
    for _ in range(400):
        q = random_q(robot, rng)
        target = fk_tcp(robot, q)
        sols = ik_all(robot, target)
        assert any(np.allclose(s.q, q, atol=1e-7) for s in sols), "the generating solution is missing"
        for s in sols:
            assert np.all(s.q >= robot.lower) and np.all(s.q <= robot.upper)
            t = fk_tcp(robot, s.q)
            assert np.linalg.norm(t[:3, 3] - target[:3, 3]) < 1e-6
            assert rotation_error(t[:3, :3], target[:3, :3]) < 1e-6
            assert s.conf == confdata(robot, s.q)
        keys = {tuple(np.round(s.q, 6)) for s in sols}
        assert len(keys) == len(sols), "duplicate solutions"


def numeric_solutions(robot, target_flange, starts):
    """Multi-start damped least squares with Pinocchio: an independent oracle."""
    import pinocchio as pin

    want = pin.SE3(target_flange[:3, :3], target_flange[:3, 3])
    found = []
    for q in starts:
        for _ in range(100):
            pin.forwardKinematics(robot.model, robot.data, q)
            cur = pin.updateFramePlacement(robot.model, robot.data, robot.flange_id)
            err = pin.log6(cur.actInv(want)).vector
            if np.linalg.norm(err) < 1e-11:
                break
            jac = pin.computeFrameJacobian(robot.model, robot.data, q, robot.flange_id, pin.ReferenceFrame.LOCAL)
            q = q + jac.T @ np.linalg.solve(jac @ jac.T + 1e-8 * np.eye(6), err)
        if np.linalg.norm(err) < 1e-9 and np.all(q >= robot.lower - 1e-9) and np.all(q <= robot.upper + 1e-9):
            if not any(np.allclose(q, f, atol=1e-5) for f in found):
                found.append(q)
    return found


def test_solution_count_matches_numerical_oracle(robot):
    rng = np.random.default_rng(11)
    for _ in range(6):
        q = random_q(robot, rng)
        q[4] = math.copysign(max(abs(q[4]), 0.3), q[4])  # keep away from the wrist singularity
        target = fk_tcp(robot, q)
        analytic = ik_all(robot, target)
        starts = [random_q(robot, rng) for _ in range(500)] + [s.q + rng.normal(0, 0.05, 6) for s in analytic]
        numeric = numeric_solutions(robot, fk_flange(robot, q), starts)
        for n in numeric:
            assert any(np.allclose(n, s.q, atol=1e-5) for s in analytic), f"numerical solution {n} missing"
        assert len(numeric) == len(analytic)


def test_axis4_and_6_turns_enumerated(robot):
    # q4 = 10 deg admits q4 - 360 = -350? no (limit 200); q6 = 10 deg admits -350 and +370
    q = np.radians([20, 10, 5, 10, 40, 10])
    sols = ik_all(robot, fk_tcp(robot, q))
    same_arm = [s for s in sols if np.allclose(s.q[:3], q[:3]) and np.isclose(s.q[4], q[4])]
    q6s = sorted(round(math.degrees(s.q[5]), 6) for s in same_arm if np.isclose(s.q[3], q[3]))
    assert q6s == [-350.0, 10.0, 370.0]
    # q4 = 150 deg: its -210 turn is outside +-200, the wrist flip q4 = -30 is inside
    q = np.radians([20, 10, 5, 150, 40, 10])
    q4s = sorted({round(math.degrees(s.q[3]), 6) for s in ik_all(robot, fk_tcp(robot, q))
                  if np.allclose(s.q[:3], q[:3])})
    assert q4s == [-30.0, 150.0]


def test_unreachable_pose_gives_no_solution(robot):
    t = np.eye(4)
    t[:3, 3] = [3.0, 0.0, 1.0]
    assert ik_all(robot, t) == []


def test_singular_poses_give_no_solution(robot):
    # wrist singularity: q5 = 0 (axes 4 and 6 aligned)
    assert ik_all(robot, fk_tcp(robot, np.radians([0, 20, 10, 0, 0, 0]))) == []
    # shoulder singularity: the wrist centre on axis 1
    flange = np.eye(4)
    flange[:3, :3] = tcp_orientation(np.array([0.0, 0.0, 1.0]), 1)  # tool pointing down
    flange[:3, 3] = [0.0, 0.0, 1.2 - 0.085]  # wrist centre at (0, 0, 1.2)
    tcp = flange @ robot.spec.tool.tcp
    assert ik_all(robot, tcp) == []


def test_confdata_hand_computed(robot):
    deg = np.radians
    assert confdata(robot, deg([0, 0, 0, 0, 0, 0])) == (0, 0, 0, 0)
    # negative quadrants: floor(-10/90) = -1, floor(-100/90) = -2, floor(185/90) = 2; q5 > 0
    assert confdata(robot, deg([-10, 0, 0, -100, 30, 185])) == (-1, -2, 2, 0)
    assert confdata(robot, deg([90, 0, 0, 0, -30, -90])) == (1, 0, -1, 1)
    # arm tilted far back: wrist centre at r = 0.705 sin(-100) + upper arm (-0.756) = -1.45 m
    # from the shoulder, a1 + r = -1.35 m < 0: behind axis 1; in front of the lower arm
    assert confdata(robot, deg([0, -100, -60, 0, 30, 0])) == (0, 0, 0, 4)
    # upper arm folded back (q3 = 120, outside the IRB 2400's limits but defined):
    # 0.755 cos 120 + 0.135 sin 120 = -0.261 behind the lower arm and a1 - 0.261 < 0 behind axis 1
    assert confdata(robot, deg([0, 0, 120, 0, -10, 0])) == (0, 0, 0, 7)
    # a value that is numerically just below zero reads as quadrant 0
    assert confdata(robot, np.array([-1e-12, 0, 0, 0, 0.1, -1e-13]))[0:3] == (0, 0, 0)


def test_confdata_front_back_from_ik(robot):
    # a point in front of the robot: both front (cfx bit 4 = 0) and back solutions, where the limits allow
    q = np.radians([0, 30, -20, 0, 45, 0])
    sols = ik_all(robot, fk_tcp(robot, q))
    assert {s.conf[3] & 4 for s in sols} <= {0, 4}
    front = [s for s in sols if not s.conf[3] & 4]
    assert front and all(abs(s.q[0]) < 1e-9 for s in front)
    for s in sols:
        if s.conf[3] & 4:
            assert abs(abs(s.q[0]) - math.pi) < 1e-9


def test_yourdfpy_and_pinocchio_agree_on_fk(robot):
    import yourdfpy

    urdf = yourdfpy.URDF.load(str(IRB2400_URDF), load_meshes=False, build_scene_graph=True)
    names = [f"joint_{i}" for i in range(1, 7)]
    rng = np.random.default_rng(3)
    for _ in range(50):
        q = random_q(robot, rng)
        urdf.update_cfg(dict(zip(names, q)))
        t_y = urdf.get_transform("tool0", "base_link")
        np.testing.assert_allclose(t_y, fk_flange(robot, q), atol=1e-9)


def test_tcp_orientation_poses(robot):
    n = np.array([0.0, 1.0, 0.0])
    r1 = tcp_orientation(n, 1)
    rm = tcp_orientation(n, -1)
    np.testing.assert_allclose(r1[:, 2], -n)  # tool z into the part
    np.testing.assert_allclose(r1[:, 0], [0, 0, -1])  # tong hanging down
    np.testing.assert_allclose(rm[:, 0], -r1[:, 0])
    np.testing.assert_allclose(rm[:, 2], r1[:, 2])
    assert np.linalg.det(r1) == pytest.approx(1.0) and np.linalg.det(rm) == pytest.approx(1.0)
