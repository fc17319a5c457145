"""Local shape features of a part: PCA normals and FPFH histograms (Rusu, Blodow and
Beetz, ICRA 2009), computed from the pairs of points closer than a radius, for many parts
at once (``features.part_descriptors`` lays the parts apart in one KD-tree). Pure
numpy/scipy.

Normals
    PCA of each point's neighbours within ``NORMAL_RADIUS`` (1 cm) in its own
    part, all its points: the eigenvector of the smallest eigenvalue, oriented
    to agree with a reference normal (the model's for training parts, the
    camera-facing one for observed points) or, without one, away from the
    part's centroid. Both sides of a comparison get the same estimator.

FPFH
    For a pair of points s, t of one part closer than ``FPFH_RADIUS`` (1.5 cm),
    the source is the one whose normal makes the smaller angle with the line
    joining them; with ``d = (p_t - p_s) / |p_t - p_s|``, the Darboux frame
    ``u = n_s, v = u x d / |u x d|, w = u x v`` gives

        alpha = v . n_t,   phi = u . d,   theta = atan2(w . n_t, u . n_t)

    (computed in closed form, see ``pair_features``; a pair with no clear
    source counts both ways at weight 1/2). SPFH(p): the three values over
    p's neighbours, each binned into 11 equal bins of its range ([-1, 1],
    [-1, 1], [-pi, pi]); 33 bins, each block of 11 divided by the number of
    neighbours. FPFH(p) = SPFH(p) + (1/k) sum_i SPFH(p_i) / omega_i over the k
    neighbours p_i, with omega_i the distance |p - p_i| in units of the radius
    (floored at 0.1) -- Rusu's weighting made dimensionless, so that the
    balance between a point and its neighbours does not change with scale.
    Each block of FPFH(p) is then normalized to sum 1. The values depend only
    on distances and angles: FPFH is invariant to rigid transforms.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.spatial import cKDTree

FPFH_BINS = 11
HIST_SIZE = 3 * FPFH_BINS
#: Neighbourhood radius of the PCA normals, metres (about 12 neighbours at the observation's
#: 5 mm voxels, as ``ObservationConfig.normal_neighbours``; about 20 at 4 mm sampling).
NORMAL_RADIUS = 0.01
#: Neighbourhood radius of the FPFH pair features, metres.
FPFH_RADIUS = 0.015
#: Floor of the FPFH neighbour distance omega, in units of the radius.
_OMEGA_MIN = 0.1


def point_pairs(spread_pts, points, radius):
    """Unordered pairs (i < j) of points closer than ``radius`` and their distances: found
    on ``spread_pts`` (the points, or parts laid apart), measured on ``points``."""
    pairs = cKDTree(spread_pts).query_pairs(radius, output_type="ndarray")
    i, j = pairs[:, 0], pairs[:, 1]
    diff = points[j] - points[i]
    return i, j, np.sqrt(np.einsum("ij,ij->i", diff, diff))


def _smallest_eigenvectors(C):
    """Unit eigenvectors (n, 3) of the smallest eigenvalue of symmetric 3x3 matrices
    (n, 3, 3), in closed form (trigonometric eigenvalues, then the null direction of
    C - lambda I as the cross product of two of its rows); NaN rows where undefined
    (isotropic or line-like neighbourhoods)."""
    a, b, c = C[:, 0, 0], C[:, 1, 1], C[:, 2, 2]
    d, e, f = C[:, 0, 1], C[:, 0, 2], C[:, 1, 2]
    q = (a + b + c) / 3
    p1 = d * d + e * e + f * f
    p = np.sqrt(((a - q) ** 2 + (b - q) ** 2 + (c - q) ** 2 + 2 * p1) / 6)
    ps = np.where(p > 0, p, 1.0)
    A, B, Cc = (a - q) / ps, (b - q) / ps, (c - q) / ps
    D, E, F = d / ps, e / ps, f / ps
    det = A * (B * Cc - F * F) - D * (D * Cc - F * E) + E * (D * F - B * E)
    phi = np.arccos(np.clip(det / 2, -1.0, 1.0)) / 3
    lam = q + 2 * p * np.cos(phi + 2 * np.pi / 3)
    r0 = np.stack([a - lam, d, e], axis=1)
    r1 = np.stack([d, b - lam, f], axis=1)
    r2 = np.stack([e, f, c - lam], axis=1)
    cands = np.stack([np.cross(r0, r1), np.cross(r0, r2), np.cross(r1, r2)], axis=1)
    norms = np.linalg.norm(cands, axis=2)
    best = np.argmax(norms, axis=1)
    v = cands[np.arange(len(C)), best]
    nv = norms[np.arange(len(C)), best]
    ok = (p > 0) & (nv > 1e-12 * np.maximum(p, 1e-300) ** 2)
    return np.where(ok[:, None], v / np.where(nv > 0, nv, 1.0)[:, None], np.nan)


def pca_normals(points, ids, i, j, dist, radius, reference):
    """PCA normals of the points (of parts ``ids``) from their pairs (``point_pairs``): of
    each point's neighbours closer than ``radius`` (itself included), oriented along
    ``reference`` (or away from the part's centroid); where the neighbourhood is too small
    or degenerate, the reference (or that outward direction)."""
    n = len(points)
    m = dist < radius
    i, j = i[m], j[m]
    qd = points[j] - points[i]  # offsets relative to the query point: no cancellation
    # Per point: sum of its neighbours' offsets (j seen from i is -(i seen from j)) and of
    # their outer products (the same both ways).
    first = np.column_stack([np.bincount(i, qd[:, c], n) - np.bincount(j, qd[:, c], n)
                             for c in range(3)])
    # The 6 distinct entries of the outer products: xx, yy, zz, xy, xz, yz.
    S2 = np.column_stack([np.bincount(i, w, n) + np.bincount(j, w, n)
                          for w in (qd[:, 0] * qd[:, 0], qd[:, 1] * qd[:, 1],
                                    qd[:, 2] * qd[:, 2], qd[:, 0] * qd[:, 1],
                                    qd[:, 0] * qd[:, 2], qd[:, 1] * qd[:, 2])])
    cnt = 1.0 + np.bincount(i, minlength=n) + np.bincount(j, minlength=n)
    mean = first / cnt[:, None]
    M = S2 / cnt[:, None]
    C = np.empty((n, 3, 3))
    for (r, c), col in zip(((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)), range(6)):
        C[:, r, c] = C[:, c, r] = M[:, col] - mean[:, r] * mean[:, c]
    nrm = _smallest_eigenvectors(C)
    if reference is not None:
        toward = reference
    else:
        centre = np.zeros((ids.max() + 1, 3))
        np.add.at(centre, ids, points)
        centre /= np.bincount(ids)[:, None]
        toward = points - centre[ids]
    bad = ~np.isfinite(nrm).all(axis=1) | (cnt < 4)
    fallback = toward / np.maximum(np.linalg.norm(toward, axis=1, keepdims=True), 1e-300)
    nrm = np.where(bad[:, None], fallback, nrm)
    flip = np.einsum("ij,ij->i", nrm, toward) < 0
    return np.where(flip[:, None], -nrm, nrm)


# --- FPFH -----------------------------------------------------------------------------------

def _bins(x, lo, hi):
    return np.clip(((x - lo) * (FPFH_BINS / (hi - lo))).astype(np.int64), 0, FPFH_BINS - 1)


#: Pairs whose normals make angles with the joining line within this (in cosine) of each
#: other have no clear source: both orders count, half each. (Points with the same
#: neighbours have the same PCA normal up to rounding: without this, rounding would pick
#: the source.)
_TIE = 1e-9


def pair_features(ps, ns, pt, nt):
    """Rusu's (alpha, phi, theta) of point pairs (arrays (m, 3), unit normals), and weights.

    The source of each pair is the point whose normal makes the smaller angle with the
    line joining them. With ``a = n_s . d``, ``b = n_t . d``, ``c = n_s . n_t`` and
    ``g = (n_s x d) . n_t`` the Darboux-frame values are, in closed form,
    ``alpha = g / sqrt(1 - a^2)``, ``phi = a``, ``theta = atan2(a c - b, c sqrt(1 - a^2))``
    (and the same with the roles swapped). Ties (within ``_TIE``) count both ways at
    weight 1/2: the returned arrays then hold such a pair twice. Returns ``alpha, phi,
    theta, weight, pair`` (``pair``: the input row each value belongs to).
    """
    d = pt - ps
    d /= np.maximum(np.sqrt(np.einsum("ij,ij->i", d, d)), 1e-300)[:, None]
    a = np.einsum("ij,ij->i", ns, d)
    b = np.einsum("ij,ij->i", nt, d)
    c = np.einsum("ij,ij->i", ns, nt)
    g = np.einsum("ij,ij->i", np.cross(ns, d), nt)
    swap = np.abs(b) > np.abs(a) + _TIE
    tie = np.flatnonzero(np.abs(np.abs(b) - np.abs(a)) <= _TIE)

    def values(a_, b_, c_, g_, sign):
        # Source normal u with u . d = a_, target t with t . d = b_ (d from source to target).
        s = np.sqrt(np.maximum(1.0 - a_ * a_, 0.0))
        ok = s > 1e-12
        alpha = np.where(ok, g_ / np.where(ok, s, 1.0), 0.0)
        y = np.where(ok, sign * (a_ * c_ - b_), 0.0)
        y = np.where(np.abs(y) < _TIE, 0.0, y)  # theta = +-pi (opposite normals): +pi
        theta = np.arctan2(y, np.where(ok, c_ * s, 1.0))
        return alpha, a_, theta

    # Swapped: source n_t, target n_s, direction -d: a' = -b, b' = -a, c and g unchanged.
    au = np.where(swap, -b, a)
    bu = np.where(swap, -a, b)
    alpha, phi, theta = values(au, bu, c, g, 1.0)
    at, bt = -b[tie], -a[tie]
    alpha2, phi2, theta2 = values(at, bt, c[tie], g[tie], 1.0)
    weight = np.ones(len(a) + len(tie))
    weight[tie] = 0.5
    weight[len(a):] = 0.5
    return (np.concatenate([alpha, alpha2]), np.concatenate([phi, phi2]),
            np.concatenate([theta, theta2]), weight, np.concatenate([np.arange(len(a)), tie]))


def fpfh_from_pairs(points, normals, i, j, dist, radius):
    """(n, 33) FPFH of each point from its unit normals and its pairs (``point_pairs``)."""
    n = len(points)
    alpha, phi, theta, wt, row = pair_features(points[i], normals[i], points[j], normals[j])
    # Each pair counts in the SPFH of both its points (its values do not depend on which
    # one is the query point).
    owners = np.concatenate([i[row], j[row]]) * HIST_SIZE
    w2 = np.concatenate([wt, wt])
    spfh = np.zeros(n * HIST_SIZE)
    for off, x, lo, hi in ((0, alpha, -1.0, 1.0), (FPFH_BINS, phi, -1.0, 1.0),
                           (2 * FPFH_BINS, theta, -np.pi, np.pi)):
        bins = _bins(x, lo, hi)
        spfh += np.bincount(owners + off + np.concatenate([bins, bins]), w2, n * HIST_SIZE)
    spfh = spfh.reshape(n, HIST_SIZE)
    k = (np.bincount(i, minlength=n) + np.bincount(j, minlength=n)).astype(float)
    spfh /= np.maximum(k, 1.0)[:, None]
    omega = np.maximum(dist / radius, _OMEGA_MIN)
    rows, cols = np.concatenate([i, j]), np.concatenate([j, i])
    W = sp.coo_matrix((1.0 / np.concatenate([omega, omega]) / np.maximum(k, 1.0)[rows],
                       (rows, cols)), shape=(n, n))
    return normalize_blocks(spfh + W @ spfh)


def normalize_blocks(h):
    """Each block of 11 bins of each row divided by its sum (rows of zeros stay so)."""
    h = h.reshape(len(h), 3, FPFH_BINS)
    s = h.sum(axis=2, keepdims=True)
    return (h / np.where(s > 0, s, 1.0)).reshape(len(h), HIST_SIZE)
