"""Compiled planning kernels (numba): point grids, points sorted into cubic cells for exact
neighbours within a radius (a query looks at the 27 cells around it, or at growing
shells of cells: ``shell_run``), the other kernels' KD-tree; and the settings every
kernel is compiled with (``JIT``).

``plan.kernels`` (its ``__init__``) says what the kernels promise and lists the other parts.
"""

from __future__ import annotations

import numpy as np
from numba import njit

JIT = dict(cache=True, nogil=True, error_model="numpy")

#: Cells of a ``PointGrid`` at most (its cell grows beyond that; a query stays exact).
MAX_CELLS = 1 << 20


@njit(**JIT)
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


@njit(**JIT)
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
    emin = _empty_cell_distances(starts, dims, cap)
    return sp, lo, cell, dims, starts, order, emin


@njit(**JIT)
def _empty_cell_distances(starts, dims, cap):
    """``build_grid``'s ``emin``: per cell the Chebyshev distance, in cells, to the nearest
    occupied cell, capped at ``cap`` (cap 0: not computed, one zero)."""
    ncell = dims[0] * dims[1] * dims[2]
    emin = np.zeros(ncell if cap > 0 else 1, np.int16)
    if cap <= 0:
        return emin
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
    return emin


@njit(inline='always')
def cell_range(x, lo, cell, n):
    """Cells [a, b] (of n) that hold every point within ``cell`` of coordinate x."""
    f = np.floor((x - lo) / cell)
    if not (f >= -1.0 and f <= n):     # also False for NaN
        return 0, -1
    i = np.int64(f)
    return max(i - 1, 0), min(i + 1, n - 1)


@njit(inline='always')
def shell_runs(sh):
    """How many runs ``shell_run`` splits shell sh into: two per column (i, j)."""
    return 2 * (2 * sh + 1) ** 2


@njit(inline='always')
def shell_run(ci, cj, ck, sh, v, dims, starts):
    """Run v (of ``shell_runs(sh)``) of the grid's shell sh around cell (ci, cj, ck): the
    sorted points [a, b) of cells at Chebyshev distance sh from it, clipped to the grid
    ((ci, cj, ck) may lie outside it). Runs 2u and 2u + 1 are column u = (di + sh) * (2 sh
    + 1) + (dj + sh) of the shell: a column on the shell's side faces is one run (its cells
    dk = -sh .. sh are consecutive; run 2u + 1 is empty), an inner column two (its bottom
    and top cell, dk = -sh and sh). The runs in order visit the cells by di, dj, then dk,
    and each cell's points in their order: every kernel that walks shells visits the same
    points in the same order."""
    nx, ny, nz = dims[0], dims[1], dims[2]
    w = 2 * sh + 1
    u = v >> 1
    di = u // w - sh
    dj = u % w - sh
    i = ci + di
    j = cj + dj
    if i < 0 or i >= nx or j < 0 or j >= ny:
        return 0, 0
    base = (i * ny + j) * nz
    if di == -sh or di == sh or dj == -sh or dj == sh:
        if v & 1:
            return 0, 0
        k0, k1 = max(ck - sh, 0), min(ck + sh, nz - 1)
        if k0 > k1:
            return 0, 0
        return starts[base + k0], starts[base + k1 + 1]
    k = ck - sh if (v & 1) == 0 else ck + sh
    if k < 0 or k >= nz:
        return 0, 0
    return starts[base + k], starts[base + k + 1]


@njit(**JIT)
def cell_lower_bounds(sp, lo, cell, dims, starts, emin, r):
    """Per cell, a lower bound on the distance from any point of the cell to the nearest
    grid point (r or more: none within r): what lets ``nearest`` answer a query far from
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
                    for v in range(shell_runs(sh)):
                        a, b = shell_run(ci, cj, ck, sh, v, dims, starts)
                        for u in range(a, b):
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
def nearest(sp, lo, cell, dims, starts, emin, dlow, x, y, z, r, mask, use_mask):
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
        for v in range(shell_runs(sh)):
            a, b = shell_run(ci, cj, ck, sh, v, dims, starts)
            for s in range(a, b):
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
