"""Compiled inner loops of planning (numba): the loops over points of ``observation``,
``scoring``, ``refinement`` and ``matching``.

Each kernel computes what the numpy code it stands for computes, term by term
and in the same precision (the pre-score's float32 steps stay float32), so
results agree with it to float rounding: sums run in another order and
products of three terms are not done by BLAS. ``tests/test_plan_kernels.py``
checks every kernel against the numpy code it replaced
(``tests/plan_reference.py``) on random inputs. No fastmath anywhere.

Exact nearest neighbours within a radius use ``PointGrid``: the points sorted
into cubic cells no smaller than the radius, so that a query looks at the 27
cells around it. Kernels are compiled on first use and cached on disk;
``warm_up()`` compiles them all (the planner calls it once per process, so
that no plan pays for compilation).
"""

from __future__ import annotations

import numpy as np
from numba import njit

_JIT = dict(cache=True, nogil=True, error_model="numpy")

#: Cells of a ``PointGrid`` at most (its cell grows beyond that; a query stays exact).
_MAX_CELLS = 1 << 20


# --- voxel averaging of the raw cloud ----------------------------------------------------------

_EMPTY = -1
_GOLDEN = 0x9E3779B97F4A7C15


@njit(**_JIT)
def _voxel_grow(keys, sums, cnt, m, cap, shift):
    """The hash table of a bigger ``cap`` (slots' keys and cells) and the cells' arrays."""
    skeys = np.full(cap, _EMPTY, np.int64)
    scell = np.empty(cap, np.int64)
    keys2 = np.empty(cap // 2, np.int64)
    sums2 = np.zeros((cap // 2, 3))
    cnt2 = np.zeros(cap // 2, np.int64)
    keys2[:m] = keys[:m]
    sums2[:m] = sums[:m]
    cnt2[:m] = cnt[:m]
    for c in range(m):
        s = np.int64((np.uint64(keys2[c]) * np.uint64(_GOLDEN)) >> shift)
        while skeys[s] != _EMPTY:
            s = (s + 1) & (cap - 1)
        skeys[s] = keys2[c]
        scell[s] = c
    return skeys, scell, keys2, sums2, cnt2


@njit(**_JIT)
def _voxel_chunk(p, q0, q1, lo, hi, use_lo, use_hi, use_table, z_min, h, skeys, scell, keys,
                 sums, cnt, m, shift, counts, kb):
    """Points q0..q1 of ``crop_voxelize``: their cells' keys first (a loop without
    lookups), then the hash table and the sums. Returns the number of cells."""
    OFF = np.int64(1) << 20
    LIM = 1048575.0                  # |index| < 2**20: 21 bits per axis, packed in an int64
    cap = skeys.shape[0]
    n_fin = 0
    n_box = 0
    n_obj = 0
    for q in range(q0, q1):
        x = np.float64(p[q, 0])
        y = np.float64(p[q, 1])
        z = np.float64(p[q, 2])
        fin = np.isfinite(x) & np.isfinite(y) & np.isfinite(z)
        inb = fin
        if use_lo:
            inb = inb & (x >= lo[0]) & (y >= lo[1]) & (z >= lo[2])
        if use_hi:
            inb = inb & (x <= hi[0]) & (y <= hi[1]) & (z <= hi[2])
        keep = inb & ((not use_table) | (z > z_min))
        n_fin += fin
        n_box += inb
        n_obj += keep
        fx, fy, fz = np.floor(x / h), np.floor(y / h), np.floor(z / h)
        fits = (abs(fx) <= LIM) & (abs(fy) <= LIM) & (abs(fz) <= LIM)
        if keep and not fits:
            counts[3] = 1
        kb[q - q0] = ((((np.int64(fx) + OFF) << 42) | ((np.int64(fy) + OFF) << 21)
                       | (np.int64(fz) + OFF)) if keep and fits else _EMPTY)
    counts[0] += n_fin
    counts[1] += n_box
    counts[2] += n_obj
    if counts[3]:
        return m
    # The current cell's sums stay in registers while consecutive points (pixels of a row)
    # fall in it; added in the points' order all the same.
    c = -1
    lastkey = np.int64(_EMPTY)
    sx = sy = sz = 0.0
    nc = 0
    for q in range(q0, q1):
        key = kb[q - q0]
        if key == _EMPTY:
            continue
        if key != lastkey:
            if c >= 0:
                sums[c, 0], sums[c, 1], sums[c, 2], cnt[c] = sx, sy, sz, nc
            s = np.int64((np.uint64(key) * np.uint64(_GOLDEN)) >> shift)
            while True:
                kk = skeys[s]
                if kk == key:
                    c = scell[s]
                    break
                if kk == _EMPTY:
                    c = m
                    skeys[s] = key
                    scell[s] = c
                    keys[c] = key
                    m += 1
                    break
                s = (s + 1) & (cap - 1)
            lastkey = key
            sx, sy, sz, nc = sums[c, 0], sums[c, 1], sums[c, 2], cnt[c]
        sx += np.float64(p[q, 0])
        sy += np.float64(p[q, 1])
        sz += np.float64(p[q, 2])
        nc += 1
    if c >= 0:
        sums[c, 0], sums[c, 1], sums[c, 2], cnt[c] = sx, sy, sz, nc
    return m


@njit(**_JIT)
def crop_voxelize(p, lo, hi, use_lo, use_hi, use_table, z_min, h):
    """One pass over a raw cloud (N, 3): finite points in [lo, hi] with z > z_min, averaged
    per cell ``floor(p / h)``; each centroid the same sums in the same order as
    ``observation.voxel_downsample``'s.

    Returns (centroids (M, 3), keys (M,), n_finite, n_in_box, n_kept, ok): the centroids
    in the order of their cells' first points, ``np.argsort(keys)`` the order of
    ``voxel_downsample`` (by i, then j, then k). ok is False when a cell index is 2**20 or
    more (points kilometres away: the caller then uses the numpy code). Cells are found
    in a hash table of their packed (i, j, k), grown between chunks of points.
    """
    CH = 4096
    cap = 1 << 13                    # hash slots (a power of two), at most half full
    shift = np.uint64(64 - 13)
    skeys = np.full(cap, _EMPTY, np.int64)
    scell = np.empty(cap, np.int64)
    keys = np.empty(cap // 2, np.int64)
    sums = np.zeros((cap // 2, 3))
    cnt = np.zeros(cap // 2, np.int64)
    counts = np.zeros(4, np.int64)   # finite, in the box, kept, too far
    kb = np.empty(CH, np.int64)
    m = 0
    n = p.shape[0]
    for q0 in range(0, n, CH):
        q1 = min(q0 + CH, n)
        while 2 * (m + (q1 - q0)) > cap:
            cap *= 2
            shift -= np.uint64(1)
            skeys, scell, keys, sums, cnt = _voxel_grow(keys, sums, cnt, m, cap, shift)
        m = _voxel_chunk(p, q0, q1, lo, hi, use_lo, use_hi, use_table, z_min, h, skeys, scell,
                         keys, sums, cnt, m, shift, counts, kb)
        if counts[3]:
            return np.zeros((0, 3)), np.zeros(0, np.int64), counts[0], counts[1], counts[2], False
    out = np.empty((m, 3))
    for c in range(m):
        for a in range(3):
            out[c, a] = sums[c, a] / cnt[c]
    return out, keys[:m].copy(), counts[0], counts[1], counts[2], True


# --- point grids: exact neighbours within a radius ------------------------------------------------

@njit(**_JIT)
def grid_cell(p, radius, per_point):
    """A cell side for neighbour grids of the points p: about ``per_point`` cells per point
    in their box, and no smaller than radius / 8."""
    n = p.shape[0]
    if n == 0:
        return radius
    vol = 1.0
    for a in range(3):
        lo_a = p[0, a]
        hi_a = p[0, a]
        for q in range(n):
            lo_a = min(lo_a, p[q, a])
            hi_a = max(hi_a, p[q, a])
        vol *= max(hi_a - lo_a, max(radius / 8, 1e-6))
    return max(max(radius / 8, (vol / (per_point * n)) ** (1.0 / 3.0)), 1e-6)


@njit(**_JIT)
def build_grid(p, cell, max_cells, cap):
    """The points (N, 3) sorted into cubic cells of side >= ``cell``:
    (sorted points, lo, cell, dims, starts, order, emin).

    Sorted point s is ``p[order[s]]``; cell c = (i * ny + j) * nz + k holds sorted points
    starts[c] to starts[c + 1]. ``emin[c]`` is the Chebyshev distance, in cells, from c to
    the nearest occupied cell, capped at ``cap`` (0: not computed).
    """
    n = p.shape[0]
    lo = np.zeros(3)
    hi = np.zeros(3)
    if n:
        for a in range(3):
            lo[a] = p[0, a]
            hi[a] = p[0, a]
        for q in range(n):
            for a in range(3):
                lo[a] = min(lo[a], p[q, a])
                hi[a] = max(hi[a], p[q, a])
    dims = np.ones(3, np.int64)
    while True:
        total = 1.0
        for a in range(3):
            total *= np.floor((hi[a] - lo[a]) / cell) + 1.0
        if total <= max_cells:
            break
        cell *= max(1.01, (total / max_cells) ** (1.0 / 3.0))
    for a in range(3):
        dims[a] = np.int64(np.floor((hi[a] - lo[a]) / cell)) + 1
    ncell = dims[0] * dims[1] * dims[2]
    lin = np.empty(n, np.int64)
    starts = np.zeros(ncell + 1, np.int64)
    for q in range(n):
        c = 0
        for a in range(3):
            i = np.int64(np.floor((p[q, a] - lo[a]) / cell))
            i = min(max(i, 0), dims[a] - 1)
            c = c * dims[a] + i
        lin[q] = c
        starts[c + 1] += 1
    for c in range(ncell):
        starts[c + 1] += starts[c]
    fill = starts[:-1].copy()
    order = np.empty(n, np.int64)
    for q in range(n):
        order[fill[lin[q]]] = q
        fill[lin[q]] += 1
    sp = np.empty((n, 3))
    for s in range(n):
        for a in range(3):
            sp[s, a] = p[order[s], a]
    emin = np.zeros(ncell if cap > 0 else 1, np.int16)
    if cap > 0:
        # Chebyshev distance transform, one axis at a time: g = min_d max(|d|, f(x + d)).
        for c in range(ncell):
            emin[c] = 0 if starts[c + 1] > starts[c] else cap
        tmp = np.empty(max(dims[0], max(dims[1], dims[2])), np.int16)
        nx, ny, nz = dims[0], dims[1], dims[2]
        for ax in range(3):
            L = dims[ax]
            if L == 1:
                continue
            st = ny * nz if ax == 0 else (nz if ax == 1 else 1)
            # the lines along ax: every cell whose ax coordinate is 0
            na = 1 if ax == 0 else nx
            nb_ = 1 if ax == 1 else ny
            nc = 1 if ax == 2 else nz
            for a in range(na):
                for b in range(nb_):
                    for cc in range(nc):
                        base = (a * ny + b) * nz + cc
                        for x in range(L):
                            tmp[x] = emin[base + x * st]
                        for x in range(L):
                            g = np.int64(tmp[x])
                            d = 1
                            while d < g:
                                if x - d >= 0 and tmp[x - d] < g:
                                    g = max(d, np.int64(tmp[x - d]))
                                if x + d < L and tmp[x + d] < g:
                                    g = max(d, np.int64(tmp[x + d]))
                                d += 1
                            emin[base + x * st] = g
    return sp, lo, cell, dims, starts, order, emin


@njit(inline='always')
def _cell_range(x, lo, cell, n):
    """Cells [a, b] (of n) that hold every point within ``cell`` of coordinate x."""
    f = np.floor((x - lo) / cell)
    if not (f >= -1.0 and f <= n):     # also False for NaN
        return 0, -1
    i = np.int64(f)
    return max(i - 1, 0), min(i + 1, n - 1)


@njit(**_JIT)
def cell_lower_bounds(sp, lo, cell, dims, starts, emin, r):
    """Per cell, a lower bound on the distance from any point of the cell to the nearest
    grid point (r or more: none within r): what lets ``_nearest`` answer a query far from
    the points at once. Exact box-to-point distances, less 1e-9 for rounding."""
    nx, ny, nz = dims[0], dims[1], dims[2]
    out = np.empty(nx * ny * nz)
    R = np.int64(np.ceil(r / cell)) + 1
    for ci in range(nx):
        for cj in range(ny):
            for ck in range(nz):
                c = (ci * ny + cj) * nz + ck
                s0 = np.int64(emin[c])
                if (s0 - 1) * cell >= r:
                    out[c] = r
                    continue
                blo0, blo1, blo2 = lo[0] + ci * cell, lo[1] + cj * cell, lo[2] + ck * cell
                bhi0, bhi1, bhi2 = blo0 + cell, blo1 + cell, blo2 + cell
                best = np.inf
                for sh in range(s0, R + 2):
                    for di in range(-sh, sh + 1):
                        i = ci + di
                        if i < 0 or i >= nx:
                            continue
                        for dj in range(-sh, sh + 1):
                            j = cj + dj
                            if j < 0 or j >= ny:
                                continue
                            base = (i * ny + j) * nz
                            face = di == -sh or di == sh or dj == -sh or dj == sh
                            step = 1 if face else max(2 * sh, 1)
                            for dk in range(-sh, sh + 1, step):
                                k = ck + dk
                                if k < 0 or k >= nz:
                                    continue
                                for u in range(starts[base + k], starts[base + k + 1]):
                                    g0 = max(max(blo0 - sp[u, 0], sp[u, 0] - bhi0), 0.0)
                                    g1 = max(max(blo1 - sp[u, 1], sp[u, 1] - bhi1), 0.0)
                                    g2 = max(max(blo2 - sp[u, 2], sp[u, 2] - bhi2), 0.0)
                                    best = min(best, g0 * g0 + g1 * g1 + g2 * g2)
                    # cells beyond shell sh are at least sh * cell from this cell's box
                    if best <= (sh * cell) ** 2 or sh * cell >= r:
                        break
                out[c] = min(np.sqrt(best), r) - 1e-9
    return out


@njit(inline='always')
def _nearest(sp, lo, cell, dims, starts, emin, dlow, x, y, z, r, mask, use_mask):
    """Nearest grid point closer than r to (x, y, z): (d2, sorted index) or (inf, -1).
    With ``use_mask`` only sorted points s with mask[s] count.

    Cells are visited in shells of growing Chebyshev distance around the query's cell,
    from the first that can hold a point (``emin``); points beyond shell s are at least
    s * cell away, so the search stops as soon as the best distance is that small (or
    s * cell reaches r). ``dlow`` (when given, a bound per cell) answers far queries at
    once."""
    R = np.int64(np.ceil(r / cell)) + 1
    fx = np.floor((x - lo[0]) / cell)
    fy = np.floor((y - lo[1]) / cell)
    fz = np.floor((z - lo[2]) / cell)
    nx, ny, nz = dims[0], dims[1], dims[2]
    best = np.inf
    arg = -1
    if not (fx >= -R and fx <= nx + R and fy >= -R and fy <= ny + R
            and fz >= -R and fz <= nz + R):       # far from every point (or NaN)
        return best, arg
    ci, cj, ck = np.int64(fx), np.int64(fy), np.int64(fz)
    if ci >= 0 and ci < nx and cj >= 0 and cj < ny and ck >= 0 and ck < nz:
        c = (ci * ny + cj) * nz + ck
        if dlow.shape[0] and dlow[c] >= r:
            return best, arg
        s0 = np.int64(emin[c])
    else:                                          # outside: as far as the grid's box
        s0 = max(max(max(-ci, ci - nx + 1), max(-cj, cj - ny + 1)), max(-ck, ck - nz + 1))
    r2 = r * r
    if s0 <= 1:
        # Shells 0 and 1 at once: the 3 x 3 x 3 cells are 9 runs of consecutive points.
        k0, k1 = max(ck - 1, 0), min(ck + 1, nz - 1)
        if k0 <= k1:
            for i in range(max(ci - 1, 0), min(ci + 2, nx)):
                for j in range(max(cj - 1, 0), min(cj + 2, ny)):
                    base = (i * ny + j) * nz
                    for s in range(starts[base + k0], starts[base + k1 + 1]):
                        if use_mask and not mask[s]:
                            continue
                        dx = x - sp[s, 0]
                        dy = y - sp[s, 1]
                        dz = z - sp[s, 2]
                        d2 = dx * dx + dy * dy + dz * dz
                        if d2 < best:
                            best = d2
                            arg = s
        if best <= cell * cell or cell >= r:
            return (best, arg) if best < r2 else (np.inf, -1)
        s0 = 2
    for sh in range(s0, R + 1):
        for di in range(-sh, sh + 1):
            i = ci + di
            if i < 0 or i >= nx:
                continue
            for dj in range(-sh, sh + 1):
                j = cj + dj
                if j < 0 or j >= ny:
                    continue
                base = (i * ny + j) * nz
                face = di == -sh or di == sh or dj == -sh or dj == sh
                step = 1 if face else max(2 * sh, 1)
                for dk in range(-sh, sh + 1, step):
                    k = ck + dk
                    if k < 0 or k >= nz:
                        continue
                    for s in range(starts[base + k], starts[base + k + 1]):
                        if use_mask and not mask[s]:
                            continue
                        dx = x - sp[s, 0]
                        dy = y - sp[s, 1]
                        dz = z - sp[s, 2]
                        d2 = dx * dx + dy * dy + dz * dz
                        if d2 < best:
                            best = d2
                            arg = s
        reach = sh * cell
        if best <= reach * reach or reach >= r:
            break
    if best < r2:
        return best, arg
    return np.inf, -1


@njit(**_JIT)
def _frame_at(p, q, k, sp, lo, cell, dims, starts, views, centroid, bd, bi, C):
    """``ObservedCloud.local_frames`` at point q of p: the unit normal (least spread
    direction of its k nearest points, on p's grid sp ... starts), facing the nearest view
    point (or away from the centroid), and the tangent (largest spread): (n0, n1, n2, t0,
    t1, t2). The same sums in the same order as the numpy code, and the same LAPACK
    eigh. bd, bi (k,) and C (3, 3) are scratch."""
    nx, ny, nz = dims[0], dims[1], dims[2]
    smax = max(nx, max(ny, nz))
    x, y, z = p[q, 0], p[q, 1], p[q, 2]
    ci = min(max(np.int64(np.floor((x - lo[0]) / cell)), 0), nx - 1)
    cj = min(max(np.int64(np.floor((y - lo[1]) / cell)), 0), ny - 1)
    ck = min(max(np.int64(np.floor((z - lo[2]) / cell)), 0), nz - 1)
    c = 0
    for sh in range(smax + 1):
        for di in range(-sh, sh + 1):
            i = ci + di
            if i < 0 or i >= nx:
                continue
            for dj in range(-sh, sh + 1):
                j = cj + dj
                if j < 0 or j >= ny:
                    continue
                base = (i * ny + j) * nz
                face = di == -sh or di == sh or dj == -sh or dj == sh
                step = 1 if face else max(2 * sh, 1)
                for dk in range(-sh, sh + 1, step):
                    kk = ck + dk
                    if kk < 0 or kk >= nz:
                        continue
                    for s in range(starts[base + kk], starts[base + kk + 1]):
                        dx = x - sp[s, 0]
                        dy = y - sp[s, 1]
                        dz = z - sp[s, 2]
                        d2 = dx * dx + dy * dy + dz * dz
                        if c < k or d2 < bd[k - 1]:
                            m = c if c < k else k - 1
                            while m > 0 and bd[m - 1] > d2:
                                bd[m] = bd[m - 1]
                                bi[m] = bi[m - 1]
                                m -= 1
                            bd[m] = d2
                            bi[m] = s
                            if c < k:
                                c += 1
        reach = sh * cell
        if c == k and bd[k - 1] <= reach * reach:
            break
    # nb = p[nn] - p[nn].mean(); eigh(nb.T @ nb)
    mx = 0.0
    my = 0.0
    mz = 0.0
    for m in range(c):
        mx += sp[bi[m], 0]
        my += sp[bi[m], 1]
        mz += sp[bi[m], 2]
    mx /= c
    my /= c
    mz /= c
    C[:, :] = 0.0
    for m in range(c):
        a0 = sp[bi[m], 0] - mx
        a1 = sp[bi[m], 1] - my
        a2 = sp[bi[m], 2] - mz
        C[0, 0] += a0 * a0
        C[0, 1] += a0 * a1
        C[0, 2] += a0 * a2
        C[1, 1] += a1 * a1
        C[1, 2] += a1 * a2
        C[2, 2] += a2 * a2
    C[1, 0], C[2, 0], C[2, 1] = C[0, 1], C[0, 2], C[1, 2]
    _, v = np.linalg.eigh(C)
    n0, n1, n2 = v[0, 0], v[1, 0], v[2, 0]
    if views.shape[0]:
        bv = 0
        bdist = np.inf
        for w in range(views.shape[0]):
            e0, e1, e2 = x - views[w, 0], y - views[w, 1], z - views[w, 2]
            dd = np.sqrt(e0 * e0 + e1 * e1 + e2 * e2)
            if dd < bdist:
                bdist = dd
                bv = w
        t0, t1, t2 = views[bv, 0] - x, views[bv, 1] - y, views[bv, 2] - z
    else:
        t0, t1, t2 = x - centroid[0], y - centroid[1], z - centroid[2]
    if n0 * t0 + n1 * t1 + n2 * t2 < 0:
        n0, n1, n2 = -n0, -n1, -n2
    return n0, n1, n2, v[0, 2], v[1, 2], v[2, 2]


@njit(**_JIT)
def knn_frames(p, idx, k, sp, lo, cell, dims, starts, views, centroid):
    """``ObservedCloud.local_frames(idx)``: (normals, tangents) at points idx of p."""
    n = np.empty((len(idx), 3))
    t = np.empty((len(idx), 3))
    bd = np.empty(k)
    bi = np.empty(k, np.int64)
    C = np.empty((3, 3))
    for r in range(len(idx)):
        n[r, 0], n[r, 1], n[r, 2], t[r, 0], t[r, 1], t[r, 2] = _frame_at(
            p, idx[r], k, sp, lo, cell, dims, starts, views, centroid, bd, bi, C)
    return n, t


@njit(**_JIT)
def depth_buffer(points, view, bin_rad):
    """``DepthBuffer.__init__``: (lo, shape, buffer) of the nearest range per direction bin
    (azimuth, elevation) seen from view, holes closed by a 3x3 minimum."""
    n = points.shape[0]
    az = np.empty(n)
    el = np.empty(n)
    rr = np.empty(n)
    for q in range(n):
        d0, d1, d2 = points[q, 0] - view[0], points[q, 1] - view[1], points[q, 2] - view[2]
        r = np.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
        az[q] = np.arctan2(d1, d0)
        el[q] = np.arcsin(min(max(d2 / r, -1.0), 1.0))
        rr[q] = r
    lo = np.array([az.min(), el.min()]) - 2 * bin_rad
    ii = np.empty(n, np.int64)
    jj = np.empty(n, np.int64)
    for q in range(n):
        ii[q] = np.int64(np.floor((az[q] - lo[0]) / bin_rad))
        jj[q] = np.int64(np.floor((el[q] - lo[1]) / bin_rad))
    shape = np.array([ii.max() + 3, jj.max() + 3])
    buf = np.full((shape[0], shape[1]), np.inf)
    for q in range(n):
        buf[ii[q], jj[q]] = min(buf[ii[q], jj[q]], rr[q])
    out = np.full((shape[0], shape[1]), np.inf)
    for i in range(shape[0]):
        for j in range(shape[1]):
            m = np.inf
            for a in range(max(i - 1, 0), min(i + 2, shape[0])):
                for b in range(max(j - 1, 0), min(j + 2, shape[1])):
                    m = min(m, buf[a, b])
            out[i, j] = m
    return lo, shape, out


@njit(**_JIT)
def occluded(samples, R, t, view, lo, bin_rad, shape, buffer, margin):
    """``DepthBuffer.occluded`` of the points ``samples @ R.T + t``."""
    n = samples.shape[0]
    out = np.zeros(n, np.bool_)
    for q in range(n):
        sx, sy, sz = samples[q, 0], samples[q, 1], samples[q, 2]
        px = sx * R[0, 0] + sy * R[0, 1] + sz * R[0, 2] + t[0]
        py = sx * R[1, 0] + sy * R[1, 1] + sz * R[1, 2] + t[1]
        pz = sx * R[2, 0] + sy * R[2, 1] + sz * R[2, 2] + t[2]
        d0, d1, d2 = px - view[0], py - view[1], pz - view[2]
        r = np.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
        az = np.arctan2(d1, d0)
        el = np.arcsin(min(max(d2 / r, -1.0), 1.0))
        fi = np.floor((az - lo[0]) / bin_rad)
        fj = np.floor((el - lo[1]) / bin_rad)
        if not (fi >= 0 and fi < shape[0] and fj >= 0 and fj < shape[1]):
            continue
        out[q] = r > buffer[np.int64(fi), np.int64(fj)] + margin
    return out


@njit(**_JIT)
def count_within(p, r):
    """Per point of p (N, 3), how many points of p (itself included) lie within r."""
    sp, lo, cell, dims, starts, order, _ = build_grid(p, r * (1.0 + 1e-9) + 1e-12, _MAX_CELLS, 0)
    r2 = r * r
    out = np.zeros(p.shape[0], np.int64)
    for q in range(p.shape[0]):
        x, y, z = p[q, 0], p[q, 1], p[q, 2]
        i0, i1 = _cell_range(x, lo[0], cell, dims[0])
        j0, j1 = _cell_range(y, lo[1], cell, dims[1])
        k0, k1 = _cell_range(z, lo[2], cell, dims[2])
        c = 0
        for i in range(i0, i1 + 1):
            for j in range(j0, j1 + 1):
                base = (i * dims[1] + j) * dims[2]
                for s in range(starts[base + k0], starts[base + k1 + 1]):
                    dx = sp[s, 0] - x
                    dy = sp[s, 1] - y
                    dz = sp[s, 2] - z
                    if dx * dx + dy * dy + dz * dz <= r2:
                        c += 1
        out[q] = c
    return out


# --- observation -------------------------------------------------------------------------------

@njit(**_JIT)
def neighbourhood_covariances(p, r):
    """Per point of p (N, 3): the covariance (3, 3) of the points of p within r of it
    (itself included; squared distance <= r**2, as a KD-tree's pairs), about their mean,
    over their count (``observation.unseen_points``). One pass: sums of the offsets d
    from the point and of d d^T (offsets within r: no cancellation to speak of)."""
    sp, lo, cell, dims, starts, order, _ = build_grid(p, r * (1.0 + 1e-9) + 1e-12, _MAX_CELLS, 0)
    r2 = r * r
    n = p.shape[0]
    cov = np.zeros((n, 3, 3))
    for q in range(n):
        x, y, z = p[q, 0], p[q, 1], p[q, 2]
        i0, i1 = _cell_range(x, lo[0], cell, dims[0])
        j0, j1 = _cell_range(y, lo[1], cell, dims[1])
        k0, k1 = _cell_range(z, lo[2], cell, dims[2])
        c = 0
        mx = my = mz = sxx = sxy = sxz = syy = syz = szz = 0.0
        for i in range(i0, i1 + 1):
            for j in range(j0, j1 + 1):
                base = (i * dims[1] + j) * dims[2]
                for s in range(starts[base + k0], starts[base + k1 + 1]):
                    dx, dy, dz = sp[s, 0] - x, sp[s, 1] - y, sp[s, 2] - z
                    if dx * dx + dy * dy + dz * dz <= r2:
                        c += 1
                        mx += dx
                        my += dy
                        mz += dz
                        sxx += dx * dx
                        sxy += dx * dy
                        sxz += dx * dz
                        syy += dy * dy
                        syz += dy * dz
                        szz += dz * dz
        mx, my, mz = mx / c, my / c, mz / c
        cov[q, 0, 0] = sxx / c - mx * mx
        cov[q, 1, 1] = syy / c - my * my
        cov[q, 2, 2] = szz / c - mz * mz
        cov[q, 0, 1] = cov[q, 1, 0] = sxy / c - mx * my
        cov[q, 0, 2] = cov[q, 2, 0] = sxz / c - mx * mz
        cov[q, 1, 2] = cov[q, 2, 1] = syz / c - my * mz
    return cov


@njit(**_JIT)
def shadow_depths(p, cov, view, max_depth):
    """Per point of p: the unit ray from ``view`` through it and the depth of its shadow,
    ``min(sqrt(12 * lam), max_depth)``, lam the smaller spread of ``cov`` across the ray
    (``observation.unseen_points``: the middle eigenvalue of P cov P, P the projection
    across the ray, is the smaller eigenvalue of cov restricted to that plane, in
    closed form here)."""
    n = p.shape[0]
    ray = np.empty((n, 3))
    depth = np.empty(n)
    for q in range(n):
        rx, ry, rz = p[q, 0] - view[0], p[q, 1] - view[1], p[q, 2] - view[2]
        g = max(np.sqrt(rx * rx + ry * ry + rz * rz), 1e-9)
        rx, ry, rz = rx / g, ry / g, rz / g
        ray[q, 0], ray[q, 1], ray[q, 2] = rx, ry, rz
        # u, w: an orthonormal basis of the plane across the ray.
        if abs(rx) < 0.6:
            ux, uy, uz = 0.0, rz, -ry           # ray x (1, 0, 0)
        else:
            ux, uy, uz = -rz, 0.0, rx           # ray x (0, 1, 0)
        g = np.sqrt(ux * ux + uy * uy + uz * uz)
        ux, uy, uz = ux / g, uy / g, uz / g
        wx, wy, wz = ry * uz - rz * uy, rz * ux - rx * uz, rx * uy - ry * ux
        C = cov[q]
        cux = C[0, 0] * ux + C[0, 1] * uy + C[0, 2] * uz
        cuy = C[1, 0] * ux + C[1, 1] * uy + C[1, 2] * uz
        cuz = C[2, 0] * ux + C[2, 1] * uy + C[2, 2] * uz
        cwx = C[0, 0] * wx + C[0, 1] * wy + C[0, 2] * wz
        cwy = C[1, 0] * wx + C[1, 1] * wy + C[1, 2] * wz
        cwz = C[2, 0] * wx + C[2, 1] * wy + C[2, 2] * wz
        a = ux * cux + uy * cuy + uz * cuz
        b = wx * cux + wy * cuy + wz * cuz
        c = wx * cwx + wy * cwy + wz * cwz
        h = 0.5 * (a - c)
        lam = 0.5 * (a + c) - np.sqrt(h * h + b * b)
        depth[q] = min(np.sqrt(12.0 * max(lam, 0.0)), max_depth)
    return ray, depth



@njit(**_JIT)
def plane_inlier_counts(sub, origins, normals, tol):
    """Per plane hypothesis h: #points of sub with |(s - origins[h]) . normals[h]| <= tol."""
    out = np.zeros(origins.shape[0], np.int64)
    m = sub.shape[0]
    xs, ys, zs = np.empty(m), np.empty(m), np.empty(m)   # contiguous: the loop vectorizes
    for q in range(m):
        xs[q], ys[q], zs[q] = sub[q, 0], sub[q, 1], sub[q, 2]
    for h in range(origins.shape[0]):
        ox, oy, oz = origins[h, 0], origins[h, 1], origins[h, 2]
        nx, ny, nz = normals[h, 0], normals[h, 1], normals[h, 2]
        c = 0
        for q in range(m):
            d = (xs[q] - ox) * nx + (ys[q] - oy) * ny + (zs[q] - oz) * nz
            c += np.int64(abs(d) <= tol)
        out[h] = c
    return out


@njit(**_JIT)
def truncated_edt(ijk, dims, h, T):
    """``min(d / T, 1)`` (float32) on a grid of ``dims`` cells of side h, d the distance
    between cell centres to the nearest cell of ``ijk``, as scipy's EDT computes it
    (sqrt of the summed squares of the offsets times h). Only offsets with d < T are
    visited, a run along k per (i, j) offset."""
    R = int(np.floor(T / h)) + 1
    W = 2 * R + 1
    # Per (di, dj): the run dk in [-m, m] within T (m = -1: none); per offset its d.
    run = np.full((W, W), -1, np.int64)
    o_d = np.empty((W, W, W))
    for di in range(-R, R + 1):
        for dj in range(-R, R + 1):
            for dk in range(-R, R + 1):
                a, b, c = di * h, dj * h, dk * h
                d = np.sqrt(a * a + b * b + c * c)
                o_d[di + R, dj + R, dk + R] = d
                if d < T and abs(dk) > run[di + R, dj + R]:
                    run[di + R, dj + R] = abs(dk)
    nx, ny, nz = dims[0], dims[1], dims[2]
    ncell = nx * ny * nz
    # Per cell (squared offset << 32) + offset index of the nearest occupied cell found:
    # one compare per update (ties go to the lower offset index).
    NONE = np.int64(1) << 62
    best = np.full(ncell, NONE, np.int64)
    done = np.zeros(ncell, np.bool_)
    for q in range(ijk.shape[0]):
        ci, cj, ck = ijk[q, 0], ijk[q, 1], ijk[q, 2]
        if done[(ci * ny + cj) * nz + ck]:
            continue
        done[(ci * ny + cj) * nz + ck] = True
        for di in range(-R, R + 1):
            i = ci + di
            if i < 0 or i >= nx:
                continue
            for dj in range(-R, R + 1):
                m = run[di + R, dj + R]
                j = cj + dj
                if m < 0 or j < 0 or j >= ny:
                    continue
                sij = di * di + dj * dj
                base = (i * ny + j) * nz
                oij = ((di + R) * W + (dj + R)) * W + R
                for dk in range(max(-m, -ck), min(m, nz - 1 - ck) + 1):
                    c = base + ck + dk
                    v = (np.int64(sij + dk * dk) << 32) + (oij + dk)
                    if v < best[c]:
                        best[c] = v
    out = np.ones(ncell, np.float32)
    flat = o_d.ravel()
    for c in range(ncell):
        if best[c] < NONE:
            out[c] = np.float32(min(flat[best[c] & 0xFFFFFFFF] / T, 1.0))
    return out.reshape((nx, ny, nz))


@njit(**_JIT)
def farthest_points(p, n, start):
    """``observation.farthest_point_seeds``: greedy farthest-point sampling from ``start``."""
    N = p.shape[0]
    out = np.empty(n, np.int64)
    out[0] = start
    d = np.empty(N)
    for q in range(N):
        dx = p[q, 0] - p[start, 0]
        dy = p[q, 1] - p[start, 1]
        dz = p[q, 2] - p[start, 2]
        d[q] = np.sqrt(dx * dx + dy * dy + dz * dz)
    for s in range(1, n):
        i = 0
        for q in range(1, N):
            if d[q] > d[i]:
                i = q
        out[s] = i
        for q in range(N):
            dx = p[q, 0] - p[i, 0]
            dy = p[q, 1] - p[i, 1]
            dz = p[q, 2] - p[i, 2]
            e = np.sqrt(dx * dx + dy * dy + dz * dz)
            if e < d[q]:
                d[q] = e
    return out


@njit(**_JIT)
def shift_seeds(p, seeds, radius):
    """Each seed moved to the point nearest the mean of the points within ``radius``."""
    r2 = radius * radius
    out = np.empty(len(seeds), np.int64)
    for s in range(len(seeds)):
        cx, cy, cz = p[seeds[s], 0], p[seeds[s], 1], p[seeds[s], 2]
        sx = 0.0
        sy = 0.0
        sz = 0.0
        k = 0
        for q in range(p.shape[0]):
            dx = p[q, 0] - cx
            dy = p[q, 1] - cy
            dz = p[q, 2] - cz
            if dx * dx + dy * dy + dz * dz <= r2:
                sx += p[q, 0]
                sy += p[q, 1]
                sz += p[q, 2]
                k += 1
        mx, my, mz = sx / k, sy / k, sz / k
        best = np.inf
        arg = 0
        for q in range(p.shape[0]):
            dx = p[q, 0] - mx
            dy = p[q, 1] - my
            dz = p[q, 2] - mz
            d2 = dx * dx + dy * dy + dz * dz
            if d2 < best:
                best = d2
                arg = q
        out[s] = arg
    return out


@njit(**_JIT)
def sorted_neighbourhoods(p, centres, radius):
    """Per centre the points within radius (a KD-tree's ball: squared distance <=
    radius**2), nearest first by ``np.linalg.norm`` distance, ties by index (a stable
    merge sort): (idx, dist), padded with len(p) and inf to the longest list."""
    r2 = radius * radius
    S, N = centres.shape[0], p.shape[0]
    d = np.empty((S, N))
    cnt = np.zeros(S, np.int64)
    mem = np.empty((S, N), np.int64)
    for s in range(S):
        for q in range(N):
            dx = p[q, 0] - centres[s, 0]
            dy = p[q, 1] - centres[s, 1]
            dz = p[q, 2] - centres[s, 2]
            d2 = dx * dx + dy * dy + dz * dz
            d[s, q] = np.sqrt(d2)
            if d2 <= r2:
                mem[s, cnt[s]] = q
                cnt[s] += 1
    k = max(1, cnt.max())
    idx = np.full((S, k), N, np.int64)
    dist = np.full((S, k), np.inf)
    a = np.empty(N, np.int64)
    b = np.empty(N, np.int64)
    for s in range(S):
        n = cnt[s]
        a[:n] = mem[s, :n]
        width = 1               # bottom-up merge sort of the members (in index order)
        while width < n:
            for lo in range(0, n, 2 * width):
                mid = min(lo + width, n)
                hi = min(lo + 2 * width, n)
                i, j, o = lo, mid, lo
                while i < mid and j < hi:
                    if d[s, a[j]] < d[s, a[i]]:
                        b[o] = a[j]
                        j += 1
                    else:
                        b[o] = a[i]
                        i += 1
                    o += 1
                while i < mid:
                    b[o] = a[i]
                    i += 1
                    o += 1
                while j < hi:
                    b[o] = a[j]
                    j += 1
                    o += 1
            a, b = b, a
            width *= 2
        for r in range(n):
            idx[s, r] = a[r]
            dist[s, r] = d[s, a[r]]
    return idx, dist


# --- scoring ------------------------------------------------------------------------------------

@njit(inline='always')
def _lookup32(values, lo, h, dims, x, y, z):
    """``DistanceGrid.lookup`` of one float32 point: the value at the nearest cell centre."""
    fi = np.rint((x - lo[0]) / h)
    fj = np.rint((y - lo[1]) / h)
    fk = np.rint((z - lo[2]) / h)
    i = 0 if not fi > 0 else (dims[0] - 1 if fi > dims[0] - 1 else np.int64(fi))
    j = 0 if not fj > 0 else (dims[1] - 1 if fj > dims[1] - 1 else np.int64(fj))
    k = 0 if not fk > 0 else (dims[2] - 1 if fk > dims[2] - 1 else np.int64(fk))
    return values[(i * dims[1] + j) * dims[2] + k]


@njit(inline='always')
def _in_gripper(x, y, z, g):
    """``scoring.in_gripper`` of one point (float64) for the packed boxes g (see
    scoring._gripper_boxes): palm half extents, palm centre z, finger centre |x|, finger
    half extents, finger centre z."""
    ax, ay = abs(x), abs(y)
    if ax <= g[0] and ay <= g[1] and abs(z - g[3]) <= g[2]:
        return True
    return abs(ax - g[4]) <= g[5] and ay <= g[6] and abs(z - g[8]) <= g[7]


@njit(inline='always')
def _visible(nx, ny, nz, px, py, pz, views):
    if views.shape[0] == 0:
        return True
    for v in range(views.shape[0]):
        if nx * (views[v, 0] - px) + ny * (views[v, 1] - py) + nz * (views[v, 2] - pz) > 0:
            return True
    return False


@njit(**_JIT)
def prescore(pts32, nb, nbd, reach, Rs, ts, roi_c, roi_he, tvals, tlo, th, tdims, grip,
             weight, sub, subn, views, ovals, olo, oh, odims, scale, cw, up):
    """``scoring.prescore`` (float32 steps as there); nb (S, K) are the neighbours of the
    seeds, hypothesis h using row h % S (S = H: a row each); those farther than reach
    (their distances nbd) and index len(pts32) - 1, the far pad which no ROI or gripper
    holds, do not count (``Neighbourhoods.within``).

    The loops are split so that the compiler vectorizes the transform and the gripper
    test; the template field is read only at the points in the ROI.
    """
    H, S, K = Rs.shape[0], nb.shape[0], nb.shape[1]
    far = pts32.shape[0] - 1
    out = np.empty(H)
    c0, c1, c2 = roi_c[0], roi_c[1], roi_c[2]
    e0, e1, e2 = roi_he[0], roi_he[1], roi_he[2]
    g0, g1, g2, g3, g4, g5, g6, g7, g8 = (grip[0], grip[1], grip[2], grip[3], grip[4],
                                          grip[5], grip[6], grip[7], grip[8])
    xs = np.empty(K, np.float32)
    ys = np.empty(K, np.float32)
    zs = np.empty(K, np.float32)
    X = np.empty(K, np.float32)
    Y = np.empty(K, np.float32)
    Z = np.empty(K, np.float32)
    sel = np.empty(K + 1, np.int64)
    P = sub.shape[0]
    PX = np.empty(P, np.float32)
    PY = np.empty(P, np.float32)
    PZ = np.empty(P, np.float32)
    NX = np.empty(P, np.float32)
    NY = np.empty(P, np.float32)
    NZ = np.empty(P, np.float32)
    for row in range(S):
        kv = 0  # the row's neighbours, gathered once for the hypotheses that share it
        for kk in range(K):
            q = nb[row, kk]
            if q == far or nbd[row, kk] > reach:
                continue
            xs[kv] = pts32[q, 0]
            ys[kv] = pts32[q, 1]
            zs[kv] = pts32[q, 2]
            kv += 1
        for h in range(row, H, S):
            r00, r01, r02 = Rs[h, 0, 0], Rs[h, 0, 1], Rs[h, 0, 2]
            r10, r11, r12 = Rs[h, 1, 0], Rs[h, 1, 1], Rs[h, 1, 2]
            r20, r21, r22 = Rs[h, 2, 0], Rs[h, 2, 1], Rs[h, 2, 2]
            t0, t1, t2 = ts[h, 0], ts[h, 1], ts[h, 2]
            for k in range(kv):   # p_G = (q - t) @ R, float32
                dx, dy, dz = xs[k] - t0, ys[k] - t1, zs[k] - t2
                X[k] = dx * r00 + dy * r10 + dz * r20
                Y[k] = dx * r01 + dy * r11 + dz * r21
                Z[k] = dx * r02 + dy * r12 + dz * r22
            hit = 0  # in_gripper, on the float32 coordinates promoted to float64 as numpy does
            for k in range(kv):
                ax, ay, zz = abs(np.float64(X[k])), abs(np.float64(Y[k])), np.float64(Z[k])
                hit += np.int64(((ax <= g0) & (ay <= g1) & (abs(zz - g3) <= g2)) | (
                    (abs(ax - g4) <= g5) & (ay <= g6) & (abs(zz - g8) <= g7)))
            n_o = 0
            for k in range(kv):
                inr = ((abs(X[k] - c0) <= e0) & (abs(Y[k] - c1) <= e1)
                       & (abs(Z[k] - c2) <= e2))
                sel[n_o] = k
                n_o += inr
            f_o = 0.0
            for u in range(n_o):
                k = sel[u]
                f_o += _lookup32(tvals, tlo, th, tdims, X[k], Y[k], Z[k])
            for k in range(P):    # p_W = P @ R.T + t and n_W = N @ R.T, float32
                sx, sy, sz = sub[k, 0], sub[k, 1], sub[k, 2]
                PX[k] = sx * r00 + sy * r01 + sz * r02 + t0
                PY[k] = sx * r10 + sy * r11 + sz * r12 + t1
                PZ[k] = sx * r20 + sy * r21 + sz * r22 + t2
                mx, my, mz = subn[k, 0], subn[k, 1], subn[k, 2]
                NX[k] = mx * r00 + my * r01 + mz * r02
                NY[k] = mx * r10 + my * r11 + mz * r12
                NZ[k] = mx * r20 + my * r21 + mz * r22
            f_p = 0.0
            n_v = 0
            for k in range(P):
                if _visible(np.float64(NX[k]), np.float64(NY[k]), np.float64(NZ[k]),
                            np.float64(PX[k]), np.float64(PY[k]), np.float64(PZ[k]), views):
                    f_p += _lookup32(ovals, olo, oh, odims, PX[k], PY[k], PZ[k])
                    n_v += 1
            denom = n_o * weight + n_v * scale
            if denom > 0:
                c = (f_o * weight + f_p * scale + cw * (hit * weight)) / max(denom, 1e-9)
            else:
                c = 1.0
            out[h] = c + up[h]
    return out


@njit(**_JIT)
def prescore_visible_all(F, A, seeds, anchors, points, normals, weight, views, ovals, olo,
                         oh, odims, uw, up, has_up):
    """``scoring.prescore_visible_all``: (T, H) costs; F (H, 3, 3) seed frames, A (T, 3, 3)
    anchor frames, seeds (S, 3) with hypothesis h on seed h % S (all float32)."""
    T, H, S, P = A.shape[0], F.shape[0], seeds.shape[0], points.shape[1]
    out = np.empty((T, H))
    R = np.empty((3, 3), np.float32)
    t = np.empty(3, np.float32)
    one = np.float32(1.0)
    for ti in range(T):
        a = A[ti]
        for h in range(H):
            f = F[h]
            for r in range(3):
                for c in range(3):
                    R[r, c] = f[r, 0] * a[c, 0] + f[r, 1] * a[c, 1] + f[r, 2] * a[c, 2]
            for r in range(3):
                t[r] = seeds[h % S, r] - (R[r, 0] * anchors[ti, 0] + R[r, 1] * anchors[ti, 1]
                                          + R[r, 2] * anchors[ti, 2])
            r00, r01, r02 = R[0, 0], R[0, 1], R[0, 2]
            r10, r11, r12 = R[1, 0], R[1, 1], R[1, 2]
            r20, r21, r22 = R[2, 0], R[2, 1], R[2, 2]
            t0, t1, t2 = t[0], t[1], t[2]
            fs = 0.0
            n = 0
            for k in range(P):
                if not weight[ti, k] > 0:
                    continue
                sx, sy, sz = points[ti, k, 0], points[ti, k, 1], points[ti, k, 2]
                px = sx * r00 + sy * r01 + sz * r02 + t0
                py = sx * r10 + sy * r11 + sz * r12 + t1
                pz = sx * r20 + sy * r21 + sz * r22 + t2
                mx, my, mz = normals[ti, k, 0], normals[ti, k, 1], normals[ti, k, 2]
                nx = mx * r00 + my * r01 + mz * r02
                ny = mx * r10 + my * r11 + mz * r12
                nz = mx * r20 + my * r21 + mz * r22
                if _visible(np.float64(nx), np.float64(ny), np.float64(nz), np.float64(px),
                            np.float64(py), np.float64(pz), views):
                    fs += _lookup32(ovals, olo, oh, odims, px, py, pz)
                    n += 1
            c = fs / n if n > 0 else 1.0
            if uw != 0 and has_up[ti]:
                upz = r20 * up[ti, 0] + r21 * up[ti, 1] + r22 * up[ti, 2]
                c += np.float32(uw) * (one - abs(upz))
            out[ti, h] = c
    return out


@njit(**_JIT)
def collision_free(points, Rs, ts, grip, max_points, use_table, table_z, corners, pregrasp):
    """``scoring.collision_free``: per pose, at most max_points points in the gripper
    (p_G in float32 as there) and every box corner above the table at grasp and pre-grasp."""
    H = Rs.shape[0]
    ok = np.ones(H, np.bool_)
    g0, g1, g2, g3, g4, g5, g6, g7, g8 = (grip[0], grip[1], grip[2], grip[3], grip[4],
                                          grip[5], grip[6], grip[7], grip[8])
    for h in range(H):
        r00, r01, r02 = np.float32(Rs[h, 0, 0]), np.float32(Rs[h, 0, 1]), np.float32(Rs[h, 0, 2])
        r10, r11, r12 = np.float32(Rs[h, 1, 0]), np.float32(Rs[h, 1, 1]), np.float32(Rs[h, 1, 2])
        r20, r21, r22 = np.float32(Rs[h, 2, 0]), np.float32(Rs[h, 2, 1]), np.float32(Rs[h, 2, 2])
        t0, t1, t2 = ts[h, 0], ts[h, 1], ts[h, 2]
        n = 0
        for q in range(points.shape[0]):
            dx = np.float32(points[q, 0] - t0)
            dy = np.float32(points[q, 1] - t1)
            dz = np.float32(points[q, 2] - t2)
            ax = abs(np.float64(dx * r00 + dy * r10 + dz * r20))
            ay = abs(np.float64(dx * r01 + dy * r11 + dz * r21))
            zz = np.float64(dx * r02 + dy * r12 + dz * r22)
            n += ((ax <= g0) & (ay <= g1) & (abs(zz - g3) <= g2)) | (
                (abs(ax - g4) <= g5) & (ay <= g6) & (abs(zz - g8) <= g7))
            if n > max_points:
                break
        if n > max_points:
            ok[h] = False
            continue
        if use_table:
            for shift in (0.0, pregrasp):
                lowest = np.inf
                for c in range(corners.shape[0]):
                    w = (corners[c, 0] * Rs[h, 2, 0] + corners[c, 1] * Rs[h, 2, 1]
                         + (corners[c, 2] - shift) * Rs[h, 2, 2]) + ts[h, 2]
                    lowest = min(lowest, w)
                if not lowest > table_z:
                    ok[h] = False
    return ok


@njit(**_JIT)
def fit_pose(obs, R, t, roi_c, roi_he, tg_sp, tg_lo, tg_cell, tg_dims, tg_starts, tg_order,
             tg_emin, tg_dlow, P, N, scale, views, og_sp, og_lo, og_cell, og_dims, og_starts,
             og_order, og_emin, og_dlow, T, cw, grip0, gsc, width0, clearance, tol, adapt,
             score_width, nrm, known, k_nn, centroid):
    """``scoring.grasp_contacts`` and then ``scoring.score_pose`` at the width it gives.

    gsc: pad_width_y, finger_base_z, tip_z, stroke, pad_length_z, pad_inset,
    finger_thickness_x. grip0 are the packed boxes at width0, whose finger centre is
    replaced at the width scored: the adapted one, or ``score_width`` when >= 0. The
    normals at the contacts come from the memo (nrm, known), estimated where missing
    (k_nn neighbours, as ``ObservedCloud.normals_at``). Returns (cost, n_obs, n_vis,
    clearance, width, alignment).
    """
    n = obs.shape[0]
    r00, r01, r02 = R[0, 0], R[0, 1], R[0, 2]
    r10, r11, r12 = R[1, 0], R[1, 1], R[1, 2]
    r20, r21, r22 = R[2, 0], R[2, 1], R[2, 2]
    t0, t1, t2 = t[0], t[1], t[2]
    pg = np.empty((n, 3))
    for q in range(n):
        dx, dy, dz = obs[q, 0] - t0, obs[q, 1] - t1, obs[q, 2] - t2
        pg[q, 0] = dx * r00 + dy * r10 + dz * r20
        pg[q, 1] = dx * r01 + dy * r11 + dz * r21
        pg[q, 2] = dx * r02 + dy * r12 + dz * r22
    # grasp_contacts
    pad_y, base_z, tip_z, stroke, pad_z = gsc[0], gsc[1], gsc[2], gsc[3], gsc[4]
    width = width0
    between = np.empty(n, np.int64)
    nb = 0
    half_span = 0.0
    for q in range(n):
        if ((abs(pg[q, 1]) <= pad_y / 2 + tol) & (pg[q, 2] >= base_z) & (pg[q, 2] <= tip_z)
                & (abs(pg[q, 0]) <= stroke / 2)):
            between[nb] = q
            nb += 1
            half_span = max(half_span, abs(pg[q, 0]))
    sides = np.full((2, max(nb, 1)), -1, np.int64)
    counts = np.zeros(2, np.int64)
    alignment = 0.0
    if nb == 0:
        clear = width / 2
    else:
        if adapt and half_span + clearance > width / 2:
            width = min(stroke, 2 * (half_span + clearance))
        clear = width / 2 - half_span
        for side in range(2):
            ext = -1.0
            for b in range(nb):
                q = between[b]
                x = pg[q, 0]
                if (x < 0 if side == 0 else x > 0) and abs(pg[q, 2]) <= pad_z / 2 + tol:
                    ext = max(ext, abs(x))
            if ext < 0:
                continue
            for b in range(nb):
                q = between[b]
                x = pg[q, 0]
                if ((x < 0 if side == 0 else x > 0) and abs(pg[q, 2]) <= pad_z / 2 + tol
                        and abs(x) >= ext - tol):
                    sides[side, counts[side]] = q
                    counts[side] += 1
        # The better side counts: a single view often shows only the rim of the far face.
        bd = np.empty(k_nn)
        bi = np.empty(k_nn, np.int64)
        C = np.empty((3, 3))
        for side in range(2):
            if counts[side] == 0:
                continue
            acc = 0.0
            for u in range(counts[side]):
                q = sides[side, u]
                if not known[q]:
                    nrm[q, 0], nrm[q, 1], nrm[q, 2], _, _, _ = _frame_at(
                        obs, q, k_nn, og_sp, og_lo, og_cell, og_dims, og_starts, views,
                        centroid, bd, bi, C)
                    known[q] = True
                acc += abs(nrm[q, 0] * r00 + nrm[q, 1] * r10 + nrm[q, 2] * r20)
            alignment = max(alignment, acc / counts[side])
    # score_pose at that width
    w = min(max(width if score_width < 0 else score_width, 0.0), stroke)
    g0, g1, g2, g3, g5, g6, g7, g8 = (grip0[0], grip0[1], grip0[2], grip0[3], grip0[5],
                                      grip0[6], grip0[7], grip0[8])
    g4 = w / 2 + gsc[5] + gsc[6] / 2
    c0, c1, c2 = roi_c[0], roi_c[1], roi_c[2]
    e0, e1, e2 = roi_he[0], roi_he[1], roi_he[2]
    cost_o = 0.0
    n_o = 0
    hit = 0
    nomask = np.zeros(1, np.bool_)
    for q in range(n):
        x, y, z = pg[q, 0], pg[q, 1], pg[q, 2]
        if (abs(x - c0) <= e0) & (abs(y - c1) <= e1) & (abs(z - c2) <= e2):
            d2, _ = _nearest(tg_sp, tg_lo, tg_cell, tg_dims, tg_starts, tg_emin, tg_dlow, x, y, z,
                             T, nomask, False)
            cost_o += min(np.sqrt(d2) / T, 1.0)
            n_o += 1
        ax, ay = abs(x), abs(y)
        hit += ((ax <= g0) & (ay <= g1) & (abs(z - g3) <= g2)) | (
            (abs(ax - g4) <= g5) & (ay <= g6) & (abs(z - g8) <= g7))
    cost_p = 0.0
    n_v = 0
    for k in range(P.shape[0]):
        sx, sy, sz = P[k, 0], P[k, 1], P[k, 2]
        px = sx * r00 + sy * r01 + sz * r02 + t0
        py = sx * r10 + sy * r11 + sz * r12 + t1
        pz = sx * r20 + sy * r21 + sz * r22 + t2
        mx, my, mz = N[k, 0], N[k, 1], N[k, 2]
        nx = mx * r00 + my * r01 + mz * r02
        ny = mx * r10 + my * r11 + mz * r12
        nz = mx * r20 + my * r21 + mz * r22
        if _visible(nx, ny, nz, px, py, pz, views):
            d2, _ = _nearest(og_sp, og_lo, og_cell, og_dims, og_starts, og_emin, og_dlow, px, py, pz,
                             T, nomask, False)
            cost_p += min(np.sqrt(d2) / T, 1.0)
            n_v += 1
    cost = cost_o + cost_p * scale + cw * hit
    n_vis = n_v * scale
    denom = n_o + n_vis
    fit = cost / denom if denom > 0 else 1.0
    return fit, n_o, n_vis, clear, width, alignment


# --- a matcher's templates at once ----------------------------------------------------------
#
# A "bank" (scoring.template_bank) holds every template's arrays end to end, with offsets:
#  0 sub points (float32), 1 their normals, 2 offsets; 3 ROI (centre, half extents) float32,
#  4 the same float64; 5 template fields' values (float32, flat), 6 offsets, 7 their lo
#  (float32), 8 cell (float32), 9 dims; 10 packed gripper boxes at the template's width,
#  11 box corners, 12 the width clipped; 13 pre-score scale, 14 exact-score scale; 15 point
#  grids' sorted points, 16 order, 17 offsets, 18 lo, 19 cell, 20 dims, 21 starts, 22
#  offsets, 23 emin, 24 dlow, 25 offsets (cells); 26 ICP points, 27 normals, 28 offsets;
#  29 gripper scalars; 30 reach (pre-score); 31 ICP's reach (ROI + T, plus its margin).

@njit(**_JIT)
def _template_grid(bank, t):
    sp = bank[15][bank[17][t]:bank[17][t + 1]]
    order = bank[16][bank[17][t]:bank[17][t + 1]]
    starts = bank[21][bank[22][t]:bank[22][t + 1]]
    emin = bank[23][bank[25][t]:bank[25][t + 1]]
    dlow = bank[24][bank[25][t]:bank[25][t + 1]]
    return sp, bank[18][t], bank[19][t], bank[20][t], starts, order, emin, dlow


@njit(**_JIT)
def prescore_templates(bank, tis, Rs32, ts32, Rs, ts, up, pts32, nb, nbd, views, ovals, olo,
                       oh, odims, weight, cw, ntop, cpoints, max_points, use_table, table_z,
                       pregrasp):
    """``prescore`` of templates tis (of the bank) at their hypotheses (Rs32, ts32: (n, H,
    ...) float32; Rs, ts float64), each within its reach of the seeds; the best ntop of each
    (a stable order) and ``collision_free`` there. Returns (costs (n, H), order (n, m),
    free (n, m)), m = min(ntop, H)."""
    n, H = Rs32.shape[0], Rs32.shape[1]
    m = min(ntop, H)
    costs = np.empty((n, H))
    order = np.empty((n, m), np.int64)
    free = np.empty((n, m), np.bool_)
    for k in range(n):
        t = tis[k]
        sub = bank[0][bank[2][t]:bank[2][t + 1]]
        subn = bank[1][bank[2][t]:bank[2][t + 1]]
        tvals = bank[5][bank[6][t]:bank[6][t + 1]]
        c = prescore(pts32, nb, nbd, bank[30][t], Rs32[k], ts32[k], bank[3][t, :3],
                     bank[3][t, 3:], tvals, bank[7][t], bank[8][t], bank[9][t], bank[10][t],
                     weight, sub, subn, views, ovals, olo, oh, odims, bank[13][t], cw, up[k])
        costs[k] = c
        # the first m of a stable sort (np.argsort(kind="stable")[:m])
        sel = np.empty(m, np.int64)
        cnt = 0
        for h in range(H):
            if cnt == m and not c[h] < c[sel[m - 1]]:
                continue
            j = cnt if cnt < m else m - 1
            while j > 0 and c[sel[j - 1]] > c[h]:
                sel[j] = sel[j - 1]
                j -= 1
            sel[j] = h
            if cnt < m:
                cnt += 1
        order[k] = sel
        free[k] = collision_free(cpoints, Rs[k][sel], ts[k][sel], bank[10][t], max_points,
                                 use_table, table_z, bank[11][t], pregrasp)
    return costs, order, free


@njit(**_JIT)
def fit_templates(bank, tis, Rs, ts, obs, views, og_sp, og_lo, og_cell, og_dims, og_starts,
                  og_order, og_emin, og_dlow, T, cw, clearance, tol, adapt, score_width, nrm,
                  known, k_nn, centroid):
    """``fit_pose`` of template tis[b] (of the bank) at pose b: (fit, n_obs, n_vis, clearance,
    width, alignment), each (B,)."""
    B = len(tis)
    fit = np.empty(B)
    n_o = np.empty(B, np.int64)
    n_v = np.empty(B)
    clear = np.empty(B)
    width = np.empty(B)
    align = np.empty(B)
    for b in range(B):
        t = tis[b]
        tg = _template_grid(bank, t)
        P = bank[26][bank[28][t]:bank[28][t + 1]]
        N = bank[27][bank[28][t]:bank[28][t + 1]]
        fit[b], n_o[b], n_v[b], clear[b], width[b], align[b] = fit_pose(
            obs, Rs[b], ts[b], bank[4][t, :3], bank[4][t, 3:], tg[0], tg[1], tg[2], tg[3],
            tg[4], tg[5], tg[6], tg[7], P, N, bank[14][t], views, og_sp, og_lo, og_cell,
            og_dims, og_starts, og_order, og_emin, og_dlow, T, cw, bank[10][t], bank[29],
            bank[12][t], clearance, tol, adapt, score_width, nrm, known, k_nn, centroid)
    return fit, n_o, n_v, clear, width, align


@njit(**_JIT)
def refine_templates(bank, tis, Rs, ts, views, og_sp, og_lo, og_cell, og_dims, og_starts,
                     og_order, og_emin, og_dlow, T, iterations, tolerance):
    """``refine_icp`` of template tis[b] (of the bank) from pose b: (Rs, ts) refined."""
    B = len(tis)
    Ro = np.empty((B, 3, 3))
    to = np.empty((B, 3))
    he = np.empty(3)
    for b in range(B):
        t = tis[b]
        tg = _template_grid(bank, t)
        P = bank[26][bank[28][t]:bank[28][t + 1]]
        N = bank[27][bank[28][t]:bank[28][t + 1]]
        for a in range(3):
            he[a] = bank[4][t, 3 + a] + T
        R, tt = refine_icp(np.ascontiguousarray(Rs[b]), np.ascontiguousarray(ts[b]),
                           np.ascontiguousarray(bank[4][t, :3]), he, bank[31][t], tg[0], tg[1],
                           tg[2],
                           tg[3], tg[4], tg[5], tg[6], tg[7], P, N, views, og_sp, og_lo, og_cell,
                           og_dims, og_starts, og_order, og_emin, og_dlow, T, iterations,
                           tolerance)
        Ro[b] = R
        to[b] = tt
    return Ro, to


# --- refinement ---------------------------------------------------------------------------------

@njit(**_JIT)
def _kabsch(A, B, m):
    ca = np.zeros(3)
    cb = np.zeros(3)
    for r in range(m):
        for a in range(3):
            ca[a] += A[r, a]
            cb[a] += B[r, a]
    ca /= m
    cb /= m
    Hm = np.zeros((3, 3))
    for r in range(m):
        for a in range(3):
            da = A[r, a] - ca[a]
            for b in range(3):
                Hm[a, b] += da * (B[r, b] - cb[b])
    U, _, Vt = np.linalg.svd(Hm)
    D = np.eye(3)
    D[2, 2] = np.sign(np.linalg.det(Vt.T @ U.T))
    R = Vt.T @ D @ U.T
    return R, cb - R @ ca


@njit(**_JIT)
def refine_icp(R, t, roi_c, he, reach, tg_sp, tg_lo, tg_cell, tg_dims, tg_starts, tg_order,
               tg_emin, tg_dlow, P, N, views, og_sp, og_lo, og_cell, og_dims, og_starts,
               og_order, og_emin, og_dlow, T, iterations, tolerance):
    """``refinement.refine_icp``: truncated symmetric ICP from (R, t) on the observed points
    (their grid og_*) and the template's (tg_*). ``he`` are the ROI's half extents grown by
    T, ``reach`` the radius (about the ROI's centre at the start) of the observed points
    it sees."""
    n = og_sp.shape[0]
    c0 = R @ roi_c + t
    inO = np.zeros(n, np.bool_)
    O = np.empty(n, np.int64)
    nO = 0
    r2 = reach * reach
    for s in range(n):
        dx, dy, dz = og_sp[s, 0] - c0[0], og_sp[s, 1] - c0[1], og_sp[s, 2] - c0[2]
        if dx * dx + dy * dy + dz * dz <= r2:
            inO[s] = True
            O[nO] = s
            nO += 1
    if nO < 6:
        return R, t
    A = np.empty((nO + P.shape[0], 3))
    B = np.empty((nO + P.shape[0], 3))
    nomask = np.zeros(1, np.bool_)
    rc0, rc1, rc2 = roi_c[0], roi_c[1], roi_c[2]
    e0, e1, e2 = he[0], he[1], he[2]
    for _ in range(iterations):
        r00, r01, r02 = R[0, 0], R[0, 1], R[0, 2]
        r10, r11, r12 = R[1, 0], R[1, 1], R[1, 2]
        r20, r21, r22 = R[2, 0], R[2, 1], R[2, 2]
        t0, t1, t2 = t[0], t[1], t[2]
        m = 0
        for u in range(nO):
            s = O[u]
            dx, dy, dz = og_sp[s, 0] - t0, og_sp[s, 1] - t1, og_sp[s, 2] - t2
            x = dx * r00 + dy * r10 + dz * r20
            y = dx * r01 + dy * r11 + dz * r21
            z = dx * r02 + dy * r12 + dz * r22
            if (abs(x - rc0) <= e0) & (abs(y - rc1) <= e1) & (abs(z - rc2) <= e2):
                _, j = _nearest(tg_sp, tg_lo, tg_cell, tg_dims, tg_starts, tg_emin, tg_dlow, x, y, z,
                                T, nomask, False)
                if j >= 0:
                    A[m, 0], A[m, 1], A[m, 2] = tg_sp[j, 0], tg_sp[j, 1], tg_sp[j, 2]
                    B[m, 0], B[m, 1], B[m, 2] = og_sp[s, 0], og_sp[s, 1], og_sp[s, 2]
                    m += 1
        for k in range(P.shape[0]):
            sx, sy, sz = P[k, 0], P[k, 1], P[k, 2]
            px = sx * r00 + sy * r01 + sz * r02 + t0
            py = sx * r10 + sy * r11 + sz * r12 + t1
            pz = sx * r20 + sy * r21 + sz * r22 + t2
            mx, my, mz = N[k, 0], N[k, 1], N[k, 2]
            nx = mx * r00 + my * r01 + mz * r02
            ny = mx * r10 + my * r11 + mz * r12
            nz = mx * r20 + my * r21 + mz * r22
            if _visible(nx, ny, nz, px, py, pz, views):
                _, j = _nearest(og_sp, og_lo, og_cell, og_dims, og_starts, og_emin, og_dlow, px, py, pz,
                                T, inO, True)
                if j >= 0:
                    A[m, 0], A[m, 1], A[m, 2] = sx, sy, sz
                    B[m, 0], B[m, 1], B[m, 2] = og_sp[j, 0], og_sp[j, 1], og_sp[j, 2]
                    m += 1
        if m < 6:
            break
        R_new, t_new = _kabsch(A, B, m)
        dt = np.sqrt(((t_new[0] - t[0]) ** 2 + (t_new[1] - t[1]) ** 2) + (t_new[2] - t[2]) ** 2)
        done = dt < tolerance and np.abs(R_new - R).max() < tolerance
        R, t = R_new, t_new
        if done:
            break
    return R, t


# --- filtering ----------------------------------------------------------------------------------

@njit(**_JIT)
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


@njit(**_JIT)
def count_in_swept_boxes(p, centers, halves, d, length):
    """How many points lie in the union of the boxes swept by s * d, s in [0, length]
    (``filtering._swept_box_mask``, term by term)."""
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


# --- for tests ----------------------------------------------------------------------------------

@njit(**_JIT)
def nearest_within(sp, lo, cell, dims, starts, order, emin, dlow, queries, r):
    """(distances, indices) of each query's nearest grid point closer than r (inf, -1:
    none), as ``cKDTree.query(queries, distance_upper_bound=r)`` gives them; for tests."""
    n = queries.shape[0]
    d = np.full(n, np.inf)
    idx = np.full(n, -1, np.int64)
    nomask = np.zeros(1, np.bool_)
    for q in range(n):
        d2, s = _nearest(sp, lo, cell, dims, starts, emin, dlow, queries[q, 0], queries[q, 1],
                         queries[q, 2], r, nomask, False)
        if s >= 0:
            d[q] = np.sqrt(d2)
            idx[q] = order[s]
    return d, idx


@njit(**_JIT)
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
