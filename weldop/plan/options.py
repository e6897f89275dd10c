"""Every tuning value of the planner, one frozen options dataclass per algorithm, kept
next to its algorithm and gathered here into ``PlannerOptions``. A cell file may set
any of them in ``process.advanced`` (mm and degrees, as everywhere in the file), one
section per algorithm; ``ADVANCED`` is that schema, ``planner_options`` reads it."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from weldop.avoid.aco import ACOOptions
from weldop.avoid.rrt import RRTOptions
from weldop.plan.assign import AssignOptions
from weldop.plan.interlock import InterlockOptions
from weldop.plan.program import ProgramOptions
from weldop.plan.reach import ReachOptions


@dataclass(frozen=True)
class SequencingOptions:
    """How a robot's order is found around the sequencer (``order_joints``)."""

    refine_rounds: int = 3  # orders solved again once the pairs they use have their ant-colony routes
    exact_up_to: int = 8  # joints per robot ordered exactly (Held-Karp, 2^n n^2 steps) rather than by the swarm
    retries: int = 2  # orders tried again without an air move that no attempt could make
    measured_rounds: int = 2  # orders solved again with the air moves the program measured slower than estimated
    measured_slack: float = 0.2  # s an air move may take beyond its estimate before it counts as slower
    measured_within: float = 0.1  # no rounds for a robot this fraction below another's estimated time


@dataclass(frozen=True)
class PlannerOptions:
    reach: ReachOptions = ReachOptions()
    assignment: AssignOptions = AssignOptions()
    sequencing: SequencingOptions = SequencingOptions()
    ant_colony: ACOOptions = ACOOptions()
    program: ProgramOptions = ProgramOptions()
    joint_space: RRTOptions = RRTOptions()
    interlocks: InterlockOptions = InterlockOptions()


# fields in SI named in the cell file's units: (section, field) -> (key in the file, file unit in SI)
FILE_UNITS = {
    ("reach", "linear_step"): ("linear_step_mm", 0.001),
    ("reach", "max_joint_step"): ("max_joint_step_deg", math.pi / 180.0),
    ("joint_space", "step"): ("step_deg", math.pi / 180.0),
    ("joint_space", "quicken_step"): ("quicken_step_deg", math.pi / 180.0),
    ("interlocks", "sweep_joint_step"): ("sweep_joint_step_deg", math.pi / 180.0),
    ("interlocks", "sweep_tcp_step"): ("sweep_tcp_step_mm", 0.001),
    ("interlocks", "sync_cost"): ("sync_cost_s", 1.0),
    ("program", "shortcut_keep"): ("shortcut_keep_mm", 0.001),
    ("program", "alternative_from"): ("alternative_from_s", 1.0),
    ("sequencing", "measured_slack"): ("measured_slack_s", 1.0),
}
ZERO_ALLOWED = {"kicks", "kick_max_joints", "quick_kicks_per_node", "rechecks", "shortcut_passes",
                "joint_space_pairs", "alternative_seeds", "alternative_from", "config_retries", "exact_up_to",
                "retries", "measured_rounds", "measured_slack",
                "measured_within",
                "alpha", "beta", "sync_cost",
                "goal_bias", "joint_shortcut", "shortcut_keep", "quicken_trials", "tighten_passes", "phase_shifts",
                "speed_split", "detours", "nearest_within"}
# held_karp: 2^n n; shortcut 0/1; measured_within a fraction
AT_MOST = {"goal_bias": 1.0, "rho": 1.0, "exact_up_to": 12, "joint_shortcut": 1, "speed_split": 1, "detours": 36,
           "measured_within": 1.0}
AT_LEAST = {"quick_population": 2}  # a swarm of one has nobody to compete with
INT_MOST = 100_000  # any count: larger asks for hours (the products are checked at load too)
WORK = {("assignment", "quick_population", "quick_iterations"): 2e6, ("ant_colony", "ants", "iterations"): 2e6}


def _schema() -> dict[str, dict[str, tuple[str, type, float, float, float, bool]]]:
    """section -> key in the file -> (field, int or float, factor to SI, lowest, highest,
    whether the lowest itself is excluded)."""
    out = {}
    for f in dataclasses.fields(PlannerOptions):
        keys = {}
        for g in dataclasses.fields(f.default):
            if dataclasses.is_dataclass(g.default):  # ProgramOptions.joint_space: its own section
                continue
            key, factor = FILE_UNITS.get((f.name, g.name), (g.name, 1.0))
            kind = int if isinstance(g.default, int) else float
            low = AT_LEAST.get(g.name, 0.0 if g.name in ZERO_ALLOWED or kind is float else 1.0)
            high = AT_MOST.get(g.name, INT_MOST if kind is int else math.inf)
            keys[key] = (g.name, kind, factor, low, high, kind is float and g.name not in ZERO_ALLOWED)
        out[f.name] = keys
    return out


ADVANCED = _schema()


def planner_options(advanced: dict) -> PlannerOptions:
    """The options of a cell's ``process.advanced`` (already checked by the loader against
    ``ADVANCED``), defaults for the rest."""
    sections = {}
    for f in dataclasses.fields(PlannerOptions):
        given = advanced.get(f.name, {})
        values = {}
        for key, value in given.items():
            name, kind, factor = ADVANCED[f.name][key][:3]
            values[name] = kind(value) if kind is int else float(value) * factor
        sections[f.name] = dataclasses.replace(f.default, **values)
    sections["program"] = dataclasses.replace(sections["program"], joint_space=sections["joint_space"])
    return PlannerOptions(**sections)
