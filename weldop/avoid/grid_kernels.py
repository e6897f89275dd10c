"""The compiled kernel of the part's grid (``grid.build_grid``): the paper's obstacle
rule over every triangle's cubes. Apart from ``grid`` so the install can compile it
without trimesh (``weldop.compiled``)."""

from __future__ import annotations

import math

from weldop.compiled import helper, kernel


@helper
def _dot(a0, a1, a2, b0, b1, b2):
    return a0 * b0 + a1 * b1 + a2 * b2


@helper
def _side_distance(p0, p1, p2, s0, s1, s2, d0, d1, d2):
    """Distance (m) from p to the segment from s to s + d (all in the triangle's plane)."""
    r0, r1, r2 = p0 - s0, p1 - s1, p2 - s2
    t = min(max(_dot(r0, r1, r2, d0, d1, d2) / _dot(d0, d1, d2, d0, d1, d2), 0.0), 1.0)
    x0, x1, x2 = r0 - t * d0, r1 - t * d1, r2 - t * d2
    return math.sqrt(_dot(x0, x1, x2, x0, x1, x2))


@helper
def _span(c0, c1, c2, origin, pitch, threshold, n):
    """The first and last cube index (along one axis, clipped to 0..n-1) whose centre lies
    within ``threshold`` of the corners' coordinates c0..c2."""
    c_lo = min(min(c0, c1), c2) - threshold
    c_hi = max(max(c0, c1), c2) + threshold
    return max(int(math.ceil((c_lo - origin) / pitch)), 0), min(int(math.floor((c_hi - origin) / pitch)), n - 1)


@kernel("i8(f8[:, :, ::1], f8[::1], f8, f8, f8, b1[:, :, ::1])")
def mark_triangles(tris, origin, pitch, threshold, on_edge, occ):
    """Mark in ``occ`` every cube whose centre lies within ``threshold`` (m) of a triangle's
    plane and projects inside the triangle or within ``on_edge`` (m) of one of its sides;
    ``tris`` (T, 3, 3) corners, ``origin`` the centre of cube (0, 0, 0). Returns the
    number of triangles skipped as degenerate (twice their area under 1e-15 m^2). The
    dot products are summed left to right, the same on every machine."""
    nx, ny, nz = occ.shape
    skipped = 0
    for t in range(tris.shape[0]):
        a0, a1, a2 = tris[t, 0, 0], tris[t, 0, 1], tris[t, 0, 2]
        e10, e11, e12 = tris[t, 1, 0] - a0, tris[t, 1, 1] - a1, tris[t, 1, 2] - a2
        e20, e21, e22 = tris[t, 2, 0] - a0, tris[t, 2, 1] - a1, tris[t, 2, 2] - a2
        n0 = e11 * e22 - e12 * e21
        n1 = e12 * e20 - e10 * e22
        n2 = e10 * e21 - e11 * e20
        area2 = math.sqrt(_dot(n0, n1, n2, n0, n1, n2))
        if area2 < 1e-15:
            skipped += 1
            continue
        n0, n1, n2 = n0 / area2, n1 / area2, n2 / area2
        lo0, hi0 = _span(tris[t, 0, 0], tris[t, 1, 0], tris[t, 2, 0], origin[0], pitch, threshold, nx)
        lo1, hi1 = _span(tris[t, 0, 1], tris[t, 1, 1], tris[t, 2, 1], origin[1], pitch, threshold, ny)
        lo2, hi2 = _span(tris[t, 0, 2], tris[t, 1, 2], tris[t, 2, 2], origin[2], pitch, threshold, nz)
        if hi0 < lo0 or hi1 < lo1 or hi2 < lo2:
            continue
        d00 = _dot(e10, e11, e12, e10, e11, e12)
        d01 = _dot(e10, e11, e12, e20, e21, e22)
        d11 = _dot(e20, e21, e22, e20, e21, e22)
        den = d00 * d11 - d01 * d01
        for i in range(lo0, hi0 + 1):
            r0 = (origin[0] + i * pitch) - a0
            for j in range(lo1, hi1 + 1):
                r1 = (origin[1] + j * pitch) - a1
                for k in range(lo2, hi2 + 1):
                    if occ[i, j, k]:
                        continue
                    r2 = (origin[2] + k * pitch) - a2
                    dist = _dot(r0, r1, r2, n0, n1, n2)
                    if not abs(dist) < threshold:
                        continue
                    p0, p1, p2 = r0 - dist * n0, r1 - dist * n1, r2 - dist * n2
                    d20 = _dot(p0, p1, p2, e10, e11, e12)
                    d21 = _dot(p0, p1, p2, e20, e21, e22)
                    v = (d11 * d20 - d01 * d21) / den
                    w = (d00 * d21 - d01 * d20) / den
                    inside = v >= 0.0 and w >= 0.0 and v + w <= 1.0
                    if not inside:  # within on_edge of a side (segments, not lines)
                        near = min(_side_distance(p0, p1, p2, 0.0, 0.0, 0.0, e10, e11, e12),
                                   _side_distance(p0, p1, p2, 0.0, 0.0, 0.0, e20, e21, e22),
                                   _side_distance(p0, p1, p2, e10, e11, e12, e20 - e10, e21 - e11, e22 - e12))
                        inside = near <= on_edge
                    if inside:
                        occ[i, j, k] = True
    return skipped
