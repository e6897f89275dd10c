"""TSPLIB reader: EUC_2D, CEIL_2D, ATT and explicit FULL_MATRIX instances, with
distances rounded as TSPLIB defines them (EUC_2D: nint of the Euclidean distance)."""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from weldop.errors import InputError


@dataclass(frozen=True)
class Instance:
    name: str
    cost: np.ndarray  # (n, n)
    optimum: float | None  # from a COMMENT "optimal tour length N", if present
    path: Path | None  # None: generated


def read_tsplib(path: str | Path) -> Instance:
    p = Path(path)
    if not p.is_file():
        raise InputError(str(p), "", "TSPLIB file not found")
    spec: dict[str, str] = {}
    comments: list[str] = []
    coords: list[tuple[float, float]] = []
    weights: list[float] = []
    section = None
    for raw in p.read_text(encoding="utf-8", errors="replace").splitlines():
        line = raw.strip()
        if not line or line == "EOF":
            if line == "EOF":
                break
            continue
        if ":" in line and section is None or re.match(r"^[A-Z_]+\s*:", line):
            key, _, value = line.partition(":")
            key = key.strip().upper()
            if key == "COMMENT":
                comments.append(value.strip())
            else:
                spec[key] = value.strip()
            section = None
            continue
        if line.upper().endswith("_SECTION"):
            section = line.upper()
            continue
        if section == "NODE_COORD_SECTION":
            parts = line.split()
            coords.append((float(parts[1]), float(parts[2])))
        elif section == "EDGE_WEIGHT_SECTION":
            weights += [float(v) for v in line.split()]
    kind = spec.get("EDGE_WEIGHT_TYPE", "").upper()
    try:
        n = int(spec["DIMENSION"])
    except (KeyError, ValueError):
        raise InputError(str(p), "DIMENSION", "expected the number of nodes") from None
    if kind in ("EUC_2D", "CEIL_2D", "ATT"):
        xy = np.array(coords, dtype=float)
        if xy.shape != (n, 2):
            raise InputError(str(p), "NODE_COORD_SECTION", f"expected {n} coordinates, got {len(coords)}")
        if kind == "EUC_2D":
            cost = euc_2d(xy)
        elif kind == "CEIL_2D":
            cost = np.ceil(np.sqrt(_squared_distances(xy)))
        else:
            r = np.sqrt(_squared_distances(xy) / 10.0)
            t = np.floor(r + 0.5)
            cost = np.where(t < r, t + 1, t)
    elif kind == "EXPLICIT" and spec.get("EDGE_WEIGHT_FORMAT", "").upper() == "FULL_MATRIX":
        if len(weights) != n * n:
            raise InputError(str(p), "EDGE_WEIGHT_SECTION", f"expected {n * n} weights")
        cost = np.array(weights).reshape(n, n)
    else:
        raise InputError(str(p), "EDGE_WEIGHT_TYPE",
                         f"expected EUC_2D, CEIL_2D, ATT or EXPLICIT FULL_MATRIX, got {kind!r}")
    np.fill_diagonal(cost, 0.0)
    optimum = None
    for c in comments:
        m = re.search(r"optimal tour length\s*[:=]?\s*([0-9.]+)", c, re.IGNORECASE)
        if m:
            optimum = float(m.group(1))
    return Instance(spec.get("NAME", p.stem), cost, optimum, p)


def _squared_distances(xy: np.ndarray) -> np.ndarray:
    return ((xy[:, None, :] - xy[None, :, :]) ** 2).sum(axis=2)


def euc_2d(xy: np.ndarray) -> np.ndarray:
    """TSPLIB's EUC_2D distances: the nearest integer to the Euclidean distance."""
    return np.floor(np.sqrt(_squared_distances(xy)) + 0.5)


def random_uniform(n: int, seed: int) -> Instance:
    """n points drawn uniformly on a 1 000 000-wide square with integer coordinates,
    EUC_2D distances (as the DIMACS TSP challenge's random uniform instances); the
    optimum is unknown."""
    xy = np.random.default_rng([n, seed]).integers(0, 1_000_000, size=(n, 2)).astype(float)
    cost = euc_2d(xy)
    np.fill_diagonal(cost, 0.0)
    return Instance(f"rand{n}-s{seed}", cost, None, None)


def read_tour(path: str | Path, n: int) -> np.ndarray:
    """A TSPLIB TOUR file's tour as 0-based node indices, checked to visit each of the n
    nodes once."""
    p = Path(path)
    nodes, section = [], False
    for raw in p.read_text(encoding="utf-8", errors="replace").splitlines():
        line = raw.strip()
        if line.upper() == "TOUR_SECTION":
            section = True
        elif section:
            for v in line.split():
                if v in ("-1", "EOF"):
                    section = False
                    break
                if not v.isdigit():
                    raise InputError(str(p), "TOUR_SECTION", f"expected node numbers, got {v!r}")
                nodes.append(int(v) - 1)
    tour = np.array(nodes, dtype=np.int64)
    if len(tour) != n or not np.array_equal(np.sort(tour), np.arange(n)):
        raise InputError(str(p), "TOUR_SECTION", f"expected each of the {n} nodes once")
    return tour


def best_known_tour(inst: Instance) -> np.ndarray | None:
    """The bundled best-known tour of a generated instance (``bench/tsplib/<name>.tour``),
    or None: its length is at least the optimum, so the gap to it is at most the true gap."""
    p = bundled(inst.name).with_suffix(".tour")
    return read_tour(p, len(inst.cost)) if inst.path is None and p.is_file() else None


def bundled(name: str) -> Path:
    """Path of a TSPLIB instance shipped with weldop (berlin52, eil51, eil76, kroA100,
    st70, pr1002)."""
    return Path(__file__).resolve().parents[1] / "bench" / "tsplib" / f"{name}.tsp"
