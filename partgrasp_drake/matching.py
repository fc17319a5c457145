"""Fitting prototype parts to an observed point cloud (paper Sec. V, Fig. 10).

Given a single-view cloud ``p_WQ`` of an object and a set of *templates* (the
dictionary's prototypes; or, for baselines, its candidates or whole-object
clouds), ``PartMatcher.match`` returns gripper poses ``X_WG`` ranked by how
well a template fits the cloud there:

1. Preprocess (``observation``): drop non-finite points and the table,
   voxel-average; normals (oriented toward the camera) where needed.
2. Hypotheses: at seed points spread over the cloud (farthest-point sampling,
   moved off rims), put the template's *anchor* -- the point where the
   approach axis z_G first meets the part, normal facing the palm -- on the
   seed, its normal along the seed's normal, and its tangent directions along
   the seed's (four turns about the normal). So the palm is always on the
   observed side. Each is pre-scored on tabulated distance fields; those
   whose gripper would sit in the observed surface or the table go last.
3. Score (lower is better) with the paper's dissimilarity, made one-sided where
   the view is partial, per point so that parts of any size compare:

       cost = [ sum_{o in ROI} f(o, P) + sum_{p in P visible} f(p, O)
                + w_c * #(observed points inside the fingers or palm) ]
              / (#o in ROI + #p visible)

   ``o`` are observed points inside the template's ROI placed at the pose;
   a template point ``p`` counts only if the camera could have seen it: its
   normal faces one of the view points (``MatchingConfig.view_points``). So
   the back of a part -- which a single view never shows -- is not punished,
   while observed surface the part does not explain, and surface the part
   needs but the camera shows is not there, are.
4. Refine the best hypotheses with truncated symmetric ICP (correspondences
   closer than T both ways, Kabsch), and score them exactly; polish the best
   by small turns about z_G and slides toward the centroid.
5. Rank by cost plus small preferences: near the observed centroid (across
   the approach), clearance beside the open fingers, pads closing square onto
   the surface, fingers in space a camera saw, and the part held the way up
   it was demonstrated. The next best unrefined hypotheses follow, as
   alternatives for the collision filter.

Pure numpy/scipy. ``observation.cloud_from_drake`` converts a Drake ``PointCloud``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from .gripper import (FINGER_TIP_Z, MAX_OPENING, PAD_LENGTH_Z, PAD_WIDTH_Y, PALM_FACE_Z,
                      PREGRASP_DISTANCE, gripper_boxes)
from .observation import (DistanceGrid, ObservedCloud, cloud_from_drake, finger_samples,
                          preprocess, surface_seeds, voxel_downsample)
from .parts import ROI

T_DEFAULT = 0.02


@dataclass(frozen=True)
class Template:
    """A part to fit: points and outward normals in G, its ROI, and its grasp."""

    points: np.ndarray
    normals: np.ndarray
    roi: ROI
    width: float
    index: int
    grasp_type: str = ""
    name: str = ""
    #: Unit "up" (against gravity) in G when the grasp was demonstrated, or None.
    up: np.ndarray | None = None


def demonstrated_up(X_OG) -> np.ndarray:
    """Up in G for a grasp demonstrated on an object resting with its z axis up."""
    return np.asarray(X_OG, float)[:3, :3].T @ np.array([0.0, 0.0, 1.0])


def templates_from_dictionary(dictionary) -> list[Template]:
    """The dictionary's prototypes as templates."""
    return [Template(p.points, p.normals, p.roi, p.width, p.index, p.grasp_type,
                     f"prototype {p.index}",
                     demonstrated_up(dictionary.grasps[p.source_grasp].X_OG))
            for p in dictionary.prototypes]


@dataclass
class MatchingConfig:
    """Parameters of ``PartMatcher`` (lengths in metres)."""

    T: float = T_DEFAULT
    #: Observed points are averaged on this voxel grid before matching ...
    voxel_size: float = 0.005
    #: ... and on this coarser one for the pre-score of all hypotheses.
    coarse_voxel_size: float = 0.008
    #: Cell size of the tabulated distance fields used by the pre-score.
    grid_size: float = 0.004
    #: Points below table_z + table_margin are the table, not the object (None: keep all).
    table_z: float | None = 0.0
    table_margin: float = 0.006
    #: Camera positions in W. A template point counts in the score only if its normal
    #: faces one of them; with none, every template point counts (the paper's symmetric d).
    view_points: tuple[tuple[float, float, float], ...] = ()
    n_seeds: int = 16
    #: Seeds are moved toward the centre of the surface around them (see surface_seeds).
    seed_shift_radius: float = 0.025
    #: Template points used for the hypothesis pre-score (all are used when refining).
    n_template_points: int = 80
    #: Template points used by ICP.
    n_icp_points: int = 200
    #: Hypotheses refined with ICP and scored exactly, at most ``max_refine_per_template``
    #: of them from any one template (so that different parts compete).
    n_refine: int = 5
    max_refine_per_template: int = 2
    icp_iterations: int = 3
    #: The best this many refined fits are polished: turns about z of G (degrees), then
    #: slides toward the centroid (metres), kept when they rank better.
    n_polish: int = 1
    polish_turns_deg: tuple[float, ...] = (-30.0, -15.0, 15.0, 30.0)
    polish_slides: tuple[float, ...] = (0.015, 0.03, 0.05, 0.08)
    #: Further hypotheses returned as they are (pre-scored, not refined), ranked after the
    #: refined ones by ``unrefined_penalty``: alternatives for the collision filter.
    n_alternatives: int = 20
    unrefined_penalty: float = 0.03
    #: Cost per observed point inside the solid gripper (palm, fingers) at the grasp.
    collision_weight: float = 2.0
    #: Ranking: added cost per 10 cm between G and the observed centroid, horizontally.
    centroid_weight: float = 0.05
    #: Wanted free space between the grasped surface and each open finger pad.
    clearance: float = 0.01
    clearance_weight: float = 0.1
    #: Ranking: added cost for the fraction of the fingers' volume that lies where no
    #: camera could see (behind the observed surface): hidden parts of the object may be
    #: there. Needs ``view_points``.
    occlusion_weight: float = 0.5
    #: Ranking: added cost for pads that would not close square onto the surface,
    #: weight * (1 - mean |n . x_G|) at the first contacts (edges and corners slip).
    alignment_weight: float = 0.3
    #: Open wider than the template's width (up to the stroke) when that gives clearance.
    adapt_width: bool = True
    #: Hypotheses with more observed points inside the gripper are refined last.
    max_points_in_gripper: int = 2
    #: Ranking: added cost for tilting a template away from how it was demonstrated,
    #: weight * (1 - |cos|) of the angle between its demonstrated up and the world's up
    #: (sign-free: a part may be symmetric). Training objects are taken to rest z up.
    upright_weight: float = 0.2
    #: Fewer observed points than this in the cloud: nothing to match.
    min_points: int = 30
    seed: int = 0


@dataclass(frozen=True)
class GraspCandidate:
    """A fitted template: where to put the gripper, and how good the fit is."""

    X_WG: np.ndarray
    width: float
    prototype: int
    score: float          # fit cost: mean truncated cost per point, 0 (perfect) .. ~1
    rank_key: float       # score plus preferences; candidates are sorted by it
    n_observed: int       # observed points inside the ROI
    n_visible: int        # template points the camera could see
    clearance: float      # free space beside the grasped surface, per side (m)
    distance_to_centroid: float

    def to_dict(self) -> dict:
        return {"X_WG": np.asarray(self.X_WG).tolist(), "width": self.width,
                "prototype": self.prototype, "score": self.score, "rank_key": self.rank_key,
                "n_observed": self.n_observed, "n_visible": self.n_visible,
                "clearance": self.clearance, "distance_to_centroid": self.distance_to_centroid}


# --- templates -------------------------------------------------------------------------------------

@dataclass
class _PreparedTemplate:
    template: Template
    roi: ROI
    tree: cKDTree                 # all template points, in G
    grid: DistanceGrid            # f to the template, in G
    sub_points: np.ndarray        # subsample for the pre-score
    sub_normals: np.ndarray
    icp_points: np.ndarray        # larger subsample for ICP
    icp_normals: np.ndarray
    anchor: np.ndarray            # point, in G
    anchor_frame: np.ndarray      # columns: tangent, normal x tangent, normal (normal faces palm)

    def __post_init__(self):
        self.sub_points32 = self.sub_points.astype(np.float32)
        self.sub_normals32 = self.sub_normals.astype(np.float32)
        # Farthest ROI corner from the anchor. (The pre-score sees collisions with the
        # gripper only inside this reach; the exact score and the filter see all.)
        corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
        pts = np.asarray(self.roi.center) + corners * np.asarray(self.roi.half_extents)
        self.reach = float(np.max(np.linalg.norm(pts - self.anchor, axis=1)))


def _anchor(points, normals):
    """The template point where the approach axis first meets the part (normal to the palm)."""
    facing = normals[:, 2] < -0.5
    cand = np.flatnonzero(facing) if facing.any() else np.arange(len(points))
    r2 = points[cand, 0] ** 2 + points[cand, 1] ** 2
    near_axis = cand[r2 <= r2.min() + 0.01 ** 2]
    i = near_axis[np.argmin(points[near_axis, 2])]
    nb = np.linalg.norm(points - points[i], axis=1) < 0.025
    n = normals[nb].mean(axis=0)
    n /= np.linalg.norm(n)
    q = points[nb] - points[nb].mean(axis=0)
    q -= np.outer(q @ n, n)
    w, v = np.linalg.eigh(q.T @ q)
    t = v[:, 2] - np.dot(v[:, 2], n) * n
    t /= np.linalg.norm(t)
    return points[i], np.column_stack([t, np.cross(n, t), n])


def prepare_template(t: Template, config: MatchingConfig, rng) -> _PreparedTemplate:
    roi = t.roi.bounded(t.width)
    order = rng.permutation(len(t.points))
    sub = order[:min(config.n_template_points, len(t.points))]
    icp = order[:min(config.n_icp_points, len(t.points))]
    a, F = _anchor(t.points, t.normals)
    tree = cKDTree(t.points)
    grid = DistanceGrid(t.points, config.T, config.grid_size, tree)
    return _PreparedTemplate(t, roi, tree, grid, t.points[sub], t.normals[sub],
                             t.points[icp], t.normals[icp], a, F)


# --- scoring -------------------------------------------------------------------------------------

def _visible(n_W, p_W, views):
    """Mask of points whose normal faces at least one view point (all, if none are known)."""
    if len(views) == 0:
        return np.ones(p_W.shape[:-1], bool)
    vis = np.zeros(p_W.shape[:-1], bool)
    for v in views:
        vis |= np.einsum("...j,...j->...", n_W, v - p_W) > 0
    return vis


def _in_gripper(p_G, width):
    """Mask of points inside the solid gripper (palm, fingers) opened to ``width``.

    Uses that the boxes are axis-aligned in G and the fingers mirror each other in x.
    """
    palm, finger, _ = gripper_boxes(width)
    ax, ay, z = np.abs(p_G[..., 0]), np.abs(p_G[..., 1]), p_G[..., 2]
    in_palm = ((ax <= palm.half_extents[0]) & (ay <= palm.half_extents[1])
               & (np.abs(z - palm.center[2]) <= palm.half_extents[2]))
    in_finger = ((np.abs(ax - abs(finger.center[0])) <= finger.half_extents[0])
                 & (ay <= finger.half_extents[1])
                 & (np.abs(z - finger.center[2]) <= finger.half_extents[2]))
    return in_palm | in_finger


class _CoarseView:
    """The observation for the pre-score: a coarse point subset and f to the fine cloud."""

    def __init__(self, obs: ObservedCloud, config: MatchingConfig):
        self.points = voxel_downsample(obs.points, config.coarse_voxel_size)
        # A far point to pad neighbourhoods with: outside every ROI and gripper.
        self.points32 = np.vstack([self.points, [[1e3, 1e3, 1e3]]]).astype(np.float32)
        self.tree = cKDTree(self.points)
        # Each coarse point stands for this many fine ones (keeps the score's balance).
        self.weight = len(obs.points) / len(self.points)
        h = max(config.grid_size, config.voxel_size)
        self.grid = DistanceGrid.from_edt(obs.points, config.T, h)

    def neighbourhoods(self, centres, radius) -> np.ndarray:
        """(S, K) indices of the coarse points within ``radius`` of each centre, padded
        with the index of the far point."""
        lists = self.tree.query_ball_point(centres, radius)
        k = max(1, max(len(x) for x in lists))
        out = np.full((len(lists), k), len(self.points), dtype=np.int64)
        for i, x in enumerate(lists):
            out[i, :len(x)] = x
        return out


def prescore(pt: _PreparedTemplate, view: _CoarseView, Rs, ts, config, views,
             neighbours) -> np.ndarray:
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
    hit = _in_gripper(p_G, pt.template.width).sum(axis=1) * view.weight
    Rt = np.transpose(Rs32, (0, 2, 1))
    p_W = np.matmul(pt.sub_points32[None], Rt) + ts32[:, None, :]
    n_W = np.matmul(pt.sub_normals32[None], Rt)
    vis = _visible(n_W, p_W, views)
    scale = len(pt.template.points) / len(pt.sub_points)
    f_p = np.where(vis, view.grid.lookup(p_W), 0.0).sum(axis=1) * scale
    n_v = vis.sum(axis=1) * scale
    denom = n_o + n_v
    cost = (f_o + f_p + config.collision_weight * hit) / np.maximum(denom, 1e-9)
    return np.where(denom > 0, cost, 1.0) + upright_penalty(pt.template, Rs, config)


def upright_penalty(template: Template, Rs, config) -> np.ndarray:
    """``upright_weight * (1 - |cos|)`` of the tilt of the demonstrated up, per pose."""
    if template.up is None or config.upright_weight == 0:
        return np.zeros(len(Rs))
    up_W = np.asarray(Rs) @ template.up  # (H, 3)
    return config.upright_weight * (1.0 - np.abs(up_W[:, 2]))


@dataclass
class _Fit:
    cost: float
    n_obs: int
    n_vis: int


def score_pose(pt: _PreparedTemplate, obs: ObservedCloud, R, t, config, views,
               width=None) -> _Fit:
    """The exact fit cost of template ``pt`` with G at (R, t) in W (see module docstring)."""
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
    vis = _visible(n_W, p_W, views)
    d_p, _ = obs.tree.query(p_W[vis], k=1, distance_upper_bound=T)
    cost += np.minimum(d_p / T, 1.0).sum() * scale
    cost += config.collision_weight * _in_gripper(p_G, width).sum()
    n_vis = vis.sum() * scale
    denom = len(o) + n_vis
    return _Fit(float(cost / denom) if denom > 0 else 1.0, int(len(o)), int(round(n_vis)))


def _collision_free(points, Rs, ts, width, config) -> np.ndarray:
    """Mask of poses whose gripper holds (almost) no observed point and clears the table,
    at the grasp and at the pre-grasp (a cheap version of the filter's main checks)."""
    p_G = np.matmul((points[None] - ts[:, None, :]).astype(np.float32),
                    Rs.astype(np.float32))
    hits = _in_gripper(p_G, width).sum(axis=1)
    ok = hits <= config.max_points_in_gripper
    if config.table_z is not None:
        corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
        pts = np.vstack([b.center + corners * b.half_extents for b in gripper_boxes(width)])
        pre = pts - [0.0, 0.0, PREGRASP_DISTANCE]
        for q in (pts, pre):  # world z of the box corners: q . (row z of R) + t_z
            lowest = (np.einsum("nj,hj->hn", q, Rs[:, 2, :]) + ts[:, 2:3]).min(axis=1)
            ok &= lowest > config.table_z
    return ok


def _kabsch(A, B):
    """R, t minimizing sum |R a + t - b|^2."""
    ca, cb = A.mean(axis=0), B.mean(axis=0)
    U, _, Vt = np.linalg.svd((A - ca).T @ (B - cb))
    D = np.diag([1.0, 1.0, np.sign(np.linalg.det(Vt.T @ U.T))])
    R = Vt.T @ D @ U.T
    return R, cb - R @ ca


def refine_icp(pt: _PreparedTemplate, obs: ObservedCloud, R, t, config, views):
    """Truncated symmetric point-to-point ICP from (R, t), on the ICP subsample of the template."""
    T = config.T
    c, he = np.asarray(pt.roi.center), np.asarray(pt.roi.half_extents) + T
    # Only observed points that can come near the ROI during refinement matter.
    near = obs.tree.query_ball_point(R @ c + t, np.linalg.norm(he) + 0.03)
    O = obs.points[near]
    if len(O) < 6:
        return R, t
    o_tree = cKDTree(O)
    P, N = pt.icp_points, pt.icp_normals
    for _ in range(config.icp_iterations):
        p_G = (O - t) @ R
        o_idx = np.flatnonzero(np.all(np.abs(p_G - c) <= he, axis=1))
        d1, j1 = pt.tree.query(p_G[o_idx], k=1, distance_upper_bound=T)
        ok1 = np.isfinite(d1)
        p_W = P @ R.T + t
        vis = np.flatnonzero(_visible(N @ R.T, p_W, views))
        d2, j2 = o_tree.query(p_W[vis], k=1, distance_upper_bound=T)
        ok2 = np.isfinite(d2)
        A = np.vstack([pt.template.points[j1[ok1]], P[vis[ok2]]])  # template points, in G
        B = np.vstack([O[o_idx[ok1]], O[j2[ok2]]])                 # their matches, in W
        if len(A) < 6:
            break
        R_new, t_new = _kabsch(A, B)
        done = np.linalg.norm(t_new - t) < 2e-4 and np.abs(R_new - R).max() < 2e-4
        R, t = R_new, t_new
        if done:
            break
    return R, t


def grasp_contacts(pt: _PreparedTemplate, obs: ObservedCloud, R, t, config):
    """Where the pads would close: (clearance per side, opening to use, contact alignment).

    Clearance is the free space beside the observed part between the open
    fingers; with ``adapt_width`` the opening grows (up to the stroke) to keep
    ``config.clearance``. Alignment is the mean |n . x_G| of the observed
    surface where a pad would first touch it, on the better-seen side: 1 when
    the pads close square onto the surface, small when they would squeeze an
    edge or a corner.
    """
    p_G = (obs.points - t) @ R
    between = np.flatnonzero((np.abs(p_G[:, 1]) <= PAD_WIDTH_Y / 2 + 0.005)
                             & (p_G[:, 2] >= PALM_FACE_Z) & (p_G[:, 2] <= FINGER_TIP_Z)
                             & (np.abs(p_G[:, 0]) <= MAX_OPENING / 2))
    width = pt.template.width
    if len(between) == 0:
        return width / 2, width, 0.0
    x = p_G[between, 0]
    half_span = float(np.max(np.abs(x)))
    if config.adapt_width and half_span + config.clearance > width / 2:
        width = min(MAX_OPENING, 2 * (half_span + config.clearance))
    at_pads = np.abs(p_G[between, 2]) <= PAD_LENGTH_Z / 2 + 0.005
    sides = []
    for side in (x < 0, x > 0):
        m = side & at_pads
        if m.any():
            xs = x[m]
            extreme = np.abs(xs) >= np.abs(xs).max() - 0.005  # the first surface each pad meets
            sides.append(between[np.flatnonzero(m)[extreme]])
    if not sides:
        return width / 2 - half_span, width, 0.0
    # The better side counts: a single view often shows only the rim of the far face.
    alignment = [float(np.mean(np.abs(obs.normals_at(idx) @ R[:, 0]))) for idx in sides]
    return width / 2 - half_span, width, float(np.max(alignment))


class PartMatcher:
    """Fits templates to observed clouds. Build once per dictionary, call ``match`` per view."""

    def __init__(self, templates: list[Template], config: MatchingConfig | None = None):
        if not templates:
            raise ValueError("no templates to match (empty dictionary?)")
        self.config = config or MatchingConfig()
        rng = np.random.default_rng(self.config.seed)
        self._templates = [prepare_template(t, self.config, rng) for t in templates]
        self._template_index = {p.template.index: i for i, p in enumerate(self._templates)}

    @property
    def templates(self) -> list[Template]:
        return [p.template for p in self._templates]

    def _hypotheses(self, obs: ObservedCloud, pt: _PreparedTemplate, seeds):
        """Rotations (H, 3, 3) and translations (H, 3) putting the anchor on each seed."""
        n, tng = obs.local_frames(seeds)
        tng = tng - np.einsum("ij,ij->i", tng, n)[:, None] * n
        tng /= np.linalg.norm(tng, axis=1, keepdims=True)
        Fs = np.stack([tng, np.cross(n, tng), n], axis=2)            # (S, 3, 3)
        turns = [np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
                 for a in np.arange(4) * np.pi / 2]
        Rs = np.concatenate([Fs @ Rz @ pt.anchor_frame.T for Rz in turns])   # (4S, 3, 3)
        ts = np.tile(obs.points[seeds], (4, 1)) - Rs @ pt.anchor
        return Rs, ts

    def match(self, p_WQ) -> list[GraspCandidate]:
        """Ranked grasp candidates for an (N, 3) cloud in W (or a Drake PointCloud)."""
        if hasattr(p_WQ, "xyzs"):
            p_WQ = cloud_from_drake(p_WQ)
        cfg = self.config
        obs = preprocess(p_WQ, cfg)
        if obs is None:
            return []
        views = np.asarray(cfg.view_points, float).reshape(-1, 3)
        seeds = surface_seeds(obs, cfg.n_seeds, cfg.seed_shift_radius, cfg.seed)
        view = _CoarseView(obs, cfg)
        scored = []  # (cost, template, R, t)
        for ti, pt in enumerate(self._templates):
            Rs, ts = self._hypotheses(obs, pt, seeds)
            # Every hypothesis puts the anchor on its seed: the ROI lies within reach.
            nb = view.neighbourhoods(obs.points[seeds], pt.reach)
            costs = prescore(pt, view, Rs, ts, cfg, views, np.tile(nb, (4, 1)))
            order = np.argsort(costs, kind="stable")[:max(cfg.n_refine, cfg.n_alternatives)]
            # A hypothesis whose gripper would sit in the observed surface or in the table
            # is not worth refining: the filter would reject it.
            free = _collision_free(view.points, Rs[order], ts[order], pt.template.width, cfg)
            # Colliding ones stay only as a last resort.
            scored.extend((float(costs[i]) + (0.0 if f else 1.0), ti, Rs[i], ts[i])
                          for i, f in zip(order, free))
        scored.sort(key=lambda x: x[0])
        chosen, per = [], {}
        for item in scored:
            if per.get(item[1], 0) < cfg.max_refine_per_template:
                per[item[1]] = per.get(item[1], 0) + 1
                chosen.append(item)
                if len(chosen) == cfg.n_refine:
                    break
        out = [self._candidate(obs, ti, *refine_icp(self._templates[ti], obs, R, t, cfg, views),
                               views) for _, ti, R, t in chosen]
        out.sort(key=lambda c: c.rank_key)
        out = [self._polish(obs, c, views) if i < cfg.n_polish else c for i, c in enumerate(out)]
        # Behind the refined fits, the next best hypotheses as they are: alternatives for
        # when the filter rejects the best ones (a finger would hit the pot beside a handle).
        taken = {id(c) for c in chosen}
        rest = [x for x in scored if id(x) not in taken][:cfg.n_alternatives]
        out += [self._candidate(obs, ti, R, t, views, prescored=cost) for cost, ti, R, t in rest]
        out.sort(key=lambda c: c.rank_key)
        return out

    def _polish(self, obs, cand: GraspCandidate, views) -> GraspCandidate:
        """Local search on the ranking key around a refined fit.

        ICP aligns a part but cannot tell where along a symmetric part (a handle,
        a long body) to grasp, nor fix a rotation about the approach axis that the
        tolerant T hides; the preferences can. Try small turns about z of G, then
        slides toward the centroid (across the approach), keeping what ranks better.
        """
        ti = self._template_index[cand.prototype]
        best = cand
        R0, t0 = cand.X_WG[:3, :3], cand.X_WG[:3, 3]
        for deg in self.config.polish_turns_deg:
            a = np.radians(deg)
            Rz = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1.0]])
            c = self._candidate(obs, ti, R0 @ Rz, t0, views)
            if c.rank_key < best.rank_key:
                best = c
        R, t = best.X_WG[:3, :3], best.X_WG[:3, 3]
        off = obs.centroid - t
        off -= np.dot(off, R[:, 2]) * R[:, 2]
        dist = np.linalg.norm(off)
        for step in self.config.polish_slides:
            if step >= dist:
                break
            c = self._candidate(obs, ti, R, t + off / dist * step, views)
            if c.rank_key < best.rank_key:
                best = c
        return best

    def _candidate(self, obs, ti, R, t, views, prescored=None) -> GraspCandidate:
        cfg, pt = self.config, self._templates[ti]
        # Offset from the centroid, not counting the part along the approach axis: a
        # top grasp sits above the centroid, a side grasp in front of it.
        off = obs.centroid - t
        dist = float(np.linalg.norm(off - np.dot(off, R[:, 2]) * R[:, 2]))
        X = np.eye(4)
        X[:3, :3], X[:3, 3] = R, t
        if prescored is not None:
            # An unrefined fallback (its pre-score holds the upright term already), ranked
            # after refined fits of the same cost; contacts and visibility are left to the
            # filter.
            key = prescored + cfg.unrefined_penalty + cfg.centroid_weight * dist / 0.1
            return GraspCandidate(X, float(pt.template.width), pt.template.index,
                                  float(prescored), float(key), 0, 0, 0.0, dist)
        up = float(upright_penalty(pt.template, R[None], cfg)[0])
        clearance, width, alignment = grasp_contacts(pt, obs, R, t, cfg)
        fit = score_pose(pt, obs, R, t, cfg, views, width=width)
        cost, n_obs, n_vis = fit.cost, fit.n_obs, fit.n_vis
        deficit = max(0.0, cfg.clearance - clearance) / cfg.clearance
        # Fingers in space no camera saw may meet hidden parts of the object there.
        hidden = 0.0
        if obs.buffers:
            hidden = float(obs.occluded(finger_samples(width) @ R.T + t).mean())
        key = (cost + cfg.centroid_weight * dist / 0.1 + cfg.clearance_weight * deficit
               + cfg.occlusion_weight * hidden + cfg.alignment_weight * (1.0 - alignment) + up)
        return GraspCandidate(X, float(width), pt.template.index, cost, float(key), n_obs, n_vis,
                              float(clearance), dist)
