"""Baseline grasp generators, for comparison with the part dictionary.

All of them turn an observed cloud in W into ranked ``GraspCandidate``s and
share the filter and the executor with the part planner:

- ``per-example``: every part candidate of the training experience is a
  template (no clustering: the data-driven approaches of the paper's [15, 37]).
- ``whole-object``: one template per demonstrated grasp covering the whole
  object (the high-information end of the paper's Fig. 1).
- ``antipodal``: pairs of observed points with opposing normals that fit
  between the fingers; no learning.
- ``centroid``: the naive floor: one top-down grasp at the centre of the
  cloud's horizontal bounding box, 2 cm below its top, closing across the
  box's narrower side, fully open.

The template baselines use ``matching.PartMatcher`` with other templates.
"""

from __future__ import annotations

import numpy as np

from .gripper import MAX_OPENING
from .matching import (GraspCandidate, MatchingConfig, PartMatcher, Template, demonstrated_up,
                       templates_from_dictionary)
from .observation import clean_points, preprocess
from .parts import ROI
from .transforms import look_at_rotation

METHODS = ("part", "antipodal", "whole-object", "per-example", "centroid")


def per_example_templates(dictionary) -> list[Template]:
    """Every training candidate as a template (index = candidate index)."""
    out = []
    for i, c in enumerate(dictionary.candidates):
        g = dictionary.grasps[c.grasp_index]
        out.append(Template(c.points, c.normals, c.roi, g.width, i, g.grasp_type,
                            f"candidate {i}", demonstrated_up(g.X_OG)))
    return out


def whole_object_templates(dictionary) -> list[Template]:
    """Each demonstrated grasp's whole object as one template (index = grasp index)."""
    out = []
    for i, g in enumerate(dictionary.grasps):
        lo, hi = g.whole_object.min(axis=0), g.whole_object.max(axis=0)
        roi = ROI("whole_object", tuple((lo + hi) / 2), tuple((hi - lo) / 2 + 0.005))
        # The ROI spans the whole object; it is not clipped to the finger opening.
        out.append(Template(g.whole_object, g.whole_object_normals,
                            _unclipped(roi, g.width), g.width, i, g.grasp_type, f"grasp {i}",
                            demonstrated_up(g.X_OG)))
    return out


class _UnclippedROI(ROI):
    def bounded(self, width):  # the whole object is the "part", however wide
        return self


def _unclipped(roi: ROI, width: float) -> ROI:
    return _UnclippedROI(roi.name, roi.center, roi.half_extents)


def make_generator(method: str, dictionary=None, config: MatchingConfig | None = None):
    """A callable ``points (N, 3) -> ranked list[GraspCandidate]`` for ``method``."""
    config = config or MatchingConfig()
    if method not in METHODS:
        raise ValueError(f"planner must be one of {list(METHODS)}, got {method!r}")
    if method in ("part", "per-example", "whole-object"):
        if dictionary is None:
            raise ValueError(f"the {method!r} planner needs a dictionary")
        templates = {"part": templates_from_dictionary,
                     "per-example": per_example_templates,
                     "whole-object": whole_object_templates}[method](dictionary)
        return PartMatcher(templates, config).match
    if method == "antipodal":
        return lambda p: antipodal_grasps(p, config)
    return lambda p: centroid_grasps(p, config)


def centroid_grasps(p_W, config: MatchingConfig) -> list[GraspCandidate]:
    """The naive floor: a top-down grasp at the centre of the cloud's bounding box."""
    p = clean_points(p_W, config)
    if len(p) < config.min_points:
        return []
    xy = p[:, :2] - p[:, :2].mean(axis=0)
    # The box is aligned with the cloud's horizontal principal axes.
    _, vecs = np.linalg.eigh(xy.T @ xy)
    minor, major = vecs[:, 0], vecs[:, 1]
    u, v = xy @ major, xy @ minor
    centre = p[:, :2].mean(axis=0) + major * (u.max() + u.min()) / 2 + minor * (v.max() + v.min()) / 2
    top = p[:, 2].max()
    X = np.eye(4)
    X[:3, :3] = look_at_rotation([0, 0, -1], [minor[0], minor[1], 0.0])
    X[:3, 3] = [centre[0], centre[1], top - 0.02]
    return [GraspCandidate(X, MAX_OPENING, -1, 0.0, 0.0, 0, 0, 0.0, 0.0)]


def antipodal_grasps(p_W, config: MatchingConfig, n_samples: int = 400,
                     max_angle_deg: float = 25.0, n_best: int = 30) -> list[GraspCandidate]:
    """Normal-based antipodal sampling on the observed cloud.

    A grasp is a pair (p, q) of observed points with the segment between them
    along both (outward) normals within ``max_angle_deg`` and short enough for
    the opening. Each pair gives two approaches perpendicular to the closing
    axis: the one closest to straight down, and the horizontal one from the
    camera's side. The opening leaves 2 cm per side. Ranked by antipodality,
    then by distance to the centroid.
    """
    obs = preprocess(p_W, config)
    if obs is None:
        return []
    rng = np.random.default_rng(config.seed)
    pts = obs.points
    nrm, _ = obs.local_frames()
    cos_max = np.cos(np.radians(max_angle_deg))
    views = np.asarray(config.view_points, float).reshape(-1, 3)
    toward = (obs.centroid - views.mean(axis=0)) if len(views) else np.array([1.0, 0, 0])
    idx = rng.choice(len(pts), min(n_samples, len(pts)), replace=False)
    out = []
    for i in idx:
        p, n = pts[i], nrm[i]
        cand = np.asarray(obs.tree.query_ball_point(p, MAX_OPENING - 0.04))
        if len(cand) < 2:
            continue
        d = pts[cand] - p
        dist = np.linalg.norm(d, axis=1)
        ok = dist > 0.01
        cand, d, dist = cand[ok], d[ok], dist[ok]
        axis = d / dist[:, None]
        # Both contacts' normals must point out of the part, along the closing axis.
        c1 = -(axis @ n)
        c2 = np.einsum("ij,ij->i", axis, nrm[cand])
        good = (c1 > cos_max) & (c2 > cos_max)
        if not good.any():
            continue
        j = np.argmax((c1 + c2) * good)
        q, x_axis = pts[cand[j]], axis[j]
        width = min(MAX_OPENING, float(dist[j]) + 0.04)
        cost = float(1 - (c1[j] + c2[j]) / 2)
        down = np.array([0.0, 0.0, -1.0])
        side = np.cross(x_axis, [0.0, 0.0, 1.0])
        side = side if np.dot(side, toward) >= 0 else -side
        for z in (down - np.dot(down, x_axis) * x_axis, side):
            if np.linalg.norm(z) < 0.2:
                continue  # closing axis (near) vertical: no such approach
            R = look_at_rotation(z, x_axis)
            X = np.eye(4)
            X[:3, :3], X[:3, 3] = R, (p + q) / 2
            off = obs.centroid - X[:3, 3]
            dc = float(np.linalg.norm(off - np.dot(off, R[:, 2]) * R[:, 2]))
            out.append(GraspCandidate(X, width, -1, cost, cost + config.centroid_weight * dc / 0.1,
                                      0, 0, 0.0, dc))
    out.sort(key=lambda c: c.rank_key)
    # Drop near-duplicates so the list offers real alternatives.
    kept = []
    for c in out:
        if all(np.linalg.norm(c.X_WG[:3, 3] - k.X_WG[:3, 3]) > 0.01
               or abs(np.dot(c.X_WG[:3, 2], k.X_WG[:3, 2])) < 0.9 for k in kept):
            kept.append(c)
        if len(kept) == n_best:
            break
    return kept
