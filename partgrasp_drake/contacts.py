"""Where the pads would touch, and whether those contacts can hold (pure numpy).

A parallel gripper holds by friction: a pad whose contact surface is tilted
from the closing direction by more than the friction cone's half-angle
(atan(mu): 27 deg at mu = 0.5) squeezes the object out instead of holding it.
This happens in piles: a top-down grasp on a lying bottle centred above its
axis touches the curved surface high up. ``contact_angle`` estimates, from the
observed points in the closing region nearest each pad and their normals, how
far the contact surfaces tilt; ``pad_coverage`` how much of the pads would touch.
"""

from __future__ import annotations

import numpy as np

from .gripper import DEFAULT_GRIPPER, GripperModel


def contact_angle(obs, X_WG, width: float, gripper: GripperModel = DEFAULT_GRIPPER,
                  band: float = 0.004) -> float | None:
    """The larger over the two pads of the median angle (degrees) between the closing
    direction and the surface normals of the observed points within ``band`` of the
    pad's first contact (the outermost points of the closing region on its side); None
    when the closing region holds too few points to say."""
    X_WG = np.asarray(X_WG, float)
    R, t = X_WG[:3, :3], X_WG[:3, 3]
    p_G = (obs.points - t) @ R
    idx = np.flatnonzero(gripper.closing_region(width).contains(p_G))
    if len(idx) < 6:
        return None
    x = p_G[idx, 0]
    worst = 0.0
    for near in (x <= x.min() + band, x >= x.max() - band):
        if near.sum() < 3:
            continue
        n_G = obs.normals_at(idx[near]) @ R
        angles = np.degrees(np.arccos(np.clip(np.abs(n_G[:, 0]), 0.0, 1.0)))
        worst = max(worst, float(np.median(angles)))
    return worst


def pad_coverage(obs, X_WG, width: float, gripper: GripperModel = DEFAULT_GRIPPER) -> float:
    """The fraction of the pads' length (along z of G) over which observed points lie
    between them: a grasp at the very edge of a surface touches with a sliver of each
    pad and is pushed off as the pads squeeze."""
    X_WG = np.asarray(X_WG, float)
    p_G = (obs.points - X_WG[:3, 3]) @ X_WG[:3, :3]
    region = gripper.closing_region(width)
    z = p_G[region.contains(p_G), 2]
    if len(z) < 2:
        return 0.0
    return float((z.max() - z.min()) / (2 * region.half_extents[2]))
