"""The cell file's structure as JSON Schema (draft 2020-12), for editors.

The loader (``weldop.cell.load``) takes every mapping's required and optional keys
from the tables here, and its limits (``MAX_NUMBER``, joint ids, weld times, enums,
``process.advanced``) from the same constants, so the schema and the loader cannot
drift apart on them; ``tests/cell/test_schema.py`` breaks every value of the bundled
cells and checks that both refuse it at the same key. What a schema cannot say (files
exist, URDF frames, reach, joints on the part, names unique across robots) only the
loader and ``weldop check`` check.
"""

from __future__ import annotations

from typing import Any

MAX_NUMBER = 1e9  # largest magnitude read from a cell file (mm, deg, s, kg)
MAX_JOINTS = 2000
MAX_JOINT_ID = 99_999_999
MAX_APPROACH_MM = 500.0
MAX_WELD_TIME = 60.0  # s
MAX_KRL_IO = 4096  # KR C4 $IN / $OUT numbers
KRL_GROUP_BITS = 8  # the interlock rendezvous number's outputs and inputs (kuka_krl)
# kuka_krl's I/O numbers on each robot's own controller, unless process.krl_io gives them
KRL_IO_DEFAULTS = {"close_output": 1, "open_output": 2, "closed_input": 1, "opened_input": 2, "sync_output": 9,
                   "sync_input": 9, "part_present_input": 17, "start_input": 18, "done_output": 17}
WELD_ROUTINES = ("generic", "spotware")
TIME_MODELS = ("ruckig", "paper")  # what the sequencer and the assignment minimise
ROBOTS_PER_CELL = (2, 4)  # MultiMove tasks: fewest and most the planner coordinates

# mapping -> (required keys, optional keys), in the order the loader's messages list them
KEYS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "cell": (("name", "robots", "workpiece"),
             ("seed", "process", "fixtures", "weld_joints", "weld_joints_file", "weld_joints_frame")),
    "process": ((), ("tcp_speed_mm_s", "approach_speed_mm_s", "air_zone_mm", "approach_zone_mm", "reversal_time_s",
                     "approach_distance_mm", "safety_distance_mm", "clearance_margin_mm", "grid_pitch_mm",
                     "obstacle_threshold_mm", "floor_z_mm", "weld_routine", "sequencer", "time_model",
                     "sequencer_population", "sequencer_iterations", "postprocessor", "io", "sync_timeout_s",
                     "home_speed_mm_s", "home_tolerance_deg", "cycle", "advanced", "krl_io")),
    "krl_io": ((), ("close_output", "open_output", "closed_input", "opened_input", "sync_output", "sync_input",
                    "part_present_input", "start_input", "done_output")),
    "io": ((), ("close_output", "open_output", "spotdata", "gundata")),
    "cycle": ((), ("start_input", "part_present_input", "done_output")),
    "robot": (("task", "urdf", "base_frame", "tool", "home_deg", "accel_limits_deg_s2", "jerk_limits_deg_s3"),
              ("flange_frame", "joint_limits_deg", "gun")),
    "tool": (("name", "tcp", "mass_kg"), ("cog_mm", "geometry", "inertia_kgm2")),
    "gun": ((), ("close_output", "open_output", "closed_input", "opened_input", "feedback_time_s", "spotdata",
                 "gundata", "spotdata_value", "gundata_value")),
    "pose": ((), ("xyz_mm", "rpy_deg", "quat_wxyz")),
    "primitive": ((), ("box", "cylinder")),
    "placed_primitive": ((), ("box", "cylinder", "pose")),
    "box": (("size_mm",), ()),
    "cylinder": (("radius_mm", "length_mm"), ()),
    "workpiece": (("mesh", "pose"), ("mesh_units", "joint_tolerance_mm")),
    "fixture": (("name", "pose"), ("box", "cylinder", "mesh", "mesh_units")),
    "joint": (("id", "position_mm", "normal", "pose"), ("weld_time_s", "tong_x")),
}

# process keys by kind: > 0, >= 0, any number
PROCESS_POSITIVE = ("tcp_speed_mm_s", "approach_speed_mm_s", "approach_distance_mm", "grid_pitch_mm",
                    "obstacle_threshold_mm", "sync_timeout_s", "home_speed_mm_s", "home_tolerance_deg",
                    "clearance_margin_mm")  # a zero margin: boxes that touch would bound nothing
PROCESS_NON_NEGATIVE = ("air_zone_mm", "approach_zone_mm", "reversal_time_s", "safety_distance_mm")


def first_overlap(spans) -> tuple[tuple, tuple] | None:
    """Of the (first, last, name) number ranges, the first two that share a number (in
    the order of their first numbers): (the range held, the one overlapping it), or None.
    kuka_krl's outputs, and its inputs, must each have numbers of their own."""
    held = None
    for span in sorted(spans):
        if held is not None and span[0] <= held[1]:
            return held, span
        if held is None or span[1] > held[1]:
            held = span
    return None


def krl_io_overlap(io: dict[str, int], keys, sync_width: int = KRL_GROUP_BITS) -> tuple[tuple, tuple] | None:
    """Of kuka_krl's I/O numbers ``io`` named in ``keys``, the first two outputs, else
    inputs, that share a number (``first_overlap``; a sync group is ``sync_width``
    numbers wide), or None."""
    for suffix in ("_output", "_input"):
        found = first_overlap((io[k], io[k] + (sync_width - 1 if k.startswith("sync") else 0), k) for k in keys
                              if k.endswith(suffix))
        if found is not None:
            return found
    return None


def keys(mapping: str) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """(required, optional) keys of one of the cell file's mappings."""
    return KEYS[mapping]


def _number(low: float | None = None, *, exclusive: bool = False, high: float = MAX_NUMBER) -> dict:
    s: dict[str, Any] = {"type": "number", "maximum": high}
    if low is None:
        s["minimum"] = -MAX_NUMBER
    elif exclusive:
        s["exclusiveMinimum"] = low
    else:
        s["minimum"] = low
    return s


def _vector(n: int, item: dict | None = None) -> dict:
    return {"type": "array", "items": item or _number(), "minItems": n, "maxItems": n}


def _direction() -> dict:
    return {**_vector(3), "not": {"const": [0, 0, 0]}, "description": "a direction, normalised on load"}


def _text() -> dict:
    return {"type": "string", "pattern": r"\S"}


def _caseless(word: str) -> str:
    return "".join(f"[{c.upper()}{c.lower()}]" if c.isalpha() else c for c in word)


def _identifier() -> dict:
    from weldop.rapid.names import PREDEFINED, RESERVED

    taken = sorted({w.lower() for w in RESERVED | PREDEFINED})
    return {"type": "string", "pattern": "^(?!(?:" + "|".join(_caseless(w) for w in taken) + ")$)"
            r"[A-Za-z][A-Za-z0-9_]{0,31}$",
            "description": "a RAPID identifier: letter first, then letters, digits or _, at most 32 characters, "
                           "not a reserved or predefined name (ignoring case)"}


def _mapping(name: str, properties: dict[str, dict], **extra: Any) -> dict:
    required, optional = KEYS[name]
    assert set(properties) == set(required + optional), (name, set(properties) ^ set(required + optional))
    s: dict[str, Any] = {"type": "object", "properties": {k: properties[k] for k in required + optional},
                         "additionalProperties": False}
    if required:
        s["required"] = list(required)
    s.update(extra)
    return s


STEP_FILE = {"properties": {"mesh": {"type": "string", "pattern": r"\.([Ss][Tt][Ee][Pp]|[Ss][Tt][Pp])$"}},
             "required": ["mesh"]}  # a STEP file carries its own length unit: no mesh_units


def _exactly_one(options: tuple[str, ...]) -> list[dict]:
    return [{"required": [k]} for k in options]


def _pose() -> dict:
    return _mapping("pose", {"xyz_mm": _vector(3), "rpy_deg": _vector(3),
                             "quat_wxyz": {**_vector(4), "not": {"const": [0, 0, 0, 0]},
                                           "description": "w, x, y, z; normalised on load"}},
                    description="a frame: position in mm, rotation as roll-pitch-yaw in degrees (fixed axes x, y, "
                                "z) or a quaternion; both parts optional",
                    **{"not": {"required": ["rpy_deg", "quat_wxyz"]}})


def _shapes() -> dict[str, dict]:
    return {"box": _mapping("box", {"size_mm": _vector(3, _number(0.0, exclusive=True))}),
            "cylinder": _mapping("cylinder", {"radius_mm": _number(0.0, exclusive=True),
                                              "length_mm": _number(0.0, exclusive=True)})}


def _postprocessors() -> list[str]:
    import postprocessors

    return postprocessors.available()


def _advanced() -> dict:
    from weldop.plan.options import ADVANCED, INT_MOST

    sections = {}
    for section, fields in ADVANCED.items():
        props = {}
        for key, (_, kind, _, low, high, strict) in fields.items():
            s: dict[str, Any] = {"type": "integer" if kind is int else "number"}
            s["exclusiveMinimum" if strict else "minimum"] = low
            s["maximum"] = min(high, MAX_NUMBER if kind is float else INT_MOST)
            props[key] = s
        sections[section] = {"type": "object", "properties": props, "additionalProperties": False}
    return {"type": "object", "properties": sections, "additionalProperties": False,
            "description": "the planner's tuning values by algorithm (docs/cell-file.md)"}


def cell_schema() -> dict:
    """The JSON Schema of a cell file (``weldop schema``)."""
    from weldop.sequence import ALGORITHMS

    positive, any_number = _number(0.0, exclusive=True), _number()
    process_props: dict[str, dict] = {k: positive for k in PROCESS_POSITIVE}
    process_props.update({k: _number(0.0) for k in PROCESS_NON_NEGATIVE})
    process_props["approach_distance_mm"] = _number(0.0, exclusive=True, high=MAX_APPROACH_MM)
    process_props.update({
        "floor_z_mm": any_number,
        "weld_routine": {"enum": list(WELD_ROUTINES)},
        "sequencer": {"enum": list(ALGORITHMS)},
        "time_model": {"enum": list(TIME_MODELS)},
        "sequencer_population": {"type": "integer", "minimum": 2},
        "sequencer_iterations": {"type": "integer", "minimum": 2},
        "postprocessor": {"enum": _postprocessors()},
        "io": _mapping("io", {k: _identifier() for k in KEYS["io"][1]}),
        "cycle": _mapping("cycle", {k: _identifier() for k in KEYS["cycle"][1]}),
        "advanced": _advanced(),
        "krl_io": _mapping("krl_io", {k: {"type": "integer", "minimum": 1,
                                          "maximum": MAX_KRL_IO - (KRL_GROUP_BITS - 1 if k.startswith("sync") else 0)}
                                      for k in KEYS["krl_io"][1]},
                           description="$IN / $OUT numbers on each robot's KUKA controller (kuka_krl); sync_output and "
                                       "sync_input are the first of 8"),
    })
    limit = _number(1.0)
    gun = {k: _identifier() for k in KEYS["gun"][1]}
    gun["feedback_time_s"] = positive
    gun["spotdata_value"] = {"type": "string", "pattern": r"^\s*\[.*\{schedule\}.*\]\s*$", "maxLength": 500}
    gun["gundata_value"] = {"type": "string", "pattern": r"^\s*\[.*\]\s*$", "maxLength": 500}
    placed = _mapping("placed_primitive", {**_shapes(), "pose": _pose()}, oneOf=_exactly_one(("box", "cylinder")))
    tool = _mapping("tool", {"name": _identifier(), "tcp": _pose(), "mass_kg": positive, "cog_mm": _vector(3),
                             "geometry": {"type": "array", "items": placed},
                             "inertia_kgm2": _vector(3, _number(0.0))})
    robot = _mapping("robot", {
        "task": _identifier(), "urdf": _text(), "base_frame": _pose(), "tool": tool, "home_deg": _vector(6),
        "accel_limits_deg_s2": _vector(6, limit), "jerk_limits_deg_s3": _vector(6, limit), "flange_frame": _text(),
        "joint_limits_deg": _vector(6, {"oneOf": [{"type": "null"}, _vector(2)]}), "gun": _mapping("gun", gun)})
    fewest, most = ROBOTS_PER_CELL
    joint = _mapping("joint", {
        "id": {"type": "integer", "minimum": 0, "maximum": MAX_JOINT_ID}, "position_mm": _vector(3),
        "normal": _direction(), "pose": {"enum": [1, -1, 0], "description": "tong pose 1, -1, or 0 (either)"},
        "weld_time_s": _number(0.0, high=MAX_WELD_TIME), "tong_x": _direction()})
    workpiece = _mapping("workpiece", {"mesh": _text(), "pose": _pose(), "mesh_units": {"enum": ["mm", "m"]},
                                       "joint_tolerance_mm": positive},
                         **{"if": STEP_FILE, "then": {"not": {"required": ["mesh_units"]}}})
    fixture = _mapping("fixture", {"name": _text(), "pose": _pose(), **_shapes(), "mesh": _text(),
                                   "mesh_units": {"enum": ["mm", "m"]}},
                       oneOf=_exactly_one(("box", "cylinder", "mesh")),
                       dependentRequired={"mesh_units": ["mesh"]},
                       **{"if": STEP_FILE, "then": {"not": {"required": ["mesh_units"]}}})
    top = _mapping("cell", {
        "name": _text(), "seed": {"type": "integer", "minimum": 0}, "process": _mapping("process", process_props),
        "robots": {"type": "array", "items": robot, "minItems": fewest, "maxItems": most},
        "workpiece": workpiece, "fixtures": {"type": "array", "items": fixture},
        "weld_joints": {"type": "array", "items": joint, "minItems": 1, "maxItems": MAX_JOINTS},
        "weld_joints_file": {**_text(), "description": "a weld-point list (CSV or tab-separated), relative to the "
                                                       "cell file (docs/cell-file.md)"},
        "weld_joints_frame": {"enum": ["workpiece", "world"]}},
        oneOf=_exactly_one(("weld_joints", "weld_joints_file")),
        dependentRequired={"weld_joints_frame": ["weld_joints_file"]},
        # SpotWare's data are declared in each task: their values are the installed version's, so the cell gives them
        **{"if": {"properties": {"process": {"properties": {"weld_routine": {"const": "spotware"}},
                                             "required": ["weld_routine"]}}, "required": ["process"]},
           "then": {"properties": {"robots": {"items": {
               "required": ["gun"], "properties": {"gun": {"required": ["spotdata_value", "gundata_value"]}}}}}}})
    return {"$schema": "https://json-schema.org/draft/2020-12/schema",
            "title": "weldop cell file",
            "description": "A welding cell for weldop plan: robots, part, fixtures and weld joints, in mm and degrees "
                           "(docs/cell-file.md).",
            **top}
