"""Compiled planning kernels (numba): the filter's point counts with the points moved into
the gripper's frame inside the kernel (``filtering.GraspFilter.check``'s fast path).

The filter's reference moves every point into G with numpy ((p - t) @ R, BLAS) and counts
those in the gripper's boxes (``filter.count_in_boxes``, ``count_in_swept_boxes``). Here
the move and the counts are one pass, without the (N, 3) temporaries. The move rounds
differently from BLAS (by ~1e-16 m), so each count is made twice, with the half extents
less and more ``tol``: a point whose verdict the rounding could change is counted in one
and not the other, and the caller falls back on the reference when that decides a check.

Stamped with the other parts (``kernels._PARTS``): ``all_boxes_clear`` calls
``filter.boxes_clear``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .filter import boxes_clear

JIT = dict(cache=True, nogil=True, error_model="numpy")


@njit(**JIT)
def _in_swept(q0, q1, q2, c, h, e, d, length):
    """Whether the point (q0, q1, q2) lies in the box (centre c, half extents h + e) swept
    by s * d, s in [0, length] (``count_in_swept_boxes``' slab intervals)."""
    lo = 0.0
    hi = length
    for a in range(3):
        r = (q0 if a == 0 else (q1 if a == 1 else q2)) - c[a]
        ha = h[a] + e
        if abs(d[a]) < 1e-12:
            if abs(r) > ha:
                return False
        else:
            s1, s2 = (r - ha) / d[a], (r + ha) / d[a]
            lo = max(lo, min(s1, s2))
            hi = min(hi, max(s1, s2))
    return lo <= hi


@njit(**JIT)
def _in_boxes(q0, q1, q2, centers, halves, e):
    """Whether the point lies in the union of the boxes grown by e: all |q - c| <= h + e."""
    for b in range(centers.shape[0]):
        if (abs(q0 - centers[b, 0]) <= halves[b, 0] + e
                and abs(q1 - centers[b, 1]) <= halves[b, 1] + e
                and abs(q2 - centers[b, 2]) <= halves[b, 2] + e):
            return True
    return False


@njit(**JIT)
def _in_any_swept(q0, q1, q2, centers, halves, e, d, length):
    for b in range(centers.shape[0]):
        if _in_swept(q0, q1, q2, centers[b], halves[b], e, d, length):
            return True
    return False


@njit(**JIT)
def posed_counts(p, R, t, centers, grown, region, back, pregrasp, up, drop, tol, most):
    """(4, 2) counts of the points p (N, 3) in W, moved into G as (p - t) @ R, for the
    filter's tests on the observed points: 0 in the boxes (``grown`` half extents) at the
    grasp, 1 in them swept by s * ``back``, s in [0, ``pregrasp``], 2 (``drop`` > 0) the
    points moved up by ``pregrasp`` along z (into the pre-grasp frame) in them swept by
    s * ``up``, s in [0, ``drop``], 3 in the closing region (half extents ``region``, at
    G). Column 0 counts with the half extents less ``tol`` (surely in), column 1 with them
    more (possibly in); a point with a coordinate not finite is possibly in everything.
    Once more than ``most`` points are surely in the boxes at the grasp (the filter's first
    count, which then decides), the counts stop there."""
    out = np.zeros((4, 2), np.int64)
    # Axis-aligned boxes around each swept volume, grown by tol and 1e-9 for rounding:
    # points outside them all skip the tests (as in ``count_in_swept_boxes``).
    nb = centers.shape[0]
    slack = tol + 1e-9
    alo, ahi = np.empty((nb, 3)), np.empty((nb, 3))
    dlo, dhi = np.empty((nb, 3)), np.empty((nb, 3))
    for b in range(nb):
        for a in range(3):
            s = pregrasp * back[a]
            alo[b, a] = centers[b, a] - grown[b, a] + min(s, 0.0) - slack
            ahi[b, a] = centers[b, a] + grown[b, a] + max(s, 0.0) + slack
            s = drop * up[a]
            dlo[b, a] = centers[b, a] - grown[b, a] + min(s, 0.0) - slack
            dhi[b, a] = centers[b, a] + grown[b, a] + max(s, 0.0) + slack
    # One box around all of them (and the closing region) first: most points are far.
    ulo, uhi = np.empty(3), np.empty(3)
    for a in range(3):
        ulo[a] = -region[a] - slack
        uhi[a] = region[a] + slack
        for b in range(nb):
            ulo[a] = min(ulo[a], alo[b, a], dlo[b, a] - pregrasp * (a == 2))
            uhi[a] = max(uhi[a], ahi[b, a], dhi[b, a] - pregrasp * (a == 2))
    for i in range(p.shape[0]):
        d0, d1, d2 = p[i, 0] - t[0], p[i, 1] - t[1], p[i, 2] - t[2]
        q0 = d0 * R[0, 0] + d1 * R[1, 0] + d2 * R[2, 0]
        q1 = d0 * R[0, 1] + d1 * R[1, 1] + d2 * R[2, 1]
        q2 = d0 * R[0, 2] + d1 * R[1, 2] + d2 * R[2, 2]
        if not (np.isfinite(q0) and np.isfinite(q1) and np.isfinite(q2)):
            for k in range(4):
                out[k, 1] += 1
            continue
        if not (ulo[0] <= q0 <= uhi[0] and ulo[1] <= q1 <= uhi[1] and ulo[2] <= q2 <= uhi[2]):
            continue
        near_a = near_d = False
        for b in range(nb):
            if (alo[b, 0] <= q0 <= ahi[b, 0] and alo[b, 1] <= q1 <= ahi[b, 1]
                    and alo[b, 2] <= q2 <= ahi[b, 2]):
                near_a = True
            if drop > 0 and (dlo[b, 0] <= q0 <= dhi[b, 0] and dlo[b, 1] <= q1 <= dhi[b, 1]
                             and dlo[b, 2] <= q2 + pregrasp <= dhi[b, 2]):
                near_d = True
        # Each test: possibly in (grown by tol), and only then surely in (shrunk by tol).
        if near_a:
            if _in_boxes(q0, q1, q2, centers, grown, tol):
                out[0, 1] += 1
                if _in_boxes(q0, q1, q2, centers, grown, -tol):
                    out[0, 0] += 1
                    if out[0, 0] > most:
                        return out
            if _in_any_swept(q0, q1, q2, centers, grown, tol, back, pregrasp):
                out[1, 1] += 1
                if _in_any_swept(q0, q1, q2, centers, grown, -tol, back, pregrasp):
                    out[1, 0] += 1
        # (The closing region lies between the boxes, in none of their own boxes.)
        if abs(q0) <= region[0] + tol and abs(q1) <= region[1] + tol and \
                abs(q2) <= region[2] + tol:
            out[3, 1] += 1
            if abs(q0) <= region[0] - tol and abs(q1) <= region[1] - tol and \
                    abs(q2) <= region[2] - tol:
                out[3, 0] += 1
        if near_d and _in_any_swept(q0, q1, q2 + pregrasp, centers, grown, tol, up, drop):
            out[2, 1] += 1
            if _in_any_swept(q0, q1, q2 + pregrasp, centers, grown, -tol, up, drop):
                out[2, 0] += 1
    return out


@njit(**JIT)
def posed_swept_counts(p, R, t, centers, halves, d, length, tol):
    """(2,) counts of the points p (N, 3) in W, moved into G as (p - t) @ R, in the union
    of the boxes swept by s * d, s in [0, length], with the half extents less and more
    ``tol`` (a point not finite: in the second only)."""
    out = np.zeros(2, np.int64)
    nb = centers.shape[0]
    slack = tol + 1e-9
    blo = np.empty((nb, 3))
    bhi = np.empty((nb, 3))
    for b in range(nb):
        for a in range(3):
            s = length * d[a]
            blo[b, a] = centers[b, a] - halves[b, a] + min(s, 0.0) - slack
            bhi[b, a] = centers[b, a] + halves[b, a] + max(s, 0.0) + slack
    for i in range(p.shape[0]):
        d0, d1, d2 = p[i, 0] - t[0], p[i, 1] - t[1], p[i, 2] - t[2]
        q0 = d0 * R[0, 0] + d1 * R[1, 0] + d2 * R[2, 0]
        q1 = d0 * R[0, 1] + d1 * R[1, 1] + d2 * R[2, 1]
        q2 = d0 * R[0, 2] + d1 * R[1, 2] + d2 * R[2, 2]
        if not (np.isfinite(q0) and np.isfinite(q1) and np.isfinite(q2)):
            out[1] += 1
            continue
        near = False
        for b in range(nb):
            if (blo[b, 0] <= q0 <= bhi[b, 0] and blo[b, 1] <= q1 <= bhi[b, 1]
                    and blo[b, 2] <= q2 <= bhi[b, 2]):
                near = True
                break
        if not near:
            continue
        for e_i in range(2):
            if _in_any_swept(q0, q1, q2, centers, halves, -tol if e_i == 0 else tol, d,
                             length):
                out[e_i] += 1
    return out


@njit(**JIT)
def posed_in_box(p, R, t, center, half, tol):
    """Indices (ascending) of the points p (N, 3) in W that, moved into the frame (R, t)
    as (p - t) @ R, may lie in the box (``center``, ``half`` extents): within ``half`` +
    ``tol`` of its centre on every axis (a point not finite: always)."""
    out = np.empty(p.shape[0], np.int64)
    n = 0
    for i in range(p.shape[0]):
        d0, d1, d2 = p[i, 0] - t[0], p[i, 1] - t[1], p[i, 2] - t[2]
        q0 = d0 * R[0, 0] + d1 * R[1, 0] + d2 * R[2, 0]
        q1 = d0 * R[0, 1] + d1 * R[1, 1] + d2 * R[2, 1]
        q2 = d0 * R[0, 2] + d1 * R[1, 2] + d2 * R[2, 2]
        if not (abs(q0 - center[0]) > half[0] + tol or abs(q1 - center[1]) > half[1] + tol
                or abs(q2 - center[2]) > half[2] + tol):
            out[n] = i
            n += 1
    return out[:n].copy()


@njit(**JIT)
def all_boxes_clear(c0, slope, R_G, halves, spheres, lo, hi, Xs, width, limit):
    """Whether ``filter.boxes_clear`` holds at every pose of Xs (K, 4, 4): the gripper's
    boxes, placed by each pose and made axis-aligned in W, farther than ``limit`` from
    every static box [lo, hi]; one call for all the poses the filter asks the scene about
    (the approach's samples and the top of the descent)."""
    for k in range(Xs.shape[0]):
        if not boxes_clear(c0, slope, R_G, halves, spheres, lo, hi, Xs[k], width, limit):
            return False
    return True
