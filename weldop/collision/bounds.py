"""The batch lower bounds of ``arm.pair_bounds`` as a numba kernel: per configuration the
joint frames of the chain, each robot part's bounding-sphere centre, and per collision
pair the gap from that sphere to the obstacle's world box (numpy over the
configurations built a (k, 3, 3) array per joint and spent most of its time in
temporaries: about 4 ms for a batch of some 500 configurations, where the motion checks
of one blocked air move's detours ask for about a hundred such batches)."""

from __future__ import annotations

import math

import numpy as np

from weldop.compiled import kernel


@kernel("f8[:, :](f8[:, ::1], i8[::1], i8[::1], f8[:, :, ::1], f8[:, ::1], f8[:, ::1], i8[::1], "
        "f8[:, ::1], i8[::1], f8[:, ::1], f8[:, ::1], f8[::1])")
def sphere_box_gaps(qs, parent, iq, place_rot, place_pos, axis, part_joint, part_local, pair_part, lo, hi,
                    radius):
    """Gaps (k, pairs), m, at the configurations ``qs`` (k, nq): per joint j (frame j + 1;
    frame 0 the universe) its parent frame ``parent``, index in q ``iq``, placement
    ``place_rot`` (n, 3, 3) and ``place_pos`` (n, 3) and unit ``axis`` (n, 3) of a
    revolute joint (frame = parent . placement . Rodrigues(axis, q)); per part the frame
    carrying it ``part_joint`` and its sphere centre there ``part_local`` (parts, 3); per
    pair its part ``pair_part``, the obstacle's box ``lo``/``hi`` (pairs, 3) and the
    sphere radius ``radius`` (pairs,). A gap is |max(0, lo - c, c - hi)| - radius: at
    most the pair's distance."""
    k, n = qs.shape[0], parent.shape[0]
    parts, pairs = part_joint.shape[0], pair_part.shape[0]
    out = np.empty((k, pairs))
    rot = np.empty((n + 1, 3, 3))
    pos = np.empty((n + 1, 3))
    centre = np.empty((parts, 3))
    tmp = np.empty((3, 3))
    for r in range(3):
        for c in range(3):
            rot[0, r, c] = 1.0 if r == c else 0.0
        pos[0, r] = 0.0
    for m in range(k):
        for j in range(n):
            p = parent[j]
            q = qs[m, iq[j]]
            s, c = math.sin(q), math.cos(q)
            x, y, z = axis[j, 0], axis[j, 1], axis[j, 2]
            v = 1.0 - c
            t00, t01, t02 = c + x * x * v, x * y * v - z * s, x * z * v + y * s
            t10, t11, t12 = y * x * v + z * s, c + y * y * v, y * z * v - x * s
            t20, t21, t22 = z * x * v - y * s, z * y * v + x * s, c + z * z * v
            for r in range(3):  # tmp = rot[p] @ place_rot[j]
                for col in range(3):
                    tmp[r, col] = (rot[p, r, 0] * place_rot[j, 0, col] + rot[p, r, 1] * place_rot[j, 1, col]
                                   + rot[p, r, 2] * place_rot[j, 2, col])
            for r in range(3):
                a0, a1, a2 = tmp[r, 0], tmp[r, 1], tmp[r, 2]
                rot[j + 1, r, 0] = a0 * t00 + a1 * t10 + a2 * t20
                rot[j + 1, r, 1] = a0 * t01 + a1 * t11 + a2 * t21
                rot[j + 1, r, 2] = a0 * t02 + a1 * t12 + a2 * t22
                pos[j + 1, r] = pos[p, r] + (rot[p, r, 0] * place_pos[j, 0] + rot[p, r, 1] * place_pos[j, 1]
                                             + rot[p, r, 2] * place_pos[j, 2])
        for i in range(parts):
            f = part_joint[i]
            for r in range(3):
                centre[i, r] = (rot[f, r, 0] * part_local[i, 0] + rot[f, r, 1] * part_local[i, 1]
                                + rot[f, r, 2] * part_local[i, 2] + pos[f, r])
        for e in range(pairs):
            i = pair_part[e]
            d2 = 0.0
            for r in range(3):
                g = max(0.0, lo[e, r] - centre[i, r], centre[i, r] - hi[e, r])
                d2 += g * g
            out[m, e] = math.sqrt(d2) - radius[e]
    return out


def chain_frames(joints: tuple) -> tuple:
    """``sphere_box_gaps``' chain arrays (after ``qs``) of ``Robot.chain``'s joints."""
    return (np.array([parent for parent, *_ in joints], dtype=np.int64),
            np.array([iq for _, iq, *_ in joints], dtype=np.int64),
            np.ascontiguousarray([r for _, _, r, *_ in joints], dtype=float),
            np.ascontiguousarray([t for _, _, _, t, *_ in joints], dtype=float),
            np.ascontiguousarray([a for *_, a, _ in joints], dtype=float))
