"""Compiled planning kernels (numba): the observation's (``observation``): local
frames and normals, depth buffers and occlusion, outlier counts. Its passes over the
whole cloud (the unseen space, background planes, distance fields, seeds) are in ``cloud``.

``plan.kernels`` (its ``__init__``) says what the kernels promise and lists the other parts.
"""

from __future__ import annotations

import numpy as np
from numba import njit

import partgrasp_drake.plan.kernels.grid as G

JIT = G.JIT


@njit(**JIT)
def frame_at(p, q, k, sp, lo, cell, dims, starts, views, centroid, bd, bi, C):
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
        for v in range(G.shell_runs(sh)):
            a, b = G.shell_run(ci, cj, ck, sh, v, dims, starts)
            for s in range(a, b):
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


@njit(**JIT)
def knn_frames(p, idx, k, sp, lo, cell, dims, starts, views, centroid):
    """``ObservedCloud.local_frames(idx)``: (normals, tangents) at points idx of p."""
    n = np.empty((len(idx), 3))
    t = np.empty((len(idx), 3))
    bd = np.empty(k)
    bi = np.empty(k, np.int64)
    C = np.empty((3, 3))
    for r in range(len(idx)):
        n[r, 0], n[r, 1], n[r, 2], t[r, 0], t[r, 1], t[r, 2] = frame_at(
            p, idx[r], k, sp, lo, cell, dims, starts, views, centroid, bd, bi, C)
    return n, t


@njit(**JIT)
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


@njit(**JIT)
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


@njit(**JIT)
def count_within(p, r):
    """Per point of p (N, 3), how many points of p (itself included) lie within r."""
    sp, lo, cell, dims, starts, order, _ = G.build_grid(p, r * (1.0 + 1e-9) + 1e-12,
                                                        G.MAX_CELLS, 0)
    r2 = r * r
    out = np.zeros(p.shape[0], np.int64)
    for q in range(p.shape[0]):
        x, y, z = p[q, 0], p[q, 1], p[q, 2]
        i0, i1 = G.cell_range(x, lo[0], cell, dims[0])
        j0, j1 = G.cell_range(y, lo[1], cell, dims[1])
        k0, k1 = G.cell_range(z, lo[2], cell, dims[2])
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
