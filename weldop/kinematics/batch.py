"""The batch forward kinematics of ``tcp_points`` as a numba kernel: the TCP point carried
from the flange out to the base through a serial chain, one configuration after another
(numpy over the configurations spent most of its time in per-call overhead: about 90 us
for 41 configurations, where the timing's TCP speed check takes 41 a segment)."""

from __future__ import annotations

import numpy as np

from weldop.compiled import kernel


@kernel("f8[:, :](f8[:, ::1], i8[::1], f8[:, :, ::1], f8[:, ::1], f8[:, ::1], i8[:, ::1], f8[::1], "
        "f8[:, ::1], f8[::1])")
def chain_points(qs, iq, rot, trans, axis, turned, start, base_rot, base_pos):
    """World points (k, 3), m, of the point ``start`` (flange frame) at the configurations
    ``qs`` (k, nq) of a serial chain: per joint, last to first, its index in q ``iq``,
    placement ``rot`` (n, 3, 3) and ``trans`` (n, 3), unit ``axis`` (n, 3) and the two
    coordinates an axis-aligned joint turns (``turned`` (n, 2): (1, 2) about x, (2, 0)
    about y, (0, 1) about z, -1 for any other axis); then the base placement."""
    k, n = qs.shape[0], iq.shape[0]
    out = np.empty((k, 3))
    for m in range(k):
        p0, p1, p2 = start[0], start[1], start[2]
        for j in range(n - 1, -1, -1):
            q = qs[m, iq[j]]
            s, c = np.sin(q), np.cos(q)
            a = turned[j, 0]
            if a == 1:  # about x: y and z turn
                t0, t1, t2 = p0, c * p1 - s * p2, s * p1 + c * p2
            elif a == 2:  # about y: z and x
                t0, t1, t2 = s * p2 + c * p0, p1, c * p2 - s * p0
            elif a == 0:  # about z: x and y
                t0, t1, t2 = c * p0 - s * p1, s * p0 + c * p1, p2
            else:  # Rodrigues about the unit axis
                x, y, z = axis[j, 0], axis[j, 1], axis[j, 2]
                along = (p0 * x + p1 * y + p2 * z) * (1.0 - c)
                t0 = p0 * c + (y * p2 - z * p1) * s + x * along
                t1 = p1 * c + (z * p0 - x * p2) * s + y * along
                t2 = p2 * c + (x * p1 - y * p0) * s + z * along
            r = rot[j]
            p0 = r[0, 0] * t0 + r[0, 1] * t1 + r[0, 2] * t2 + trans[j, 0]
            p1 = r[1, 0] * t0 + r[1, 1] * t1 + r[1, 2] * t2 + trans[j, 1]
            p2 = r[2, 0] * t0 + r[2, 1] * t1 + r[2, 2] * t2 + trans[j, 2]
        out[m, 0] = base_rot[0, 0] * p0 + base_rot[0, 1] * p1 + base_rot[0, 2] * p2 + base_pos[0]
        out[m, 1] = base_rot[1, 0] * p0 + base_rot[1, 1] * p1 + base_rot[1, 2] * p2 + base_pos[1]
        out[m, 2] = base_rot[2, 0] * p0 + base_rot[2, 1] * p1 + base_rot[2, 2] * p2 + base_pos[2]
    return out


def chain_arrays(joints: tuple, f_rot: np.ndarray, f_pos: np.ndarray, tcp: np.ndarray, base: np.ndarray) -> tuple:
    """``chain_points``' arrays (after ``qs``) of a serial chain as ``Robot.chain`` holds it,
    the tool's TCP (4x4, flange frame) and the base placement (4x4)."""
    n = len(joints)
    turned = np.full((n, 2), -1, dtype=np.int64)
    for j, (*_, pair) in enumerate(joints):
        if pair is not None:
            turned[j] = pair
    return (np.array([iq for _, iq, *_ in joints], dtype=np.int64),
            np.ascontiguousarray([r for _, _, r, *_ in joints], dtype=float),
            np.ascontiguousarray([t for _, _, _, t, *_ in joints], dtype=float),
            np.ascontiguousarray([a for *_, a, _ in joints], dtype=float),
            turned,
            np.ascontiguousarray(f_pos + f_rot @ tcp[:3, 3], dtype=float),
            np.ascontiguousarray(base[:3, :3], dtype=float),
            np.ascontiguousarray(base[:3, 3], dtype=float))
