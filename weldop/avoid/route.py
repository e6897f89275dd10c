"""Air moves of the TCP (the tong as a point) between two targets, as the paper does it:

1. the straight segment, if it crosses no obstacle cube of the part's grid and keeps
   the safety distance to every fixture;
2. else, if only a fixture is too close: a transition point on an edge where two of
   its faces meet (Line 2), at that edge's intersection with the perpendicular bisector
   (plane) of the start-end segment (Line 1), pushed out along the edge's outward
   bisector until both legs are clear; the shortest such detour wins. The tong
   reverses there (the reversal time is paid when the tong pose changes);
3. else an ant-colony path on the free grid (part obstacles and the fixtures grown by
   the safety distance), then the second optimisation: drop nodes while the straight
   segments stay clear (never longer than the ant path, never colliding).
All points are in the workpiece frame (m).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from weldop.avoid.aco import ACOOptions, aco_path, segment_mask_check, shortest_grid_path
from weldop.avoid.fixtures import fixture_edges
from weldop.collision.points import fixtures_kept, min_fixture_distance
from weldop.avoid.grid import Grid, build_grid, dilate, sample_segment
from weldop.cell.model import Cell
from weldop.geometry import inverse


@dataclass(frozen=True)
class AirPath:
    points: tuple[np.ndarray, ...]  # intermediate points between start and end, workpiece frame
    kinds: tuple[str, ...]  # "via" or "transition" per point
    length: float  # m, start -> points -> end
    method: str  # "straight" | "transition" | "aco" | "grid" | "direct" (an end walled in on the grid) | "none"


REGION_MARGIN = 0.3  # m around the part where the free-space mask is precomputed
PARALLEL_EDGE_OFFSET = 0.1  # m, an edge parallel to the bisector plane within this counts as meeting it


@dataclass
class AvoidContext:
    cell: Cell
    grid: Grid
    wobj: np.ndarray
    wobj_inv: np.ndarray
    safety: float
    free: np.ndarray  # bool mask on the grid's lattice over the region around the part
    free_lo: np.ndarray  # index (in the grid's lattice) of free[0, 0, 0]
    tool_clearance: float = 0.0  # m, the part's obstacle cubes are grown by this for the routes
    floor_z: float = -np.inf  # m, world height the route must stay above
    aco: ACOOptions = field(default_factory=ACOOptions)
    cache: dict = field(default_factory=dict)  # (start, end, seed) -> AirPath: routes found so far (a memo)
    wide: AvoidContext | None = field(default=None, repr=False)  # the gun-body-clearance context, once made


def packed_context(ctx: AvoidContext) -> tuple:
    """The context as plain data for another process: without its cell, memo and wide
    context, its masks packed 8 cubes a byte (the sample's free mask: 14.4 MB as is)."""
    grid, free = ctx.grid, ctx.free
    return (grid.origin, grid.pitch, grid.occupied.shape, np.packbits(grid.occupied), ctx.wobj, ctx.wobj_inv,
            ctx.safety, free.shape, np.packbits(free), ctx.free_lo, ctx.tool_clearance, ctx.floor_z, ctx.aco)


def unpacked_context(cell: Cell, packed: tuple) -> AvoidContext:
    """``packed_context``'s context again, on ``cell`` (the same values)."""
    origin, pitch, occ_shape, occ, wobj, wobj_inv, safety, free_shape, free, lo, clear_r, floor, aco = packed

    def mask(bits, shape):
        return np.unpackbits(bits, count=int(np.prod(shape))).astype(bool).reshape(shape)

    return AvoidContext(cell, Grid(origin, pitch, mask(occ, occ_shape)), wobj, wobj_inv, safety,
                        mask(free, free_shape), lo, clear_r, floor, aco)


def tool_clearance(cell: Cell) -> float:
    """How far (m) the TCP route keeps from the part beyond the paper's point model: the
    lateral half-extent of the tool primitive nearest the TCP (the electrode) plus the
    clearance margin, so the tong body clears edges the TCP passes."""
    r = 0.0
    for robot in cell.robots:
        prims = robot.tool.geometry
        if not prims:
            continue
        tip = min(prims, key=lambda p: float(np.linalg.norm(robot.tool.tcp[:3, 3] - p.pose[:3, 3])))
        half = float(np.hypot(tip.size[0], tip.size[1])) / 2.0 if tip.kind == "box" else tip.radius
        r = max(r, half)
    return r + cell.process.clearance_margin if r > 0 else 0.0


def tool_radius(cell: Cell) -> float:
    """Largest lateral half-extent (m) of any tool primitive (the gun body), plus the margin:
    the wider clearance an air move falls back to when the tong body hits a fixture."""
    r = 0.0
    for robot in cell.robots:
        for p in robot.tool.geometry:
            r = max(r, float(np.hypot(p.size[0], p.size[1])) / 2.0 if p.kind == "box" else p.radius)
    return r + cell.process.clearance_margin if r > 0 else 0.0


def wide_context(ctx: AvoidContext) -> AvoidContext:
    """The same cell with the fixtures kept at the gun body's clearance (made once per ctx)."""
    if ctx.wide is None:
        ctx.wide = make_context(ctx.cell, fixture_clearance=tool_radius(ctx.cell), aco=ctx.aco)
    return ctx.wide


def make_context(cell: Cell, fixture_clearance: float | None = None, aco: ACOOptions = ACOOptions()) -> AvoidContext:
    """Grid of the part plus a free-space mask of the region around it: a cube is free when
    it is outside the part's obstacle cubes grown by the tool clearance, and every point in
    it keeps the safety distance (or the tool clearance, if larger) to the fixtures (cube
    centre at least that + half the cube diagonal away: conservative)."""
    grid = build_grid(cell.workpiece.mesh, cell.process.grid_pitch, cell.process.obstacle_threshold)
    wobj = cell.workpiece.pose
    wobj_inv = inverse(wobj)
    pitch = grid.pitch
    lo = grid.index(cell.workpiece.mesh.bounds[0:1] - REGION_MARGIN)[0]
    hi = grid.index(cell.workpiece.mesh.bounds[1:2] + REGION_MARGIN)[0]
    shape = hi - lo + 1
    free = np.ones(shape, dtype=bool)
    clear_r = tool_clearance(cell)
    grown = int(np.ceil(clear_r / pitch))
    occ = np.pad(grid.occupied, grown)  # lattice block starting at index -grown
    occ = dilate(occ, clear_r / pitch)
    a = np.maximum(-grown - lo, 0)
    b = np.minimum(np.array(occ.shape) - grown - lo, shape)
    if np.all(b > a):
        o = lo + grown
        free[a[0]:b[0], a[1]:b[1], a[2]:b[2]] &= ~occ[a[0] + o[0]:b[0] + o[0], a[1] + o[1]:b[1] + o[1],
                                                      a[2] + o[2]:b[2] + o[2]]
    floor = cell.process.floor_z + cell.process.safety_distance
    centres = [grid.origin[k] + (lo[k] + np.arange(shape[k])) * pitch for k in range(3)]
    # world height of each cube centre, one x slab at a time (the whole array of them was
    # 115 MB of float64 on the sample), summed in the same order as over the whole array
    xy = wobj[2, 0] * centres[0][:, None] + wobj[2, 1] * centres[1][None, :]
    z_part = wobj[2, 2] * centres[2]
    above = floor + pitch * np.sqrt(3.0) / 2.0
    for i in range(shape[0]):
        free[i] &= (xy[i][:, None] + z_part[None, :]) + wobj[2, 3] >= above
    keep = clear_r if fixture_clearance is None else fixture_clearance
    need = max(cell.process.safety_distance, keep) + pitch * np.sqrt(3.0) / 2.0
    for fixture in cell.fixtures:  # only the cubes near each fixture need its distance
        corners = fixture.world_mesh().bounds
        box = np.array([[x, y, z] for x in corners[:, 0] for y in corners[:, 1] for z in corners[:, 2]])
        local = box @ wobj_inv[:3, :3].T + wobj_inv[:3, 3]
        f_lo = np.maximum(grid.index(local.min(axis=0, keepdims=True) - need)[0] - lo, 0)
        f_hi = np.minimum(grid.index(local.max(axis=0, keepdims=True) + need)[0] - lo, shape - 1)
        if np.any(f_hi < f_lo):
            continue
        axes = [np.arange(f_lo[k], f_hi[k] + 1) for k in range(3)]
        gi, gj, gk = np.meshgrid(*axes, indexing="ij")
        idx = np.stack([gi.ravel(), gj.ravel(), gk.ravel()], axis=1)
        centres = grid.centre(idx + lo)
        world = centres @ wobj[:3, :3].T + wobj[:3, 3]
        near = ~fixtures_kept([fixture], world, need).reshape(gi.shape)
        free[f_lo[0]:f_hi[0] + 1, f_lo[1]:f_hi[1] + 1, f_lo[2]:f_hi[2] + 1] &= ~near
    return AvoidContext(cell, grid, wobj, wobj_inv, cell.process.safety_distance, free, lo, clear_r, floor, aco)


def _to_world(ctx: AvoidContext, pts: np.ndarray) -> np.ndarray:
    return np.atleast_2d(pts) @ ctx.wobj[:3, :3].T + ctx.wobj[:3, 3]


def points_clear(ctx: AvoidContext, pts: np.ndarray) -> np.ndarray:
    """Per point: outside the part's obstacle cubes, at least the safety distance from the
    fixtures (mask lookup inside the region, exact test outside it) and above the floor."""
    above = _to_world(ctx, pts)[:, 2] >= ctx.floor_z
    idx = ctx.grid.index(pts) - ctx.free_lo
    shape = np.array(ctx.free.shape)
    inside = np.all((idx >= 0) & (idx < shape), axis=1)
    out = np.empty(len(pts), dtype=bool)
    ii = idx[inside]
    out[inside] = ctx.free[ii[:, 0], ii[:, 1], ii[:, 2]]
    if (~inside).any():
        rest = pts[~inside]
        ok = np.ones(len(rest), dtype=bool)  # beyond REGION_MARGIN of the part: only fixtures matter
        if ctx.cell.fixtures:
            ok &= fixtures_kept(ctx.cell.fixtures, _to_world(ctx, rest), max(ctx.safety, ctx.tool_clearance))
        out[~inside] = ok
    return out & above


def segment_clear(ctx: AvoidContext, a: np.ndarray, b: np.ndarray) -> bool:
    """Whether the straight segment a-b is clear (sampled every half cube)."""
    step = ctx.grid.pitch / 2.0
    a = np.ascontiguousarray(a, dtype=float)  # one compiled signature of the kernel, whatever the caller's layout
    b = np.ascontiguousarray(b, dtype=float)
    if np.isfinite(ctx.floor_z):
        za = (ctx.wobj[2, :3] @ a) + ctx.wobj[2, 3]
        zb = (ctx.wobj[2, :3] @ b) + ctx.wobj[2, 3]
        if min(za, zb) < ctx.floor_z:
            return False
    res = segment_mask_check(ctx.free, ctx.free_lo, ctx.grid.origin, ctx.grid.pitch, a, b, step)
    if res == 0:
        return False
    if res == 1:
        return True
    return bool(points_clear(ctx, sample_segment(a, b, step)).all())


def path_length(points: list[np.ndarray]) -> float:
    return float(sum(np.linalg.norm(q - p) for p, q in zip(points[:-1], points[1:])))


def transition_point(ctx: AvoidContext, s: np.ndarray, e: np.ndarray) -> np.ndarray | None:
    """The paper's geometric transition point for a move s -> e passing a fixture, or None."""
    m = (s + e) / 2.0
    u = (e - s) / max(np.linalg.norm(e - s), 1e-12)
    best, best_len = None, np.inf
    for fixture in ctx.cell.fixtures:
        for p0w, p1w, ow in fixture_edges(fixture):
            p0 = ctx.wobj_inv[:3, :3] @ p0w + ctx.wobj_inv[:3, 3]
            p1 = ctx.wobj_inv[:3, :3] @ p1w + ctx.wobj_inv[:3, 3]
            out = ctx.wobj_inv[:3, :3] @ ow
            d = p1 - p0
            du = float(d @ u)
            if abs(du) > 1e-9:  # Line 2 crosses the bisector plane of s-e
                t = float((m - p0) @ u) / du
                if not 0.0 <= t <= 1.0:
                    continue
                x = p0 + t * d
            elif abs(float((p0 - m) @ u)) < PARALLEL_EDGE_OFFSET:  # Line 2 (nearly) in the plane: nearest point to m
                t = float(np.clip((m - p0) @ d / max(d @ d, 1e-12), 0.0, 1.0))
                x = p0 + t * d
            else:
                continue
            # push out along the edge's outward bisector, or away from the chord s-e within
            # the bisector plane; the shortest clear detour of either wins
            away = x - m - float((x - m) @ u) * u
            dirs = [out] + ([away / np.linalg.norm(away)] if np.linalg.norm(away) > 1e-9 else [])
            for direction in dirs:
                k = ctx.safety
                while k <= 0.3:
                    cand = x + k * direction
                    length = np.linalg.norm(cand - s) + np.linalg.norm(e - cand)
                    if length >= best_len:
                        break
                    if segment_clear(ctx, s, cand) and segment_clear(ctx, cand, e):
                        best, best_len = cand, length
                        break
                    k += ctx.grid.pitch
    return best


def shortcut(ctx: AvoidContext, pts: list[np.ndarray]) -> list[np.ndarray]:
    """Second optimisation: from each kept node jump to the farthest node that is
    reachable in a clear straight segment."""
    out = [pts[0]]
    i = 0
    while i < len(pts) - 1:
        j = len(pts) - 1
        while j > i + 1 and not segment_clear(ctx, pts[i], pts[j]):
            j -= 1
        out.append(pts[j])
        i = j
    return out


def _opens(free: np.ndarray, c: np.ndarray) -> bool:
    """Whether a free cube neighbours cube ``c`` (26-neighbourhood) in the box ``free``.
    Where none does, the A* search would take every cube it reaches from the other end
    before it fails (0.07-0.7 s a move in a cell whose gun clearance walls the approach
    points in), and no ant could arrive."""
    lo = np.maximum(c - 1, 0)
    near = free[lo[0]:c[0] + 2, lo[1]:c[1] + 2, lo[2]:c[2] + 2]
    return int(near.sum()) > int(free[tuple(c)])


def _inside(ctx: AvoidContext, pts: np.ndarray) -> bool:
    """Whether a point (workpiece frame, m) lies in one of the part's obstacle cubes (the
    grid's own, not grown) or inside a fixture."""
    if ctx.grid.blocked(pts).any():
        return True
    return bool(ctx.cell.fixtures) and float(min_fixture_distance(ctx.cell.fixtures, _to_world(ctx, pts)).min()) <= 0.0


def grid_route(ctx: AvoidContext, s: np.ndarray, e: np.ndarray, seed: int | None) -> list[np.ndarray] | tuple | None:
    """Path in a box around s and e on the free grid, before shortcutting: the ant colony
    (``seed`` given) or an A* search (``seed`` None, the quick estimate).
    None if nothing arrived (or an end walled in lies in an obstacle); () if an end is
    walled in by the clearance grown round the obstacles only (``_opens``)."""
    pitch = ctx.grid.pitch
    shape = np.array(ctx.free.shape)
    lo_pt = ctx.grid.centre(ctx.free_lo[None])[0] + pitch
    hi_pt = ctx.grid.centre((ctx.free_lo + shape - 1)[None])[0] - pitch
    s_in, e_in = np.clip(s, lo_pt, hi_pt), np.clip(e, lo_pt, hi_pt)
    # an end outside the region (a home position high above the part) joins it straight
    for outer, inner in ((s, s_in), (e, e_in)):
        if np.linalg.norm(outer - inner) > 1e-9 and not segment_clear(ctx, outer, inner):
            return None
    si = ctx.grid.index(s_in[None])[0] - ctx.free_lo
    ei = ctx.grid.index(e_in[None])[0] - ctx.free_lo
    margin = int(np.ceil(0.12 / pitch))
    lo = np.maximum(np.minimum(si, ei) - margin, 0)
    hi = np.minimum(np.maximum(si, ei) + margin, shape - 1)
    free = ctx.free[lo[0]:hi[0] + 1, lo[1]:hi[1] + 1, lo[2]:hi[2] + 1].copy()
    si, ei = si - lo, ei - lo
    free[tuple(si)] = free[tuple(ei)] = True
    if not np.array_equal(si, ei) and not (_opens(free, si) and _opens(free, ei)):
        # an end walled in: no search can leave or reach it. Inside an obstacle it has no
        # route; inside the clearance grown round one only, the grid cannot tell
        return None if _inside(ctx, np.array([s_in, e_in])) else ()
    path = shortest_grid_path(free, si, ei) if seed is None else aco_path(free, si, ei, seed, ctx.aco)
    if len(path) == 0 and seed is not None:  # no ant arrived (trapped greedy walks): the A* path
        path = shortest_grid_path(free, si, ei)
    if len(path) == 0:
        return None
    inner = list(ctx.grid.centre(path[1:-1] + lo + ctx.free_lo))
    pts = [s] + ([s_in] if np.linalg.norm(s - s_in) > 1e-9 else []) + inner + \
          ([e_in] if np.linalg.norm(e - e_in) > 1e-9 else []) + [e]
    return pts


def point_key(p: np.ndarray) -> tuple:
    """A point's part of ``air_path``'s cache key: its coordinates to 1 nm (tolist: the
    same values as Python floats, half the cost of a numpy tuple)."""
    return tuple(np.asarray(p, dtype=float).round(9).tolist())


def air_path(ctx: AvoidContext, s: np.ndarray, e: np.ndarray, seed: int | None = 0, label: str = "",
             allow_transition: bool = True, keys: tuple | None = None) -> AirPath:
    """The TCP path for an air move s -> e (workpiece frame, m); cached per (s, e, quick).

    ``seed`` None gives the quick estimate (A* on the same grid instead of the ant
    colony) that fills the sequencer's cost matrix; the programmed moves use the ants.
    ``allow_transition`` False skips the fixture transition point (for an arm that
    cannot follow it). When no path is found the method is "none", with the estimate's
    prohibitive length and no points. ``keys``: the ends' ``point_key`` when the caller
    has them (a cost matrix asks for every pair of the same points)."""
    ks, ke = keys if keys is not None else (point_key(s), point_key(e))
    if ke < ks:  # routes are symmetric: b -> a is a -> b reversed (so costs are symmetric too)
        rev = air_path(ctx, e, s, seed, label, allow_transition, (ke, ks))
        return AirPath(rev.points[::-1], rev.kinds[::-1], rev.length, rev.method)
    key = (ks, ke, seed is None) if allow_transition else (ks, ke, seed is None, "no transition")
    if key in ctx.cache:
        return ctx.cache[key]
    direct = float(np.linalg.norm(e - s))
    if segment_clear(ctx, s, e):
        res = AirPath((), (), direct, "straight")
    else:
        t = transition_point(ctx, s, e) if allow_transition and ctx.grid.segment_free(s, e) else None
        if t is not None:
            res = AirPath((t,), ("transition",), path_length([s, t, e]), "transition")
        else:
            pts = grid_route(ctx, s, e, seed)
            if pts == ():  # the grid cannot tell (an end inside the tool clearance grown round the part):
                res = AirPath((), (), direct, "direct")  # the direct move, which the arm's check then decides
            elif pts is None:  # a prohibitive cost for the estimate; the program stage tries the arm's planner
                res = AirPath((), (), 100.0 * max(direct, 1.0), "none")
            else:
                pts = shortcut(ctx, pts)
                res = AirPath(tuple(pts[1:-1]), ("via",) * (len(pts) - 2), path_length(pts),
                              "aco" if seed is not None else "grid")
    ctx.cache[key] = res
    return res
