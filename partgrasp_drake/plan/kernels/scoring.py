"""Compiled planning kernels (numba): scoring (``scoring``): the coarse view's sorted
neighbourhoods, the pre-score and the batched shortlist, the matcher's collision check,
the exact score with the grasp contacts (``fit``).

``plan.kernels`` (its ``__init__``) says what the kernels promise and lists the other parts.
"""

from __future__ import annotations

import numpy as np
from numba import njit

import partgrasp_drake.plan.kernels.grid as G

JIT = G.JIT


@njit(**JIT)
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


@njit(inline='always')
def _lookup32(values, lo, h, dims, x, y, z):
    """A ``DistanceGrid``'s value at one float32 point: that of the nearest cell centre."""
    fi = np.rint((x - lo[0]) / h)
    fj = np.rint((y - lo[1]) / h)
    fk = np.rint((z - lo[2]) / h)
    i = 0 if not fi > 0 else (dims[0] - 1 if fi > dims[0] - 1 else np.int64(fi))
    j = 0 if not fj > 0 else (dims[1] - 1 if fj > dims[1] - 1 else np.int64(fj))
    k = 0 if not fk > 0 else (dims[2] - 1 if fk > dims[2] - 1 else np.int64(fk))
    return values[(i * dims[1] + j) * dims[2] + k]


@njit(inline='always')
def visible(nx, ny, nz, px, py, pz, views):
    if views.shape[0] == 0:
        return True
    for v in range(views.shape[0]):
        if nx * (views[v, 0] - px) + ny * (views[v, 1] - py) + nz * (views[v, 2] - pz) > 0:
            return True
    return False


@njit(inline='always')
def _template_term(sub, subn, R, t, views, ovals, olo, oh, odims, PX, PY, PZ, NX, NY, NZ):
    """``prescore``'s template term at one hypothesis (R, t): the truncated distances of the
    template points a camera could see to the observed cloud (float32 steps), and their
    count. PX..NZ are work buffers of the template's length."""
    r00, r01, r02 = R[0, 0], R[0, 1], R[0, 2]
    r10, r11, r12 = R[1, 0], R[1, 1], R[1, 2]
    r20, r21, r22 = R[2, 0], R[2, 1], R[2, 2]
    t0, t1, t2 = t[0], t[1], t[2]
    P = sub.shape[0]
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
        if visible(np.float64(NX[k]), np.float64(NY[k]), np.float64(NZ[k]),
                   np.float64(PX[k]), np.float64(PY[k]), np.float64(PZ[k]), views):
            f_p += _lookup32(ovals, olo, oh, odims, PX[k], PY[k], PZ[k])
            n_v += 1
    return f_p, n_v


@njit(**JIT)
def prescore(pts32, nb, nbd, reach, Rs, ts, roi_c, roi_he, tvals, tlo, th, tdims, grip,
             weight, sub, subn, views, ovals, olo, oh, odims, scale, cw, up):
    """``scoring.prescore`` (float32 steps as there); nb (S, K) are the neighbours of the
    seeds, hypothesis h using row h % S (S = H: a row each); those farther than reach
    (their distances nbd) and index len(pts32) - 1, the far pad which no ROI or gripper
    holds, do not count (a row of ``scoring.Neighbourhoods`` cut at reach).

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
            hit = 0  # in the gripper's boxes, on float32 coordinates promoted to float64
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
            f_p, n_v = _template_term(sub, subn, Rs[h], ts[h], views, ovals, olo, oh, odims,
                                      PX, PY, PZ, NX, NY, NZ)
            denom = n_o * weight + n_v * scale
            if denom > 0:
                c = (f_o * weight + f_p * scale + cw * (hit * weight)) / max(denom, 1e-9)
            else:
                c = 1.0
            out[h] = c + up[h]
    return out


@njit(**JIT)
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
                if visible(np.float64(nx), np.float64(ny), np.float64(nz), np.float64(px),
                            np.float64(py), np.float64(pz), views):
                    fs += _lookup32(ovals, olo, oh, odims, px, py, pz)
                    n += 1
            c = fs / n if n > 0 else 1.0
            if uw != 0 and has_up[ti]:
                upz = r20 * up[ti, 0] + r21 * up[ti, 1] + r22 * up[ti, 2]
                c += np.float32(uw) * (one - abs(upz))
            out[ti, h] = c
    return out


@njit(**JIT)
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
