"""Fitting prototype parts to an observed point cloud (paper Sec. V, Fig. 10).

Given a single-view cloud ``p_WQ`` of an object and a set of *templates* (the
dictionary's prototypes; or, for baselines, its candidates or whole-object
clouds), ``PartMatcher.match`` returns gripper poses ``X_WG`` ranked by how
well a template fits the cloud there:

1. Preprocess: drop non-finite points and the table, voxel-downsample, estimate
   normals (oriented toward the camera) and local principal directions.
2. Hypotheses: at seed points spread over the cloud (farthest-point sampling),
   put the template's *anchor* -- the point where the approach axis z_G first
   meets the part, normal facing the palm -- on the seed, its normal along the
   seed's normal, and its tangent directions along the seed's (four turns about
   the normal). So the palm is always on the observed side.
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
   closer than T both ways, Kabsch), and score them exactly.
5. Rank by cost plus small preferences for grasps near the observed centroid
   (horizontally) and with clearance beside the open fingers.

Pure numpy/scipy. ``cloud_from_drake`` converts a Drake ``PointCloud``.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import lru_cache

import numpy as np
from scipy import ndimage
from scipy.spatial import cKDTree

from .gripper import (FINGER_TIP_Z, MAX_OPENING, PAD_LENGTH_Z, PAD_WIDTH_Y, PALM_FACE_Z,
                      PREGRASP_DISTANCE, gripper_boxes)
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
    n_icp_points: int = 250
    #: Hypotheses refined with ICP and scored exactly, at most ``max_refine_per_template``
    #: of them from any one template (so that different parts compete).
    n_refine: int = 5
    max_refine_per_template: int = 2
    icp_iterations: int = 4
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


# --- observed cloud ------------------------------------------------------------------------------

@dataclass
class ObservedCloud:
    """The preprocessed observation: voxel-averaged points, their centroid, a KD-tree."""

    points: np.ndarray
    centroid: np.ndarray
    tree: cKDTree = field(repr=False)
    view_points: np.ndarray = field(repr=False, default_factory=lambda: np.zeros((0, 3)))
    buffers: list = field(repr=False, default_factory=list)  # a DepthBuffer per view point
    _normals: dict = field(repr=False, default_factory=dict)  # point index -> normal

    def normals_at(self, idx) -> np.ndarray:
        """Normals at points ``idx``, each estimated once per observation (memoized)."""
        idx = np.asarray(idx, dtype=np.int64)
        new = np.array([i for i in np.unique(idx) if i not in self._normals], dtype=np.int64)
        if len(new):
            n, _ = self.local_frames(new)
            self._normals.update(zip(new.tolist(), n))
        return np.array([self._normals[i] for i in idx.tolist()]).reshape(-1, 3)

    def occluded(self, q) -> np.ndarray:
        """Mask of points hidden from every camera (unknown space); none without cameras."""
        if not self.buffers:
            return np.zeros(np.shape(q)[:-1], bool)
        m = self.buffers[0].occluded(q)
        for b in self.buffers[1:]:
            m &= b.occluded(q)
        return m

    def local_frames(self, idx=None, k: int = 12):
        """Unit normals (facing the camera) and tangents (largest spread) at points ``idx``.

        Computed on demand: matching needs them only at its seed points.
        """
        idx = np.arange(len(self.points)) if idx is None else np.asarray(idx)
        p = self.points[idx]
        _, nn = self.tree.query(p, k=min(k, len(self.points)))
        nb = self.points[nn] - self.points[nn].mean(axis=1, keepdims=True)
        _, v = np.linalg.eigh(np.einsum("nki,nkj->nij", nb, nb))  # ascending
        n, t = v[:, :, 0], v[:, :, 2]
        if len(self.view_points):
            # Orient normals toward the nearest view point: the side the camera saw.
            d = np.linalg.norm(p[:, None] - self.view_points[None], axis=2)
            toward = self.view_points[np.argmin(d, axis=1)] - p
        else:
            toward = p - self.centroid  # no camera known: outward from the centroid
        n = np.where(np.einsum("ij,ij->i", n, toward)[:, None] < 0, -n, n)
        return n, t


def cloud_from_drake(point_cloud) -> np.ndarray:
    """(N, 3) array of the points of a Drake ``PointCloud`` (non-finite points kept)."""
    return np.asarray(point_cloud.xyzs(), dtype=float).T.copy()


def clean_points(p_WQ, config: MatchingConfig) -> np.ndarray:
    """Finite points above the table (all finite points when ``table_z`` is None)."""
    p = np.asarray(p_WQ, dtype=float).reshape(-1, 3)
    if config.table_z is not None:
        # A comparison is False for NaN: this drops the table and most invalid pixels in
        # one cheap pass over the (often mostly invalid) raw snapshot.
        p = p[p[:, 2] > config.table_z + config.table_margin]
    return p[np.all(np.isfinite(p), axis=1)]


def voxel_downsample(p, h):
    """Centroid of the points in each occupied cell of an h grid (order: by cell)."""
    if len(p) == 0:
        return p
    ijk = np.floor((p - p.min(axis=0)) / h).astype(np.int64)
    key = (ijk[:, 0] * (ijk[:, 1].max() + 1) + ijk[:, 1]) * (ijk[:, 2].max() + 1) + ijk[:, 2]
    _, inv, cnt = np.unique(key, return_inverse=True, return_counts=True)
    out = np.zeros((len(cnt), 3))
    np.add.at(out, inv, p)
    return out / cnt[:, None]


def preprocess(p_WQ, config: MatchingConfig) -> ObservedCloud | None:
    """Cleans and downsamples the cloud; None if too few points remain."""
    p = clean_points(p_WQ, config)
    if len(p) < config.min_points:
        return None
    p = voxel_downsample(p, config.voxel_size)
    if len(p) < config.min_points:
        return None
    views = np.asarray(config.view_points, float).reshape(-1, 3)
    buffers = [DepthBuffer(p, v) for v in views] if config.occlusion_weight > 0 else []
    return ObservedCloud(p, p.mean(axis=0), cKDTree(p), views, buffers)


def surface_seeds(obs: ObservedCloud, n: int, shift_radius: float, start: int = 0):
    """Seed points spread over the cloud and moved off its rims.

    Farthest-point sampling spreads the seeds but favours extremities (a
    handle's far corner); templates are anchored at face centres, so each seed
    is moved to the observed point nearest the centroid of its neighbourhood
    (one mean-shift step of radius ``shift_radius``).
    """
    seeds = farthest_point_seeds(obs.points, n, start)
    if shift_radius <= 0:
        return seeds
    out = []
    for i, nb in zip(seeds, obs.tree.query_ball_point(obs.points[seeds], shift_radius)):
        _, j = obs.tree.query(obs.points[nb].mean(axis=0))
        out.append(int(j))
    return np.array(list(dict.fromkeys(out)))


def farthest_point_seeds(p, n, start=0):
    n = min(n, len(p))
    chosen = [start % len(p)]
    d = np.linalg.norm(p - p[chosen[0]], axis=1)
    for _ in range(n - 1):
        i = int(np.argmax(d))
        chosen.append(i)
        d = np.minimum(d, np.linalg.norm(p - p[i], axis=1))
    return np.array(chosen)


# --- distance grids -------------------------------------------------------------------------------

class DistanceGrid:
    """Truncated cost ``f = min(d / T, 1)`` to a point set, tabulated on a grid.

    Built once (for a template, or per observed cloud) so that scoring many
    poses is a gather instead of a nearest-neighbour search. Values are exact
    at the cell centres and read at the nearest centre (error below
    ``h * sqrt(3) / 2`` in distance); outside the grid f = 1.
    """

    def __init__(self, points, T, h, tree=None):
        self.T, self.h = float(T), float(h)
        self.lo = points.min(axis=0) - T
        dims = np.ceil((points.max(axis=0) + T - self.lo) / h).astype(int) + 1
        self.dims = dims
        ijk = np.indices(dims).reshape(3, -1).T
        centres = self.lo + ijk * h
        tree = tree or cKDTree(points)
        d, _ = tree.query(centres, k=1, distance_upper_bound=T)
        self.values = np.minimum(d / T, 1.0).astype(np.float32).reshape(tuple(dims))

    def lookup(self, q) -> np.ndarray:
        # The grid reaches T beyond every point, so its border cells hold f = 1: points
        # outside can simply be clamped onto the border.
        dt = q.dtype.type
        i = np.rint((q[..., 0] - dt(self.lo[0])) / dt(self.h)).astype(np.int32)
        j = np.rint((q[..., 1] - dt(self.lo[1])) / dt(self.h)).astype(np.int32)
        k = np.rint((q[..., 2] - dt(self.lo[2])) / dt(self.h)).astype(np.int32)
        nx, ny, nz = (int(n) for n in self.dims)
        np.clip(i, 0, nx - 1, out=i)
        np.clip(j, 0, ny - 1, out=j)
        np.clip(k, 0, nz - 1, out=k)
        return self.values.ravel()[(i * ny + j) * nz + k]


class DepthBuffer:
    """What a camera at ``view`` saw: the nearest observed range in each direction.

    Rebuilt from the cloud itself (directions binned by azimuth and elevation,
    holes of a bin closed by a 3x3 minimum), so that any point can be asked
    whether it lies behind the observed surface -- in space the camera could
    not see, where hidden parts of the object may be.
    """

    def __init__(self, points, view, bin_rad: float = 0.01, margin: float = 0.01):
        self.view, self.bin, self.margin = np.asarray(view, float), float(bin_rad), float(margin)
        az, el, r = self._polar(points)
        self.lo = np.array([az.min(), el.min()]) - 2 * self.bin
        ij = np.floor((np.column_stack([az, el]) - self.lo) / self.bin).astype(int)
        self.shape = tuple(ij.max(axis=0) + 3)
        buf = np.full(self.shape, np.inf)
        np.minimum.at(buf, (ij[:, 0], ij[:, 1]), r)
        self.buffer = ndimage.minimum_filter(buf, size=3, mode="constant", cval=np.inf)

    def _polar(self, q):
        d = np.asarray(q, float) - self.view
        r = np.linalg.norm(d, axis=-1)
        return (np.arctan2(d[..., 1], d[..., 0]), np.arcsin(np.clip(d[..., 2] / r, -1, 1)), r)

    def occluded(self, q) -> np.ndarray:
        """Mask of points farther from the camera than the surface it saw in their direction."""
        az, el, r = self._polar(q)
        ij = np.floor((np.stack([az, el], axis=-1) - self.lo) / self.bin).astype(int)
        inside = np.all((ij >= 0) & (ij < self.shape), axis=-1)
        ij = np.clip(ij, 0, np.array(self.shape) - 1)
        seen = self.buffer[ij[..., 0], ij[..., 1]]
        return inside & (r > seen + self.margin)


@lru_cache(maxsize=256)
def _finger_samples(width_mm: int, step: float) -> np.ndarray:
    from .gripper import finger_boxes
    out = []
    width = width_mm / 1000
    for b in finger_boxes(width):
        axes = [np.linspace(c - h, c + h, max(2, int(np.ceil(2 * h / step)) + 1))
                for c, h in zip(b.center, b.half_extents)]
        out.append(np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3))
    pts = np.vstack(out)
    pts.setflags(write=False)
    return pts


def finger_samples(width: float, step: float = 0.006) -> np.ndarray:
    """Points (N, 3) filling both finger boxes at opening ``width`` (to the mm), in G."""
    return _finger_samples(int(round(width * 1000)), step)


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
        self.grid = _edt_grid(obs.points, config.T, h)

    def neighbourhoods(self, centres, radius) -> np.ndarray:
        """(S, K) indices of the coarse points within ``radius`` of each centre, padded
        with the index of the far point."""
        lists = self.tree.query_ball_point(centres, radius)
        k = max(1, max(len(x) for x in lists))
        out = np.full((len(lists), k), len(self.points), dtype=np.int64)
        for i, x in enumerate(lists):
            out[i, :len(x)] = x
        return out


def _edt_grid(points, T, h):
    """A DistanceGrid of f to ``points`` from a Euclidean distance transform (fast)."""
    g = object.__new__(DistanceGrid)
    g.T, g.h = float(T), float(h)
    g.lo = points.min(axis=0) - T - h  # one more cell, so the border is surely f = 1
    g.dims = np.ceil((points.max(axis=0) + T + h - g.lo) / h).astype(int) + 1
    occ = np.ones(tuple(g.dims), bool)
    ijk = np.rint((points - g.lo) / h).astype(int)
    occ[ijk[:, 0], ijk[:, 1], ijk[:, 2]] = False
    d = ndimage.distance_transform_edt(occ, sampling=h)
    g.values = np.minimum(d / T, 1.0).astype(np.float32)
    return g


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

    def with_config(self, **changes) -> "PartMatcher":
        new = object.__new__(PartMatcher)
        new.config = replace(self.config, **changes)
        new._templates = self._templates
        new._template_index = self._template_index
        return new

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
