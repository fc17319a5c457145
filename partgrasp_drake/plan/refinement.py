"""Refining a template's pose on the observed cloud: truncated symmetric ICP (Kabsch steps)."""

from __future__ import annotations

import numpy as np

import partgrasp_drake.plan.kernels as K
from .observation import ObservedCloud
from .scoring import _observation_args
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
    Only observed points that can come near the ROI during refinement are seen:
    those within the ROI's reach (grown by ``icp_reach_margin``) of its centre.
    Compiled (``_plan_kernels.refine_icp``; tests/plan_reference.py keeps the numpy code).
    """
    T = float(config.T)
    c, he = np.asarray(pt.roi.center, float), np.asarray(pt.roi.half_extents, float) + T
    reach = float(np.linalg.norm(he) + config.icp_reach_margin)
    _, views, grid, _ = _observation_args(obs, T)
    return K.refine_icp(np.ascontiguousarray(R, float), np.ascontiguousarray(t, float),
                        c, he, reach, *pt.point_grid(T).args(), pt.icp_points, pt.icp_normals,
                        views, *grid, T, int(config.icp_iterations), float(config.icp_tolerance))
