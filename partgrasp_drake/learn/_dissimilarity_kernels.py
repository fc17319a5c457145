"""Compiled (numba) kernels of the fast distance matrix; see ``dissimilarity``.

Imported on the first fast-path call only, so that importing the package does
not import numba. ``cache=True`` keeps the compiled code next to this file (or
in numba's user cache when that is not writable): the first call in a fresh
environment compiles for a few seconds, later processes load it in well under a
second.

The arithmetic is exactly the one of the earlier scipy implementation (field
values in float64 rounded to float32, then float32 products summed per pair in
the order of the cells): the kernels compute the same matrix bit for bit, only
faster. Two things make them fast:

* the truncated field of a part Q is computed by splatting: every point of Q
  updates the squared distance of the cell centres within T of it, in a dense
  box around Q (no KD-tree, no distance transform), and only occupied cells are
  kept;
* the sum over cells runs cell by cell over an inverted index (for each cell,
  the parts that have points in it and their count and first moments) against
  the fields of ``LANES`` parts at once, so that each cell's field values are
  read once per group of parts and the inner loop is a short vector loop.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

LANES = 32  # parts Q whose fields are evaluated together (the width of the inner vector loop)
MAX_BOX_CELLS = 1 << 22  # splat buffers per slab of a part's box: 4 M cells, 48 MB


@nb.njit(cache=True, nogil=True)
def _splat(qpts, a, b, best, near, i_lo, i_hi, box, cxs, cys, czs, dyy, dzz, Tb, T2b,
           origin, h):
    """For the points qpts[a:b], the least squared distance from each cell centre of the box
    (slab ``i_lo..i_hi`` of it) to a point, and that point (index from ``a``), where < T2b."""
    bj0, bj1, bk0, bk1 = box[2], box[3], box[4], box[5]
    BJ = bj1 - bj0 + 1
    BK = bk1 - bk0 + 1
    for p in range(a, b):
        qx, qy, qz = qpts[p, 0], qpts[p, 1], qpts[p, 2]
        # The cells whose centre is within Tb > T of the point along each axis (centre of
        # cell i: origin + (i + 0.5) h); the exact test is below.
        i0 = max(int(math.floor((qx - Tb - origin[0]) / h - 0.5)), i_lo)
        i1 = min(int(math.floor((qx + Tb - origin[0]) / h - 0.5)) + 1, i_hi)
        if i1 < i0:
            continue
        j0 = max(int(math.floor((qy - Tb - origin[1]) / h - 0.5)), bj0)
        j1 = min(int(math.floor((qy + Tb - origin[1]) / h - 0.5)) + 1, bj1)
        k0 = max(int(math.floor((qz - Tb - origin[2]) / h - 0.5)), bk0)
        k1 = min(int(math.floor((qz + Tb - origin[2]) / h - 0.5)) + 1, bk1)
        if j1 < j0 or k1 < k0:
            continue
        for j in range(j0, j1 + 1):
            d = cys[j] - qy
            dyy[j - j0] = d * d
        for k in range(k0, k1 + 1):
            d = czs[k] - qz
            dzz[k - k0] = d * d
        nk = np.uint64(k1 - k0 + 1)
        ip = np.int32(p - a)
        for i in range(i0, i1 + 1):
            d = cxs[i] - qx
            sx = d * d  # the sum in the order of scipy's KD-tree: (dx^2 + dy^2) + dz^2
            if not sx < T2b:
                continue
            for j in range(j0, j1 + 1):
                sxy = sx + dyy[j - j0]
                if not sxy < T2b:
                    continue
                # Unsigned indices: no wrap-around test, so that this loop is vectorized.
                u = np.uint64(((i - i_lo) * BJ + (j - bj0)) * BK + (k0 - bk0))
                for t in range(nk):
                    s = sxy + dzz[t]
                    old = best[u + t]
                    old_p = near[u + t]
                    m = s < old
                    # min() and a select, not "store if smaller": a masked store is slow on AMD.
                    best[u + t] = np.fmin(s, old)
                    near[u + t] = ip if m else old_p


@nb.njit(cache=True, nogil=True)
def _fields(lut, origin, h, T, qpts, qoff, F, hit, max_box_cells):
    """F[v, :, k]: g_Q - 1 and (with 4 rows) grad g_Q at the occupied cells v within T of the
    k-th part Q = qpts[qoff[k]:qoff[k + 1]]; ``hit[v]`` is set where some Q wrote."""
    I, J, K = lut.shape
    nbv = F.shape[1]
    cxs = np.empty(I)
    cys = np.empty(J)
    czs = np.empty(K)
    # Cell centres exactly as numpy computes them: origin + (index + 0.5) * h.
    for i in range(I):
        cxs[i] = origin[0] + (i + 0.5) * h
    for j in range(J):
        cys[j] = origin[1] + (j + 0.5) * h
    for k in range(K):
        czs[k] = origin[2] + (k + 0.5) * h
    T2 = T * T
    T2b = T2 * (1.0 + 1e-9)
    Tb = T * (1.0 + 1e-9)
    w = 2 * int(math.ceil(Tb / h)) + 4
    dyy = np.empty(w)
    dzz = np.empty(w)
    best = np.empty(1)
    near = np.empty(1, np.int32)
    box = np.empty(6, np.int64)
    for q in range(qoff.shape[0] - 1):
        a, b = qoff[q], qoff[q + 1]
        lo = qpts[a].copy()
        hi = qpts[a].copy()
        for p in range(a + 1, b):
            for ax in range(3):
                lo[ax] = min(lo[ax], qpts[p, ax])
                hi[ax] = max(hi[ax], qpts[p, ax])
        dims = (I, J, K)
        for ax in range(3):
            box[2 * ax] = max(int(math.floor((lo[ax] - Tb - origin[ax]) / h - 0.5)), 0)
            box[2 * ax + 1] = min(int(math.floor((hi[ax] + Tb - origin[ax]) / h - 0.5)) + 1,
                                  dims[ax] - 1)
        BJ = box[3] - box[2] + 1
        BK = box[5] - box[4] + 1
        if BJ <= 0 or BK <= 0 or box[1] < box[0]:
            continue
        slab = max(1, max_box_cells // (BJ * BK))  # i-slices per pass: bounded buffers
        for i_lo in range(box[0], box[1] + 1, slab):
            i_hi = min(i_lo + slab - 1, box[1])
            n = (i_hi - i_lo + 1) * BJ * BK
            if best.shape[0] < n:
                best = np.empty(n)
                near = np.empty(n, np.int32)
            for c in range(n):
                best[c] = T2b
            _splat(qpts, a, b, best, near, i_lo, i_hi, box, cxs, cys, czs, dyy, dzz, Tb, T2b,
                   origin, h)
            # Occupied cells within T: the values of the earlier implementation, which took
            # the distance from scipy's KD-tree (sqrt of the same sum, bound T).
            for i in range(i_lo, i_hi + 1):
                for j in range(box[2], box[3] + 1):
                    row = lut[i, j]
                    base = ((i - i_lo) * BJ + (j - box[2])) * BK - box[4]
                    for k in range(box[4], box[5] + 1):
                        s = best[base + k]
                        if not s < T2:
                            continue
                        v = row[k]
                        if v < 0:
                            continue
                        dist = math.sqrt(s)
                        if not dist < T:
                            continue
                        hit[v] = True
                        F[v, 0, q] = np.float32(dist / T - 1.0)
                        if nbv == 4:
                            p = a + near[base + k]
                            den = max(dist, 1e-12) * T
                            F[v, 1, q] = np.float32((cxs[i] - qpts[p, 0]) / den)
                            F[v, 2, q] = np.float32((cys[j] - qpts[p, 1]) / den)
                            F[v, 3, q] = np.float32((czs[k] - qpts[p, 2]) / den)


@nb.njit(cache=True, nogil=True)
def _accumulate(cell_ptr, ent_part, ent_val, F, hit, acc):
    """acc[P, k] += sum over the cells v of P, in increasing v, of ent_val . F[v, :, k].

    Float32 throughout, one rounding per product and per sum, in the order of the
    earlier sparse product (cells increasing, then count, x, y, z moments).
    Cells no Q of the group reaches are skipped: their terms are +-0.
    """
    nbv = F.shape[1]
    L = np.uint64(F.shape[2])
    for v in range(cell_ptr.shape[0] - 1):
        if not hit[v]:
            continue
        Fv = F[v]
        F0 = Fv[0]
        if nbv == 4:
            F1 = Fv[1]
            F2 = Fv[2]
            F3 = Fv[3]
            for e in range(cell_ptr[v], cell_ptr[v + 1]):
                a0 = ent_val[e, 0]
                a1 = ent_val[e, 1]
                a2 = ent_val[e, 2]
                a3 = ent_val[e, 3]
                row = acc[ent_part[e]]
                for c in range(L):
                    t = row[c] + a0 * F0[c]
                    t = t + a1 * F1[c]
                    t = t + a2 * F2[c]
                    row[c] = t + a3 * F3[c]
        else:
            for e in range(cell_ptr[v], cell_ptr[v + 1]):
                a0 = ent_val[e, 0]
                row = acc[ent_part[e]]
                for c in range(L):
                    row[c] = row[c] + a0 * F0[c]


@nb.njit(cache=True, nogil=True)
def fast_columns(lut, origin, h, T, cell_ptr, ent_part, ent_val, qpts, qoff, counts, out,
                 max_box_cells=MAX_BOX_CELLS):
    """out[P, k]: the first-order estimate of d*(P, Q_k) (before clipping) for every part P
    of the grid and each part Q_k = qpts[qoff[k]:qoff[k + 1]]: counts[P] plus the float32
    sum over the cells of P, computed for ``LANES`` parts Q at a time."""
    n = counts.shape[0]
    nbv = ent_val.shape[1]
    V = cell_ptr.shape[0] - 1
    F = np.zeros((V, nbv, LANES), np.float32)
    hit = np.zeros(V, np.bool_)
    acc = np.zeros((n, LANES), np.float32)
    nq = qoff.shape[0] - 1
    for g0 in range(0, nq, LANES):
        g1 = min(g0 + LANES, nq)
        _fields(lut, origin, h, T, qpts, qoff[g0:g1 + 1], F, hit, max_box_cells)
        _accumulate(cell_ptr, ent_part, ent_val, F, hit, acc)
        for i in range(n):
            for c in range(g1 - g0):
                out[i, g0 + c] = counts[i] + np.float64(acc[i, c])
                acc[i, c] = 0.0
        for v in range(V):
            if hit[v]:
                hit[v] = False
                F[v] = 0.0
