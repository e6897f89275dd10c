"""Test-side RAPID checker: parses a module with weldop.rapid.syntax and checks it
semantically, the way the controller would refuse to load or run it.

- every declared name follows the identifier rules (no reserved or predefined names);
- every name used is declared (module data, routines, parameters), predefined, or
  listed as external (I/O signals, SpotWare data) with its type;
- data values have the field structure of their type (robtarget, jointtarget,
  tooldata, wobjdata, speeddata, zonedata, tasks), quaternions are normalised,
  confdata are integers, tool mass > 0;
- instruction calls have the right number and types of arguments, in every branch of
  an IF and in ERROR handlers; expressions read only declared names and FUNCs return
  their declared type.
"""

from __future__ import annotations

import math

from weldop.rapid.names import PREDEFINED_DATA, identifier_problem
from weldop.rapid.syntax import (Assign, Call, Expr, Field, If, Module, RapidSyntaxError, Ref, Return, names_in,
                                 parse_module, statements)

NUM, BOOL, STR = "num", "bool", "string"
POS = [NUM] * 3
ORIENT = ("quat",)
SHAPES = {
    "robtarget": [POS, ORIENT, ("conf",), [NUM] * 6],
    "jointtarget": [[NUM] * 6, [NUM] * 6],
    "tooldata": [BOOL, [POS, ORIENT], [("mass",), POS, ORIENT, NUM, NUM, NUM]],
    "wobjdata": [BOOL, BOOL, STR, [POS, ORIENT], [POS, ORIENT]],
    "speeddata": [NUM] * 4,
    "zonedata": [BOOL] + [NUM] * 6,
    "num": NUM,
    "bool": BOOL,
    "string": STR,
}
NO_VALUE_TYPES = {"syncident"}
FREE_SHAPE = {"spotdata", "gundata"}  # their fields are the SpotWare version's (the cell gives the values)

# positional argument types and optional arguments of the instructions weldop uses
INSTRUCTIONS = {
    "MoveJ": (["robtarget", "speeddata", "zonedata", "tooldata"], {"WObj": "wobjdata"}),
    "MoveL": (["robtarget", "speeddata", "zonedata", "tooldata"], {"WObj": "wobjdata"}),
    "MoveAbsJ": (["jointtarget", "speeddata", "zonedata", "tooldata"], {"WObj": "wobjdata"}),
    "SpotL": (["robtarget", "speeddata", "spotdata", "gundata", "tooldata"], {"WObj": "wobjdata"}),
    "ConfJ": ([], {"On": None, "Off": None}),
    "ConfL": ([], {"On": None, "Off": None}),
    "WaitSyncTask": (["syncident", "tasks"], {"InPos": None, "TimeOut": NUM}),
    "ErrWrite": ([STR, STR], {"W": None, "I": None, "RL2": STR, "RL3": STR, "RL4": STR}),
    "Stop": ([], {"NoRegain": None, "AllMoveTasks": None}),
    "RETRY": ([], {}),
    "ResetRetryCount": ([], {}),
    "WaitTime": ([NUM], {}),
    "SetDO": (["signaldo", NUM], {}),
    "WaitDI": (["signaldi", NUM], {"MaxTime": NUM}),
}


# built-in functions weldop uses: argument types, return type
FUNCTIONS = {"CJointT": ([], "jointtarget"), "Abs": ([NUM], NUM)}
# record components: type -> component -> type
COMPONENTS = {"jointtarget": {"robax": "robjoint", "extax": "extjoint"},
              "robjoint": {f"rax_{i}": NUM for i in range(1, 7)},
              "extjoint": {f"eax_{c}": NUM for c in "abcdef"}}


class RapidCheckError(Exception):
    pass


def _shape_errors(value, shape, where: str) -> list[str]:
    if isinstance(shape, list):
        if not isinstance(value, list) or len(value) != len(shape):
            n = len(value) if isinstance(value, list) else "no"
            return [f"{where}: expected {len(shape)} fields, got {n}"]
        out = []
        for i, (v, s) in enumerate(zip(value, shape)):
            out += _shape_errors(v, s, f"{where}[{i + 1}]")
        return out
    if shape == NUM:
        return [] if isinstance(value, float) else [f"{where}: expected a number"]
    if shape == BOOL:
        return [] if isinstance(value, bool) else [f"{where}: expected TRUE or FALSE"]
    if shape == STR:
        return [] if isinstance(value, str) else [f"{where}: expected a string"]
    if shape == ORIENT:
        if not (isinstance(value, list) and len(value) == 4 and all(isinstance(v, float) for v in value)):
            return [f"{where}: expected a quaternion of 4 numbers"]
        norm = math.sqrt(sum(v * v for v in value))
        return [] if abs(norm - 1.0) <= 1e-5 else [f"{where}: quaternion norm {norm:.6f} is not 1"]
    if shape == ("conf",):
        if not (isinstance(value, list) and len(value) == 4 and all(isinstance(v, float) for v in value)):
            return [f"{where}: expected confdata of 4 integers"]
        return [] if all(v == int(v) for v in value) else [f"{where}: confdata must be integers"]
    if shape == ("mass",):
        return [] if isinstance(value, float) and value > 0 else [f"{where}: tool mass must be > 0"]
    raise AssertionError(shape)


def check_module(text: str, externals: dict[str, str] | None = None) -> Module:
    """Parse and check; raise RapidCheckError listing every problem. ``externals``:
    names declared outside the module (name -> type), e.g. I/O signals."""
    try:
        mod = parse_module(text)
    except RapidSyntaxError as exc:
        raise RapidCheckError(f"syntax: {exc}") from None
    errors: list[str] = []
    types: dict[str, str] = {k.lower(): v for k, v in PREDEFINED_DATA.items()}
    for k, v in (externals or {}).items():
        types[k.lower()] = v
    declared: set[str] = set()

    def declare(name: str, what: str, line: int) -> None:
        problem = identifier_problem(name)
        if problem:
            errors.append(f"line {line}: {what} {name!r}: {problem}")
        if name.lower() in declared:
            errors.append(f"line {line}: {name!r} declared twice")
        declared.add(name.lower())

    declare(mod.name, "module", 1)
    routines = {r.name.lower(): r for r in mod.routines}
    for d in mod.data:
        declare(d.name, d.type, d.line)
        types[d.name.lower()] = d.type
        errors += _value_errors(d, types)
    for r in mod.routines:
        declare(r.name, "routine", r.line)
    if "main" not in routines:
        errors.append("no PROC main()")
    for r in mod.routines:
        local = dict(types)
        for p in r.params:
            if identifier_problem(p.name):
                errors.append(f"line {r.line}: parameter {p.name!r}: {identifier_problem(p.name)}")
            local[p.name.lower()] = p.type
        for d in r.data:
            local[d.name.lower()] = d.type
        for st in [*statements(r.body), *statements(r.error)]:
            if isinstance(st, Call):
                errors += _call_errors(st, local, routines)
                values = [a.value for a in st.args]
            elif isinstance(st, Assign):
                if st.target.split(".")[0].lower() not in local:
                    errors.append(f"line {st.line}: assignment to undeclared {st.target!r}")
                values = [st.value]
            elif isinstance(st, If):
                if _arg_type(st.cond, local, routines) != BOOL:
                    errors.append(f"line {st.line}: IF condition is not a bool")
                values = [st.cond]
            elif isinstance(st, Return):
                got = None if st.value is None else _arg_type(st.value, local, routines)
                if got != (r.returns or None):
                    errors.append(f"line {st.line}: RETURN of {got} in {r.name} (returns {r.returns or 'nothing'})")
                values = [st.value]
            for ref in names_in(values):
                if ref.name.lower() not in local:
                    errors.append(f"line {ref.line}: {ref.name!r} is not declared")
            errors += [f"line {e.line}: undeclared function {e.name!r}" for v in values for e in _calls(v)
                       if e.name not in FUNCTIONS and e.name.lower() not in routines]
    if errors:
        raise RapidCheckError("\n".join(errors))
    return mod


def _value_errors(d, types) -> list[str]:
    where = f"line {d.line}: {d.type} {d.name}"
    if d.type in NO_VALUE_TYPES:
        return [] if d.value is None else [f"{where}: takes no value"]
    if d.type == "tasks":
        if not d.dims or not isinstance(d.value, list) or len(d.value) != d.dims[0]:
            return [f"{where}: expected {d.dims[0] if d.dims else '?'} task entries"]
        bad = [v for v in d.value if not (isinstance(v, list) and len(v) == 1 and isinstance(v[0], str))]
        return [f"{where}: each task is [\"name\"]"] if bad else []
    if d.type in FREE_SHAPE:
        return [] if isinstance(d.value, list) else [f"{where}: expected an aggregate value"]
    if d.type not in SHAPES:
        return [f"{where}: unknown data type"]
    if d.value is None:
        return [] if d.storage != "CONST" else [f"{where}: CONST without value"]
    if isinstance(d.value, Ref):
        ref_type = types.get(d.value.name.lower())
        return [] if ref_type == d.type else [f"{where}: {d.value.name!r} is not a declared {d.type}"]
    return _shape_errors(d.value, SHAPES[d.type], where)


def _calls(value) -> list[Expr]:
    if isinstance(value, Expr):
        return ([value] if value.op == "call" else []) + [c for a in value.args for c in _calls(a)]
    if isinstance(value, list):
        return [c for v in value for c in _calls(v)]
    return []


def _arg_type(value, types, routines=None) -> str | None:
    if isinstance(value, Field):
        t = types.get(value.base.name.lower())
        for part in value.path:
            t = COMPONENTS.get(t, {}).get(part)
        return t
    if isinstance(value, Expr):
        if value.op == "call":
            if value.name in FUNCTIONS:
                return FUNCTIONS[value.name][1]
            r = (routines or {}).get(value.name.lower())
            return r.returns if r is not None and r.returns else None
        if value.op in ("=", "<>", "<", ">", "<=", ">=", "AND", "OR", "XOR", "NOT"):
            return BOOL
        kinds = {_arg_type(a, types, routines) for a in value.args}
        return STR if value.op == "+" and kinds == {STR} else NUM if kinds == {NUM} else None
    if isinstance(value, float):
        return NUM
    if isinstance(value, bool):
        return BOOL
    if isinstance(value, str):
        return STR
    if isinstance(value, Ref):
        return types.get(value.name.lower())
    return "aggregate"


def _call_errors(call: Call, types, routines) -> list[str]:
    where = f"line {call.line}: {call.routine}"
    if call.routine in INSTRUCTIONS:
        positional, optional = INSTRUCTIONS[call.routine]
    elif call.routine.lower() in routines:
        r = routines[call.routine.lower()]
        positional, optional = [p.type for p in r.params], {}
    else:
        return [f"{where}: undeclared routine or instruction"]
    errors = []
    pos = [a for a in call.args if a.name is None]
    opts = [a for a in call.args if a.name is not None]
    if len(pos) != len(positional):
        errors.append(f"{where}: expected {len(positional)} arguments, got {len(pos)}")
    for i, (a, want) in enumerate(zip(pos, positional)):
        got = _arg_type(a.value, types, routines)
        if got is None and isinstance(a.value, Ref):
            errors.append(f"{where}: argument {i + 1} {a.value.name!r} is not declared")
        elif got is None:
            errors.append(f"{where}: argument {i + 1} has no type")
        elif got != want:
            errors.append(f"{where}: argument {i + 1} is {got}, expected {want}")
    for a in opts:
        if a.name not in optional:
            errors.append(f"{where}: unknown optional argument \\{a.name}")
            continue
        want = optional[a.name]
        if want is None and a.value is not None:
            errors.append(f"{where}: \\{a.name} is a switch and takes no value")
        elif want is not None:
            got = _arg_type(a.value, types, routines)
            if got != want:
                errors.append(f"{where}: \\{a.name} is {got}, expected {want}")
    if call.routine in ("ConfJ", "ConfL") and len(opts) != 1:
        errors.append(f"{where}: expected exactly one of \\On, \\Off")
    return errors
