"""The Plan: what post-processors and reports read. SI units inside.

Plain data, no cell or kinematic objects: a post-processor is a pure function of it,
it crosses process boundaries as it is, and ``plan.json`` round-trips it
(``weldop.report.plan_from_json``). A robot's plan is its program in order: one
``Step`` per programmed target, with the joint solution that was checked for it and
its times on the plan's clock.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from weldop.cell.model import Gun, ProcessSettings

KINDS = ("home", "approach", "weld", "retract", "via", "transition")


@dataclass(frozen=True)
class Step:
    kind: str  # one of KINDS
    target: str  # RAPID identifier of the target
    joint_id: int | None  # weld joint for approach/weld/retract, else None
    pose: np.ndarray  # TCP pose in the work-object frame, 4x4, m
    q: np.ndarray  # joint solution checked for this target, rad
    conf: tuple[int, int, int, int]  # ABB confdata of q
    move: str  # "abs_joint" (MoveAbsJ), "joint" (MoveJ) or "linear" (MoveL)
    speed: str  # "air" or "approach"
    zone: str  # "air", "approach" or "fine"
    t_start: float  # s, arrival at the target
    t_end: float  # s, leaving the target
    weld_time: float = 0.0  # s, for weld steps
    tong_pose: int | None = None  # 1 or -1 for approach/weld/retract
    length: float = 0.0  # m, TCP travel of the motion into this target
    clearance: float = float("inf")  # m, smallest whole-arm clearance over the motion into this target
    reversal: bool = False  # the tong reverses here (a transition point between two tong poses)
    interlocks: tuple[str, ...] = ()  # WaitSyncTask names to pass before moving into this step
    label: str = ""  # the joint's name in the weld-point list, when it is not its id


@dataclass(frozen=True)
class ToolLoad:
    """The controller's tooldata: TCP in the flange frame (tool0), load about the cog."""

    name: str
    tcp: np.ndarray  # 4x4, m
    mass_kg: float
    cog: tuple[float, float, float]  # m, flange frame
    inertia: tuple[float, float, float]  # kg m^2 about the cog, flange axes


@dataclass(frozen=True)
class RobotPlan:
    task: str
    base: np.ndarray  # base frame in world, 4x4, m
    home: np.ndarray  # rad, ABB joint convention
    tool: ToolLoad
    gun: Gun
    joints: tuple[int, ...]  # weld order
    steps: tuple[Step, ...]
    path_length: float  # m, TCP path home -> ... -> home
    end_time: float  # s, on the plan's clock
    paper_time: float  # s, length / speed + weld times + reversals
    weld_time: float  # s, total
    waits: float = 0.0  # s, interlock waits
    curve: np.ndarray = field(default_factory=lambda: np.zeros(0), repr=False)  # sequencer's best cost per iteration
    min_clearance: float = float("inf")  # m, over every checked motion
    end_interlocks: tuple[str, ...] = ()  # WaitSyncTask names after the last step (the other robot waits for the end)


@dataclass(frozen=True)
class Plan:
    cell_name: str
    wobj: np.ndarray  # work object user frame (the workpiece pose) in world, 4x4, m
    process: ProcessSettings
    seed: int
    robots: tuple[RobotPlan, ...]
    timing_model: str  # "ruckig" (jerk-limited, both robots on one clock) or "paper"
    input_hash: str  # sha256 of the cell file and every file it names
    unreached: tuple[int, ...] = ()
    notes: tuple[str, ...] = field(default=())
    interlocks: tuple[str, ...] = ()  # every interlock name (declared in every task)
    robot_clearance: float = float("inf")  # m, smallest robot-robot distance on the common clock
    assignment_trace: tuple[dict, ...] = ()  # why each joint went where it went
    robot_clearance_any_timing: float = float("inf")  # m, smallest over every timing the rendezvous allow

    @property
    def makespan(self) -> float:
        return max((r.end_time for r in self.robots), default=0.0)

    @property
    def paper_makespan(self) -> float:
        return max((r.paper_time for r in self.robots), default=0.0)
