"""Load and validate a cell file (YAML, mm and degrees) into the SI data model.

Every rejection is an ``InputError`` naming the file, the key path
(``weld_joints[12].pose``) and what was expected, so the CLI can print one line
and exit 2. Paths in the file are relative to the file.
"""

from __future__ import annotations

import math
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from weldop.cell.model import (Cell, Fixture, Gun, Primitive, ProcessSettings, RobotSpec, Tool, WeldJoint, Workpiece,
                               default_gun)
from weldop.cell.schema import (KRL_GROUP_BITS, KRL_IO_DEFAULTS, MAX_APPROACH_MM, MAX_JOINT_ID, MAX_JOINTS,
                                MAX_KRL_IO, MAX_NUMBER, MAX_WELD_TIME, PROCESS_NON_NEGATIVE, PROCESS_POSITIVE,
                                ROBOTS_PER_CELL, TIME_MODELS, WELD_ROUTINES, keys, krl_io_overlap)
from weldop.errors import InputError
from weldop.geometry import quat_to_matrix, rpy_to_matrix, transform
from weldop.rapid.names import EMITTED_NAMES, EMITTED_PATTERN, identifier_problem

MM = 1e-3
DEG = math.pi / 180.0
MAX_APPROACH = MAX_APPROACH_MM * MM  # m


class _Reader:
    """Typed access to the parsed YAML with key paths in every message."""

    def __init__(self, file: Path) -> None:
        self.file = file
        self.base_dir = file.parent

    def fail(self, key: str, expected: str) -> InputError:
        return InputError(str(self.file), key, expected)

    def mapping(self, node: Any, key: str, required: tuple[str, ...], optional: tuple[str, ...] = ()) -> dict:
        if not isinstance(node, dict):
            raise self.fail(key or "(top level)", f"expected a mapping, got {_kind(node)}")
        for k in node:
            if not isinstance(k, str) or (k not in required and k not in optional):
                allowed = ", ".join(required + optional)
                raise self.fail(_join(key, str(k)), f"unknown key; expected one of: {allowed}")
        for k in required:
            if k not in node:
                raise self.fail(_join(key, k), "missing key")
        return node

    def number(self, node: Any, key: str, *, positive: bool = False, non_negative: bool = False) -> float:
        if isinstance(node, bool) or not isinstance(node, (int, float)):
            raise self.fail(key, f"expected a number, got {_kind(node)}")
        value = float(node)
        if not math.isfinite(value):
            raise self.fail(key, f"expected a finite number, got {node}")
        if abs(value) > MAX_NUMBER:  # beyond any cell in mm, deg or s, and beyond what RAPID's num writes
            raise self.fail(key, f"expected a number of magnitude at most {MAX_NUMBER:.0e}, got {value:.3g}")
        if positive and value <= 0.0:
            raise self.fail(key, f"expected a number > 0, got {node}")
        if non_negative and value < 0.0:
            raise self.fail(key, f"expected a number >= 0, got {node}")
        return value

    def integer(self, node: Any, key: str) -> int:
        if isinstance(node, bool) or not isinstance(node, int):
            raise self.fail(key, f"expected an integer, got {_kind(node)}")
        return int(node)

    def string(self, node: Any, key: str) -> str:
        if not isinstance(node, str) or not node.strip():
            raise self.fail(key, f"expected a non-empty string, got {_kind(node)}")
        return node

    def identifier(self, node: Any, key: str) -> str:
        text = self.string(node, key)
        problem = identifier_problem(text)
        if problem:
            raise self.fail(key, f"expected a RAPID identifier, {text!r} {problem}" if "RAPID" in problem
                            else f"expected a RAPID identifier ({problem}), got {text!r}")
        return text

    def vector(self, node: Any, key: str, n: int) -> np.ndarray:
        if not isinstance(node, list) or len(node) != n:
            raise self.fail(key, f"expected a list of {n} numbers, got {_kind(node)}")
        return np.array([self.number(v, f"{key}[{i}]") for i, v in enumerate(node)])

    def direction(self, node: Any, key: str) -> np.ndarray:
        v = self.vector(node, key, 3)
        norm = float(np.linalg.norm(v))
        if not norm > 1e-9 or not math.isfinite(norm):
            raise self.fail(key, "expected a direction of non-zero length")
        return v / norm

    def path(self, node: Any, key: str) -> Path:
        p = self.base_dir / self.string(node, key)
        if not p.is_file():
            raise self.fail(key, f"file not found: {p}")
        return p

    def mesh(self, node: Any, key: str, scale: float) -> tuple[Path, Any]:
        import trimesh

        p = self.path(node, key)
        if is_step(p):
            return p, self._step_mesh(p, key)
        try:
            raw = trimesh.load(p, force="mesh", process=False)  # as in the file: nothing dropped yet
            if isinstance(raw, trimesh.Trimesh) and not np.all(np.isfinite(raw.vertices)):
                raise self.fail(key, f"mesh {p} has non-finite (NaN or infinite) vertex coordinates")
            mesh = trimesh.load(p, force="mesh")
        except InputError:
            raise
        except Exception as exc:  # trimesh raises many types for bad files
            raise self.fail(key, f"cannot read mesh {p} (STL/OBJ/PLY, or STEP with the step extra, expected): "
                            f"{exc}") from None
        if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
            raise self.fail(key, f"cannot read mesh {p}: no triangles found (STL/OBJ/PLY expected)")
        if not np.all(np.isfinite(mesh.vertices)):
            raise self.fail(key, f"mesh {p} has non-finite vertices")
        mesh.apply_scale(scale)
        return p, mesh

    def _step_mesh(self, p: Path, key: str) -> Any:
        """A STEP part tessellated by OpenCASCADE (cascadio, the ``step`` extra) to
        ``STEP_TOLERANCE_MM``, in metres whatever the file's own length unit."""
        import importlib.util
        import io

        import trimesh

        if importlib.util.find_spec("cascadio") is None:
            raise self.fail(key, f"{p.name} is a STEP file: reading it needs weldop's step extra (pip install "
                            "'weldop[step]', which brings cascadio); or export the part as STL, OBJ or PLY")
        import cascadio

        try:
            glb = cascadio.load(p.read_bytes(), file_type="step", tol_linear=STEP_TOLERANCE_MM,
                                tol_angular=STEP_TOLERANCE_RAD, use_parallel=False)  # serial: the same mesh every run
            mesh = trimesh.load(io.BytesIO(glb), file_type="glb", force="mesh") if glb else None
        except Exception as exc:  # OpenCASCADE and the GLB reader raise many types for bad files
            raise self.fail(key, f"cannot read STEP file {p}: {exc}") from None
        if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
            raise self.fail(key, f"cannot read STEP file {p}: no surface found (a STEP file with faces expected)")
        if not np.all(np.isfinite(mesh.vertices)):
            raise self.fail(key, f"STEP file {p} has non-finite vertices")
        return mesh

    def pose(self, node: Any, key: str) -> np.ndarray:
        """``{xyz_mm: [x, y, z], rpy_deg: [r, p, y]}`` or ``{xyz_mm, quat_wxyz}``; both parts optional."""
        m = self.mapping(node, key, *keys("pose"))
        if "rpy_deg" in m and "quat_wxyz" in m:
            raise self.fail(_join(key, "quat_wxyz"), "expected either rpy_deg or quat_wxyz, not both")
        xyz = self.vector(m["xyz_mm"], _join(key, "xyz_mm"), 3) * MM if "xyz_mm" in m else np.zeros(3)
        if "quat_wxyz" in m:
            q = self.vector(m["quat_wxyz"], _join(key, "quat_wxyz"), 4)
            if not np.linalg.norm(q) > 1e-9:
                raise self.fail(_join(key, "quat_wxyz"), "expected a quaternion of non-zero length")
            rot = quat_to_matrix(q)
        elif "rpy_deg" in m:
            rot = rpy_to_matrix(*(self.vector(m["rpy_deg"], _join(key, "rpy_deg"), 3) * DEG))
        else:
            rot = np.eye(3)
        return transform(rot, xyz)

    def primitive(self, node: Any, key: str, *, with_pose: bool) -> Primitive:
        m = self.mapping(node, key, *keys("placed_primitive" if with_pose else "primitive"))
        pose = self.pose(m["pose"], _join(key, "pose")) if "pose" in m else np.eye(4)
        return self._shape(m, key, pose)

    def _shape(self, m: dict, key: str, pose: np.ndarray) -> Primitive:
        kinds = [k for k in ("box", "cylinder") if k in m]
        if len(kinds) != 1:
            raise self.fail(key, "expected exactly one of: box, cylinder")
        k = _join(key, kinds[0])
        if kinds[0] == "box":
            b = self.mapping(m["box"], k, *keys("box"))
            size = self.vector(b["size_mm"], _join(k, "size_mm"), 3)
            for i, s in enumerate(size):
                self.number(s, f"{k}.size_mm[{i}]", positive=True)
            return Primitive("box", pose, size=tuple(float(s) * MM for s in size))
        c = self.mapping(m["cylinder"], k, *keys("cylinder"))
        radius = self.number(c["radius_mm"], _join(k, "radius_mm"), positive=True) * MM
        length = self.number(c["length_mm"], _join(k, "length_mm"), positive=True) * MM
        return Primitive("cylinder", pose, radius=radius, length=length)


def _kind(node: Any) -> str:
    if node is None:
        return "nothing"
    if isinstance(node, bool):
        return f"a boolean ({node})"
    if isinstance(node, (int, float)):
        return f"a number ({node})"
    if isinstance(node, str):
        return f"a string ({node!r})" if len(node) < 40 else "a string"
    if isinstance(node, list):
        return f"a list of {len(node)}"
    if isinstance(node, dict):
        return "a mapping"
    return type(node).__name__


def _join(key: str, sub: str) -> str:
    return f"{key}.{sub}" if key else sub


class _DuplicateKey(Exception):
    def __init__(self, key: object, where: str) -> None:
        self.key, self.where = key, where


class _UniqueKeyLoader(yaml.SafeLoader):
    """yaml.safe_load that refuses a mapping with the same key twice."""

    def construct_mapping(self, node, deep=False):
        seen = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=True)
            try:
                duplicate = key in seen
            except TypeError:  # an unhashable key: the base class reports it
                break
            if duplicate:
                m = key_node.start_mark
                raise _DuplicateKey(key, f"line {m.line + 1}, column {m.column + 1}")
            seen.add(key)
        return super().construct_mapping(node, deep)


def load_cell(path: str | Path) -> Cell:
    """Read a cell file; raise ``InputError`` on anything wrong with it or the files it names."""
    file = Path(path)
    if not file.is_file():
        raise InputError(str(file), "", "cell file not found")
    try:
        text = file.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(str(file), "", f"cannot read the cell file: {exc}") from None
    try:
        doc = yaml.load(text, Loader=_UniqueKeyLoader)
    except _DuplicateKey as exc:
        raise InputError(str(file), exc.where, f"duplicate key {exc.key!r}: expected each key once (a second "
                         "one would silently replace the first)") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or str(exc)
        raise InputError(str(file), where, f"YAML syntax error: {problem}") from None
    r = _Reader(file)
    top = r.mapping(doc, "", *keys("cell"))
    if "weld_joints_frame" in top and "weld_joints_file" not in top:
        raise r.fail("weld_joints_frame", "expected weld_joints_frame only with weld_joints_file (weld_joints are "
                     "in the workpiece frame)")
    if ("weld_joints" in top) == ("weld_joints_file" in top):
        raise r.fail("weld_joints", "expected exactly one of weld_joints (a list in the file) and weld_joints_file "
                     "(a weld-point list: CSV or tab-separated)")
    name = r.string(top["name"], "name")
    seed = r.integer(top.get("seed", 1), "seed")
    if seed < 0:
        raise r.fail("seed", f"expected a non-negative integer, got {seed}")
    process = _process(r, top.get("process", {}))
    robots = _robots(r, top["robots"], process.weld_routine, process.io)
    workpiece = _workpiece(r, top["workpiece"])
    fixtures = _fixtures(r, top.get("fixtures", []))
    spots_path = None
    if "weld_joints" in top:
        joints = _joints(r, top["weld_joints"])
    else:
        spots_path = r.path(top["weld_joints_file"], "weld_joints_file")
        joints = _list_joints(r, spots_path, top.get("weld_joints_frame", "workpiece"), workpiece)
    cycle = {k: v for k, v in (("start_input", process.cycle_start_input),
                               ("part_present_input", process.part_present_input),
                               ("done_output", process.cycle_done_output)) if v}
    _check_names(r, robots, cycle, len({j.weld_time_s for j in joints}))
    _check_bounds(r, process, workpiece, joints)
    _check_on_part(r, workpiece, joints, spots_path)
    return Cell(name, file, seed, process, robots, workpiece, fixtures, joints, spots_path)


def _list_joints(r: _Reader, path: Path, frame: Any, workpiece: Workpiece) -> tuple[WeldJoint, ...]:
    """The joints of a weld-point list (weldop.cell.spots), in the workpiece frame: as
    listed, or from world (``weld_joints_frame: world``); a row without a direction takes
    the normal of the part mesh's nearest triangle."""
    if frame not in ("workpiece", "world"):
        raise r.fail("weld_joints_frame", f"expected workpiece or world, got {_kind(frame)}")
    return list_joints(path, frame, workpiece)


def list_joints(path: Path, frame: str, workpiece: Workpiece) -> tuple[WeldJoint, ...]:
    """The weld joints of a weld-point list file (``weld_joints_file``) for this part."""
    import trimesh

    from weldop.cell.spots import read_spots, spot_ids

    spots = read_spots(path)
    if len(spots) > MAX_JOINTS:
        raise InputError(str(path), f"line {spots[MAX_JOINTS].line}", f"expected at most {MAX_JOINTS} weld points")
    ids = spot_ids(spots, path, MAX_JOINT_ID)
    inv = np.linalg.inv(workpiece.pose) if frame == "world" else np.eye(4)
    positions = np.array([inv[:3, :3] @ (s.position_mm * MM) + inv[:3, 3] for s in spots])
    need = [k for k, s in enumerate(spots) if s.normal is None]
    mesh_normals = {}
    if need and len(workpiece.mesh.faces):
        _, _, tri = trimesh.proximity.closest_point(workpiece.mesh, positions[need])
        mesh_normals = dict(zip(need, workpiece.mesh.face_normals[tri]))
    out = []
    for k, (s, (jid, label)) in enumerate(zip(spots, ids)):
        normal = inv[:3, :3] @ s.normal if s.normal is not None else np.asarray(mesh_normals.get(k, np.zeros(3)),
                                                                                  dtype=float)
        if not np.linalg.norm(normal) > 1e-9:
            raise InputError(str(path), f"line {s.line}", "expected a direction (NX/NY/NZ or RX/RY/RZ): the part "
                             "mesh has no normal there (a degenerate triangle)")
        out.append(WeldJoint(id=jid, position=positions[k], normal=normal / np.linalg.norm(normal), pose=s.pose,
                             weld_time_s=s.weld_time_s, key=f"weld_joints_file line {s.line}", label=label,
                             normal_from_mesh=s.normal is None))
    return tuple(out)


MAX_GRID_CELLS = 3e8  # the part's obstacle grid and free-space mask (bytes each)
MAX_SWARM_WORK = 2e6  # sequencer population x iterations


def _check_bounds(r: _Reader, process: ProcessSettings, workpiece: Workpiece, joints) -> None:
    """Resource limits checked up front, with the figure and the limit, instead of a
    MemoryError or an hour-long run later."""
    from weldop.avoid.route import REGION_MARGIN

    ext = workpiece.mesh.bounds[1] - workpiece.mesh.bounds[0] + 2 * REGION_MARGIN
    cells = float(np.prod(np.ceil(ext / process.grid_pitch)))
    if cells > MAX_GRID_CELLS:
        size = " x ".join(f"{e * 1000:.0f}" for e in ext)
        raise r.fail("process.grid_pitch_mm", f"the part's grid ({size} mm with the margin) would have {cells:.3g} "
                     f"cubes of {process.grid_pitch * 1000:g} mm (limit {MAX_GRID_CELLS:.0e}); expected a coarser "
                     "pitch, or check workpiece.mesh_units")
    work = process.sequencer_population * process.sequencer_iterations
    if work > MAX_SWARM_WORK:
        raise r.fail("process.sequencer_iterations", f"population x iterations is {work} (limit {MAX_SWARM_WORK:.0e}); "
                     "expected fewer")
    if process.approach_distance > MAX_APPROACH:
        raise r.fail("process.approach_distance_mm", f"expected at most {MAX_APPROACH * 1000:.0f} mm, got "
                     f"{process.approach_distance * 1000:g}")
    if len(joints) > MAX_JOINTS:
        raise r.fail("weld_joints", f"{len(joints)} joints (limit {MAX_JOINTS}); expected fewer per cell")
    for j in joints:
        if j.weld_time_s > MAX_WELD_TIME:
            raise r.fail(f"{j.key}.weld_time_s", f"expected at most {MAX_WELD_TIME:g} s, got {j.weld_time_s:g}")


def _process(r: _Reader, node: Any) -> ProcessSettings:
    m = r.mapping(node, "process", *keys("process"))
    d = ProcessSettings()

    def num(k: str, default: float, scale: float = 1.0) -> float:
        positive = k in PROCESS_POSITIVE  # else PROCESS_NON_NEGATIVE: the schema's two kinds
        assert positive or k in PROCESS_NON_NEGATIVE, k
        if k not in m:
            return default
        return r.number(m[k], f"process.{k}", positive=positive, non_negative=not positive) * scale

    routine = m.get("weld_routine", d.weld_routine)
    if routine not in WELD_ROUTINES:
        raise r.fail("process.weld_routine", f"expected one of {', '.join(WELD_ROUTINES)}, got {_kind(routine)}")
    from weldop.sequence import ALGORITHMS

    sequencer = m.get("sequencer", d.sequencer)
    if sequencer not in ALGORITHMS:
        raise r.fail("process.sequencer", f"expected one of {', '.join(ALGORITHMS)}, got {_kind(sequencer)}")
    time_model = m.get("time_model", d.time_model)
    if time_model not in TIME_MODELS:
        raise r.fail("process.time_model", f"expected one of {', '.join(TIME_MODELS)}, got {_kind(time_model)}")
    counts = {}
    for k, default in (("sequencer_population", d.sequencer_population),
                       ("sequencer_iterations", d.sequencer_iterations)):
        counts[k] = r.integer(m.get(k, default), f"process.{k}")
        if counts[k] < 2:
            raise r.fail(f"process.{k}", f"expected an integer >= 2, got {counts[k]}")
    io: dict[str, str] = {}
    if "io" in m:  # older cells: name stems, made each robot's own below (robots[i].gun)
        io_map = r.mapping(m["io"], "process.io", *keys("io"))
        io = {k: r.identifier(v, f"process.io.{k}") for k, v in io_map.items()}
    cycle = {}
    if "cycle" in m:  # optional handshake with the cell's PLC, run by the first task
        cycle_map = r.mapping(m["cycle"], "process.cycle", *keys("cycle"))
        cycle = {k: r.identifier(v, f"process.cycle.{k}") for k, v in cycle_map.items()}
    advanced = _advanced(r, m["advanced"]) if "advanced" in m else {}
    krl_io = {}
    if "krl_io" in m:  # kuka_krl: the I/O numbers on each robot's own controller
        for k, v in r.mapping(m["krl_io"], "process.krl_io", *keys("krl_io")).items():
            krl_io[k] = r.integer(v, f"process.krl_io.{k}")
            top = MAX_KRL_IO - (KRL_GROUP_BITS - 1 if k.startswith("sync") else 0)
            if not 1 <= krl_io[k] <= top:
                raise r.fail(f"process.krl_io.{k}", f"expected an integer from 1 to {top}"
                             + (f" (the first of {KRL_GROUP_BITS})" if k.startswith("sync") else "")
                             + f", got {krl_io[k]}")
        _check_krl_io(r, krl_io)
    return ProcessSettings(
        tcp_speed=num("tcp_speed_mm_s", d.tcp_speed, MM),
        approach_speed=num("approach_speed_mm_s", d.approach_speed, MM),
        air_zone=num("air_zone_mm", d.air_zone, MM),
        approach_zone=num("approach_zone_mm", d.approach_zone, MM),
        reversal_time_s=num("reversal_time_s", d.reversal_time_s),
        approach_distance=num("approach_distance_mm", d.approach_distance, MM),
        safety_distance=num("safety_distance_mm", d.safety_distance, MM),
        clearance_margin=num("clearance_margin_mm", d.clearance_margin, MM),
        grid_pitch=num("grid_pitch_mm", d.grid_pitch, MM),
        floor_z=r.number(m["floor_z_mm"], "process.floor_z_mm") * MM if "floor_z_mm" in m else d.floor_z,
        obstacle_threshold=num("obstacle_threshold_mm", d.obstacle_threshold, MM),
        weld_routine=routine,
        sequencer=sequencer,
        time_model=time_model,
        sequencer_population=counts["sequencer_population"],
        sequencer_iterations=counts["sequencer_iterations"],
        postprocessor=_postprocessor(r, m.get("postprocessor", d.postprocessor)),
        io=io,
        sync_timeout_s=num("sync_timeout_s", d.sync_timeout_s),
        home_speed=num("home_speed_mm_s", d.home_speed, MM),
        home_tolerance=num("home_tolerance_deg", d.home_tolerance, math.pi / 180.0),
        cycle_start_input=cycle.get("start_input"),
        part_present_input=cycle.get("part_present_input"),
        cycle_done_output=cycle.get("done_output"),
        advanced=advanced,
        krl_io=krl_io,
    )


def _postprocessor(r: _Reader, node: Any) -> str:
    import postprocessors

    name = r.identifier(node, "process.postprocessor")
    if name not in postprocessors.available():
        raise r.fail("process.postprocessor", f"expected one of {', '.join(postprocessors.available())}, got "
                     f"{name!r}")
    return name


def _check_krl_io(r: _Reader, given: dict[str, int]) -> None:
    """No two of kuka_krl's outputs (or inputs) share a number: the rendezvous number's
    eight would otherwise switch a gun signal."""
    io = {**KRL_IO_DEFAULTS, **given}
    found = krl_io_overlap(io, io)
    if found is not None:
        (a0, b0, k0), (a1, b1, k1) = found
        key = k1 if k1 in given else k0
        other = k0 if key == k1 else k1
        raise r.fail(f"process.krl_io.{key}", f"{key} {io[key]} overlaps {other} ({a0}..{b0} and {a1}..{b1}"
                     f"{'' if other in given else ', its default'}); expected numbers of their own")


def _advanced(r: _Reader, node: Any) -> dict[str, dict[str, float]]:
    """``process.advanced``: the planner's tuning values by algorithm (weldop.plan.options),
    each a number in its range (integers where the option counts something)."""
    from weldop.plan.options import ADVANCED

    sections = r.mapping(node, "process.advanced", (), tuple(ADVANCED))
    out = {}
    for name, section in sections.items():
        values = r.mapping(section, f"process.advanced.{name}", (), tuple(ADVANCED[name]))
        out[name] = {}
        for key, value in values.items():
            where = f"process.advanced.{name}.{key}"
            _, kind, _, low, high, strict = ADVANCED[name][key]
            x = r.integer(value, where) if kind is int else r.number(value, where)
            if not (low <= x <= high) or (strict and x == low):
                span = ("> " if strict else ">= ") + f"{low:g}" + ("" if math.isinf(high) else f" and <= {high:g}")
                got = str(x) if kind is int else f"{x:g}"  # a count as written: 1000000000, not 1e+09
                raise r.fail(where, f"expected {'an integer' if kind is int else 'a number'} {span}, got {got}")
            out[name][key] = x
    from weldop.plan.options import WORK, planner_options

    options = planner_options(out)
    for (name, a, b), limit in WORK.items():
        sec = getattr(options, name)
        if getattr(sec, a) * getattr(sec, b) > limit:
            raise r.fail(f"process.advanced.{name}", f"{a} x {b} = {getattr(sec, a) * getattr(sec, b):g} "
                         f"(limit {limit:g}); expected less work")
    return out


def _robots(r: _Reader, node: Any, weld_routine: str = "generic", io: dict | None = None) -> tuple[RobotSpec, ...]:
    if not isinstance(node, list) or not node:
        raise r.fail("robots", f"expected a non-empty list of robots, got {_kind(node)}")
    if not ROBOTS_PER_CELL[0] <= len(node) <= ROBOTS_PER_CELL[1]:  # MultiMove: up to four robots per controller
        raise r.fail("robots", f"expected {ROBOTS_PER_CELL[0]} to {ROBOTS_PER_CELL[1]} robots (MultiMove tasks, "
                     f"e.g. T_ROB1 to T_ROB4), got {len(node)}")
    robots = []
    tasks: set[str] = set()
    tools: set[str] = set()
    for i, item in enumerate(node):
        key = f"robots[{i}]"
        m = r.mapping(item, key, *keys("robot"))
        task = r.identifier(m["task"], f"{key}.task")
        if task.lower() in tasks:
            raise r.fail(f"{key}.task", f"expected a unique task name (RAPID ignores case), {task!r} is used twice")
        tasks.add(task.lower())
        urdf = r.path(m["urdf"], f"{key}.urdf")
        flange = r.string(m.get("flange_frame", "tool0"), f"{key}.flange_frame")
        meshes = _urdf_meshes(r, urdf, key)
        urdf_limits = _check_urdf(r, urdf, flange, key)
        overrides: list[tuple[float, float] | None] = []
        if "joint_limits_deg" in m:
            lim = m["joint_limits_deg"]
            lkey = f"{key}.joint_limits_deg"
            if not isinstance(lim, list) or len(lim) != 6:
                raise r.fail(lkey, f"expected a list of 6 entries ([lower, upper] or null), got {_kind(lim)}")
            for j, entry in enumerate(lim):
                if entry is None:
                    overrides.append(None)
                    continue
                lo, hi = r.vector(entry, f"{lkey}[{j}]", 2) * DEG
                if not lo < hi:
                    raise r.fail(f"{lkey}[{j}]", "expected [lower, upper] with lower < upper")
                u_lo, u_hi = urdf_limits[j]
                if lo < u_lo - 1e-9 or hi > u_hi + 1e-9:
                    raise r.fail(
                        f"{lkey}[{j}]",
                        f"expected limits within the URDF's [{math.degrees(u_lo):.1f}, {math.degrees(u_hi):.1f}] deg",
                    )
                overrides.append((float(lo), float(hi)))
        tool = _tool(r, m["tool"], f"{key}.tool")
        if tool.name.lower() in tools:
            raise r.fail(f"{key}.tool.name", f"expected a tool name unique among the robots (RAPID ignores case), "
                         f"{tool.name!r} is used twice")
        tools.add(tool.name.lower())
        gun = _gun(r, m.get("gun", {}), f"{key}.gun", task, weld_routine, io or {})
        robots.append(
            RobotSpec(
                task=task,
                urdf=urdf,
                flange_frame=flange,
                base=r.pose(m["base_frame"], f"{key}.base_frame"),
                tool=tool,
                home=r.vector(m["home_deg"], f"{key}.home_deg", 6) * DEG,
                accel_limits=_positive_vector(r, m["accel_limits_deg_s2"], f"{key}.accel_limits_deg_s2") * DEG,
                jerk_limits=_positive_vector(r, m["jerk_limits_deg_s3"], f"{key}.jerk_limits_deg_s3") * DEG,
                limit_overrides=tuple(overrides),
                key=key,
                gun=gun,
                urdf_meshes=meshes,
            )
        )
    return tuple(robots)


def _gun(r: _Reader, node: Any, key: str, task: str, weld_routine: str, io: dict) -> Gun:
    """The robot's gun names: as given, else from the cell's ``process.io`` (signal names
    with _<task> appended, so each robot still drives its own; data names as they are),
    else derived from the task name."""
    m = r.mapping(node, key, *keys("gun"))
    d = default_gun(task)
    fallback = {k: getattr(d, k) for k in ("close_output", "open_output", "closed_input", "opened_input")}
    fallback.update({k: f"{io[k]}_{task}" for k in ("close_output", "open_output") if k in io})
    fallback.update({k: io.get(k) for k in ("spotdata", "gundata")})
    values = {}
    if weld_routine == "spotware":  # SpotL's data, declared in the task: their structure is the SpotWare version's
        for k in ("spotdata", "gundata"):
            if k not in m and not fallback[k]:
                raise r.fail(f"{key}.{k}", f"missing key (weld_routine spotware: the name of this robot's {k})")
        for k in ("spotdata_value", "gundata_value"):
            if k not in m:
                raise r.fail(f"{key}.{k}", "missing key (weld_routine spotware: the RAPID value of this robot's "
                             f"{k[:-6]}, field by field as the controller's SpotWare version defines it, e.g. "
                             + ('"[{schedule},1,1,1]"' if k == "spotdata_value" else '"[...]"') + ")")
            values[k] = _rapid_value(r, m[k], f"{key}.{k}", k == "spotdata_value")
    names = {}
    for k in ("close_output", "open_output", "closed_input", "opened_input", "spotdata", "gundata"):
        if k in m:
            names[k] = r.identifier(m[k], f"{key}.{k}")
        elif fallback[k]:
            problem = identifier_problem(fallback[k])
            if problem:
                source = f"process.io.{k}" if k in io else f"{key}.task"
                raise r.fail(f"{key}.{k}", f"the name {fallback[k]!r} derived from {source} {problem}; give the name")
            names[k] = fallback[k]
        else:
            names[k] = None
    wait = r.number(m["feedback_time_s"], f"{key}.feedback_time_s", positive=True) if "feedback_time_s" in m \
        else d.feedback_time_s
    return Gun(feedback_time_s=wait, **names, **values)


def _rapid_value(r: _Reader, node: Any, key: str, schedule: bool) -> str:
    """A RAPID aggregate value given as text ("[1,2,TRUE]"): literals only, at most 500
    characters; a spotdata's must name its weld schedule as {schedule}."""
    from weldop.rapid.syntax import RapidSyntaxError, Ref, _Parser, tokenize

    if not isinstance(node, str):
        raise r.fail(key, f"expected a RAPID value in quotes such as \"[1,1,1,1]\", got {_kind(node)}")
    text = node.strip()
    if schedule and "{schedule}" not in text:
        raise r.fail(key, "expected {schedule} where the value holds the weld schedule (program) number")
    try:
        tokens, comments = tokenize(text.replace("{schedule}", "1"))
        parser = _Parser(tokens)
        value = parser.value()
        trailing = parser.tok.kind != "eof"
    except RapidSyntaxError as exc:
        raise r.fail(key, f"expected a RAPID aggregate value: {exc}") from None

    def literal(v) -> bool:
        return isinstance(v, list) and all(literal(x) for x in v) or isinstance(v, (float, str, bool))
    if len(text) > 500 or trailing or comments or not isinstance(value, list) or not literal(value) \
            or any(isinstance(x, Ref) for x in [value]):
        raise r.fail(key, f"expected a bracketed RAPID value of numbers, strings and TRUE/FALSE, got {text[:60]!r}")
    return text


def _check_names(r: _Reader, robots: list[RobotSpec], cycle: dict[str, str], schedules: int) -> None:
    """Every user-given RAPID name is unique ignoring case, is none of the names the
    post-processor emits, and no two robots share a signal; a robot's spot and gun data
    (declared in its own task) differ from its other names and from every gun signal."""
    emitted = {n.lower() for n in EMITTED_NAMES} | {f"Weld_{s.task}"[:32].lower() for s in robots}  # module names
    seen: dict[str, str] = {}  # the station-wide names: tasks, tools, gun and cycle signals
    for k, name in cycle.items():
        _not_emitted(r, f"process.cycle.{k}", name, emitted)
        clash = seen.get(name.lower())
        if clash:
            raise r.fail(f"process.cycle.{k}", f"{name!r} is also used at {clash} (RAPID ignores case); "
                         "expected a name of its own")
        seen[name.lower()] = f"process.cycle.{k}"
    data: list[tuple[RobotSpec, str, str]] = []
    for spec in robots:
        gun = spec.gun
        names = [(f"{spec.key}.task", spec.task), (f"{spec.key}.tool.name", spec.tool.name)]
        names += [(f"{spec.key}.gun.{k}", getattr(gun, k)) for k in ("close_output", "open_output", "closed_input",
                                                                     "opened_input") if getattr(gun, k)]
        data += [(spec, f"{spec.key}.gun.{k}", getattr(gun, k)) for k in ("spotdata", "gundata") if getattr(gun, k)]
        if spec.gun.spotdata_value:  # <spotdata>_<schedule>, one per distinct weld time
            longest = f"{gun.spotdata}_{schedules}"
            if len(longest) > 32:
                raise r.fail(f"{spec.key}.gun.spotdata", f"{longest!r} (one spot data per weld schedule, "
                             f"{schedules} here) is longer than RAPID's 32 characters; expected a shorter name")
        for key, name in names:
            _not_emitted(r, key, name, emitted)
            clash = seen.get(name.lower())
            if clash:
                shared = ".gun." in key and ".gun." in clash
                raise r.fail(key, f"{name!r} is also used at {clash} (RAPID ignores case); expected a name of its own"
                             + (": two robots must not drive the same gun signal" if shared else ""))
            seen[name.lower()] = key
    local: dict[tuple[str, str], str] = {}
    for spec, key, name in data:
        _not_emitted(r, key, name, emitted)
        clash = seen.get(name.lower()) or local.get((spec.key, name.lower()))
        if clash:
            raise r.fail(key, f"{name!r} is also used at {clash} (RAPID ignores case); expected a name of its own")
        local[(spec.key, name.lower())] = key


def _not_emitted(r: _Reader, key: str, name: str, emitted: set[str]) -> None:
    if name.lower() in emitted or EMITTED_PATTERN.fullmatch(name):
        raise r.fail(key, f"{name!r} is a name weldop's RAPID output declares itself; expected another name")


def _positive_vector(r: _Reader, node: Any, key: str) -> np.ndarray:
    """Six acceleration or jerk limits (deg): at least 1 each, below which timing is meaningless."""
    v = r.vector(node, key, 6)
    for i, x in enumerate(v):
        if not r.number(float(x), f"{key}[{i}]", positive=True) >= 1.0:
            raise r.fail(f"{key}[{i}]", f"expected at least 1, got {x:g}")
    return v


@contextmanager
def _captured_stderr():
    """Collect what C libraries write on file descriptor 2 (into the yielded list's first item)."""
    import os
    import sys
    import tempfile

    out = [""]
    sys.stderr.flush()
    saved = os.dup(2)
    with tempfile.TemporaryFile(mode="w+b") as tmp:
        os.dup2(tmp.fileno(), 2)
        try:
            yield out
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            tmp.seek(0)
            out[0] = tmp.read().decode("utf-8", "replace")


def _urdf_meshes(r: _Reader, urdf: Path, key: str) -> tuple[Path, ...]:
    """Parse the URDF with yourdfpy (before Pinocchio, whose URDF parser prints to stderr
    on bad XML) and check that every collision mesh it names exists; returns those files."""
    import logging

    import yourdfpy

    log = logging.getLogger("yourdfpy")
    level = log.level
    log.setLevel(logging.CRITICAL)
    try:
        model = yourdfpy.URDF.load(str(urdf), build_scene_graph=False, load_meshes=False,
                                   load_collision_meshes=False)
    except Exception as exc:  # lxml and yourdfpy raise many types for bad files
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise r.fail(f"{key}.urdf", f"cannot read URDF {urdf}: {first}") from None
    finally:
        log.setLevel(level)
    files = []
    for link in model.robot.links:
        for col in link.collisions:
            mesh = col.geometry.mesh if col.geometry is not None else None
            if mesh is None:
                continue
            name = mesh.filename
            if name.startswith("package://"):
                raise r.fail(f"{key}.urdf", f"link {link.name}: collision mesh {name!r} uses package://; expected a "
                             "path relative to the URDF file")
            path = Path(name[len("file://"):] if name.startswith("file://") else name)
            path = path if path.is_absolute() else urdf.parent / path
            if not path.is_file():
                raise r.fail(f"{key}.urdf", f"link {link.name}: collision mesh {path} not found")
            files.append(path)
    return tuple(files)


def _check_urdf(r: _Reader, urdf: Path, flange: str, key: str) -> list[tuple[float, float]]:
    """Parse the URDF, check the flange frame; return the joint limits (rad) for override checks."""
    import pinocchio as pin

    with _captured_stderr() as said:  # urdfdom prints its parse errors on the C stderr
        try:
            model = pin.buildModelFromUrdf(str(urdf))
        except Exception as exc:  # Pinocchio raises ValueError/RuntimeError for bad XML
            model, error = None, exc
    if model is None:
        text = (said[0].strip().splitlines() or [""])[0].strip() or str(error).strip() or type(error).__name__
        raise r.fail(f"{key}.urdf", f"cannot read URDF {urdf}: {' '.join(text.split())}") from None
    slow = [k + 1 for k, v in enumerate(model.velocityLimit) if not v > 1e-6]
    if slow:
        raise r.fail(f"{key}.urdf", f"joint(s) {', '.join(map(str, slow))} of {urdf.name} have no velocity limit "
                     "(<limit velocity> 0 or missing): expected a positive velocity, timing needs it")
    if not model.existFrame(flange):
        frames = ", ".join(f.name for f in model.frames if f.name != "universe")
        raise r.fail(f"{key}.flange_frame",
                     f"expected a frame of {urdf.name}, {flange!r} is not one (frames: {frames})")
    return list(zip(model.lowerPositionLimit.tolist(), model.upperPositionLimit.tolist()))


def _tool(r: _Reader, node: Any, key: str) -> Tool:
    m = r.mapping(node, key, *keys("tool"))
    geometry = m.get("geometry", [])
    if not isinstance(geometry, list):
        raise r.fail(f"{key}.geometry", f"expected a list of primitives, got {_kind(geometry)}")
    cog = r.vector(m["cog_mm"], f"{key}.cog_mm", 3) * MM if "cog_mm" in m else np.zeros(3)
    return Tool(
        name=r.identifier(m["name"], f"{key}.name"),
        tcp=r.pose(m["tcp"], f"{key}.tcp"),
        mass_kg=r.number(m["mass_kg"], f"{key}.mass_kg", positive=True),
        cog=tuple(float(c) for c in cog),
        geometry=tuple(r.primitive(g, f"{key}.geometry[{i}]", with_pose=True) for i, g in enumerate(geometry)),
        inertia_kgm2=tuple(float(r.number(float(x), f"{key}.inertia_kgm2[{i}]", non_negative=True))
                           for i, x in enumerate(r.vector(m["inertia_kgm2"], f"{key}.inertia_kgm2", 3)))
        if "inertia_kgm2" in m else None,
    )


def _workpiece(r: _Reader, node: Any) -> Workpiece:
    m = r.mapping(node, "workpiece", *keys("workpiece"))
    scale = _mesh_scale(r, m, "workpiece")
    path, mesh = r.mesh(m["mesh"], "workpiece.mesh", scale)
    tolerance = r.number(m["joint_tolerance_mm"], "workpiece.joint_tolerance_mm", positive=True) * MM \
        if "joint_tolerance_mm" in m else Workpiece.joint_tolerance
    return Workpiece(path, r.pose(m["pose"], "workpiece.pose"), mesh, tolerance)


def _check_on_part(r: _Reader, workpiece: Workpiece, joints, spots_path: Path | None = None) -> None:
    """Every weld joint within the tolerance of the part's surface; when none is but all
    would be on the part 1000 times larger or smaller, the message says so (mesh_units)."""
    import trimesh

    pts = np.array([j.position for j in joints])
    if not len(pts) or len(workpiece.mesh.faces) == 0:
        return
    tol = workpiece.joint_tolerance
    _, dist, _ = trimesh.proximity.closest_point(workpiece.mesh, pts)
    off = np.nonzero(dist > tol)[0]
    if not len(off):
        return
    hint = ""
    if len(off) == len(pts):
        for factor, units in ((1000.0, "m"), (0.001, "mm")):
            scaled = workpiece.mesh.copy()
            scaled.apply_scale(factor)
            if np.all(trimesh.proximity.closest_point(scaled, pts)[1] <= tol):
                hint = (f"; every joint lies on the part {factor:g} times {'larger' if factor > 1 else 'smaller'}: "
                        f"check workpiece.mesh_units (the mesh looks to be in {units})")
                break
    k = int(off[np.argmax(dist[off])])
    joint = joints[k]
    expected = (f"expected a point on the part (within workpiece.joint_tolerance_mm {tol * 1000:g} mm): joint "
                f"{joint.id} is {dist[k] * 1000:.1f} mm from its surface"
                + (f" ({len(off)} joints are off it)" if len(off) > 1 else "") + hint)
    if spots_path is not None:  # a weld-point list's row: its file and line
        raise InputError(str(spots_path), joint.key.removeprefix("weld_joints_file "), expected)
    raise r.fail(f"{joint.key}.position_mm", expected)


STEP_SUFFIXES = (".step", ".stp")
STEP_TOLERANCE_MM = 0.1  # largest distance of the tessellated surface from the STEP part
STEP_TOLERANCE_RAD = 0.5  # largest angle between neighbouring facets of a curved face


def is_step(path: Path) -> bool:
    return path.suffix.lower() in STEP_SUFFIXES


def _mesh_scale(r: _Reader, m: dict, key: str) -> float:
    """Metres per mesh unit: ``mesh_units`` for STL/OBJ/PLY; a STEP file carries its own unit."""
    if isinstance(m.get("mesh"), str) and is_step(Path(m["mesh"])):
        if "mesh_units" in m:
            raise r.fail(f"{key}.mesh_units", "expected no mesh_units with a STEP file (it carries its own length "
                         "unit, which the reader applies)")
        return 1.0
    units = m.get("mesh_units", "mm")
    if units not in ("mm", "m"):
        raise r.fail(f"{key}.mesh_units", f"expected 'mm' or 'm', got {_kind(units)}")
    return MM if units == "mm" else 1.0


def _fixtures(r: _Reader, node: Any) -> tuple[Fixture, ...]:
    if not isinstance(node, list):
        raise r.fail("fixtures", f"expected a list of fixtures, got {_kind(node)}")
    out = []
    names: set[str] = set()
    for i, item in enumerate(node):
        key = f"fixtures[{i}]"
        m = r.mapping(item, key, *keys("fixture"))
        name = r.string(m["name"], f"{key}.name")
        if name in names:
            raise r.fail(f"{key}.name", f"expected a unique fixture name, {name!r} is used twice")
        names.add(name)
        pose = r.pose(m["pose"], f"{key}.pose")
        shapes = [k for k in ("box", "cylinder", "mesh") if k in m]
        if len(shapes) != 1:
            raise r.fail(key, "expected exactly one of: box, cylinder, mesh")
        if shapes[0] == "mesh":
            path, mesh = r.mesh(m["mesh"], f"{key}.mesh", _mesh_scale(r, m, key))
            out.append(Fixture(name, pose, mesh_path=path, mesh=mesh))
        else:
            if "mesh_units" in m:
                raise r.fail(f"{key}.mesh_units", "only allowed with mesh")
            out.append(Fixture(name, pose, primitive=r._shape(m, key, np.eye(4))))
    return tuple(out)


def _joints(r: _Reader, node: Any) -> tuple[WeldJoint, ...]:
    if not isinstance(node, list) or not node:
        raise r.fail("weld_joints", f"expected a non-empty list of weld joints, got {_kind(node)}")
    out = []
    seen: dict[int, int] = {}
    for i, item in enumerate(node):
        key = f"weld_joints[{i}]"
        m = r.mapping(item, key, *keys("joint"))
        jid = r.integer(m["id"], f"{key}.id")
        if not 0 <= jid <= MAX_JOINT_ID:
            raise r.fail(f"{key}.id", f"expected an integer from 0 to {MAX_JOINT_ID} (targets such as "
                         f"pV<id>_<id>_<n> stay within RAPID's 32 characters), got {jid}")
        if jid in seen:
            raise r.fail(f"{key}.id", f"expected a unique id, {jid} is also weld_joints[{seen[jid]}]")
        seen[jid] = i
        pose = m["pose"]
        if isinstance(pose, bool) or pose not in (1, -1, 0):
            raise r.fail(f"{key}.pose", f"expected 1, -1 or 0 (either), got {_kind(pose)}")
        normal = r.direction(m["normal"], f"{key}.normal")
        tong_x = None
        if "tong_x" in m:
            tong_x = r.direction(m["tong_x"], f"{key}.tong_x")
            if abs(float(tong_x @ normal)) > 0.999:
                raise r.fail(f"{key}.tong_x", "expected a direction not parallel to the normal")
        out.append(
            WeldJoint(
                id=jid,
                position=r.vector(m["position_mm"], f"{key}.position_mm", 3) * MM,
                normal=normal,
                pose=int(pose),
                weld_time_s=r.number(m.get("weld_time_s", 0.5), f"{key}.weld_time_s", non_negative=True),
                tong_x=tong_x,
                key=key,
            )
        )
    return tuple(out)
