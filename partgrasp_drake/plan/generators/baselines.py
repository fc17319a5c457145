"""Geometric grasp generators that learn nothing, for comparison with the part dictionary.

Both turn an ``ObservedCloud`` into ranked ``GraspCandidate``s and share the
filter and the executor with the part planner:

- ``antipodal``: pairs of observed points with opposing normals that fit
  between the fingers.
- ``centroid``: the naive floor: one top-down grasp at the centre of the
  cloud's horizontal bounding box, a little below its top, closing across the
  box's narrower side, fully open.
- ``top-down``: top-down grasps across the cloud's horizontal minor axis at
  several places along its major axis, each a little below the local top,
  opened to the local width plus clearance (the planner's fallback).
- ``bar-pinch`` (``bar_pinch``): top-down pinches across narrow raised features
  (handles beside a body, rims, bars) in several directions, on height profiles.
- ``edge-pinch``: thin horizontal parts (handles, rims, flat lips) pinched from
  the side with a vertical closing line: gravity then has no lever arm about the
  closing line, which is what pads at low friction need on a long handle.

The template baselines (``per-example``, ``whole-object``) are the matcher
with other templates (``templates``); ``generators`` maps method names to all.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

import partgrasp_drake.plan.kernels as K
from ..candidates import GraspCandidate
from ...world.gripper import DEFAULT_GRIPPER, GripperModel
from ..observation import ObservedCloud
from ...world.transforms import look_at_rotation
from ..unseen import unseen_points


@dataclass
class BaselineConfig:
    """Parameters of the geometric generators (lengths in metres)."""

    #: Antipodal: observed points tried as the first contact ...
    antipodal_samples: int = 400
    #: ... paired with points whose normal and the closing line make at most this angle ...
    antipodal_max_angle_deg: float = 25.0
    #: ... at least this far away (no pair within one surface patch) ...
    antipodal_min_span: float = 0.01
    #: ... opening this much wider than the pair, per side, within the stroke.
    antipodal_finger_clearance: float = 0.02
    #: Distinct antipodal grasps kept (nearer than ``dedupe_distance`` with an approach within
    #: ``dedupe_cos`` of a kept one counts as the same grasp).
    antipodal_n_best: int = 30
    dedupe_distance: float = 0.01
    dedupe_cos: float = 0.9
    #: An approach this close to the closing axis (|sin| below it) is not tried.
    min_approach_sin: float = 0.2
    #: Centroid: G this far below the cloud's top.
    centroid_depth: float = 0.02
    #: Ranking: added cost per 10 cm between G and the observed centroid.
    centroid_weight: float = 0.05
    #: Top-down: places along the major axis (evenly spread over its extent) ...
    topdown_positions: int = 7
    #: ... each taking the points within this half-length along the major axis.
    topdown_slice: float = 0.015
    #: Edge pinch: observed points tried ...
    edge_samples: int = 200
    #: ... each with the observed and unseen points within this horizontal radius as its
    #: column; a
    #: column at most ``edge_max_thickness`` tall whose lowest point stands at least
    #: ``edge_min_bottom_gap`` above the table is a thin part with room for a finger below.
    edge_radius: float = 0.01
    edge_max_thickness: float = 0.045
    edge_min_bottom_gap: float = 0.02
    #: ... opened this much wider than the column, per side (a finger goes under a handle).
    edge_finger_clearance: float = 0.01
    #: The space where the lower finger goes must have been seen free: at most this
    #: fraction of it hidden from every camera (under a body's far rim it all is).
    edge_max_hidden_below: float = 0.5
    #: Bar pinch (``bar_pinch``): closing directions tried, evenly over 180 deg from the
    #: cloud's major axis; height-profile bins; a local top is the highest bin within
    #: ``bar_peak_window`` bins; a run is higher than the tips + ``bar_margin``; runs
    #: narrower than ``bar_min_span`` are noise.
    bar_yaws: int = 8
    bar_bin: float = 0.002
    bar_peak_window: int = 5
    bar_margin: float = 0.002
    bar_min_span: float = 0.004
    #: ... opened this much wider than the run, per side; tips this far above the table.
    bar_finger_clearance: float = 0.01
    bar_tip_clearance: float = 0.006
    seed: int = 0


def centroid_grasps(obs: ObservedCloud, config: BaselineConfig | None = None,
                    gripper: GripperModel = DEFAULT_GRIPPER) -> list[GraspCandidate]:
    """The naive floor: a top-down grasp at the centre of the cloud's bounding box."""
    config = config or BaselineConfig()
    p = obs.points
    xy = p[:, :2] - p[:, :2].mean(axis=0)
    # The box is aligned with the cloud's horizontal principal axes.
    _, vecs = np.linalg.eigh(xy.T @ xy)
    minor, major = vecs[:, 0], vecs[:, 1]
    u, v = xy @ major, xy @ minor
    centre = (p[:, :2].mean(axis=0) + major * (u.max() + u.min()) / 2
              + minor * (v.max() + v.min()) / 2)
    X = np.eye(4)
    X[:3, :3] = look_at_rotation([0, 0, -1], [minor[0], minor[1], 0.0])
    X[:3, 3] = [centre[0], centre[1], p[:, 2].max() - config.centroid_depth]
    return [GraspCandidate(X, gripper.stroke, -1, 0.0, 0.0, method="centroid")]


def topdown_grasps(obs: ObservedCloud, config: BaselineConfig | None = None,
                   gripper: GripperModel = DEFAULT_GRIPPER) -> list[GraspCandidate]:
    """Top-down grasps across the cloud's horizontal minor axis (see the module doc).

    At each of ``topdown_positions`` places along the major axis, the points
    within ``topdown_slice`` give the local top (G ``centroid_depth`` below it)
    and the local extent across; slices wider than the opening are skipped.
    Ranked by the distance to the centroid (``centroid_weight``).
    """
    config = config or BaselineConfig()
    p = obs.points
    mean = p[:, :2].mean(axis=0)
    xy = p[:, :2] - mean
    _, vecs = np.linalg.eigh(xy.T @ xy)
    minor, major = vecs[:, 0], vecs[:, 1]
    u, v = xy @ major, xy @ minor
    pad = 2 * config.antipodal_finger_clearance
    out = []
    for s in np.linspace(u.min(), u.max(), config.topdown_positions + 2)[1:-1]:
        near = np.abs(u - s) <= config.topdown_slice
        if near.sum() < 3:
            continue
        lo, hi = v[near].min(), v[near].max()
        if hi - lo + pad > gripper.stroke:
            continue
        centre = mean + major * s + minor * (lo + hi) / 2
        X = np.eye(4)
        X[:3, :3] = look_at_rotation([0, 0, -1], [minor[0], minor[1], 0.0])
        X[:3, 3] = [centre[0], centre[1], p[near, 2].max() - config.centroid_depth]
        dc = float(np.linalg.norm(centre - obs.centroid[:2]))
        out.append(GraspCandidate(X, min(gripper.stroke, hi - lo + pad), -1, 0.0,
                                  config.centroid_weight * dc / 0.1, distance_to_centroid=dc,
                                  method="top-down"))
    out.sort(key=lambda c: c.rank_key)
    return out


def antipodal_grasps(obs: ObservedCloud, config: BaselineConfig | None = None,
                     gripper: GripperModel = DEFAULT_GRIPPER) -> list[GraspCandidate]:
    """Normal-based antipodal sampling on the observed cloud.

    A grasp is a pair (p, q) of observed points with the segment between them
    along both (outward) normals within ``antipodal_max_angle_deg`` and short
    enough for the opening. Each pair gives two approaches perpendicular to the
    closing axis: the one closest to straight down, and the horizontal one from
    the camera's side. Ranked by antipodality, then by distance to the centroid.
    Each sample's partner is searched by a compiled kernel (``_plan_kernels``).
    """
    config = config or BaselineConfig()
    rng = np.random.default_rng(config.seed)
    pts = obs.points
    nrm, _ = obs.local_frames()
    cos_max = np.cos(np.radians(config.antipodal_max_angle_deg))
    pad = 2 * config.antipodal_finger_clearance
    views = obs.view_points
    toward = (obs.centroid - views.mean(axis=0)) if len(views) else np.array([1.0, 0, 0])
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
            approaches = _horizontal_approaches(x_axis, (p + q) / 2, obs.centroid, toward)
        for z in approaches:
            if np.linalg.norm(z) < config.min_approach_sin:
                continue  # approach (near) along the closing axis: not a grasp
            R = look_at_rotation(z, x_axis)
            X = np.eye(4)
            X[:3, :3], X[:3, 3] = R, (p + q) / 2
            off = obs.centroid - X[:3, 3]
            dc = float(np.linalg.norm(off - np.dot(off, R[:, 2]) * R[:, 2]))
            out.append(GraspCandidate(X, width, -1, cost,
                                      cost + config.centroid_weight * dc / 0.1,
                                      distance_to_centroid=dc, method="antipodal"))
    out.sort(key=lambda c: c.rank_key)
    return _dedupe(out, config)  # so the list offers real alternatives


def _horizontal_approaches(x_axis, p, centroid, toward) -> list[np.ndarray]:
    """Approaches across a (near) vertical closing line ``x_axis`` at ``p``: from the
    camera's side, toward the centroid, and both ways along the tangent (the ways a
    hand takes a handle sticking out of a body)."""
    out = []
    radial = np.asarray(centroid, float) - p
    radial[2] = 0.0
    for h in (np.asarray(toward, float), radial):
        h = h - np.dot(h, x_axis) * x_axis
        if np.linalg.norm(h) > 1e-6:
            out.append(h / np.linalg.norm(h))
    if len(out) == 2:
        t = np.cross(x_axis, out[1])
        out += [t, -t]
    return out


#: Where the lower finger of an edge pinch goes, in units of (edge_radius, edge_radius,
#: edge_finger_clearance) from the column's foot: a 3 x 3 x 2 grid.
_BELOW_OFFSETS = np.array([[a, b, -c] for a in (-1, 0, 1) for b in (-1, 0, 1) for c in (0.5, 1.0)])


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
    approaching horizontally (``_horizontal_approaches``). Ranked by the
    distance to the centroid (``centroid_weight``); near-duplicates dropped.
    """
    config = config or BaselineConfig()
    rng = np.random.default_rng(config.seed)
    pts = obs.points
    hidden = obs.unseen if obs.unseen is not None else unseen_points(obs)
    solid = np.concatenate([pts, hidden]) if len(hidden) else pts
    table = obs.table_z if obs.table_z is not None else -np.inf
    pad = 2 * config.edge_finger_clearance
    views = obs.view_points
    toward = (obs.centroid - views.mean(axis=0)) if len(views) else np.array([1.0, 0, 0])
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
        below = p + _BELOW_OFFSETS * [config.edge_radius, config.edge_radius,
                                      config.edge_finger_clearance]
        below[:, 2] += bottom - p[2]
        if obs.occluded(below).mean() > config.edge_max_hidden_below:
            continue
        centre = np.array([p[0], p[1], (top + bottom) / 2])
        dc = float(np.linalg.norm((obs.centroid - centre)[:2]))
        for zdir in _horizontal_approaches(x_axis, centre, obs.centroid, toward):
            X = np.eye(4)
            X[:3, :3], X[:3, 3] = look_at_rotation(zdir, x_axis), centre
            out.append(GraspCandidate(X, width, -1, 0.0, config.centroid_weight * dc / 0.1,
                                      distance_to_centroid=dc, method="edge-pinch"))
    out.sort(key=lambda c: c.rank_key)
    return _dedupe(out, config)


def _dedupe(ranked, config: BaselineConfig) -> list[GraspCandidate]:
    """The first ``antipodal_n_best`` of ``ranked`` that are not near-duplicates of a kept
    one (nearer than ``dedupe_distance`` with an approach within ``dedupe_cos``)."""
    kept = []
    for c in ranked:
        if all(np.linalg.norm(c.X_WG[:3, 3] - k.X_WG[:3, 3]) > config.dedupe_distance
               or abs(np.dot(c.X_WG[:3, 2], k.X_WG[:3, 2])) < config.dedupe_cos for k in kept):
            kept.append(c)
        if len(kept) == config.antipodal_n_best:
            break
    return kept
