"""Compiled planning kernels (numba): the geometric generators' loops: the runs
of a height profile around its local tops (``bar_pinch``), the antipodal pair search and
the edge pinch's columns.

``plan.kernels`` (its ``__init__``) says what the kernels promise and lists the other parts.
"""

from __future__ import annotations

import numpy as np
from numba import njit

import partgrasp_drake.plan.kernels.grid as G

JIT = G.JIT


@njit(**JIT)
def bar_runs(rows, m, window, depth, g_min, tip_z, margin, n_slot, min_bins, max_bins):
    """The raised runs of height profiles (``bar_pinch``), ``rows`` (R, C) the profiles of
    thin rows, -inf where empty, padded with at least ``n_slot`` + 1 empty columns on each
    side. A band (a finger's depth) is rows r .. r + m - 1, its profile their maximum.

    At each local top c of band r (the highest bin within ``window`` bins, the leftmost of
    a plateau), G stands at g = max(top - depth, g_min) (none if g >= top), the tips at
    g - tip_z; the run is the bins around c higher than the tips + ``margin``. Kept when
    it is ``min_bins`` .. ``max_bins`` long, and the rows on either side of the band
    (r - 1 and r + m) are higher than that somewhere within it while the ``n_slot`` bins
    beside it, on both sides, are not, in the band and in those rows: a bar crossing
    the band with room for the fingers, not a corner nor a tip. Returns rows (r, lo, hi)
    and G's heights, band by band, top by top.
    """
    R, C = rows.shape
    out = np.empty((R * C, 3), np.int64)  # at most one run per top
    gs = np.empty(R * C)
    k = 0
    h = np.empty(C)
    for r in range(1, R - m):
        for j in range(C):
            h[j] = rows[r, j]
            for i in range(1, m):
                h[j] = max(h[j], rows[r + i, j])
        for c in range(C):
            top = h[c]
            if not np.isfinite(top) or (c > 0 and h[c - 1] >= top):
                continue
            peak = True
            for j in range(max(0, c - window), min(C, c + window + 1)):
                if h[j] > top:
                    peak = False
                    break
            if not peak:
                continue
            g = max(top - depth, g_min)
            if g >= top:
                continue
            tip = g - tip_z + margin
            lo = c
            while lo > 0 and h[lo - 1] > tip:
                lo -= 1
            hi = c
            while hi < C - 1 and h[hi + 1] > tip:
                hi += 1
            n = hi - lo + 1
            if n < min_bins or n > max_bins or lo < n_slot or hi + n_slot >= C:
                continue
            ok = True
            for j in range(1, n_slot + 1):
                for q in (h[lo - j], h[hi + j], rows[r - 1, lo - j], rows[r - 1, hi + j],
                          rows[r + m, lo - j], rows[r + m, hi + j]):
                    if q > tip:
                        ok = False
                if not ok:
                    break
            if not ok:
                continue
            below, above = False, False
            for j in range(lo, hi + 1):
                below = below or rows[r - 1, j] > tip
                above = above or rows[r + m, j] > tip
            if below and above:
                out[k, 0], out[k, 1], out[k, 2], gs[k] = r, lo, hi, g
                k += 1
    return out[:k].copy(), gs[:k].copy()


@njit(**JIT)
def antipodal_pairs(p, n, idx, radius, min_span, cos_max):
    """Per sample i of ``idx``: its most antipodal partner q among the points within
    ``radius`` (squared distance <= radius**2) farther than ``min_span``, both normals
    within ``cos_max`` of the closing line (c1 = -axis . n_i, c2 = axis . n_q, the
    first q in index order of the largest c1 + c2), or -1. Returns (j, c1, c2, dist)."""
    S, N = idx.shape[0], p.shape[0]
    r2 = radius * radius
    js = np.full(S, -1, np.int64)
    c1s, c2s, ds = np.zeros(S), np.zeros(S), np.zeros(S)
    for s in range(S):
        i = idx[s]
        best = -np.inf
        for q in range(N):
            d0, d1, d2 = p[q, 0] - p[i, 0], p[q, 1] - p[i, 1], p[q, 2] - p[i, 2]
            dd = d0 * d0 + d1 * d1 + d2 * d2
            if dd > r2:
                continue
            dist = np.sqrt(dd)
            if not dist > min_span:
                continue
            a0, a1, a2 = d0 / dist, d1 / dist, d2 / dist
            c1 = -(a0 * n[i, 0] + a1 * n[i, 1] + a2 * n[i, 2])
            c2 = a0 * n[q, 0] + a1 * n[q, 1] + a2 * n[q, 2]
            if c1 > cos_max and c2 > cos_max and c1 + c2 > best:
                best = c1 + c2
                js[s], c1s[s], c2s[s], ds[s] = q, c1, c2, dist
    return js, c1s, c2s, ds


@njit(**JIT)
def column_extents(solid, centres, radius):
    """Per centre, the highest and lowest z of the points of ``solid`` within ``radius``
    horizontally (dx*dx + dy*dy <= radius**2); -inf and inf where there are none."""
    S, N = centres.shape[0], solid.shape[0]
    r2 = radius * radius
    top, bottom = np.full(S, -np.inf), np.full(S, np.inf)
    for s in range(S):
        for q in range(N):
            dx, dy = solid[q, 0] - centres[s, 0], solid[q, 1] - centres[s, 1]
            if dx * dx + dy * dy <= r2:
                z = solid[q, 2]
                top[s] = max(top[s], z)
                bottom[s] = min(bottom[s], z)
    return top, bottom


@njit(**JIT)
def spread_max(grid, row, col, z, kr, kc):
    """``grid`` (R, C) raised in place to each point's z over the cells within ``kr[k]``
    rows and ``kc[k]`` columns of its own (``row[k]``, ``col[k]``), clipped to the grid."""
    R, C = grid.shape
    for k in range(row.shape[0]):
        for r in range(max(0, row[k] - kr[k]), min(R, row[k] + kr[k] + 1)):
            for c in range(max(0, col[k] - kc[k]), min(C, col[k] + kc[k] + 1)):
                if z[k] > grid[r, c]:
                    grid[r, c] = z[k]
