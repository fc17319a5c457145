"""Distances between the scale-robust part descriptors of ``features``, and their use by
the matcher.

Descriptor distance (``descriptor_distance``, ``descriptor_distance_matrix``)

    d(a, b) = SCALE * [ 2.0 * chi2(hist_a, hist_b)
                      + 1.0 * tv(shape_a, shape_b)
                      + 0.5 * mean_k |skew_a,k - skew_b,k|
                      + 1.0 * tv(frame_a, frame_b) ] / 4.5

    with ``chi2(a, b) = 1/2 sum (a - b)^2 / (a + b)`` and the total variation
    ``tv(a, b) = 1/2 sum |a - b|``: each term lies in [0, 1], so d in [0,
    SCALE]. Symmetric, zero on identical inputs; a part of fewer than
    ``MIN_POINTS`` points has no descriptor (NaNs) and is at SCALE from all.
    Weights (``DEFAULT_WEIGHTS``): over all pairs of the training library's
    1745 candidates the median terms are chi2 0.12, shape 0.18, skew 0.08,
    frame 0.31; histogram (local shape) and the two global blocks then weigh
    about alike, skewness (noisy on thin parts) less. ``SCALE`` = 3.3 makes d
    read like the paper's mean truncated cost per point, d(P, Q) / (|P| + |Q|):
    over those pairs, at paper costs 0.2, 0.3, 0.4 the median unscaled
    descriptor distance is 0.064, 0.092, 0.117 (ratio 3.1-3.4). The learner's
    kernel width (``sigma="auto"``) does not depend on that scale; the coverage
    window of its cluster count (0.25-0.35) and the matcher's blend do.

Matching (``TemplateDescriptors``)
    Each template's per-point FPFH is computed once per matcher. For a
    candidate pose, the template's descriptor is aggregated over its points
    the cameras would see there (as the fit cost counts them), the observed
    descriptor is computed on the observed points inside the template's ROI,
    in G; ``rerank`` moves each rank key by ``w * (d - score)``.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .features import (DEFAULT_WEIGHTS, DESCRIPTOR_SIZE, FPFH_RADIUS, FRAME, HIST, MIN_POINTS,
                       NORMAL_RADIUS, SCALE, SHAPE, SKEW, aggregate, check_dissimilarity,
                       part_descriptors, subsample)


def _check_weights(weights) -> dict:
    w = dict(DEFAULT_WEIGHTS)
    if weights is not None:
        unknown = set(weights) - set(w)
        if unknown:
            raise ValueError(f"descriptor weights: unknown term(s) {sorted(unknown)}; "
                             f"expected some of {list(w)}")
        w.update({k: float(v) for k, v in weights.items()})
    if not all(np.isfinite(v) and v >= 0 for v in w.values()) or sum(w.values()) <= 0:
        raise ValueError(f"descriptor weights: expected non-negative numbers, not all 0, got {w}")
    return w


def descriptor_distance_matrix(A, B=None, weights: dict | None = None,
                               block_rows: int = 128) -> np.ndarray:
    """``D[i, j] = descriptor_distance(A[i], B[j])`` (B defaults to A: then symmetric with a
    zero diagonal). Rows of NaNs (too few points) are at distance ``SCALE`` from all."""
    w = _check_weights(weights)
    A = np.atleast_2d(np.asarray(A, float))
    same = B is None
    B = A if same else np.atleast_2d(np.asarray(B, float))
    for name, X in (("A", A), ("B", B)):
        if X.ndim != 2 or X.shape[1] != DESCRIPTOR_SIZE:
            raise ValueError(f"descriptors {name}: expected shape (n, {DESCRIPTOR_SIZE}), "
                             f"got {X.shape}")
    bad_a, bad_b = np.isnan(A).any(axis=1), np.isnan(B).any(axis=1)
    A0, B0 = np.nan_to_num(A), np.nan_to_num(B)
    total = sum(w.values())
    # Histogram bins empty in every descriptor add nothing: left out. Single precision for
    # the (rows x N x bins) block (the result is accurate to ~1e-7).
    used = (A0[:, HIST] > 0).any(axis=0) | (B0[:, HIST] > 0).any(axis=0)
    hb = B0[:, HIST][:, used].astype(np.float32)
    D = np.empty((len(A), len(B)))
    for s in range(0, len(A), block_rows):
        a = A0[s:s + block_rows]
        ha = a[:, HIST][:, used].astype(np.float32)[:, None, :]
        diff = ha - hb[None]
        # den = 0 only where both bins are 0, and then so is the numerator.
        chi2 = 0.5 * (diff * diff / (ha + hb[None] + np.float32(1e-30))).sum(axis=2,
                                                                           dtype=np.float64)
        tv_shape = 0.5 * np.abs(a[:, None, SHAPE] - B0[None, :, SHAPE]).sum(axis=2)
        skew = np.abs(a[:, None, SKEW] - B0[None, :, SKEW]).mean(axis=2)
        tv_frame = 0.5 * np.abs(a[:, None, FRAME] - B0[None, :, FRAME]).sum(axis=2)
        D[s:s + block_rows] = SCALE * (w["hist"] * chi2 + w["shape"] * tv_shape
                                       + w["skew"] * skew + w["frame"] * tv_frame) / total
    D[bad_a] = SCALE
    D[:, bad_b] = SCALE
    if same:
        D = (D + D.T) / 2  # exactly symmetric
        np.fill_diagonal(D, 0.0)
    return np.maximum(D, 0.0)


def descriptor_distance(a, b, weights: dict | None = None) -> float:
    """The distance between two descriptors (see the module doc): symmetric, 0 for equal
    ones, ``SCALE`` if either is undefined (a part of too few points)."""
    a, b = np.asarray(a, float).reshape(1, -1), np.asarray(b, float).reshape(1, -1)
    if np.array_equal(a, b, equal_nan=False) and not np.isnan(a).any():
        return 0.0
    d = descriptor_distance_matrix(a, b, weights)[0, 0]
    return float(d)


# --- matching -------------------------------------------------------------------------------

@dataclass
class TemplateDescriptors:
    """Per template, the per-point FPFH (computed once per matcher) for ranking by
    descriptor distance; see ``rerank``."""

    templates: list           # templates.PreparedTemplate
    point_fpfh: list          # (n_i, 33) per template
    index: dict               # template index -> position in ``templates``
    radius: float = FPFH_RADIUS
    normal_radius: float = NORMAL_RADIUS

    @classmethod
    def of(cls, prepared: list, radius: float = FPFH_RADIUS,
           normal_radius: float = NORMAL_RADIUS) -> "TemplateDescriptors":
        """Per-point FPFH of every template (on ``subsample`` of its points)."""
        _, per_point = part_descriptors([p.template.points for p in prepared],
                                        [p.template.normals for p in prepared], radius,
                                        normal_radius, return_fpfh=True)
        return cls(list(prepared), per_point, {p.template.index: i
                                               for i, p in enumerate(prepared)}, radius,
                   normal_radius)

    def template_descriptor(self, i: int, R=None, t=None, view_points=()) -> np.ndarray:
        """Template ``i``'s descriptor over the points the cameras would see at G = (R, t)
        in W (all of them without view points): like the observation, a single view."""
        pt = self.templates[i]
        P, N = pt.template.points, pt.template.normals
        mask = np.ones(len(P), bool)
        if R is not None and len(view_points):
            p_W, n_W = P @ R.T + t, N @ R.T
            mask[:] = False
            for v in np.reshape(view_points, (-1, 3)):
                mask |= np.einsum("ij,ij->i", n_W, v - p_W) > 0
            if mask.sum() < MIN_POINTS:
                mask[:] = True
        sub = subsample(len(P))
        return aggregate(P[mask], self.point_fpfh[i][mask[sub]])

    def _observed_cut(self, obs, i: int, R, t):
        """The observed points inside template ``i``'s ROI at G = (R, t), in G, and their
        camera-facing normals (in G), or None when there are too few."""
        p_G = (obs.points - t) @ R
        idx = np.flatnonzero(self.templates[i].roi.contains(p_G))
        if len(idx) < MIN_POINTS:
            return None
        return p_G[idx], obs.normals_at(idx) @ R

    def observed_descriptors(self, obs, poses) -> np.ndarray:
        """(len(poses), 42) descriptors of the observed points inside each template's ROI at
        each pose ``(i, R, t)``, in G (normals: PCA within the cut, oriented like the
        observation's camera-facing ones); all cuts in one batch."""
        cuts = [self._observed_cut(obs, i, R, t) for i, R, t in poses]
        out = np.full((len(poses), DESCRIPTOR_SIZE), np.nan)
        ok = [k for k, c in enumerate(cuts) if c is not None]
        if ok:
            out[ok] = part_descriptors([cuts[k][0] for k in ok], [cuts[k][1] for k in ok],
                                       self.radius, self.normal_radius)
        return out

    def distances(self, obs, poses) -> np.ndarray:
        """Descriptor distance, per pose ``(i, R, t)``, between template ``i`` (the side the
        cameras see) and the observed points in its ROI."""
        if not poses:
            return np.zeros(0)
        seen = self.observed_descriptors(obs, poses)
        return np.array([descriptor_distance(self.template_descriptor(i, R, t, obs.view_points),
                                             o) for (i, R, t), o in zip(poses, seen)])

    def rerank(self, obs, candidates, weight: float) -> list:
        """Candidates with ``rank_key`` moved by ``weight * (d - score)``: the fit cost's
        share in the key becomes ``(1 - weight) * score + weight * d``, with ``d`` the
        descriptor distance between the template (its side the cameras see at the pose)
        and the observed points in its ROI. ``score`` (the paper's fit) is kept as is.

        ``score`` holds what the fit cost holds -- the cost of observed points inside the
        gripper, and for the unrefined alternatives the pre-score's +1 of a gripper in the
        cloud or the table -- so those terms keep ``1 - weight`` of their weight too.
        """
        which = [k for k, c in enumerate(candidates) if c.prototype in self.index]
        poses = [(self.index[candidates[k].prototype], candidates[k].X_WG[:3, :3],
                  candidates[k].X_WG[:3, 3]) for k in which]
        out = list(candidates)
        for k, d in zip(which, self.distances(obs, poses)):
            c = out[k]
            out[k] = replace(c, rank_key=float(c.rank_key + weight * (d - c.score)))
        return out


def matching_descriptors(prepared: list, config) -> TemplateDescriptors | None:
    """What ``PartMatcher`` ranks with for a ``MatchingConfig``: ``TemplateDescriptors`` of
    its prepared templates when ``config.dissimilarity`` is ``fpfh``, None for ``paper``;
    ``ValueError`` naming the field for other values."""
    kind = check_dissimilarity(getattr(config, "dissimilarity", "paper"),
                               "matching.dissimilarity")
    if kind == "paper":
        return None
    w = getattr(config, "descriptor_weight", 0.5)
    if isinstance(w, bool) or not isinstance(w, (int, float)) or not 0 <= w <= 1:
        raise ValueError(f"matching.descriptor_weight: expected a number in [0, 1], got {w!r}")
    return TemplateDescriptors.of(prepared)
