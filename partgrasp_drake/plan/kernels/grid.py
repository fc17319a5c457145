"""Compiled planning kernels (numba), part 1: the raw cloud voxel-averaged in one pass, and
point grids: points sorted into cubic cells for exact neighbours within a radius (a
query looks at the 27 cells around it), the other kernels' KD-tree.

``_plan_kernels`` says what the kernels promise and lists the other parts.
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


# --- for tests --------------------------------------------------------------------------------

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
