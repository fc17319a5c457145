"""Compiled planning kernels (numba), part 6: the geometric generators' loops: the runs
of a height profile around its local tops (``bar_pinch``).

``_plan_kernels`` says what the kernels promise and lists the other parts.
"""

from __future__ import annotations

import numpy as np
from numba import njit

import partgrasp_drake._plan_grid_kernels as G

_JIT = G._JIT


@njit(**_JIT)
def bar_runs(rows, m, window, depth, g_min, tip_z, margin, n_slot, min_bins, max_bins):
    """The raised runs of height profiles (``bar_pinch``), ``rows`` (R, C) the profiles of
    thin rows, -inf where empty, padded with at least ``n_slot`` + 1 empty columns on each
    side. A band (a finger's depth) is rows r .. r + m - 1, its profile their maximum.

    At each local top c of band r (the highest bin within ``window`` bins, the leftmost of
    a plateau), G stands at g = max(top - depth, g_min) (none if g >= top), the tips at
    g - tip_z; the run is the bins around c higher than the tips + ``margin``. Kept when
    it is ``min_bins`` .. ``max_bins`` long, and the rows on either side of the band
    (r - 1 and r + 2) are higher than that somewhere within it while the ``n_slot`` bins
    beside it, on both sides, are not, in the band and in those rows: a bar crossing
    the band with room for the fingers, not a corner nor a tip. Returns rows (r, lo, hi) and G's heights, band by band, top by top.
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
