"""Compiled planning kernels (numba): ``generators.antipodal_pairs`` in two passes, so that
the antipodal generator estimates normals only where the search reads them.

``antipodal_pairs`` reads a partner's normal only when the pair already passed the
sample's own test (within the radius, beyond the span, c1 > cos_max): fewer than half the
points on the objects of the latency benchmark. ``first_contacts`` lists those partners
(with c1, the distance and the closing axis, computed term by term as there), the caller
estimates their normals, and ``best_partners`` picks each sample's partner from its list
as ``antipodal_pairs`` does (the first in index order of the largest c1 + c2): the same
answers, bit for bit (``tests/test_fast_ranked_plan.py``).

Not stamped with the other parts (``kernels._PARTS``): it calls no other kernel module, so
numba's own check of this file keeps its cache right. Stamp it if it ever does.
"""

from __future__ import annotations

import numpy as np
from numba import njit

JIT = dict(cache=True, nogil=True, error_model="numpy")


@njit(**JIT)
def first_contacts(p, n_samples, idx, radius, min_span, cos_max):
    """For each sample i of ``idx`` (its normal ``n_samples[s]``), the points q (index order)
    within ``radius`` (squared distance <= radius**2), farther than ``min_span``, with
    c1 = -axis . n_i > cos_max. Returns (starts (S + 1,), q, c1, dist, axis (M, 3)): the
    partners of sample s are rows starts[s]:starts[s + 1]."""
    S, N = idx.shape[0], p.shape[0]
    r2 = radius * radius
    cap = max(1024, 64 * S)
    qs = np.empty(cap, np.int64)
    c1s = np.empty(cap)
    ds = np.empty(cap)
    axes = np.empty((cap, 3))
    starts = np.zeros(S + 1, np.int64)
    m = 0
    # c1 > cos_max needs -(d . n_i) > cos_max * |d|: a pair short of that by a margin
    # far beyond rounding is skipped before its square root and divisions (most pairs:
    # the cone is narrow); the others are computed as in ``antipodal_pairs``.
    screen = cos_max > 1e-3  # (the margin below then dwarfs the rounding of c1)
    c2_min = cos_max * cos_max * (1.0 - 1e-9)
    for s in range(S):
        i = idx[s]
        n0, n1, n2 = n_samples[s, 0], n_samples[s, 1], n_samples[s, 2]
        x0, x1, x2 = p[i, 0], p[i, 1], p[i, 2]
        for q in range(N):
            d0, d1, d2 = p[q, 0] - x0, p[q, 1] - x1, p[q, 2] - x2
            dd = d0 * d0 + d1 * d1 + d2 * d2
            if dd > r2:
                continue
            if screen:
                dn = d0 * n0 + d1 * n1 + d2 * n2
                if dn >= 0.0 or dn * dn < c2_min * dd:
                    continue
            dist = np.sqrt(dd)
            if not dist > min_span:
                continue
            a0, a1, a2 = d0 / dist, d1 / dist, d2 / dist
            c1 = -(a0 * n_samples[s, 0] + a1 * n_samples[s, 1] + a2 * n_samples[s, 2])
            if not c1 > cos_max:
                continue
            if m == cap:  # grow the lists
                cap *= 2
                qs2, c12, ds2, ax2 = np.empty(cap, np.int64), np.empty(cap), np.empty(cap), \
                    np.empty((cap, 3))
                qs2[:m], c12[:m], ds2[:m], ax2[:m] = qs[:m], c1s[:m], ds[:m], axes[:m]
                qs, c1s, ds, axes = qs2, c12, ds2, ax2
            qs[m], c1s[m], ds[m] = q, c1, dist
            axes[m, 0], axes[m, 1], axes[m, 2] = a0, a1, a2
            m += 1
        starts[s + 1] = m
    return starts, qs[:m].copy(), c1s[:m].copy(), ds[:m].copy(), axes[:m].copy()


@njit(**JIT)
def best_partners(starts, qs, c1s, ds, axes, n, cos_max):
    """Each sample's partner among its ``first_contacts`` rows, with the normals ``n``
    (N, 3; read at the rows' points only): c2 = axis . n_q > cos_max, the smallest index
    of the largest c1 + c2, or -1. Returns (j, c1, c2, dist) as ``antipodal_pairs``."""
    S = starts.shape[0] - 1
    js = np.full(S, -1, np.int64)
    c1o, c2o, do = np.zeros(S), np.zeros(S), np.zeros(S)
    for s in range(S):
        best = -np.inf
        for r in range(starts[s], starts[s + 1]):
            q = qs[r]
            c1 = c1s[r]
            c2 = axes[r, 0] * n[q, 0] + axes[r, 1] * n[q, 1] + axes[r, 2] * n[q, 2]
            # The largest c1 + c2, the smallest index among equals: ``antipodal_pairs``'
            # first in index order.
            if c2 > cos_max and (c1 + c2 > best or (c1 + c2 == best and q < js[s])):
                best = c1 + c2
                js[s], c1o[s], c2o[s], do[s] = q, c1, c2, ds[r]
    return js, c1o, c2o, do
