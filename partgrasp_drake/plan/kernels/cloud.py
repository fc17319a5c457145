"""Compiled planning kernels (numba): the observation's passes over the whole cloud
(``observation``, ``unseen``, ``point_tables``): the unseen space's neighbourhood
covariances and shadow depths, RANSAC inlier counts, the truncated distance transform,
seeds.

``plan.kernels`` (its ``__init__``) says what the kernels promise and lists the other parts.
"""

from __future__ import annotations

import numpy as np
from numba import njit

import partgrasp_drake.plan.kernels.grid as G

JIT = G.JIT


@njit(**JIT)
def neighbourhood_covariances(p, r):
    """Per point of p (N, 3): the covariance (3, 3) of the points of p within r of it
    (itself included; squared distance <= r**2, as a KD-tree's pairs), about their mean,
    over their count (``unseen.unseen_points``). One pass: sums of the offsets d
    from the point and of d d^T (offsets within r: no cancellation to speak of)."""
    sp, lo, cell, dims, starts, order, _ = G.build_grid(p, r * (1.0 + 1e-9) + 1e-12,
                                                        G.MAX_CELLS, 0)
    r2 = r * r
    n = p.shape[0]
    cov = np.zeros((n, 3, 3))
    for q in range(n):
        x, y, z = p[q, 0], p[q, 1], p[q, 2]
        i0, i1 = G.cell_range(x, lo[0], cell, dims[0])
        j0, j1 = G.cell_range(y, lo[1], cell, dims[1])
        k0, k1 = G.cell_range(z, lo[2], cell, dims[2])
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


@njit(**JIT)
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


@njit(**JIT)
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


@njit(**JIT)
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


@njit(**JIT)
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


@njit(**JIT)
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
