"""How well a template fits the observed cloud at a gripper pose (paper Sec. V, made
one-sided where the view is partial).

    cost = [ sum_{o in ROI} f(o, P) + sum_{p in P visible} f(p, O)
             + w_c * #(observed points inside the fingers or palm) ]
           / (#o in ROI + #p visible)

``f = min(d / T, 1)``; ``o`` are observed points inside the template's ROI at
the pose; a template point ``p`` counts only if its normal faces one of the
view points (all count when none is known: the paper's symmetric d).
``prescore`` estimates it for many poses at once on tabulated fields;
``score_pose`` computes it for one. ``grasp_contacts`` looks at where the
pads would close. Pure numpy/scipy.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from .gripper import GripperModel
from .observation import DistanceGrid, ObservedCloud, voxel_downsample
from .templates import PreparedTemplate, Template

#: A point far outside every ROI and gripper: pads neighbourhood lists to equal length.
_FAR = 1e3


def visible(n_W, p_W, views) -> np.ndarray:
    """Mask of points whose normal faces at least one view point (all, if none are known)."""
    if len(views) == 0:
        return np.ones(p_W.shape[:-1], bool)
    vis = np.zeros(p_W.shape[:-1], bool)
    for v in views:
        vis |= np.einsum("...j,...j->...", n_W, v - p_W) > 0
    return vis


def in_gripper(p_G, width, gripper: GripperModel) -> np.ndarray:
    """Mask of points (..., 3) inside the solid gripper (palm, fingers) opened to ``width``.

    Uses that the boxes are axis-aligned in G and the fingers mirror each other in x.
    """
    palm, finger, _ = gripper.boxes(gripper.clip_width(width))
    ax, ay, z = np.abs(p_G[..., 0]), np.abs(p_G[..., 1]), p_G[..., 2]
    in_palm = ((ax <= palm.half_extents[0]) & (ay <= palm.half_extents[1])
               & (np.abs(z - palm.center[2]) <= palm.half_extents[2]))
    in_finger = ((np.abs(ax - abs(finger.center[0])) <= finger.half_extents[0])
                 & (ay <= finger.half_extents[1])
                 & (np.abs(z - finger.center[2]) <= finger.half_extents[2]))
    return in_palm | in_finger


class CoarseView:
    """The observation for the pre-score: a coarse point subset and f to the fine cloud."""

    def __init__(self, obs: ObservedCloud, config):
        self.points = voxel_downsample(obs.points, config.coarse_voxel_size)
        self.points32 = np.vstack([self.points, [[_FAR] * 3]]).astype(np.float32)
        self.tree = cKDTree(self.points)
        # Each coarse point stands for this many fine ones (keeps the score's balance).
        self.weight = len(obs.points) / len(self.points)
        self.grid = DistanceGrid.from_edt(obs.points, config.T, config.observed_grid_size)

    def sorted_neighbourhoods(self, centres, radius) -> "Neighbourhoods":
        """The coarse points within ``radius`` of each centre, nearest first."""
        lists = self.tree.query_ball_point(centres, radius)
        k = max(1, max(len(x) for x in lists))
        idx = np.full((len(lists), k), len(self.points), dtype=np.int64)
        dist = np.full((len(lists), k), np.inf)
        for i, x in enumerate(lists):
            d = np.linalg.norm(self.points[x] - centres[i], axis=1)
            o = np.argsort(d, kind="stable")
            idx[i, :len(x)], dist[i, :len(x)] = np.asarray(x, np.int64)[o], d[o]
        return Neighbourhoods(idx, dist, len(self.points))


@dataclass
class Neighbourhoods:
    """Per centre, point indices sorted by distance (padded with ``far``)."""

    idx: np.ndarray
    dist: np.ndarray
    far: int

    def within(self, radius) -> np.ndarray:
        """(S, K) indices within ``radius`` (a prefix of each row), padded with ``far``."""
        inside = self.dist <= radius
        k = max(1, int(inside.sum(axis=1).max()))
        return np.where(inside[:, :k], self.idx[:, :k], self.far)


def upright_penalty(template: Template, Rs, config) -> np.ndarray:
    """``upright_weight * (1 - |cos|)`` of the tilt of the demonstrated up, per pose."""
    if template.up is None or config.upright_weight == 0:
        return np.zeros(len(Rs))
    up_W = np.asarray(Rs) @ template.up  # (H, 3)
    return config.upright_weight * (1.0 - np.abs(up_W[:, 2]))


def prescore_visible(pt: PreparedTemplate, view: CoarseView, Rs, ts, config,
                     views) -> np.ndarray:
    """The template-to-cloud half of ``prescore`` alone, per pose: the mean truncated cost
    of the template's visible pre-score points to the observed cloud, plus the upright
    penalty (a cheap ranking of which templates can fit at all)."""
    Rs32, ts32 = Rs.astype(np.float32), ts.astype(np.float32)
    Rt = np.transpose(Rs32, (0, 2, 1))
    p_W = np.matmul(pt.sub_points32[None], Rt) + ts32[:, None, :]
    vis = visible(np.matmul(pt.sub_normals32[None], Rt), p_W, views)
    f = np.where(vis, view.grid.lookup(p_W), 0.0).sum(axis=1)
    n = vis.sum(axis=1)
    return np.where(n > 0, f / np.maximum(n, 1), 1.0) + upright_penalty(pt.template, Rs, config)


@dataclass
class TemplateStack:
    """All templates' pre-score points, normals and anchors stacked, for batched scoring.

    Templates with fewer pre-score points repeat their own (``weight`` keeps each
    template's mean as it is)."""

    points: np.ndarray    # (T, P, 3) float32, in G
    normals: np.ndarray   # (T, P, 3) float32
    weight: np.ndarray    # (T, P) 1 for a real point, 0 for a repeat
    anchors: np.ndarray   # (T, 3)
    frames: np.ndarray    # (T, 3, 3) anchor frames
    up: np.ndarray        # (T, 3) demonstrated up in G (zeros: none)

    @classmethod
    def of(cls, templates: list[PreparedTemplate], n_points: int | None = None
           ) -> "TemplateStack":
        """The first ``n_points`` pre-score points of each template (all: None)."""
        P = max(len(t.sub_points) for t in templates)
        P = min(P, n_points) if n_points else P
        pts = np.zeros((len(templates), P, 3), np.float32)
        nrm = np.zeros_like(pts)
        w = np.zeros((len(templates), P), np.float32)
        for i, t in enumerate(templates):
            k = min(len(t.sub_points), P)
            rep = np.arange(P) % k
            pts[i], nrm[i], w[i, :k] = t.sub_points32[rep], t.sub_normals32[rep], 1.0
        up = np.array([t.template.up if t.template.up is not None else np.zeros(3)
                       for t in templates], float)
        return cls(pts, nrm, w, np.array([t.anchor for t in templates]),
                   np.array([t.anchor_frame for t in templates]), up)


def prescore_visible_all(stack: TemplateStack, view: CoarseView, frames, seed_points, config,
                         views) -> np.ndarray:
    """``prescore_visible`` of every template at every seed hypothesis at once: (T, H).

    ``frames`` (H, 3, 3) are the seed frames (``PartMatcher._seed_frames``) and
    ``seed_points`` (H/4, 3) the seeds; a template's hypothesis h has rotation
    ``frames[h] @ anchor_frame.T`` and puts its anchor on the seed.
    """
    F = frames.astype(np.float32)
    A = stack.frames.astype(np.float32)
    Rs = np.matmul(F[None], np.swapaxes(A, 1, 2)[:, None])                  # (T, H, 3, 3)
    seeds = np.tile(seed_points, (4, 1)).astype(np.float32)                   # (H, 3)
    ts = seeds[None] - np.matmul(Rs, stack.anchors.astype(np.float32)[:, None, :, None])[..., 0]
    Rt = np.swapaxes(Rs, 2, 3)
    p_W = np.matmul(stack.points[:, None], Rt) + ts[:, :, None, :]           # (T, H, P, 3)
    n_W = np.matmul(stack.normals[:, None], Rt)
    vis = visible(n_W, p_W, views) & (stack.weight[:, None, :] > 0)
    f = np.where(vis, view.grid.lookup(p_W), 0.0).sum(axis=2)
    n = vis.sum(axis=2)
    cost = np.where(n > 0, f / np.maximum(n, 1), 1.0)
    if config.upright_weight:
        up_z = (Rs[:, :, 2, :] * stack.up.astype(np.float32)[:, None, :]).sum(axis=2)
        has_up = np.any(stack.up != 0, axis=1)[:, None]
        cost = cost + np.where(has_up, config.upright_weight * (1 - np.abs(up_z)), 0.0)
    return cost


def prescore(pt: PreparedTemplate, view: CoarseView, Rs, ts, config, views, neighbours,
             gripper: GripperModel) -> np.ndarray:
    """Approximate fit cost of template ``pt`` for H poses at once (Rs (H,3,3), ts (H,3)).

    ``neighbours`` (H, K) are the coarse observed points that can fall in the
    ROI (or the gripper) of each pose; the others cannot change its score.
    """
    Rs32, ts32 = Rs.astype(np.float32), ts.astype(np.float32)
    p_G = np.matmul(view.points32[neighbours] - ts32[:, None, :], Rs32)
    c, he = pt.roi.center, pt.roi.half_extents
    in_roi = ((np.abs(p_G[..., 0] - np.float32(c[0])) <= np.float32(he[0]))
              & (np.abs(p_G[..., 1] - np.float32(c[1])) <= np.float32(he[1]))
              & (np.abs(p_G[..., 2] - np.float32(c[2])) <= np.float32(he[2])))
    f_o = np.where(in_roi, pt.grid.lookup(p_G), 0.0).sum(axis=1) * view.weight
    n_o = in_roi.sum(axis=1) * view.weight
    hit = in_gripper(p_G, pt.template.width, gripper).sum(axis=1) * view.weight
    Rt = np.transpose(Rs32, (0, 2, 1))
    p_W = np.matmul(pt.sub_points32[None], Rt) + ts32[:, None, :]
    n_W = np.matmul(pt.sub_normals32[None], Rt)
    vis = visible(n_W, p_W, views)
    scale = len(pt.template.points) / len(pt.sub_points)
    f_p = np.where(vis, view.grid.lookup(p_W), 0.0).sum(axis=1) * scale
    n_v = vis.sum(axis=1) * scale
    denom = n_o + n_v
    cost = (f_o + f_p + config.collision_weight * hit) / np.maximum(denom, 1e-9)
    return np.where(denom > 0, cost, 1.0) + upright_penalty(pt.template, Rs, config)


@dataclass
class Fit:
    cost: float
    n_obs: int
    n_vis: int


def score_pose(pt: PreparedTemplate, obs: ObservedCloud, R, t, config, gripper: GripperModel,
               width=None) -> Fit:
    """The exact fit cost of template ``pt`` with G at (R, t) in W (see the module doc)."""
    T = config.T
    width = pt.template.width if width is None else width
    p_G = (obs.points - t) @ R
    o = p_G[pt.roi.contains(p_G)]
    d_o, _ = pt.tree.query(o, k=1, distance_upper_bound=T)
    cost = np.minimum(d_o / T, 1.0).sum()
    # The template side is estimated on its ICP subsample, scaled to all its points.
    P, N = pt.icp_points, pt.icp_normals
    scale = len(pt.template.points) / len(P)
    p_W, n_W = P @ R.T + t, N @ R.T
    vis = visible(n_W, p_W, obs.view_points)
    d_p, _ = obs.tree.query(p_W[vis], k=1, distance_upper_bound=T)
    cost += np.minimum(d_p / T, 1.0).sum() * scale
    cost += config.collision_weight * in_gripper(p_G, width, gripper).sum()
    n_vis = vis.sum() * scale
    denom = len(o) + n_vis
    return Fit(float(cost / denom) if denom > 0 else 1.0, int(len(o)), int(round(n_vis)))


def collision_free(points, Rs, ts, width, config, gripper: GripperModel, table_z,
                   pregrasp_distance: float) -> np.ndarray:
    """Mask of poses whose gripper holds (almost) no observed point and clears the table,
    at the grasp and at the pre-grasp (a cheap version of the filter's main checks)."""
    p_G = np.matmul((points[None] - ts[:, None, :]).astype(np.float32),
                    Rs.astype(np.float32))
    ok = in_gripper(p_G, width, gripper).sum(axis=1) <= config.max_points_in_gripper
    if table_z is not None:
        pts = np.vstack([b.corners() for b in gripper.boxes(gripper.clip_width(width))])
        pre = pts - [0.0, 0.0, pregrasp_distance]
        for q in (pts, pre):  # world z of the box corners: q . (row z of R) + t_z
            lowest = (np.einsum("nj,hj->hn", q, Rs[:, 2, :]) + ts[:, 2:3]).min(axis=1)
            ok &= lowest > table_z
    return ok


def grasp_contacts(pt: PreparedTemplate, obs: ObservedCloud, R, t, config,
                   gripper: GripperModel):
    """Where the pads would close: (clearance per side, opening to use, contact alignment).

    Clearance is the free space beside the observed part between the open
    fingers; with ``adapt_width`` the opening grows (up to the stroke) to keep
    ``config.clearance``. Alignment is the mean |n . x_G| of the observed
    surface where a pad would first touch it, on the better-seen side: 1 when
    the pads close square onto the surface, small when they would squeeze an
    edge or a corner.
    """
    tol = config.contact_tolerance
    p_G = (obs.points - t) @ R
    between = np.flatnonzero((np.abs(p_G[:, 1]) <= gripper.pad_width_y / 2 + tol)
                             & (p_G[:, 2] >= gripper.finger_base_z)
                             & (p_G[:, 2] <= gripper.tip_z)
                             & (np.abs(p_G[:, 0]) <= gripper.stroke / 2))
    width = gripper.clip_width(pt.template.width)
    if len(between) == 0:
        return width / 2, width, 0.0
    x = p_G[between, 0]
    half_span = float(np.max(np.abs(x)))
    if config.adapt_width and half_span + config.clearance > width / 2:
        width = min(gripper.stroke, 2 * (half_span + config.clearance))
    at_pads = np.abs(p_G[between, 2]) <= gripper.pad_length_z / 2 + tol
    sides = []
    for side in (x < 0, x > 0):
        m = side & at_pads
        if m.any():
            xs = x[m]
            extreme = np.abs(xs) >= np.abs(xs).max() - tol  # the first surface each pad meets
            sides.append(between[np.flatnonzero(m)[extreme]])
    if not sides:
        return width / 2 - half_span, width, 0.0
    # The better side counts: a single view often shows only the rim of the far face.
    alignment = [float(np.mean(np.abs(obs.normals_at(idx) @ R[:, 0]))) for idx in sides]
    return width / 2 - half_span, width, float(np.max(alignment))
