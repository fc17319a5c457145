"""``antipodal``: pairs of observed points with opposing normals that fit between the fingers.

No learning: the classic normal-based sampling, for comparison with the part
dictionary. Each sample's partner is searched by a compiled kernel
(``kernels.antipodal_pairs``).
"""

from __future__ import annotations

import numpy as np

import partgrasp_drake.plan.kernels as K
from ..candidates import GraspCandidate
from ..matching import CENTROID_DISTANCE_UNIT
from ..observation import ObservedCloud
from ...world.gripper import DEFAULT_GRIPPER, GripperModel
from ...world.transforms import look_at_rotation
from .common import BaselineConfig, camera_heading, dedupe, horizontal_approaches


def antipodal_grasps(obs: ObservedCloud, config: BaselineConfig | None = None,
                     gripper: GripperModel = DEFAULT_GRIPPER) -> list[GraspCandidate]:
    """Normal-based antipodal sampling on the observed cloud.

    A grasp is a pair (p, q) of observed points with the segment between them
    along both (outward) normals within ``antipodal_max_angle_deg`` and short
    enough for the opening. Each pair gives two approaches perpendicular to the
    closing axis: the one closest to straight down, and the horizontal one from
    the camera's side. Ranked by antipodality, then by distance to the centroid.
    """
    config = config or BaselineConfig()
    rng = np.random.default_rng(config.seed)
    pts = obs.points
    nrm, _ = obs.local_frames()
    cos_max = np.cos(np.radians(config.antipodal_max_angle_deg))
    pad = 2 * config.antipodal_finger_clearance
    toward = camera_heading(obs)
    idx = rng.choice(len(pts), min(config.antipodal_samples, len(pts)), replace=False)
    js, c1s, c2s, dists = K.antipodal_pairs(np.ascontiguousarray(pts, float),
                                            np.ascontiguousarray(nrm, float), idx,
                                            gripper.stroke - pad, config.antipodal_min_span,
                                            cos_max)
    out = []
    for i, j, c1, c2, dist in zip(idx, js, c1s, c2s, dists):
        if j < 0:
            continue
        p, q = pts[i], pts[j]
        x_axis = (q - p) / dist
        width = min(gripper.stroke, float(dist) + pad)
        cost = float(1 - (c1 + c2) / 2)
        down = np.array([0.0, 0.0, -1.0])
        side = np.cross(x_axis, [0.0, 0.0, 1.0])
        if np.linalg.norm(side) >= config.min_approach_sin:
            side = side if np.dot(side, toward) >= 0 else -side
            approaches = (down - np.dot(down, x_axis) * x_axis, side)
        else:  # closing line (near) vertical: horizontal approaches only
            approaches = horizontal_approaches(x_axis, (p + q) / 2, obs.centroid, toward)
        for z in approaches:
            if np.linalg.norm(z) < config.min_approach_sin:
                continue  # approach (near) along the closing axis: not a grasp
            R = look_at_rotation(z, x_axis)
            X = np.eye(4)
            X[:3, :3], X[:3, 3] = R, (p + q) / 2
            off = obs.centroid - X[:3, 3]
            dc = float(np.linalg.norm(off - np.dot(off, R[:, 2]) * R[:, 2]))
            out.append(GraspCandidate(X, width, -1, cost,
                                      cost + config.centroid_weight * dc / CENTROID_DISTANCE_UNIT,
                                      distance_to_centroid=dc, method="antipodal"))
    out.sort(key=lambda c: c.rank_key)
    return dedupe(out, config)  # so the list offers real alternatives
