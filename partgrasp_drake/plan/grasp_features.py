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
``pad_friction``               the gripper's pad friction (``GripperModel.pad_friction``;
                               ``ASSUMED_PAD_FRICTION`` when it is not known): a tilted
                               contact holds only inside the friction cone
=============================  =========================================================
"""

from __future__ import annotations

import numpy as np

from .contacts import (contact_angle, contact_angle_at, coverage_of, in_region, near_indices,
                       pad_coverage)

#: Generators with their own one-hot column (others: all zero).
FEATURE_METHODS = ("part", "whole-object", "per-example", "antipodal", "centroid",
                   "top-down", "edge-pinch", "bar-pinch", "box")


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
        view_estimated=float(state.status.view_source == "estimated"),
        pad_friction=g.assumed_pad_friction())
    return out


#: The feature names, in the column order of ``grasp_features``' mapping.
FEATURE_NAMES = (("fit_cost", "has_fit_cost") + tuple(f"method={m}" for m in FEATURE_METHODS)
                 + ("lever_arm", "closing_tilt_deg", "approach_elevation_deg", "opening_frac",
                    "pad_coverage", "contact_angle_deg", "seen_between", "unseen_between",
                    "tip_height", "centred", "lowered", "unseen_ignored", "extent_x",
                    "extent_y", "extent_z", "view_estimated", "pad_friction"))


def grasp_features_batch(state, ks) -> np.ndarray:
    """(K, F) array: row i is ``grasp_features(state, ks[i])`` in ``FEATURE_NAMES`` order,
    the same numbers (``tests/test_grasp_features_batch.py``), for the ranker's stage.

    Why not the reference loop: it moves every object point into each grasp's frame
    three times (its counts, ``pad_coverage``, ``contact_angle``) and tests them with
    ``Box.contains``. Here only the points that may lie between the pads are moved, once
    per grasp (``contacts.near_indices``: the same rows, bit for bit), and feed every
    feature; what does not depend on the grasp is computed once.
    """
    c, t = state.config, state.target
    g, cc = c.gripper, c.contacts
    out = np.empty((len(ks), len(FEATURE_NAMES)))
    if not len(ks):
        return out
    obs, col = t.obs, _COLUMN
    unseen = np.asarray(t.unseen, float).reshape(-1, 3)
    lo, hi = obs.bounds
    table = c.table_z if c.table_z is not None else float(lo[2])
    tip_height = state.context.filter.tip_height
    # Columns every grasp shares.
    out[:, col["extent_x"]] = float(hi[0] - lo[0])
    out[:, col["extent_y"]] = float(hi[1] - lo[1])
    out[:, col["extent_z"]] = float(hi[2] - table)
    out[:, col["view_estimated"]] = float(state.status.view_source == "estimated")
    out[:, col["pad_friction"]] = g.assumed_pad_friction()
    methods = [col[f"method={m}"] for m in FEATURE_METHODS]
    for i, k in enumerate(ks):
        row = out[i]
        X = np.asarray(k.X_WG, float)
        R, t_G = X[:3, :3], X[:3, 3]
        half = g.closing_region(k.width).half_extents
        # The points that may lie between the pads, moved into G (``near_indices``: their
        # rows of ``(obs.points - t) @ R``, bit for bit), and those that do.
        near = near_indices(obs.points, R, t_G, _ORIGIN, half)
        p_G = (obs.points[near] - t_G) @ R
        inside = in_region(p_G, half)
        angle = contact_angle_at(obs, near[inside], p_G[inside, 0], R[:, 0], cc.band,
                                 cc.max_facing_deg, cc.min_facing_points)
        row[col["fit_cost"]] = np.nan if k.score is None else float(k.score)
        row[col["has_fit_cost"]] = float(k.score is not None)
        row[methods] = [float(k.method == m) for m in FEATURE_METHODS]
        row[col["lever_arm"]] = float(k.lever_arm)
        row[col["closing_tilt_deg"]] = float(np.degrees(np.arcsin(min(1.0, abs(X[2, 0])))))
        row[col["approach_elevation_deg"]] = float(np.degrees(np.arcsin(
            np.clip(-X[2, 2], -1.0, 1.0))))
        row[col["opening_frac"]] = float(k.width / g.stroke)
        row[col["pad_coverage"]] = coverage_of(p_G[inside, 2], half[2])
        row[col["contact_angle_deg"]] = np.nan if angle is None else float(angle)
        row[col["seen_between"]] = float(inside.sum()) / 100.0
        if len(unseen):
            u_G = (unseen[near_indices(unseen, R, t_G, _ORIGIN, half)] - t_G) @ R
            row[col["unseen_between"]] = float(in_region(u_G, half).sum()) / 100.0
        else:
            row[col["unseen_between"]] = 0.0
        row[col["tip_height"]] = tip_height(X, k.width) - table
        row[col["centred"]] = float(k.centred)
        row[col["lowered"]] = float(k.lowered)
        row[col["unseen_ignored"]] = float(k.unseen_ignored)
    return out


_COLUMN = {n: i for i, n in enumerate(FEATURE_NAMES)}
_ORIGIN = np.zeros(3)
