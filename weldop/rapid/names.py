"""RAPID identifier rules: letter first, letters/digits/underscore, at most 32
characters, not a reserved word and not a predefined name (RAPID reference)."""

from __future__ import annotations

import re

IDENTIFIER = re.compile(r"^[A-Za-z][A-Za-z0-9_]{0,31}$")

RESERVED = frozenset(
    """ALIAS AND BACKWARD CASE CONNECT CONST DEFAULT DIV DO ELSE ELSEIF ENDFOR ENDFUNC ENDIF
    ENDMODULE ENDPROC ENDRECORD ENDTEST ENDTRAP ENDWHILE ERROR EXIT FALSE FOR FROM FUNC GOTO
    IF INOUT LOCAL MOD MODULE NOSTEPIN NOT NOVIEW OR PERS PROC RAISE READONLY RECORD RETRY
    RETURN STEP SYSMODULE TEST THEN TO TRAP TRUE TRYNEXT UNDO VAR VIEWONLY WHILE WITH XOR""".split()
)

PREDEFINED_SPEEDS = frozenset(
    ["v5", "v10", "v20", "v30", "v40", "v50", "v60", "v80", "v100", "v150", "v200", "v300", "v400", "v500",
     "v600", "v800", "v1000", "v1500", "v2000", "v2500", "v3000", "v4000", "v5000", "v6000", "v7000", "vmax",
     "vrot1", "vrot2", "vrot5", "vrot10", "vrot20", "vrot50", "vrot100", "vlin10", "vlin20", "vlin50",
     "vlin100", "vlin200", "vlin500", "vlin1000"]
)
PREDEFINED_ZONES = frozenset(
    ["fine", "z0", "z1", "z5", "z10", "z15", "z20", "z30", "z40", "z50", "z60", "z80", "z100", "z150", "z200"]
)
PREDEFINED_DATA = {"tool0": "tooldata", "wobj0": "wobjdata", "load0": "loaddata", "ERRNO": "errnum",
                   "ERR_WAITSYNCTASK": "errnum", "ERR_WAIT_MAXTIME": "errnum"}
PREDEFINED_DATA.update({v: "speeddata" for v in PREDEFINED_SPEEDS})
PREDEFINED_DATA.update({z: "zonedata" for z in PREDEFINED_ZONES})

PREDEFINED_ROUTINES = frozenset(
    ["MoveJ", "MoveL", "MoveC", "MoveAbsJ", "MoveJDO", "MoveLDO", "ConfJ", "ConfL", "SingArea", "WaitSyncTask",
     "SyncMoveOn", "SyncMoveOff", "WaitTime", "WaitDI", "WaitDO", "SetDO", "Set", "Reset", "PulseDO", "TPWrite",
     "TPErase", "Stop", "EXIT", "SpotL", "SpotJ", "SpotML", "VelSet", "AccSet", "Offs", "RelTool", "CRobT",
     "CJointT", "ErrWrite", "Abs", "RETRY", "ResetRetryCount"]
)
PREDEFINED_TYPES = frozenset(
    ["num", "dnum", "bool", "string", "robtarget", "jointtarget", "tooldata", "wobjdata", "speeddata",
     "zonedata", "loaddata", "pos", "orient", "pose", "confdata", "extjoint", "robjoint", "tasks", "syncident",
     "signaldo", "signaldi", "signalao", "signalai", "spotdata", "gundata", "identno", "stoppointdata",
     "errnum"]
)

PREDEFINED = frozenset(PREDEFINED_DATA) | PREDEFINED_ROUTINES | PREDEFINED_TYPES


def identifier_problem(name: str) -> str | None:
    """Why ``name`` cannot be a user identifier, or None if it can (case-insensitive, as RAPID is)."""
    if not IDENTIFIER.match(name):
        return "expected letter first, then letters/digits/_, at most 32 characters"
    if name.upper() in RESERVED:
        return "is a RAPID reserved word"
    if name.lower() in {p.lower() for p in PREDEFINED}:
        return "is a predefined RAPID name"
    return None


# Names weldop's RAPID output declares in every task (plus Weld_<task>, the module): a
# user-given name (tool, signal, data) must be none of them, ignoring case.
EMITTED_NAMES = frozenset(
    ["main", "taskList", "syncStart", "syncEnd", "wobjPart", "vAir", "vApproach", "vHome", "zAir", "zApproach",
     "jHome", "jNow", "AtHome", "homeTolerance", "syncTimeout", "syncPoint", "WeldSpot", "weldTime"]
)
# ... and its target, interlock, pair task list and smaller-zone names: pA001, pW012, pR003, pV001_002_1, pT...,
# syncI3, taskList13, zAir5
EMITTED_PATTERN = re.compile(r"(p[AWRVT](\d{3,}|H)(_.*)?|syncI\d+|taskList\d+|zAir\d+)", re.IGNORECASE)
