"""The cell model (robots, workpiece, fixtures, weld joints) and its YAML loader."""

from weldop.cell.load import load_cell
from weldop.cell.model import Cell, Fixture, Primitive, ProcessSettings, RobotSpec, Tool, WeldJoint, Workpiece

__all__ = [
    "Cell",
    "Fixture",
    "Primitive",
    "ProcessSettings",
    "RobotSpec",
    "Tool",
    "WeldJoint",
    "Workpiece",
    "load_cell",
]
