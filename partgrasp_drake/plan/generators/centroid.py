"""``centroid``: the naive floor, one top-down grasp at the centre of the cloud's box.

The box is aligned with the cloud's horizontal principal axes; G sits
``centroid_depth`` below the cloud's top, closing across the box's narrower side,
fully open.
"""

from __future__ import annotations

import numpy as np

from ..candidates import GraspCandidate
from ..observation import ObservedCloud
from ...world.gripper import DEFAULT_GRIPPER, GripperModel
from ...world.transforms import look_at_rotation
from .common import BaselineConfig, horizontal_axes


def centroid_grasps(obs: ObservedCloud, config: BaselineConfig | None = None,
                    gripper: GripperModel = DEFAULT_GRIPPER) -> list[GraspCandidate]:
    """The naive floor: a top-down grasp at the centre of the cloud's bounding box."""
    config = config or BaselineConfig()
    p = obs.points
    # The box is aligned with the cloud's horizontal principal axes.
    mean, minor, major, u, v = horizontal_axes(p)
    centre = mean + major * (u.max() + u.min()) / 2 + minor * (v.max() + v.min()) / 2
    X = np.eye(4)
    X[:3, :3] = look_at_rotation([0, 0, -1], [minor[0], minor[1], 0.0])
    X[:3, 3] = [centre[0], centre[1], p[:, 2].max() - config.centroid_depth]
    return [GraspCandidate(X, gripper.stroke, -1, None, 0.0, method="centroid")]
