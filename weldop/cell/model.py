"""Typed data model of a welding cell. SI units inside: metres, radians, seconds.

The YAML file speaks millimetres and degrees; the loader converts once, at the edge,
so no algorithm ever has to guess a unit. Poses are 4x4 homogeneous transforms.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import numpy as np
import trimesh

from weldop.geometry import inverse


@dataclass(frozen=True)
class Primitive:
    """Collision/visual primitive: a box (``size`` = full extents, m) or a cylinder
    (``radius``, ``length`` along its local z, m), placed by ``pose`` in its parent frame."""

    kind: str  # "box" | "cylinder"
    pose: np.ndarray
    size: tuple[float, float, float] | None = None
    radius: float | None = None
    length: float | None = None

    def to_mesh(self) -> trimesh.Trimesh:
        if self.kind == "box":
            return trimesh.creation.box(extents=self.size, transform=self.pose)
        return trimesh.creation.cylinder(radius=self.radius, height=self.length, transform=self.pose, sections=32)


@dataclass(frozen=True)
class Tool:
    """The welding tong on the flange: TCP pose in the flange frame (tool0), load data."""

    name: str
    tcp: np.ndarray
    mass_kg: float
    cog: tuple[float, float, float]  # m, in the flange frame
    geometry: tuple[Primitive, ...] = ()
    inertia_kgm2: tuple[float, float, float] | None = None  # about the cog, flange axes; None: estimated

    def inertia(self) -> tuple[float, float, float]:
        """Moments of inertia (kg m^2) about the cog along the flange axes: as given, or
        estimated with the mass spread evenly over the collision primitives' volumes
        (solid), or, without primitives, as a solid sphere of 100 mm radius."""
        if self.inertia_kgm2 is not None:
            return self.inertia_kgm2
        if not self.geometry:
            i = 0.4 * self.mass_kg * 0.1 ** 2
            return (i, i, i)
        vols = [float(np.prod(p.size)) if p.kind == "box" else np.pi * p.radius ** 2 * p.length for p in self.geometry]
        total = np.zeros((3, 3))
        cog = np.asarray(self.cog, dtype=float)
        for p, v in zip(self.geometry, vols):
            m = self.mass_kg * v / sum(vols)
            if p.kind == "box":
                a, b, c = p.size
                local = np.diag([b * b + c * c, a * a + c * c, a * a + b * b]) * m / 12.0
            else:
                r, h = p.radius, p.length
                side = m * (3 * r * r + h * h) / 12.0
                local = np.diag([side, side, m * r * r / 2.0])
            rot, d = p.pose[:3, :3], p.pose[:3, 3] - cog
            total += rot @ local @ rot.T + m * (float(d @ d) * np.eye(3) - np.outer(d, d))
        return tuple(float(x) for x in np.diag(total))


@dataclass(frozen=True)
class Gun:
    """The welding gun's I/O and weld data names of one robot (RAPID identifiers): each
    robot drives only its own signals."""

    close_output: str
    open_output: str
    closed_input: str | None = None  # feedback: the gun is closed (WaitDI before the weld time)
    opened_input: str | None = None  # feedback: the gun is open (WaitDI before moving on)
    feedback_time_s: float = 2.0  # s, longest wait for a feedback input before the program stops
    spotdata: str = ""  # SpotWare spot data name stem: <spotdata>_<schedule> per weld time (weld_routine spotware)
    gundata: str = ""  # SpotWare gun data name
    spotdata_value: str = ""  # RAPID value of a spotdata, "{schedule}" standing for the schedule number
    gundata_value: str = ""  # RAPID value of the gundata


def default_gun(task: str) -> Gun:
    """Signal and data names derived from the task name (e.g. doGunClose_T_ROB1)."""
    return Gun(f"doGunClose_{task}", f"doGunOpen_{task}", spotdata=f"spot_{task}", gundata=f"gun_{task}")


@dataclass(frozen=True)
class RobotSpec:
    """One robot of the cell as the file describes it (kinematics are built from ``urdf``)."""

    task: str
    urdf: Path
    flange_frame: str
    base: np.ndarray  # base frame in world
    tool: Tool
    home: np.ndarray  # rad, ABB joint convention
    accel_limits: np.ndarray  # rad/s^2
    jerk_limits: np.ndarray  # rad/s^3
    limit_overrides: tuple[tuple[float, float] | None, ...] = ()  # rad, per joint, None = URDF's
    key: str = ""  # key path in the cell file, e.g. "robots[0]", for messages
    gun: Gun | None = None  # None: the names of default_gun(task)
    urdf_meshes: tuple[Path, ...] = ()  # the collision meshes the URDF names

    @property
    def gun_io(self) -> Gun:
        return self.gun if self.gun is not None else default_gun(self.task)


@dataclass(frozen=True)
class Workpiece:
    """The part. Its pose in world is the work object (RAPID wobjdata uframe)."""

    mesh_path: Path
    pose: np.ndarray
    mesh: trimesh.Trimesh = field(repr=False)  # in the workpiece frame, metres
    joint_tolerance: float = 0.005  # m, farthest a weld joint may lie from the part's surface


@dataclass(frozen=True)
class Fixture:
    """A clamp, pillar or locator: a primitive or a mesh, placed in world."""

    name: str
    pose: np.ndarray  # in world
    primitive: Primitive | None = None  # pose of the primitive is identity: ``pose`` places it
    mesh_path: Path | None = None
    mesh: trimesh.Trimesh | None = field(default=None, repr=False)  # local frame, metres

    @cached_property
    def from_world(self) -> np.ndarray:
        """The inverse of ``pose`` (4x4): world points into the fixture's frame (made once:
        the TCP tests ask for it per motion)."""
        return inverse(self.pose)

    def world_mesh(self) -> trimesh.Trimesh:
        local = self.primitive.to_mesh() if self.primitive is not None else self.mesh.copy()
        local.apply_transform(self.pose)
        return local


@dataclass(frozen=True)
class WeldJoint:
    """One spot weld: position and approach direction in the workpiece frame.

    ``normal`` is the surface normal pointing away from the part (unit); the tong's
    z axis points the other way, into the part. ``pose`` is the allowed tong pose:
    1, -1 (turned 180 degrees about the approach axis) or 0 (either).
    ``tong_x`` optionally fixes the tong's x axis for pose 1 (unit, in the workpiece frame).
    """

    id: int
    position: np.ndarray  # m
    normal: np.ndarray
    pose: int
    weld_time_s: float
    tong_x: np.ndarray | None = None
    key: str = ""
    label: str = ""  # the weld-point list's name of a joint whose name is not its id
    normal_from_mesh: bool = False  # the list gave no direction: the part mesh's normal there


@dataclass(frozen=True)
class ProcessSettings:
    tcp_speed: float = 2.0  # m/s, air moves
    approach_speed: float = 0.5  # m/s, linear approach to and retract from a weld
    air_zone: float = 0.02  # m, corner zone of air moves (via and transition points)
    approach_zone: float = 0.005  # m, corner zone at approach/retract points
    reversal_time_s: float = 2.0  # s, tong reversal at a fixture transition point
    approach_distance: float = 0.05  # m, approach and retract along the joint normal
    safety_distance: float = 0.02  # m, TCP to fixtures
    clearance_margin: float = 0.01  # m, whole-arm clearance
    floor_z: float = 0.0  # m, world height of the floor (air moves stay a safety distance above it)
    grid_pitch: float = 0.005  # m
    obstacle_threshold: float = 0.006  # m
    sequencer: str = "gcpso-ls"  # weldop.sequence.ALGORITHMS
    time_model: str = "ruckig"  # the sequencer's and the assignment's costs: "ruckig" | "paper"
    sequencer_population: int = 100
    sequencer_iterations: int = 500
    weld_routine: str = "generic"  # "generic" | "spotware"
    postprocessor: str = "abb_rapid"
    sync_timeout_s: float = 120.0  # s, longest wait at an interlock or at the end before the program stops
    home_speed: float = 0.25  # m/s, the first move home (from wherever the robot stands)
    home_tolerance: float = 0.03490658503988659  # rad (2 deg), per axis: farther from home stops the program at start
    cycle_start_input: str | None = None  # optional handshake: the first task waits for it before starting
    part_present_input: str | None = None  # ... and for this one
    cycle_done_output: str | None = None  # the first task sets it when every robot is home again
    advanced: dict = field(default_factory=dict)  # section -> key -> value: weldop.plan.options.ADVANCED
    io: dict = field(default_factory=dict)  # older cells' cell-wide gun names (robots[i].gun is derived from it)
    krl_io: dict = field(default_factory=dict)  # kuka_krl: $IN/$OUT numbers by use (postprocessors.kuka_krl.DEFAULT_IO)


@dataclass(frozen=True)
class Cell:
    name: str
    path: Path  # the cell file
    seed: int
    process: ProcessSettings
    robots: tuple[RobotSpec, ...]
    workpiece: Workpiece
    fixtures: tuple[Fixture, ...]
    joints: tuple[WeldJoint, ...]
    spots_path: Path | None = None  # the weld-point list the joints came from (weld_joints_file)

    def input_files(self) -> list[Path]:
        """Every file the plan reads: the cell file, the URDFs and the meshes."""
        files = [self.path] + [f for r in self.robots for f in (r.urdf, *r.urdf_meshes)] + [self.workpiece.mesh_path]
        files += [f.mesh_path for f in self.fixtures if f.mesh_path is not None]
        return files + ([self.spots_path] if self.spots_path is not None else [])

    def joint(self, joint_id: int) -> WeldJoint:
        for j in self.joints:
            if j.id == joint_id:
                return j
        raise KeyError(joint_id)
