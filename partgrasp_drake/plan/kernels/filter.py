"""Compiled planning kernels (numba): the filter's (``filtering``): points in the
gripper's boxes, in the boxes swept along the approach and the descent, and the static
scene's box pre-check.

``plan.kernels`` (its ``__init__``) says what the kernels promise and lists the other parts.
"""

from __future__ import annotations

import numpy as np
from numba import njit

import partgrasp_drake.plan.kernels.grid as G

JIT = G.JIT


@njit(**JIT)
def count_in_boxes(p, centers, halves):
    """How many points (N, 3) lie in the union of the boxes: all |p - c| <= h (``Box.contains``
    with h = half extents + margin)."""
    n = 0
    for q in range(p.shape[0]):
        x, y, z = p[q, 0], p[q, 1], p[q, 2]
        for b in range(centers.shape[0]):
            if ((abs(x - centers[b, 0]) <= halves[b, 0]) & (abs(y - centers[b, 1]) <= halves[b, 1])
                    & (abs(z - centers[b, 2]) <= halves[b, 2])):
                n += 1
                break
    return n


@njit(**JIT)
def count_in_swept_boxes(p, centers, halves, d, length):
    """How many points lie in the union of the boxes swept by s * d, s in [0, length]
    (tests/plan_reference.py's ``swept_box_mask``, term by term)."""
    nb = centers.shape[0]
    # Each swept box lies in an axis-aligned box (grown by 1e-9 for rounding): points outside
    # all of those are outside the swept boxes, without the slab test.
    blo = np.empty((nb, 3))
    bhi = np.empty((nb, 3))
    for b in range(nb):
        for a in range(3):
            s = length * d[a]
            blo[b, a] = centers[b, a] - halves[b, a] + min(s, 0.0) - 1e-9
            bhi[b, a] = centers[b, a] + halves[b, a] + max(s, 0.0) + 1e-9
    n = 0
    for q in range(p.shape[0]):
        for b in range(nb):
            if not (p[q, 0] >= blo[b, 0] and p[q, 0] <= bhi[b, 0] and p[q, 1] >= blo[b, 1]
                    and p[q, 1] <= bhi[b, 1] and p[q, 2] >= blo[b, 2] and p[q, 2] <= bhi[b, 2]):
                continue
            lo = 0.0
            hi = length
            for a in range(3):
                r = p[q, a] - centers[b, a]
                h = halves[b, a]
                if abs(d[a]) < 1e-12:
                    if abs(r) > h:
                        lo, hi = 1.0, 0.0
                else:
                    s1, s2 = (r - h) / d[a], (r + h) / d[a]
                    lo = max(lo, min(s1, s2))
                    hi = min(hi, max(s1, s2))
            if lo <= hi:
                n += 1
                break
    return n


@njit(**JIT)
def boxes_clear(c0, slope, R_G, halves, spheres, lo, hi, X, width, limit):
    """``StaticScene._clear``: True if every gripper shape's box (centre c0 + width * slope in
    G, orientation R_G, half extents; spheres as they are), placed by X (4x4) and made
    axis-aligned in W, is farther than limit from every static box [lo, hi]."""
    R = X[:3, :3]
    for g in range(c0.shape[0]):
        c = np.empty(3)
        e = np.empty(3)
        for a in range(3):
            c[a] = X[a, 3]
            for b in range(3):
                c[a] += R[a, b] * (c0[g, b] + width * slope[g, b])
            if spheres[g]:
                e[a] = halves[g, a]
            else:
                e[a] = 0.0
                for b in range(3):
                    m = 0.0
                    for k in range(3):
                        m += R[a, k] * R_G[g, k, b]
                    e[a] += abs(m) * halves[g, b]
        for s in range(lo.shape[0]):
            d2 = 0.0
            for a in range(3):
                gap = max(lo[s, a] - (c[a] + e[a]), 0.0) + max((c[a] - e[a]) - hi[s, a], 0.0)
                d2 += gap * gap
            if not np.sqrt(d2) > limit:
                return False
    return True
