"""Weld-point lists as the body-in-white tools export them: CSV or tab-separated text
with a header row, columns found by name.

Recognised columns (case, spaces and underscores ignored; first match wins):
- identifier: ``WeldPointName``, ``name``, ``id``, ``point``, ``spot``, ``label``;
- position (mm): ``X``, ``Y``, ``Z`` (or ``x_mm`` ...);
- direction, optional: a normal ``NX``, ``NY``, ``NZ`` (pointing out of the part), or the
  point frame's Euler angles ``RX``, ``RY``, ``RZ`` in degrees, fixed axes X then Y then
  Z (roll, pitch, yaw: R = Rz Ry Rx), whose z axis is the normal; without either, the
  normal comes from the part mesh (the nearest triangle's);
- ``pose`` (1, -1 or 0; default 0: either) and ``weld_time_s`` (default 0.5 s).
Other columns (``WeldOpName``, ``BindPart``, ``ParentOpPath``, ...) are ignored.

A name that is an integer is the joint's id; any other name is kept as the joint's label
and the joint gets the smallest unused id, in the order of the list.
"""

from __future__ import annotations

import csv
import io
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from weldop.errors import InputError
from weldop.geometry import rpy_to_matrix

ALIASES = {
    "name": ("weldpointname", "name", "id", "point", "spot", "label", "pointname"),
    "x": ("x", "xmm", "posx"), "y": ("y", "ymm", "posy"), "z": ("z", "zmm", "posz"),
    "nx": ("nx", "normalx"), "ny": ("ny", "normaly"), "nz": ("nz", "normalz"),
    "rx": ("rx", "rxdeg"), "ry": ("ry", "rydeg"), "rz": ("rz", "rzdeg"),
    "pose": ("pose", "tongpose"),
    "weld_time_s": ("weldtimes", "weldtime", "times", "wpsprocesstime"),
}


@dataclass(frozen=True)
class Spot:
    """One row of a weld-point list, in the list's units (mm) and frame."""

    line: int  # line of the file, for messages
    name: str
    position_mm: np.ndarray
    normal: np.ndarray | None  # unit, None: from the part mesh
    pose: int
    weld_time_s: float


def _squash(header: str) -> str:
    return "".join(c for c in header.lower() if c.isalnum())


def _columns(header: list[str]) -> dict[str, str]:
    """Our field -> the file's column name."""
    by_squash = {}
    for h in header:
        by_squash.setdefault(_squash(h), h)
    out = {}
    for field, names in ALIASES.items():
        for n in names:
            if n in by_squash:
                out[field] = by_squash[n]
                break
    return out


def _number(path: Path, line: int, row: dict, cols: dict, field: str, comma_decimals: bool,
            default: float | None) -> float:
    """A cell of the row as a finite number (a decimal comma where the list is not comma-separated)."""
    raw = (row.get(cols[field]) or "").strip() if field in cols else ""
    if raw == "" and default is not None:
        return default
    try:
        value = float(raw.replace(",", ".") if comma_decimals else raw)
    except ValueError:
        value = math.nan
    if not math.isfinite(value) or abs(value) > 1e9:
        raise InputError(str(path), f"line {line}, column {cols.get(field, field)}",
                         f"expected a finite number, got {raw!r}")
    return value


def read_spots(path: Path) -> list[Spot]:
    """The rows of a weld-point list; InputError (file, "line N, column C") on a bad row."""
    try:
        text = path.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError:
        text = path.read_text(encoding="latin-1")
    except OSError as exc:
        raise InputError(str(path), "", f"a readable weld-point list ({exc.strerror or exc})") from None
    lines = text.splitlines()
    if not lines:
        raise InputError(str(path), "line 1", "expected a header row (e.g. WeldPointName, X, Y, Z) and rows")
    first = lines[0]
    delimiter = "\t" if "\t" in first else (";" if first.count(";") > first.count(",") else ",")
    reader = csv.DictReader(io.StringIO(text), delimiter=delimiter)
    header = [h.strip() for h in reader.fieldnames or []]
    reader.fieldnames = header
    cols = _columns(header)
    missing = [f for f in ("x", "y", "z") if f not in cols]
    if missing:
        raise InputError(str(path), "line 1", "expected columns X, Y and Z (mm); found " + ", ".join(header))
    if any(f in cols for f in ("nx", "ny", "nz")) and not all(f in cols for f in ("nx", "ny", "nz")):
        raise InputError(str(path), "line 1", "expected all of NX, NY, NZ for the normal, or none")
    if any(f in cols for f in ("rx", "ry", "rz")) and not all(f in cols for f in ("rx", "ry", "rz")):
        raise InputError(str(path), "line 1", "expected all of RX, RY, RZ (deg) for the point frame, or none")
    spots = []
    for row in reader:
        line = reader.line_num
        if None in row:
            raise InputError(str(path), f"line {line}", f"expected at most {len(header)} fields (the header's)")
        if not any((v or "").strip() for v in row.values()):
            continue  # a blank line

        def number(field: str, default: float | None = None, row=row, line=line) -> float:
            return _number(path, line, row, cols, field, delimiter != ",", default)

        position = np.array([number("x"), number("y"), number("z")])
        normal = None
        if "nx" in cols:
            n = np.array([number("nx"), number("ny"), number("nz")])
            if np.linalg.norm(n) < 1e-9:
                raise InputError(str(path), f"line {line}, column {cols['nx']}", "expected a non-zero normal")
            normal = n / np.linalg.norm(n)
        elif "rx" in cols:
            normal = rpy_to_matrix(*np.radians([number("rx"), number("ry"), number("rz")]))[:, 2]
        pose = number("pose", 0.0)
        if pose not in (1.0, -1.0, 0.0):
            raise InputError(str(path), f"line {line}, column {cols['pose']}", f"expected 1, -1 or 0, got {pose:g}")
        weld_time = number("weld_time_s", 0.5)
        if not 0.0 <= weld_time <= 60.0:
            raise InputError(str(path), f"line {line}, column {cols['weld_time_s']}",
                             f"expected a weld time from 0 to 60 s, got {weld_time:g}")
        name = (row.get(cols["name"]) or "").strip() if "name" in cols else ""
        spots.append(Spot(line, name or str(len(spots) + 1), position, normal, int(pose), weld_time))
    if not spots:
        raise InputError(str(path), "line 2", "expected at least one weld point")
    return spots


def spot_ids(spots: list[Spot], path: Path, max_id: int) -> list[tuple[int, str]]:
    """(id, label) per spot: an integer name is the id (label empty), other names get the
    smallest unused ids in list order and keep the name as the label."""
    ids: list[int | None] = []
    used: dict[int, int] = {}
    labels: dict[str, int] = {}
    for s in spots:
        if not re.fullmatch(r"[0-9]+", s.name):
            if s.name in labels:
                raise InputError(str(path), f"line {s.line}", f"expected a unique name, {s.name!r} is also on line "
                                 f"{labels[s.name]}")
            labels[s.name] = s.line
            ids.append(None)
            continue
        jid = int(s.name)
        if not 0 <= jid <= max_id:
            raise InputError(str(path), f"line {s.line}", f"expected an id from 0 to {max_id}, got {jid}")
        if jid in used:
            raise InputError(str(path), f"line {s.line}", f"expected a unique id, {jid} is also on line {used[jid]}")
        used[jid] = s.line
        ids.append(jid)
    out, free = [], 1
    for s, jid in zip(spots, ids):
        if jid is None:
            while free in used:
                free += 1
            used[free] = s.line
            out.append((free, s.name))
        else:
            out.append((jid, ""))
    return out
