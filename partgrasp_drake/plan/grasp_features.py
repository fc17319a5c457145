"""What a grasp-success model reads of a candidate: ``grasp_features(state, k)``.

Features are in the gripper's own terms (its stroke, its pads, its fingers' reach), so
that a model learned with one gripper ranks another's grasps sensibly, and they are what
the planner's rules read today or what its records already say:

=============================  =========================================================
``fit_cost``                   the fit cost (``score``); NaN for generators without one
``has_fit_cost``               1 when it has one
``method=<m>``                 one-hot generator (``FEATURE_METHODS``)
``lever_arm``                  gravity's lever arm about the closing line (m)
``closing_tilt_deg``           the closing line's tilt from level
``approach_elevation_deg``     the approach direction's angle below the horizontal
``opening_frac``               the commanded opening over the stroke
``pad_coverage``               ``contacts.pad_coverage``: pad length with points between
``contact_angle_deg``          ``contacts.contact_angle``; NaN when it cannot say
``seen_between``               observed points between the pads (per 100)
``unseen_between``             guessed unseen points between the pads (per 100)
``tip_height``                 the fingertips' height over the table (m)
``centred``, ``lowered``       how far the refine stage moved it (m)
``unseen_ignored``             accepted only without the unseen guess
``extent_x/y/z``               the observed object's box (m), its height from the table
``view_estimated``             1 when the camera position was guessed (blind)
=============================  =========================================================
"""

from __future__ import annotations

import numpy as np

from .contacts import contact_angle, pad_coverage

#: Generators with their own one-hot column (others: all zero).
FEATURE_METHODS = ("part", "whole-object", "per-example", "antipodal", "centroid",
                   "top-down", "edge-pinch", "bar-pinch")


def grasp_features(state, k) -> dict:
    """The features of candidate ``k`` planned in ``state`` (a ``PlanState`` with its
    target): a mapping name -> float (see the module doc)."""
    c, t = state.config, state.target
    X = np.asarray(k.X_WG, float)
    g = c.gripper
    region = g.closing_region(k.width)
    p_G = (t.obs.points - X[:3, 3]) @ X[:3, :3]
    u_G = (np.asarray(t.unseen, float).reshape(-1, 3) - X[:3, 3]) @ X[:3, :3]
    angle = contact_angle(t.obs, X, k.width, g, c.contacts.band, c.contacts.max_facing_deg,
                          c.contacts.min_facing_points)
    tips = state.context.filter.tip_height(X, k.width)
    lo, hi = t.obs.bounds
    table = c.table_z if c.table_z is not None else float(lo[2])
    out = {"fit_cost": np.nan if k.score is None else float(k.score),
           "has_fit_cost": float(k.score is not None)}
    out.update({f"method={m}": float(k.method == m) for m in FEATURE_METHODS})
    out.update(
        lever_arm=float(k.lever_arm),
        closing_tilt_deg=float(np.degrees(np.arcsin(min(1.0, abs(X[2, 0]))))),
        approach_elevation_deg=float(np.degrees(np.arcsin(np.clip(-X[2, 2], -1.0, 1.0)))),
        opening_frac=float(k.width / g.stroke),
        pad_coverage=float(pad_coverage(t.obs, X, k.width, g)),
        contact_angle_deg=np.nan if angle is None else float(angle),
        seen_between=float(region.contains(p_G).sum()) / 100.0,
        unseen_between=float(region.contains(u_G).sum()) / 100.0 if len(u_G) else 0.0,
        tip_height=tips - table,
        centred=float(k.centred), lowered=float(k.lowered),
        unseen_ignored=float(k.unseen_ignored),
        extent_x=float(hi[0] - lo[0]), extent_y=float(hi[1] - lo[1]),
        extent_z=float(hi[2] - table),
        view_estimated=float(state.status.view_source == "estimated"))
    return out


#: The feature names, in the column order of ``grasp_features``' mapping.
FEATURE_NAMES = (("fit_cost", "has_fit_cost") + tuple(f"method={m}" for m in FEATURE_METHODS)
                 + ("lever_arm", "closing_tilt_deg", "approach_elevation_deg", "opening_frac",
                    "pad_coverage", "contact_angle_deg", "seen_between", "unseen_between",
                    "tip_height", "centred", "lowered", "unseen_ignored", "extent_x",
                    "extent_y", "extent_z", "view_estimated"))
