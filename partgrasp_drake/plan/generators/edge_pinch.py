"""``edge-pinch``: thin horizontal parts (handles, rims, flat lips) pinched from the side.

The closing line is vertical: gravity then has no lever arm about it, which is
what pads at low friction need on a long handle. The columns under the sampled
points are measured by a compiled kernel (``kernels.column_extents``).
"""

from __future__ import annotations

import numpy as np

import partgrasp_drake.plan.kernels as K
from ..candidates import GraspCandidate
from ..matching import CENTROID_DISTANCE_UNIT
from ..observation import ObservedCloud
from ..unseen import unseen_points
from ...world.gripper import DEFAULT_GRIPPER, GripperModel
from ...world.transforms import look_at_rotation
from .common import BaselineConfig, camera_heading, dedupe, horizontal_approaches

#: Where the lower finger of an edge pinch goes, in units of (edge_radius, edge_radius,
#: edge_finger_clearance) from the column's foot: a 3 x 3 x 2 grid.
BELOW_OFFSETS = np.array([[a, b, -c] for a in (-1, 0, 1) for b in (-1, 0, 1) for c in (0.5, 1.0)])


def edge_pinch_grasps(obs: ObservedCloud, config: BaselineConfig | None = None,
                      gripper: GripperModel = DEFAULT_GRIPPER) -> list[GraspCandidate]:
    """Side pinches of thin horizontal parts, closing vertically (see the module doc).

    A part's column at an observed point is what lies within ``edge_radius`` of
    it horizontally: the observed points and the guessed unseen space behind them
    (``obs.unseen``, else ``unseen_points``). A point at the top of a thin column
    (``edge_max_thickness``) that stands clear of the table (``edge_min_bottom_gap``)
    is the top of a thin part, a handle or a lip whose camera-facing side shows
    its thickness; a lid or a body's wall is not thin (the space under a lid is
    unseen, a wall runs down to the table). The gripper closes on the column's
    middle along the vertical, opened to its thickness plus clearance,
    approaching horizontally (``common.horizontal_approaches``). Ranked by the
    distance to the centroid (``centroid_weight``); near-duplicates dropped.
    """
    config = config or BaselineConfig()
    rng = np.random.default_rng(config.seed)
    pts = obs.points
    hidden = obs.unseen if obs.unseen is not None else unseen_points(obs)
    solid = np.concatenate([pts, hidden]) if len(hidden) else pts
    table = obs.table_z if obs.table_z is not None else -np.inf
    pad = 2 * config.edge_finger_clearance
    toward = camera_heading(obs)
    x_axis = np.array([0.0, 0.0, 1.0])
    idx = rng.choice(len(pts), min(config.edge_samples, len(pts)), replace=False)
    tops, bottoms = K.column_extents(np.ascontiguousarray(solid, float),
                                     np.ascontiguousarray(pts[idx], float), config.edge_radius)
    out = []
    for i, top, bottom in zip(idx, tops, bottoms):
        p = pts[i]
        if (p[2] < top - config.edge_radius or top - bottom > config.edge_max_thickness
                or bottom - table < config.edge_min_bottom_gap):
            continue
        width = min(gripper.stroke, top - bottom + pad)
        below = p + BELOW_OFFSETS * [config.edge_radius, config.edge_radius,
                                     config.edge_finger_clearance]
        below[:, 2] += bottom - p[2]
        if obs.occluded(below).mean() > config.edge_max_hidden_below:
            continue
        centre = np.array([p[0], p[1], (top + bottom) / 2])
        dc = float(np.linalg.norm((obs.centroid - centre)[:2]))
        for zdir in horizontal_approaches(x_axis, centre, obs.centroid, toward):
            X = np.eye(4)
            X[:3, :3], X[:3, 3] = look_at_rotation(zdir, x_axis), centre
            out.append(GraspCandidate(X, width, -1, None,
                                      config.centroid_weight * dc / CENTROID_DISTANCE_UNIT,
                                      distance_to_centroid=dc, method="edge-pinch"))
    out.sort(key=lambda c: c.rank_key)
    return dedupe(out, config)
