"""Distances between two robots' links and tools (coal, exact): one configuration pair
(``PairDistance``), and swept sets of configurations with box culling (``Sweep``):
the first pair closer than a margin (``first_close_pair``) and the smallest distance
over the pairs that may meet (``any_timing_minimum``). The interlocks and the common
clock (``weldop.plan``) are built on these."""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import coal
import numpy as np
import pinocchio as pin

from weldop.collision.arm import ArmCollision
from weldop.collision.pair_kernels import near_chunks, near_sample_pairs


class PairDistance:
    """Distance between two robots' links and tools (world), with bounding-sphere culling."""

    def __init__(self, a: ArmCollision, b: ArmCollision) -> None:
        self.arms = (a, b)
        self.parts = []
        for ac in self.arms:
            items = []
            for k in range(len(ac.robot_names)):
                geom = ac.gmodel.geometryObjects[k].geometry
                geom.computeLocalAABB()
                items.append((k, geom, float(geom.aabb_radius), np.array(geom.aabb_center)))
            self.parts.append(items)
        self.req = coal.DistanceRequest()
        self.world = [_world_model(ac) for ac in self.arms]
        self.centres = [[c for _, _, _, c in items] for items in self.parts]  # in each part's frame
        self.radii = [np.array([r for _, _, r, _ in items]) for items in self.parts]

    def _placed(self, i: int, q: np.ndarray):
        """Robot i's world placements at joints q: pinocchio's own (live: valid until
        robot i is placed again), the parts first."""
        model, data, gmodel, gdata = self.world[i]
        pin.updateGeometryPlacements(model, data, gmodel, gdata, np.asarray(q, dtype=float))
        return gdata.oMg

    def placements(self, i: int, q: np.ndarray) -> list:
        """World placement (pin.SE3) of each part of robot i at joints q (copies)."""
        return [placement.copy() for placement, _ in zip(self._placed(i, q), self.parts[i])]

    def distance(self, qa: np.ndarray, qb: np.ndarray, cutoff: float) -> tuple[float, str, str]:
        """Smallest distance (m) and the two parts; pairs whose bounding spheres are more than
        ``cutoff`` apart are skipped, and if all are, the spheres' gap (a lower bound) is returned."""
        return self.distance_and_bound(qa, qb, cutoff)[:3]

    def distance_and_bound(self, qa: np.ndarray, qb: np.ndarray, cutoff: float) -> tuple[float, str, str, float]:
        """``distance`` and the bounding spheres' smallest gap (m, a lower bound of the distance)."""
        pa, pb = self._placed(0, qa), self._placed(1, qb)  # the two robots' own: both stay valid here
        ca_all = np.array([tf.act(c) for tf, c in zip(pa, self.centres[0])])
        cb_all = np.array([tf.act(c) for tf, c in zip(pb, self.centres[1])])
        diff = ca_all[:, None, :] - cb_all[None, :, :]
        gaps = np.sqrt(np.add.reduce(diff * diff, axis=2)) - self.radii[0][:, None] - self.radii[1][None, :]
        best = (math.inf, "", "")
        bound = float(gaps.min())  # the spheres' gap never exceeds the true distance
        for ia, ib in zip(*np.nonzero(gaps <= cutoff)):
            (ka, ga, _, _), ta = self.parts[0][ia], pa[int(ia)]
            (kb, gb, _, _), tb = self.parts[1][ib], pb[int(ib)]
            res = coal.DistanceResult()
            d = coal.distance(ga, coal.Transform3s(ta.rotation, ta.translation), gb,
                              coal.Transform3s(tb.rotation, tb.translation), self.req, res)
            if d < best[0]:
                best = (float(d), self.arms[0].robot_names[ka], self.arms[1].robot_names[kb])
        if best[0] == math.inf:
            return bound, "", "", bound
        return best + (bound,)


def _world_model(ac: ArmCollision) -> tuple:
    """(model, data, geometry model, geometry data) of the arm placed in the world: the
    robot's base placement folded into the joints and parts fixed to the universe, so
    one placement update gives world placements (a robot's own model is in its base
    frame). The same placements as the base placement times the base-frame ones, to
    rounding (under 1e-15 m)."""
    base = pin.SE3(ac.robot.spec.base[:3, :3], ac.robot.spec.base[:3, 3])
    model = pin.Model(ac.robot.model)
    for j in range(1, model.njoints):
        if model.parents[j] == 0:
            model.jointPlacements[j] = base * model.jointPlacements[j]
    gmodel = ac.gmodel.copy()
    for k in range(gmodel.ngeoms):
        obj = gmodel.geometryObjects[k]
        if obj.parentJoint == 0:
            obj.placement = base * obj.placement
    return model, model.createData(), gmodel, pin.GeometryData(gmodel)


CHUNK = 8  # consecutive samples bounded together by one box per part


NEAR_BATCH = 512  # chunk pairs whose sample pairs are bounded together (any_timing_minimum)
TOUCHING = 5e-324  # m, the least positive float: a box gap under it is 0 (boxes that touch)
PROBES = 4  # sample pairs with the nearest boxes checked with coal before the oriented-box bound culls


@dataclass
class Sweep:
    """One robot's sampled units in world coordinates: per sample and part, the part's
    placement, its oriented box and that box's axis-aligned bounds; per unit, its
    samples, in chunks with a bounding box per part, and a bounding box per part."""

    rot: np.ndarray  # (S, P, 3, 3)
    pos: np.ndarray  # (S, P, 3)
    obb_centre: np.ndarray  # (S, P, 3)
    half: np.ndarray  # (P, 3), half extents of each part's box
    lo: np.ndarray  # (S, P, 3)
    hi: np.ndarray
    unit: list[np.ndarray]  # sample indices of each unit
    chunks: list[tuple]  # per unit: see chunk_boxes
    unit_lo: np.ndarray  # (U, P, 3)
    unit_hi: np.ndarray
    transforms: dict = field(default_factory=dict)  # (sample, part) -> coal.Transform3s (``placed``)


def chunk_boxes(sw: Sweep, idx: np.ndarray) -> tuple:
    """(first sample, number of samples, lo (C, P, 3), hi) of runs of CHUNK consecutive
    samples of ``idx`` (consecutive sample indices)."""
    groups = [idx[k:k + CHUNK] for k in range(0, len(idx), CHUNK)]
    return (np.array([g[0] for g in groups]), np.array([len(g) for g in groups]),
            np.array([sw.lo[g].min(axis=0) for g in groups]), np.array([sw.hi[g].max(axis=0) for g in groups]))


def sweep(pair: PairDistance, side: int, samples: list[np.ndarray], cache: dict | None = None,
          keys: tuple | None = None) -> Sweep:
    """The Sweep of robot ``side`` of the pair over its units' sampled configurations.
    With ``cache`` (of this robot, kept by the caller) and a key per unit (a digest of
    its samples), a unit's part placements are computed once."""
    rots, poss, unit, count = [], [], [], 0
    for u, qs in enumerate(samples):
        key = None if cache is None or keys is None else ("placements", keys[u])
        placed = None if key is None else cache.get(key)
        if placed is None:
            placed = _unit_placements(pair, side, qs)
            if key is not None:
                cache[key] = placed
        rots.append(placed[0])
        poss.append(placed[1])
        unit.append(np.arange(count, count + len(qs)))
        count += len(qs)
    rot, pos = np.concatenate(rots), np.concatenate(poss)
    local = []
    for _, geom, _, _ in pair.parts[side]:
        lo_, hi_ = np.array(geom.aabb_local.min_), np.array(geom.aabb_local.max_)
        local.append((0.5 * (lo_ + hi_), 0.5 * (hi_ - lo_)))
    centre_local = np.array([c for c, _ in local])
    half = np.array([h for _, h in local])
    obb = np.einsum("spij,pj->spi", rot, centre_local) + pos
    ext = np.einsum("spij,pj->spi", np.abs(rot), half)
    sw = Sweep(rot, pos, obb, half, obb - ext, obb + ext, unit, [], np.zeros(0), np.zeros(0))
    sw.chunks = [chunk_boxes(sw, idx) for idx in unit]
    sw.unit_lo = np.array([sw.lo[idx].min(axis=0) for idx in unit])
    sw.unit_hi = np.array([sw.hi[idx].max(axis=0) for idx in unit])
    return sw


def _unit_placements(pair: PairDistance, side: int, qs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rotations (S, P, 3, 3) and positions (S, P, 3) of robot ``side``'s parts at the
    configurations ``qs``."""
    n = len(pair.parts[side])
    rot, pos = np.empty((len(qs), n, 3, 3)), np.empty((len(qs), n, 3))
    for s, q in enumerate(qs):
        for k, tf in zip(range(n), pair._placed(side, q)):  # live: copied at once
            rot[s, k] = tf.rotation
            pos[s, k] = tf.translation
    return rot, pos


def box_gap(lo_a, hi_a, lo_b, hi_b) -> np.ndarray:
    """Distance (m) between axis-aligned boxes (broadcast, coordinates on the last axis)."""
    d = np.maximum(0.0, np.maximum(lo_b - hi_a, lo_a - hi_b))
    return np.sqrt(np.sum(d * d, axis=-1))


def nearest_part_boxes(lo_a, hi_a, lo_b, hi_b) -> np.ndarray:
    """(A, B): the smallest ``box_gap`` (m) between any part's box of a's set k (lo, hi:
    (A, parts, 3)) and any of b's set m; one part pair at a time (an array over every
    part pair at once is hundreds of MB on a few hundred units)."""
    out = np.full((lo_a.shape[0], lo_b.shape[0]), np.inf)
    for p in range(lo_a.shape[1]):
        for q in range(lo_b.shape[1]):
            np.minimum(out, box_gap(lo_a[:, None, p], hi_a[:, None, p], lo_b[None, :, q], hi_b[None, :, q]), out=out)
    return out


def nearest_chunks(lo_a, hi_a, lo_b, hi_b, pa, pb, margin) -> tuple[np.ndarray, np.ndarray]:
    """``near_chunks``' rows and gaps, nearest first, ties in (chunk of a, part, chunk of
    b, part) order (sorted here: a sort in the kernel took it from 1 to 5 s to compile)."""
    rows, gaps = near_chunks(lo_a, hi_a, lo_b, hi_b, pa, pb, margin)
    order = np.lexsort((rows[:, 3], rows[:, 2], rows[:, 1], rows[:, 0], gaps))
    return rows[order], gaps[order]


@functools.lru_cache(maxsize=64)
def _all_part_pairs(parts_a: int, parts_b: int) -> tuple[np.ndarray, np.ndarray]:
    """Every (part of a, part of b) as two index arrays, a's part major, as
    ``np.argwhere`` of all pairs gives them (made once per shape: the conflict search's
    standing poses and the any-timing minimum ask thousands of times; writeable, as
    numba's compiled signature has them, and never written)."""
    return np.divmod(np.arange(parts_a * parts_b, dtype=np.int64), parts_b)


def first_close_pair(pair: PairDistance, a: Sweep, chunks_a: tuple, b: Sweep, chunks_b: tuple,
                     margin: float, parts: np.ndarray | None = None) -> tuple[float, str, str] | None:
    """The first pair of samples and parts of the two chunked sample sets found closer
    than the margin, as (distance, part of a, part of b), or None if none is: the
    chunks' boxes, the samples' boxes, the parts' oriented boxes (``_obb_gap``: at least
    the margin apart), then coal on what is left, nearest first.
    ``parts`` (K, 2): the only part pairs whose boxes may come that close (all by default)."""
    lo_a, hi_a, lo_b, hi_b = chunks_a[2], chunks_a[3], chunks_b[2], chunks_b[3]
    pa, pb = _all_part_pairs(lo_a.shape[1], lo_b.shape[1]) if parts is None else (parts[:, 0].copy(),
                                                                                   parts[:, 1].copy())
    cand, _ = nearest_chunks(lo_a, hi_a, lo_b, hi_b, pa, pb, margin)
    start, size = 0, 2  # chunk pairs: 2, 8, 32, ... (2 was the quickest of 1, 2, 4 and 16 on the 240-joint cell)
    req = coal.DistanceRequest()
    geoms_a, geoms_b = [g for _, g, _, _ in pair.parts[0]], [g for _, g, _, _ in pair.parts[1]]

    def first_hit(rows):
        first, step = 0, 16
        while first < len(rows):  # in growing runs: most conflicts show among the first
            for i, j, pa, pb in rows[first:first + step].tolist():
                d = coal.distance(geoms_a[pa], placed(a, i, pa), geoms_b[pb], placed(b, j, pb), req,
                                  coal.DistanceResult())
                if d < margin:
                    return float(d), pair.arms[0].robot_names[pa], pair.arms[1].robot_names[pb]
            first, step = first + step, step * 4
        return None

    while start < len(cand):  # nearest chunk pairs first, in growing batches: a conflict is found early
        rows, gaps, bounds = near_sample_pairs(cand, start, min(start + size, len(cand)), chunks_a[0], chunks_a[1],
                                               chunks_b[0], chunks_b[1], a.lo, a.hi, a.obb_centre, a.rot, a.half,
                                               b.lo, b.hi, b.obb_centre, b.rot, b.half, margin, margin)
        order = np.argsort(gaps, kind="stable")  # nearest first (sorted here: in the kernel it compiled 1.4 s longer)
        rows, bounds = rows[order], bounds[order]
        hit = first_hit(rows[:PROBES])  # the nearest few first: most conflicts show there
        if hit is None:  # the others the oriented boxes do not keep the margin apart
            hit = first_hit(rows[PROBES:][bounds[PROBES:] < margin])
        if hit is not None:
            return hit
        start, size = start + size, size * 4
    return None


def placed(sw: Sweep, i: int, part: int) -> coal.Transform3s:
    """coal's placement of ``part`` at sample ``i`` of the sweep, made once (a sample's
    parts meet many of the other robot's units)."""
    key = (i, part)
    tf = sw.transforms.get(key)
    if tf is None:
        tf = sw.transforms[key] = coal.Transform3s(sw.rot[i, part], sw.pos[i, part])
    return tf


def standing_sample(sw: Sweep, code: int) -> np.ndarray:
    """The sample index of a robot standing at the start of unit -1 - code (at its end if past the last)."""
    k = -1 - code
    return sw.unit[k][:1] if k < len(sw.unit) else sw.unit[-1][-1:]


def any_timing_minimum(pair: PairDistance, a: Sweep, b: Sweep, blocks: list[tuple[list[int], list[int]]],
                       below: float = math.inf) -> tuple[float, str, str]:
    """The smallest distance (m) between the two robots' links and tools over every pair of
    sampled configurations that can occur at the same moment in some timing (units of one
    block of ``side_by_side_blocks``), with the two parts: exact coal distances, branch and
    bound on the boxes (a pair is computed only where its boxes are nearer than the best so far).
    Only distances under ``below`` (m) are looked for: (inf, "", "") if there is none."""
    best = [below, "", ""]
    pairs = []
    for ua, ub in blocks:  # every unit (or standing pose) of a against every one of b in the block
        ca = [a.chunks[i] if i >= 0 else chunk_boxes(a, standing_sample(a, i)) for i in ua]
        cb = [b.chunks[j] if j >= 0 else chunk_boxes(b, standing_sample(b, j)) for j in ub]
        lo_a, hi_a = np.array([c[2].min(axis=0) for c in ca]), np.array([c[3].max(axis=0) for c in ca])
        lo_b, hi_b = np.array([c[2].min(axis=0) for c in cb]), np.array([c[3].max(axis=0) for c in cb])
        gap = nearest_part_boxes(lo_a, hi_a, lo_b, hi_b)  # (units of a, units of b)
        pairs += [(float(gap[i, j]), ca[i], cb[j]) for i in range(len(ca)) for j in range(len(cb))]
    pairs.sort(key=lambda g: g[0])
    every = _all_part_pairs(a.lo.shape[1], b.lo.shape[1])

    def beyond(gap):  # boxes this far apart cannot hold a nearer pair (touching boxes may hide a penetration)
        return gap >= best[0] if best[0] > 0.0 else gap > 0.0
    req = coal.DistanceRequest()
    for gap, ca, cb in pairs:
        if beyond(gap):
            break
        # the chunk pairs not beyond the best so far (under it; touching where it is a contact), nearest first
        cand, cand_gap = nearest_chunks(ca[2], ca[3], cb[2], cb[3], every[0], every[1],
                                        best[0] if best[0] > 0.0 else TOUCHING)
        for start in range(0, len(cand), NEAR_BATCH):  # chunk pairs, nearest boxes first
            if beyond(cand_gap[start]):
                break
            rows, _, bounds = near_sample_pairs(cand, start, min(start + NEAR_BATCH, len(cand)), ca[0], ca[1], cb[0],
                                                cb[1], a.lo, a.hi, a.obb_centre, a.rot, a.half, b.lo, b.hi,
                                                b.obb_centre, b.rot, b.half, best[0] if best[0] > 0.0 else TOUCHING,
                                                math.inf)
            order = np.argsort(bounds, kind="stable")
            rows, bounds = rows[order], bounds[order]
            first, step = 0, 64
            while first < len(rows) and not beyond(bounds[first]):  # nearest bounds first, in growing runs
                for (i, j, qa, qb), g in zip(rows[first:first + step].tolist(), bounds[first:first + step].tolist()):
                    if beyond(g):
                        break
                    d = coal.distance(pair.parts[0][qa][1], placed(a, i, qa), pair.parts[1][qb][1], placed(b, j, qb),
                                      req, coal.DistanceResult())
                    if d < best[0]:
                        best = [float(d), pair.arms[0].robot_names[qa], pair.arms[1].robot_names[qb]]
                first, step = first + step, step * 4
    if not best[1]:
        return math.inf, "", ""
    return best[0], best[1], best[2]
