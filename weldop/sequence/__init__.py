"""Sequencing: order a robot's weld joints (closed tours for TSPLIB, open paths for robots)."""

from weldop.sequence.problem import Problem, nearest_neighbour

__all__ = ["Problem", "nearest_neighbour"]
