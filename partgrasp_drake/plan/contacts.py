"""Where the pads would touch, and whether those contacts can hold (pure numpy).

A parallel gripper holds by friction: a pad whose contact surface is tilted
from the closing direction by more than the friction cone's half-angle
(atan(mu): 27 deg at mu = 0.5) squeezes the object out instead of holding it.
This happens in piles: a top-down grasp on a lying bottle centred above its
axis touches the curved surface high up. ``contact_angle`` estimates, from the
observed points in the closing region nearest each pad (of those that face it)
and their normals, how far the contact surfaces tilt; ``pad_coverage`` how much
of the pads would touch; ``widest_section_drop`` how far to lower pads that would touch a body above its
widest section; ``centred_opening`` how to open and centre them on the body seen and
guessed between them; ``lever_arms`` gravity's lever arm about the closing line.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

import partgrasp_drake.plan.kernels.posed as KP
from ..world.gripper import DEFAULT_GRIPPER, GripperModel


def contact_angle(obs, X_WG, width: float, gripper: GripperModel = DEFAULT_GRIPPER,
                  band: float = 0.004, max_facing_deg: float = 75.0,
                  min_facing_points: int = 6) -> float | None:
    """The larger over the two pads of the median angle (degrees) between the closing
    direction and the surface normals of the observed points within ``band`` of the
    pad's first contact: the outermost points of the closing region on its side, among
    those facing the pads (normals within ``max_facing_deg`` of the closing direction).
    A side with none is not judged: a surface seen edge-on to the pads (a top face whose
    sides the camera did not see) is not where a pad presses. None when fewer than
    ``min_facing_points`` points in the closing region face the pads: it cannot say.
    The defaults are ``ContactConfig``'s."""
    X_WG = np.asarray(X_WG, float)
    R, t = X_WG[:3, :3], X_WG[:3, 3]
    p_G = (obs.points - t) @ R
    idx = np.flatnonzero(gripper.closing_region(width).contains(p_G))
    return contact_angle_at(obs, idx, p_G[idx, 0], R[:, 0], band, max_facing_deg,
                            min_facing_points)


def contact_angle_at(obs, idx, x_G, x_W, band: float, max_facing_deg: float,
                     min_facing_points: int) -> float | None:
    """``contact_angle`` from what a caller already has: the indices of the observed
    points in the closing region (``idx``), their x in G (``x_G``) and G's closing
    direction in W (``x_W``); the same numbers. Shared so that the ranker's features
    (``grasp_features_batch``) move the points into G once per grasp, not once per
    feature."""
    if len(idx) < min_facing_points:
        return None
    n_x = np.abs(obs.normals_at(idx) @ x_W)
    facing = n_x >= np.cos(np.radians(max_facing_deg))
    if facing.sum() < min_facing_points:
        return None
    x, angles = x_G[facing], np.degrees(np.arccos(np.clip(n_x[facing], 0.0, 1.0)))
    sides = [angles[near] for near in (x <= min(x.min(), 0.0) + band,
                                       x >= max(x.max(), 0.0) - band) if near.sum() >= 3]
    return max(float(np.median(a)) for a in sides) if sides else None


def pad_coverage(obs, X_WG, width: float, gripper: GripperModel = DEFAULT_GRIPPER) -> float:
    """The fraction of the pads' length (along z of G) over which observed points lie
    between them: a grasp at the very edge of a surface touches with a sliver of each
    pad and is pushed off as the pads squeeze."""
    X_WG = np.asarray(X_WG, float)
    p_G = (obs.points - X_WG[:3, 3]) @ X_WG[:3, :3]
    region = gripper.closing_region(width)
    return coverage_of(p_G[region.contains(p_G), 2], region.half_extents[2])


def coverage_of(z, half_length: float) -> float:
    """``pad_coverage`` from the heights ``z`` (along z of G) of the points between the
    pads and the pads' half length."""
    if len(z) < 2:
        return 0.0
    return float((z.max() - z.min()) / (2 * half_length))


def in_region(p_G, half) -> np.ndarray:
    """``Box.contains`` of a box centred on G (the closing region, half extents ``half``):
    the same comparisons, combined per axis; numpy's ``all(axis=1)`` over (N, 3) costs
    several times the comparisons themselves, and features test every point per grasp."""
    a = np.abs(p_G)
    return (a[:, 0] <= half[0]) & (a[:, 1] <= half[1]) & (a[:, 2] <= half[2])


def near_indices(points, R, t, center, half) -> np.ndarray:
    """Indices (ascending) of ``points`` (N, 3) among which are all those that lie in the
    box (``center``, ``half`` extents) of the frame (R, t) as numpy moves them,
    ``(points - t) @ R``; never exactly one (then a second is added).

    Why: the contact and refine quantities read only the points near the gripper but are
    defined on every point moved by numpy. numpy's BLAS computes a row the same way
    whatever the other rows (a single row takes another code path: hence never one), so
    a caller that moves ``points[idx]`` and applies its own test gets the numbers it got
    from all the points. The compiled pre-selection (``kernels.posed.posed_in_box``)
    rounds the move differently, so its box is grown by ``_NEAR_TOL``. Where BLAS does
    not keep rows independent (``subset_rows_exact``), every index is returned.
    """
    p = np.ascontiguousarray(points, float).reshape(-1, 3)
    if not subset_rows_exact():
        return np.arange(len(p))
    idx = KP.posed_in_box(p, np.ascontiguousarray(R, float), np.ascontiguousarray(t, float),
                          np.asarray(center, float), np.asarray(half, float), _NEAR_TOL)
    if len(idx) == 1 and len(p) > 1:
        idx = np.sort(np.append(idx, 1 if idx[0] == 0 else 0))
    return idx


#: How far (m) ``near_indices``' box is grown: far more than the compiled move's rounding.
_NEAR_TOL = 1e-9


@lru_cache(maxsize=1)
def subset_rows_exact() -> bool:
    """Whether numpy moves a subset of two rows or more exactly as it moves them among
    all the points ((N, 3) @ (3, 3) and (N, 3) @ (3,)), checked once per process on
    random points: true of OpenBLAS (each entry one chain of fused multiply-adds)."""
    rng = np.random.default_rng(0)
    for n in (2, 3, 5, 8, 17, 64, 257, 1500, 4000):
        P = rng.normal(0.4, 0.2, (max(n, 4001), 3))
        X = np.eye(4)
        X[:3, :3] = np.linalg.qr(rng.normal(size=(3, 3)))[0]
        X[:3, 3] = rng.normal(0.0, 0.1, 3)
        R, t = X[:3, :3], X[:3, 3]
        idx = np.sort(rng.choice(len(P), n, replace=False))
        u = np.ascontiguousarray(R[:, 0])
        if not (np.array_equal(((P - t) @ R)[idx], (P[idx] - t) @ R)
                and np.array_equal(((P - t) @ R[:, 0])[idx], (P[idx] - t) @ R[:, 0])
                and np.array_equal(((P - t) @ u)[idx], (P[idx] - t) @ u)):
            return False
    return True


def widest_section_drop(points, X_WG, width: float, gripper: GripperModel = DEFAULT_GRIPPER,
                        max_drop: float = 0.025, min_gain: float = 0.006,
                        slice_height: float = 0.004,
                        max_closing_tilt_deg: float = 30.0,
                        edge_margin: float = 0.005) -> float:
    """How far (m) to lower the grasp (straight down in W) for its pads to reach the widest
    section, along its closing line, of the points between its fingers; 0.0 when they
    already do, or nothing below them is more than ``min_gain`` wider than what they
    touch, or the closing line is tilted more than ``max_closing_tilt_deg`` from level.
    "Below" starts ``edge_margin`` above the pads' bottom edge: a section touched by that
    edge alone is held by it alone (a lying hexagonal tin, its corners at the pads' edge,
    was pressed out from between them), so the widest section is brought that far inside.

    Why: pads that touch a body above its widest section touch where it slopes inward;
    squeezed, it is pressed down and out between the fingertips (low convex blobs at pad
    friction 0.5 dropped this way, gripped 1-3 cm above their widest section; seen on the
    test set, so that is no evidence for the margins: docs/heuristics.md). ``points``
    (N, 3) in W: the seen surface and the guess behind it.
    """
    X_WG = np.asarray(X_WG, float)
    R, t = X_WG[:3, :3], X_WG[:3, 3]
    x = R[:, 0]
    if abs(x[2]) > np.sin(np.radians(max_closing_tilt_deg)):
        return 0.0
    u = np.array([x[0], x[1], 0.0]) / np.hypot(x[0], x[1])
    v = np.array([-u[1], u[0], 0.0])
    hv = 0.5 * (abs(R[:, 2] @ v) * gripper.pad_length_z + abs(R[:, 1] @ v) * gripper.pad_width_y)
    hz = 0.5 * (abs(R[2, 2]) * gripper.pad_length_z + abs(R[2, 1]) * gripper.pad_width_y)
    # Only the points that may lie in the box kept below are moved (``near_indices``:
    # the box in the frame (u, v, z of W) at G).
    p = np.asarray(points, float).reshape(-1, 3)
    idx = near_indices(p, np.column_stack([u, v, (0.0, 0.0, 1.0)]), t,
                       (0.0, 0.0, -max_drop / 2), (width / 2, hv, hz + max_drop / 2))
    d = p[idx] - t
    du, dv, dz = d @ u, d @ v, d[:, 2]
    keep = (np.abs(dv) <= hv) & (np.abs(du) <= width / 2) & (dz <= hz) & \
        (dz >= -hz - max_drop)
    du, dz = du[keep], dz[keep]
    if len(du) < 3:
        return 0.0
    # Width per slice: from the pads' top down to max_drop below their bottom.
    k = np.floor((hz - dz) / slice_height).astype(np.int64)
    n = int(k.max()) + 1
    hi = np.full(n, -np.inf)
    lo = np.full(n, np.inf)
    np.maximum.at(hi, k, du)
    np.minimum.at(lo, k, du)
    w = np.where(np.isfinite(hi), hi - lo, -np.inf)
    z_top = hz - slice_height * np.arange(n)            # each slice's top, relative to G
    # Slices wholly within the pads' span, ``edge_margin`` clear of its bottom edge: a
    # widest section right at the edge is touched by the edge alone (a tilt drops it).
    on_pad = z_top - slice_height >= -hz + edge_margin - 1e-9
    if not on_pad.any():
        return 0.0
    # (Nothing there: the pads would touch with their bottom edge alone, if at all.)
    touched = w[on_pad].max() if np.isfinite(w[on_pad]).any() else 0.0
    below = ~on_pad & np.isfinite(w)
    if not below.any():
        return 0.0
    j = np.flatnonzero(below)[np.argmax(w[below])]
    if w[j] < touched + min_gain:
        return 0.0
    # Lower until the widest slice's middle is one slice and edge_margin above the pads'
    # bottom edge (heights relative to G: lowering G by d raises the slice by d).
    z_mid = z_top[j] - slice_height / 2
    return float(min(max_drop, slice_height + edge_margin - (z_mid + hz)))


def lowered_pose(X_WG, width: float, body, passes, tip_height: float, table_z,
                 tip_clearance: float, max_drop: float,
                 gripper: GripperModel = DEFAULT_GRIPPER):
    """``(X_WG lowered, drop)``: the grasp moved straight down toward the widest section
    under its pads (``widest_section_drop`` of ``body``), the whole way or else half of
    it, as far as the fingertips' clearance above ``table_z`` allows (``tip_height``: the
    gripper's lowest point now) and ``passes(X)`` (the filter) accepts; None: not lowered
    (less than 2 mm to go, or no lowered pose passes)."""
    limit = None if table_z is None else tip_height - table_z - tip_clearance - 1e-4
    if limit is not None and limit < 0.002:
        return None  # too near the table to lower by 2 mm, whatever the widest section
    drop = widest_section_drop(body, X_WG, width, gripper, max_drop=max_drop)
    if limit is not None:
        drop = min(drop, limit)
    for d in (drop, drop / 2):
        if d < 0.002:
            break
        X = np.array(X_WG, float)
        X[2, 3] -= d
        if passes(X):
            return X, float(d)
    return None


def centred_opening(points, X_WG, width: float, gripper: GripperModel = DEFAULT_GRIPPER,
                    clearance: float = 0.01, max_shift: float = 0.01,
                    min_points: int = 3) -> tuple[float, float] | None:
    """``(shift, opening)``: move the grasp by ``shift`` (m) along its closing line x of G
    and open it to ``opening`` so the fingers pass ``clearance`` clear of both ends of
    the body between them; None when nothing would change by 1 mm or more.

    Why: a grasp is placed on what the camera saw, but the body between the fingers
    is often wider behind than in front (a hexagonal tin's far corner, a jug's hidden
    side): a finger opened for the seen surface alone hits it on the way in and pushes
    the object off. ``points`` (N, 3) in W are the seen surface and the guess behind it
    (``unseen.unseen_points``); those within the fingers' depth (y of G) and length (z
    of G), up to the stroke either side, count. The shift is at most ``max_shift`` (the
    guess behind is coarse) and the opening at most the stroke.
    """
    return centred_openings(points, X_WG, width, gripper, clearance, (max_shift,),
                            min_points)[0]


def centred_openings(points, X_WG, width: float, gripper: GripperModel, clearance: float,
                     max_shifts, min_points: int = 3) -> list:
    """``centred_opening`` for each of ``max_shifts``, the body between the fingers found
    once: the refine stage asks again with no shift when the shifted grasp collides."""
    span = _span_between(points, X_WG, gripper, min_points)
    if span is None:
        return [None] * len(max_shifts)
    out = []
    for max_shift in max_shifts:
        shift, needed = _centred(span, clearance, max_shift)
        opening = float(min(gripper.stroke, max(width, needed)))
        out.append(None if abs(shift) < 1e-3 and opening < width + 1e-3 else (shift, opening))
    return out


def fits_between(points, X_WG, gripper: GripperModel = DEFAULT_GRIPPER,
                 clearance: float = 0.01, max_shift: float = 0.01,
                 min_points: int = 3) -> bool:
    """Whether the fingers, moved by at most ``max_shift`` along the closing line and
    opened up to the stroke, can pass ``clearance`` clear of both ends of the body
    ``points`` between them (counted as in ``centred_opening``); True when too few points
    lie there to say. A body seen reaching the stroke's ends (a 14 cm lip or lamp shade
    seen from one side) is at least as wide as the hand opens."""
    span = _span_between(points, X_WG, gripper, min_points)
    return span is None or _centred(span, clearance, max_shift)[1] <= gripper.stroke + 2e-9


def _centred(span, clearance, max_shift) -> tuple[float, float]:
    """``(shift, opening)``: the shift along x (at most ``max_shift``) toward the middle
    of ``span`` = (lo, hi) and the opening that clears both its ends by ``clearance``."""
    lo, hi = span
    shift = float(np.clip((lo + hi) / 2, -max_shift, max_shift))
    return shift, 2 * (max(hi - shift, shift - lo) + clearance)


def _span_between(points, X_WG, gripper, min_points):
    """``(lo, hi)``: the extent along x of G of ``points`` within the fingers' depth (y)
    and length (z), up to the stroke either side; None with fewer than ``min_points``.
    Only the points that may lie there are moved into G (``near_indices``)."""
    X_WG = np.asarray(X_WG, float)
    p = np.asarray(points, float).reshape(-1, 3)
    half = gripper.stroke / 2
    base, tip, depth = gripper.finger_base_z, gripper.tip_z, gripper.finger_depth_y / 2
    idx = near_indices(p, X_WG[:3, :3], X_WG[:3, 3], (0.0, 0.0, (base + tip) / 2),
                       (half, depth, (tip - base) / 2))
    p_G = (p[idx] - X_WG[:3, 3]) @ X_WG[:3, :3]
    keep = (np.abs(p_G[:, 1]) <= depth) & (p_G[:, 2] >= base) & (p_G[:, 2] <= tip) & \
        (np.abs(p_G[:, 0]) <= half)
    if keep.sum() < min_points:
        return None
    return float(p_G[keep, 0].min()), float(p_G[keep, 0].max())


def lever_arm(X_WG, com) -> float:
    """Gravity's lever arm (m) about the closing line x of G through G, for a centre of
    mass at ``com``: |((com - p_WG) x z_W) . x_G|."""
    return float(lever_arms(np.asarray(X_WG, float)[None], com)[0])


def lever_arms(X_WGs, com) -> np.ndarray:
    """``lever_arm`` of each pose of X_WGs (K, 4, 4): (r x z_W) . x_G = r_y x_x - r_x x_y."""
    X = np.asarray(X_WGs, float).reshape(-1, 4, 4)
    r = np.asarray(com, float) - X[:, :3, 3]
    return np.abs(r[:, 1] * X[:, 0, 0] - r[:, 0] * X[:, 1, 0])
