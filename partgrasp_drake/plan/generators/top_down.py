"""``top-down``: top-down grasps across the cloud's horizontal minor axis, along its major.

At several places along the major axis, each a little below the local top,
opened to the local width plus clearance: the planner's usual fallback. A place wider
than the opening is pinched at its top instead when its highest few centimetres fit (a
lid's knob, a rim): ``BaselineConfig.topdown_top_bands``.
"""

from __future__ import annotations

import numpy as np

from ..candidates import GraspCandidate
from ..matching import CENTROID_DISTANCE_UNIT
from ..observation import ObservedCloud
from ...world.gripper import DEFAULT_GRIPPER, GripperModel
from ...world.transforms import look_at_rotation
from .common import BaselineConfig, horizontal_axes


def topdown_grasps(obs: ObservedCloud, config: BaselineConfig | None = None,
                   gripper: GripperModel = DEFAULT_GRIPPER) -> list[GraspCandidate]:
    """Top-down grasps across the cloud's horizontal minor axis (see the module doc).

    At each of ``topdown_positions`` places along the major axis, the points
    within ``topdown_slice`` (at least ``topdown_min_points`` of them) give the local
    top (G ``centroid_depth`` below it) and the local extent across; slices wider than
    the opening are skipped. Ranked by the distance to the centroid (``centroid_weight``).
    """
    config = config or BaselineConfig()
    p = obs.points
    mean, minor, major, u, v = horizontal_axes(p)
    pad = 2 * config.antipodal_finger_clearance
    out = []
    for s in np.linspace(u.min(), u.max(), config.topdown_positions + 2)[1:-1]:
        near = np.abs(u - s) <= config.topdown_slice
        if near.sum() < config.topdown_min_points:
            continue
        lo, hi = v[near].min(), v[near].max()
        top = p[near, 2].max()
        z = top - config.centroid_depth
        if hi - lo + pad > gripper.stroke:
            pinch = _top_pinch(p, v, near, top, pad, config, gripper)
            if pinch is None:
                continue
            lo, hi, z = pinch
        centre = mean + major * s + minor * (lo + hi) / 2
        X = np.eye(4)
        X[:3, :3] = look_at_rotation([0, 0, -1], [minor[0], minor[1], 0.0])
        X[:3, 3] = [centre[0], centre[1], z]
        dc = float(np.linalg.norm(centre - obs.centroid[:2]))
        out.append(GraspCandidate(X, min(gripper.stroke, hi - lo + pad), -1, None,
                                  config.centroid_weight * dc / CENTROID_DISTANCE_UNIT,
                                  distance_to_centroid=dc, method="top-down"))
    out.sort(key=lambda c: c.rank_key)
    return out


#: Points this far (m) beyond a top pinch's span are beside it (under the fingers).
_BESIDE = 0.001


def _top_pinch(p, v, near, top, pad, config, gripper):
    """``(lo, hi, z)`` of a pinch at the top of a slice too wide for the opening: the
    first of ``topdown_top_bands`` whose points (within it of the top) fit the opening,
    with G as high as keeps the fingertips ``topdown_tip_clearance`` above the slice's
    highest point beside the pinch's span (where the fingers come down; at most
    ``centroid_depth`` below the top). None when none fits, or when that puts G above
    the top (a knob too low for the fingers)."""
    for band in config.topdown_top_bands:
        high = near & (p[:, 2] >= top - band)
        if high.sum() < config.topdown_min_points:
            continue
        lo, hi = v[high].min(), v[high].max()
        if hi - lo + pad > gripper.stroke:
            continue
        # What the fingers come down beside: the slice's points out of the pinch's span.
        beside = near & ((v < lo - _BESIDE) | (v > hi + _BESIDE))
        floor = p[beside, 2].max() if beside.any() else top - band
        z = max(top - config.centroid_depth, floor + gripper.tip_z + config.topdown_tip_clearance)
        return (lo, hi, z) if z <= top else None  # above its top: the pads would miss it
    return None
