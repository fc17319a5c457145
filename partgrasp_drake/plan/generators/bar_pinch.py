"""``bar-pinch``: top-down pinches across narrow raised features, in several directions.

The ``top-down`` generator closes across the cloud's minor axis only, over the
whole chord; a loop handle beside a dish, a pan's handle, a rim or a post lying
flat is narrow along some other direction, with the body next to it. This
generator looks for such features on height profiles: for each of
``bar_yaws`` closing directions it cuts the cloud (seen points and the guessed
unseen space, ``obs.unseen``) into bands as deep as a finger, and takes each
band's height profile along the closing direction. Around each local top, the
run of bins standing higher than the fingertips would reach is the feature;
it is a candidate when it fits the stroke with ``bar_finger_clearance`` per
side, the finger's slot beside it on both sides is lower than the tips, and the
feature continues past the finger on both sides (a bar, not a corner); the narrowest
crossing at each place is kept. The profiles and their runs are compiled loops
(``plan.kernels``: ``spread_max``, ``bar_runs``); the collision filter checks every
candidate in 3-D afterwards.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

import partgrasp_drake.plan.kernels as K
from ..candidates import GraspCandidate
from ..matching import CENTROID_DISTANCE_UNIT
from ...world.gripper import DEFAULT_GRIPPER, GripperModel
from ..observation import ObservedCloud
from ...world.transforms import look_at_rotation
from ..unseen import unseen_points
from .common import BaselineConfig


def bar_pinch_grasps(obs: ObservedCloud, config: BaselineConfig | None = None,
                     gripper: GripperModel = DEFAULT_GRIPPER) -> list[GraspCandidate]:
    """Top-down pinches across narrow raised features (see the module doc), ranked by the
    distance to the centroid (``centroid_weight``); near-duplicates dropped."""
    cfg = config or BaselineConfig()
    pts = obs.points
    hidden = obs.unseen if obs.unseen is not None else unseen_points(obs)
    solid = np.concatenate([pts, hidden]) if len(hidden) else pts
    # Each point stands for the cell it was averaged over: spread it over half its
    # spacing, so that sampling holes in a surface are not slots for a finger.
    radius = np.concatenate([np.full(len(pts), _spacing(pts, obs.tree) / 2),
                             np.full(len(hidden), _spacing(hidden) / 2)])
    z = np.ascontiguousarray(solid[:, 2], float)
    table = obs.table_z if obs.table_z is not None else -np.inf
    # G sits centroid_depth below the feature's top, but keeps the tips clear of the table.
    g_min = table + cfg.bar_tip_clearance - gripper.tip_z
    clear = cfg.bar_finger_clearance
    slot = clear + gripper.pad_inset + gripper.finger_thickness_x  # finger beside the pad
    b = cfg.bar_bin
    n_slot = int(np.ceil(slot / b))
    pad = n_slot + int(np.ceil(radius.max() / b)) + 2  # empty columns on both sides
    mean = pts[:, :2].mean(axis=0)
    xy = solid[:, :2] - mean
    _, vecs = np.linalg.eigh((pts[:, :2] - mean).T @ (pts[:, :2] - mean))
    major = np.arctan2(vecs[1, 1], vecs[0, 1])
    m = cfg.bar_rows_per_finger
    row_w = gripper.finger_depth_y / m
    kr = np.rint(radius / row_w).astype(np.int64)
    kc = np.rint(radius / b).astype(np.int64)
    max_bins = int(np.floor((gripper.stroke - 2 * clear) / b + 1e-9))
    out = []
    for yaw in major + np.pi * np.arange(cfg.bar_yaws) / cfg.bar_yaws:
        d = np.array([np.cos(yaw), np.sin(yaw)])
        e = np.array([-d[1], d[0]])
        R = look_at_rotation([0, 0, -1], [d[0], d[1], 0.0])
        t, s = xy @ d, xy @ e
        t0 = t.min() - pad * b
        col = ((t - t0) / b).astype(np.int64)
        s0 = s.min() - 3 * row_w  # empty rows on both sides (beyond the spread)
        row = ((s - s0) / row_w).astype(np.int64)
        rows = np.full((int(row.max()) + 4, int(col.max()) + pad + 1), -np.inf)
        K.spread_max(rows, row, col, z, kr, kc)
        runs, g_z = K.bar_runs(rows, m, cfg.bar_peak_window, cfg.centroid_depth, g_min,
                               gripper.tip_z, cfg.bar_margin, n_slot,
                               int(np.ceil(cfg.bar_min_span / b)), max_bins)
        for (r, lo, hi), g in zip(runs, g_z):
            span = (hi - lo + 1) * b
            centre = mean + d * (t0 + (lo + hi + 1) * b / 2) + e * (s0 + (r + m / 2) * row_w)
            X = np.eye(4)
            X[:3, :3], X[:3, 3] = R, [centre[0], centre[1], g]
            dc = float(np.linalg.norm(centre - obs.centroid[:2]))
            out.append(GraspCandidate(X, span + 2 * clear, -1, None,
                                      cfg.centroid_weight * dc / CENTROID_DISTANCE_UNIT,
                                      distance_to_centroid=dc, method="bar-pinch"))
    # Across a bar, the crossing at right angles is the narrowest run at that place.
    out.sort(key=lambda k: k.width)
    kept = []
    for k in out:
        if all(np.linalg.norm(k.X_WG[:3, 3] - q.X_WG[:3, 3]) > cfg.dedupe_distance
               for q in kept):
            kept.append(k)
    kept.sort(key=lambda k: k.rank_key)
    return kept[:cfg.antipodal_n_best]


def _spacing(p, tree: cKDTree | None = None, n: int = 400) -> float:
    """The median distance from a point of ``p`` to its nearest neighbour (0: < 2 points);
    ``tree``: a KD-tree of ``p`` already built."""
    if len(p) < 2:
        return 0.0
    sample = p[np.linspace(0, len(p) - 1, min(n, len(p))).astype(int)]
    d, _ = (tree if tree is not None else cKDTree(p)).query(sample, k=2)
    return float(np.median(d[:, 1]))
