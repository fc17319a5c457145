"""Compiled planning kernels (numba): a matcher's templates at once (a "bank" of their
arrays: pre-scores with the shortlist's collision check, exact scores, ICP of many
templates in one call) and the truncated symmetric ICP that refines a fit.

``plan.kernels`` (its ``__init__``) says what the kernels promise and lists the other parts.
"""

from __future__ import annotations

import numpy as np
from numba import njit

import partgrasp_drake.plan.kernels.grid as G
import partgrasp_drake.plan.kernels.fit as F
import partgrasp_drake.plan.kernels.scoring as S

JIT = G.JIT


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

@njit(**JIT)
def _template_grid(bank, t):
    sp = bank[15][bank[17][t]:bank[17][t + 1]]
    order = bank[16][bank[17][t]:bank[17][t + 1]]
    starts = bank[21][bank[22][t]:bank[22][t + 1]]
    emin = bank[23][bank[25][t]:bank[25][t + 1]]
    dlow = bank[24][bank[25][t]:bank[25][t + 1]]
    return sp, bank[18][t], bank[19][t], bank[20][t], starts, order, emin, dlow


@njit(**JIT)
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
        c = S.prescore(pts32, nb, nbd, bank[30][t], Rs32[k], ts32[k], bank[3][t, :3],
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
        free[k] = S.collision_free(cpoints, Rs[k][sel], ts[k][sel], bank[10][t], max_points,
                                   use_table, table_z, bank[11][t], pregrasp)
    return costs, order, free


@njit(**JIT)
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
        fit[b], n_o[b], n_v[b], clear[b], width[b], align[b] = F.fit_pose(
            obs, Rs[b], ts[b], bank[4][t, :3], bank[4][t, 3:], tg[0], tg[1], tg[2], tg[3],
            tg[4], tg[5], tg[6], tg[7], P, N, bank[14][t], views, og_sp, og_lo, og_cell,
            og_dims, og_starts, og_order, og_emin, og_dlow, T, cw, bank[10][t], bank[29],
            bank[12][t], clearance, tol, adapt, score_width, nrm, known, k_nn, centroid)
    return fit, n_o, n_v, clear, width, align


@njit(**JIT)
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


# --- refinement -------------------------------------------------------------------------------

@njit(**JIT)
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


@njit(**JIT)
def refine_icp(R, t, roi_c, he, reach, tg_sp, tg_lo, tg_cell, tg_dims, tg_starts, tg_order,
               tg_emin, tg_dlow, P, N, views, og_sp, og_lo, og_cell, og_dims, og_starts,
               og_order, og_emin, og_dlow, T, iterations, tolerance):
    """Truncated symmetric ICP (Kabsch steps) from (R, t) on the observed points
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
                _, j = G.nearest(tg_sp, tg_lo, tg_cell, tg_dims, tg_starts, tg_emin, tg_dlow,
                                  x, y, z, T, nomask, False)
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
            if S.visible(nx, ny, nz, px, py, pz, views):
                _, j = G.nearest(og_sp, og_lo, og_cell, og_dims, og_starts, og_emin, og_dlow,
                                  px, py, pz, T, inO, True)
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
