"""Planning stages (assign, sequence, configurations, timing) and the Plan data model."""

from weldop.plan.model import Plan, RobotPlan, Step

__all__ = ["Plan", "RobotPlan", "Step"]
