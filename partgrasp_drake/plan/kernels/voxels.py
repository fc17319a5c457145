"""Compiled planning kernels (numba): the raw cloud cropped and voxel-averaged in one pass
(``observation.crop_and_voxelize``, ``observation.voxel_downsample``).

``plan.kernels`` (its ``__init__``) says what the kernels promise and lists the other parts.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from partgrasp_drake.plan.kernels.grid import JIT

_EMPTY = -1
_GOLDEN = 0x9E3779B97F4A7C15


@njit(**JIT)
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


@njit(**JIT)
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


@njit(**JIT)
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
