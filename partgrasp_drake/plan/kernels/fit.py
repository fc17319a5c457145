"""Compiled planning kernels (numba): the exact score of a template at one pose with the
grasp contacts (``scoring.grasp_contacts`` and ``scoring.score_pose``): ``fit_pose``.

``plan.kernels`` (its ``__init__``) says what the kernels promise and lists the other parts.
"""

from __future__ import annotations

import numpy as np
from numba import njit

import partgrasp_drake.plan.kernels.grid as G
import partgrasp_drake.plan.kernels.observation as O
from partgrasp_drake.plan.kernels.scoring import visible

JIT = G.JIT


@njit(**JIT)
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
    width, clear, alignment = _grasp_contacts(
        obs, pg, gsc, width0, clearance, tol, adapt, nrm, known, k_nn, og_sp, og_lo, og_cell,
        og_dims, og_starts, views, centroid, r00, r10, r20)
    fit, n_o, n_vis = _score_at(pg, width if score_width < 0 else score_width, R, t, roi_c,
                                roi_he, tg_sp, tg_lo, tg_cell, tg_dims, tg_starts, tg_emin,
                                tg_dlow, P, N, scale, views, og_sp, og_lo, og_cell, og_dims,
                                og_starts, og_emin, og_dlow, T, cw, grip0, gsc)
    return fit, n_o, n_vis, clear, width, alignment


@njit(**JIT)
def _grasp_contacts(obs, pg, gsc, width0, clearance, tol, adapt, nrm, known, k_nn, og_sp,
                    og_lo, og_cell, og_dims, og_starts, views, centroid, r00, r10, r20):
    """``fit_pose``'s ``scoring.grasp_contacts`` on the points ``pg`` in G: (width,
    clearance, alignment)."""
    n = pg.shape[0]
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
                    nrm[q, 0], nrm[q, 1], nrm[q, 2], _, _, _ = O.frame_at(
                        obs, q, k_nn, og_sp, og_lo, og_cell, og_dims, og_starts, views,
                        centroid, bd, bi, C)
                    known[q] = True
                acc += abs(nrm[q, 0] * r00 + nrm[q, 1] * r10 + nrm[q, 2] * r20)
            alignment = max(alignment, acc / counts[side])
    return width, clear, alignment


@njit(**JIT)
def _score_at(pg, sw, R, t, roi_c, roi_he, tg_sp, tg_lo, tg_cell, tg_dims, tg_starts, tg_emin,
              tg_dlow, P, N, scale, views, og_sp, og_lo, og_cell, og_dims, og_starts, og_emin,
              og_dlow, T, cw, grip0, gsc):
    """``fit_pose``'s ``scoring.score_pose`` at opening ``sw`` (clipped to the stroke):
    (fit, n_obs, n_vis)."""
    n = pg.shape[0]
    r00, r01, r02 = R[0, 0], R[0, 1], R[0, 2]
    r10, r11, r12 = R[1, 0], R[1, 1], R[1, 2]
    r20, r21, r22 = R[2, 0], R[2, 1], R[2, 2]
    t0, t1, t2 = t[0], t[1], t[2]
    stroke = gsc[3]
    w = min(max(sw, 0.0), stroke)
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
            d2, _ = G.nearest(tg_sp, tg_lo, tg_cell, tg_dims, tg_starts, tg_emin, tg_dlow,
                               x, y, z, T, nomask, False)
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
        if visible(nx, ny, nz, px, py, pz, views):
            d2, _ = G.nearest(og_sp, og_lo, og_cell, og_dims, og_starts, og_emin, og_dlow,
                               px, py, pz, T, nomask, False)
            cost_p += min(np.sqrt(d2) / T, 1.0)
            n_v += 1
    cost = cost_o + cost_p * scale + cw * hit
    n_vis = n_v * scale
    denom = n_o + n_vis
    fit = cost / denom if denom > 0 else 1.0
    return fit, n_o, n_vis
