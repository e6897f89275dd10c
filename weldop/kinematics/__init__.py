"""Robot kinematics: Pinocchio model of a cell robot, FK, all-solutions IK, ABB confdata."""

from weldop.kinematics.confdata import confdata
from weldop.kinematics.ik import IKSolution, ik_all, tcp_orientation, weld_tcp_pose
from weldop.kinematics.robot import Robot, fk_flange, fk_tcp, load_robot, tcp_points

__all__ = [
    "IKSolution",
    "Robot",
    "confdata",
    "fk_flange",
    "fk_tcp",
    "ik_all",
    "load_robot",
    "tcp_orientation",
    "tcp_points",
    "weld_tcp_pose",
]
