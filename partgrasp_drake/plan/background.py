"""What of an observed cloud is not the object: wide background planes (a wall, a floor, a
shelf board) and the table's own returns that depth noise lifts above the table margin.
``observation.observe`` drops both (``ObservationConfig``: ``max_plane_extent``,
``table_noise_points``)."""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

import partgrasp_drake.plan.kernels as K


def remove_large_planes(p, config, n_hypotheses: int = 256, seed: int = 0):
    """``p`` without the inliers of planes wider than ``config.max_plane_extent`` in both
    directions: the points left and how many were dropped. RANSAC, seeded: the same
    cloud, the same result."""
    rng = np.random.default_rng(seed)
    dropped = 0
    for _ in range(config.max_planes):
        if len(p) < 3 * config.min_points:
            break
        tri = p[rng.integers(0, len(p), (n_hypotheses, 3))]
        n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
        norm = np.linalg.norm(n, axis=1)
        ok = norm > 1e-9
        n, tri = n[ok] / norm[ok, None], tri[ok]
        if not len(n):
            break
        # Inlier counts of every hypothesis on a subsample, the best one on all points.
        sub = p[rng.choice(len(p), min(len(p), 2000), replace=False)]
        counts = K.plane_inlier_counts(np.ascontiguousarray(sub), np.ascontiguousarray(tri[:, 0]),
                                       np.ascontiguousarray(n), float(config.plane_tolerance))
        b = int(np.argmax(counts))
        inl = np.abs((p - tri[b, 0]) @ n[b]) <= config.plane_tolerance
        q = p[inl] - p[inl].mean(axis=0)
        if len(q) < config.min_points:
            break
        _, _, vt = np.linalg.svd(q[:: max(1, len(q) // 2000)], full_matrices=False)
        lo_q, hi_q = np.percentile(q @ vt[:2].T, [2, 98], axis=0)
        span = hi_q - lo_q
        if span.min() <= config.max_plane_extent:
            break  # the largest plane left is narrow enough to be (part of) an object
        p, dropped = p[~inl], dropped + int(inl.sum())
    return p, dropped


def table_noise(v, z_low: float, link: float, radius: float, max_points: int,
                z_cut: float | None = None, hug: float = 0.0) -> np.ndarray:
    """Which points of ``v`` (N, 3) are returns of the table (see
    ``ObservationConfig.low_band``): those below ``z_low`` in a group (linked within
    ``link``) of fewer than ``max_points`` none of which has a point at or above ``z_low``
    within ``radius``; and, with ``z_cut`` and ``hug`` > 0, those of any group whose median
    height is below ``z_cut + hug`` (the layer of a noisier camera's table returns)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    low = np.flatnonzero(v[:, 2] < z_low)
    drop = np.zeros(len(v), bool)
    if not len(low):
        return drop
    pairs = cKDTree(v[low]).query_pairs(link, output_type="ndarray")
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])),
                       shape=(len(low), len(low)))
    _, group = connected_components(graph, directed=False)
    high = np.flatnonzero(v[:, 2] >= z_low)
    near_high = np.zeros(len(low), bool)
    if len(high):
        near_high = cKDTree(v[high]).query_ball_point(v[low], radius,
                                                      return_length=True) > 0
    size = np.bincount(group)
    anchored = np.bincount(group, weights=near_high) > 0
    out = (size[group] < max_points) & ~anchored[group]
    if z_cut is not None and hug > 0:
        z = v[low, 2]
        for g in np.flatnonzero(size >= max_points):
            members = group == g
            if np.median(z[members]) < z_cut + hug:
                out |= members
    drop[low] = out
    return drop


__all__ = ["remove_large_planes", "table_noise"]
