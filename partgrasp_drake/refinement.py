"""Refining a template's pose on the observed cloud: truncated symmetric ICP (Kabsch steps)."""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from .observation import ObservedCloud
from .scoring import visible
from .templates import PreparedTemplate


def kabsch(A, B):
    """R, t minimizing sum |R a + t - b|^2."""
    ca, cb = A.mean(axis=0), B.mean(axis=0)
    U, _, Vt = np.linalg.svd((A - ca).T @ (B - cb))
    D = np.diag([1.0, 1.0, np.sign(np.linalg.det(Vt.T @ U.T))])
    R = Vt.T @ D @ U.T
    return R, cb - R @ ca


def refine_icp(pt: PreparedTemplate, obs: ObservedCloud, R, t, config):
    """Truncated symmetric point-to-point ICP from (R, t), on the ICP subsample of the template.

    Correspondences closer than T both ways (observed points in the ROI to the
    template; visible template points to the cloud). Stops after
    ``config.icp_iterations`` or when a step moves less than ``icp_tolerance``.
    """
    T = config.T
    c, he = np.asarray(pt.roi.center), np.asarray(pt.roi.half_extents) + T
    # Only observed points that can come near the ROI during refinement matter.
    near = obs.tree.query_ball_point(R @ c + t, np.linalg.norm(he) + config.icp_reach_margin)
    O = obs.points[near]
    if len(O) < 6:
        return R, t
    o_tree = cKDTree(O)
    P, N = pt.icp_points, pt.icp_normals
    for _ in range(config.icp_iterations):
        p_G = (O - t) @ R
        o_idx = np.flatnonzero(np.all(np.abs(p_G - c) <= he, axis=1))
        d1, j1 = pt.tree.query(p_G[o_idx], k=1, distance_upper_bound=T)
        ok1 = np.isfinite(d1)
        p_W = P @ R.T + t
        vis = np.flatnonzero(visible(N @ R.T, p_W, obs.view_points))
        d2, j2 = o_tree.query(p_W[vis], k=1, distance_upper_bound=T)
        ok2 = np.isfinite(d2)
        A = np.vstack([pt.template.points[j1[ok1]], P[vis[ok2]]])  # template points, in G
        B = np.vstack([O[o_idx[ok1]], O[j2[ok2]]])                 # their matches, in W
        if len(A) < 6:
            break
        R_new, t_new = kabsch(A, B)
        done = (np.linalg.norm(t_new - t) < config.icp_tolerance
                and np.abs(R_new - R).max() < config.icp_tolerance)
        R, t = R_new, t_new
        if done:
            break
    return R, t
