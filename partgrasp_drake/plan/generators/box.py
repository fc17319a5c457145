"""``box``: top-down grasps across the cloud's box, wide open, at several heights and axes.

The naive top-down grasp (``centroid``) holds more objects than any hand-made rule
suggests: it opens fully, so no finger lands on the object, and closes on whatever is
there. This generator proposes that grasp's relatives so that a grasp-success model can
choose among them: closing across the minor and across the major horizontal axis; at the
box's centre and a quarter of the way to each end along the other axis (on long objects);
G a little below the local top, at mid-height and with the pads low on the body (the
fingertips ``box_tip_clearance`` above the cloud's lowest point); opened to the stroke,
and at the centre also to the local width plus clearance (where a wide finger would
touch a neighbouring part). No fit cost (``score`` None); ranked by the distance to the
centroid, as ``top-down`` is.
"""

from __future__ import annotations

import numpy as np

from ..candidates import GraspCandidate
from ..matching import CENTROID_DISTANCE_UNIT
from ..observation import ObservedCloud
from ...world.gripper import DEFAULT_GRIPPER, GripperModel
from ...world.transforms import look_at_rotation
from .common import BaselineConfig, horizontal_axes

#: G's depths below the local top are kept this far apart (closer ones are one grasp).
_MIN_DEPTH_STEP = 0.008


def box_depths(height: float, config: BaselineConfig, gripper: GripperModel) -> list[float]:
    """G's depths below the local top for a body ``height`` tall: near the top
    (``centroid_depth``), at mid-height and with the fingertips ``box_tip_clearance`` above
    the bottom, those that keep the tips above the bottom and are distinct."""
    deepest = height - gripper.tip_z - config.box_tip_clearance
    out = []
    for d in (config.centroid_depth, height / 2, deepest):
        d = min(d, deepest)
        if d >= 0 and all(abs(d - e) >= _MIN_DEPTH_STEP for e in out):
            out.append(d)
    return out or [max(0.0, min(config.centroid_depth, height / 2))]


def box_grasps(obs: ObservedCloud, config: BaselineConfig | None = None,
               gripper: GripperModel = DEFAULT_GRIPPER) -> list[GraspCandidate]:
    """Top-down grasps across the cloud's box (see the module doc), best ranked first."""
    config = config or BaselineConfig()
    p = obs.points
    if len(p) < config.topdown_min_points:
        return []
    mean, minor, major, u, v = horizontal_axes(p)
    bottom = float(p[:, 2].min())
    half_slice = max(config.topdown_slice, gripper.finger_depth_y / 2)
    clearance = 2 * config.box_finger_clearance
    out = []
    # (closing axis, axis along which the fingers stand, coordinates across, along)
    for close, along, c_across, c_along in ((minor, major, v, u), (major, minor, u, v)):
        lo_a, hi_a = float(c_along.min()), float(c_along.max())
        mid = (lo_a + hi_a) / 2
        places = [mid]
        if hi_a - lo_a > config.box_long:
            q = (hi_a - lo_a) / 4
            places += [mid - q, mid + q]
        R = look_at_rotation([0, 0, -1], [close[0], close[1], 0.0])
        for s in places:
            near = np.abs(c_along - s) <= half_slice
            if near.sum() < config.topdown_min_points:
                continue
            lo, hi = float(c_across[near].min()), float(c_across[near].max())
            if hi - lo + clearance > gripper.stroke:
                continue
            centre = mean + along * s + close * (lo + hi) / 2
            top = float(p[near, 2].max())
            widths = [gripper.stroke]
            if s == mid and gripper.stroke - (hi - lo + clearance) > config.box_width_step:
                widths.append(hi - lo + clearance)
            dc = float(np.linalg.norm(centre - obs.centroid[:2]))
            for d in box_depths(top - bottom, config, gripper):
                for w in widths:
                    X = np.eye(4)
                    X[:3, :3] = R
                    X[:3, 3] = [centre[0], centre[1], top - d]
                    out.append(GraspCandidate(
                        X, float(w), -1, None,
                        config.centroid_weight * dc / CENTROID_DISTANCE_UNIT,
                        distance_to_centroid=dc, method="box"))
    out.sort(key=lambda c: c.rank_key)
    return out
