"""Compiled planning kernels (numba), part 2: the observation's (``observation``): local
frames and normals, depth buffers and occlusion, outlier counts, the unseen space's
neighbourhood covariances and shadow depths, RANSAC inlier counts, the truncated
distance transform, seeds.

``_plan_kernels`` says what the kernels promise and lists the other parts.
"""

from __future__ import annotations

import numpy as np
from numba import njit

import partgrasp_drake.plan.kernels.grid as G

_JIT = G._JIT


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
    sp, lo, cell, dims, starts, order, _ = G.build_grid(p, r * (1.0 + 1e-9) + 1e-12,
                                                        G._MAX_CELLS, 0)
    r2 = r * r
    out = np.zeros(p.shape[0], np.int64)
    for q in range(p.shape[0]):
        x, y, z = p[q, 0], p[q, 1], p[q, 2]
        i0, i1 = G._cell_range(x, lo[0], cell, dims[0])
        j0, j1 = G._cell_range(y, lo[1], cell, dims[1])
        k0, k1 = G._cell_range(z, lo[2], cell, dims[2])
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


# --- the unseen space, background planes, distance fields, seeds ------------------------------

@njit(**_JIT)
def neighbourhood_covariances(p, r):
    """Per point of p (N, 3): the covariance (3, 3) of the points of p within r of it
    (itself included; squared distance <= r**2, as a KD-tree's pairs), about their mean,
    over their count (``unseen.unseen_points``). One pass: sums of the offsets d
    from the point and of d d^T (offsets within r: no cancellation to speak of)."""
    sp, lo, cell, dims, starts, order, _ = G.build_grid(p, r * (1.0 + 1e-9) + 1e-12,
                                                        G._MAX_CELLS, 0)
    r2 = r * r
    n = p.shape[0]
    cov = np.zeros((n, 3, 3))
    for q in range(n):
        x, y, z = p[q, 0], p[q, 1], p[q, 2]
        i0, i1 = G._cell_range(x, lo[0], cell, dims[0])
        j0, j1 = G._cell_range(y, lo[1], cell, dims[1])
        k0, k1 = G._cell_range(z, lo[2], cell, dims[2])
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
    (``unseen.unseen_points``: the middle eigenvalue of P cov P, P the projection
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
