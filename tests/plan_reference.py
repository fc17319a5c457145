"""The planning code as it was before the compiled kernels (commit d6ef519), kept as
the reference that tests/test_plan_kernels.py checks the fast paths against.

Functions are verbatim copies; methods became functions of their object
(``local_frames(obs, ...)``, ``check(filter, ...)``, ``distance_grid_from_edt``
for ``DistanceGrid.from_edt``, ``lookup(grid, q)`` for ``DistanceGrid.lookup``,
``within(near, r)`` for ``Neighbourhoods.within``), normals are computed without
the memo, and ``from_points`` (which ``observe`` uses) builds the old ``DepthBuffer``.
Code that only this reference used left the package later (at fba865d) and lives here
too: ``swept_box_mask``, ``lookup``, ``within``, ``visible``, ``in_gripper``,
``prescore_visible``, ``kabsch``.
``ReferenceMatcher`` is ``PartMatcher`` with its old ``match``,
``_shortlist``, ``_seed_frames``, ``_polish`` and ``_candidate`` on these.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage
from scipy.spatial import cKDTree

from partgrasp_drake.plan.generators.common import (BaselineConfig, dedupe as _dedupe,
                                                   horizontal_approaches as _horizontal_approaches)
from partgrasp_drake.plan.generators.edge_pinch import BELOW_OFFSETS as _BELOW_OFFSETS
from partgrasp_drake.plan.candidates import GraspCandidate
from partgrasp_drake.plan.filtering import _count_in_boxes
from partgrasp_drake.world.gripper import DEFAULT_GRIPPER, GripperModel
from partgrasp_drake.plan.matching import PartMatcher, _rot_z
from partgrasp_drake.plan.observation import DistanceGrid, ObservationConfig, ObservedCloud
from partgrasp_drake.plan.scoring import Fit, Neighbourhoods, TemplateStack, upright_penalty
from partgrasp_drake.plan.templates import PreparedTemplate
from partgrasp_drake.world.transforms import look_at_rotation
from partgrasp_drake.plan.unseen import unseen_points as package_unseen_points


def normals_at(obs, idx):
    """``ObservedCloud.normals_at`` without the memo (the same values)."""
    n, _ = local_frames(obs, np.asarray(idx, dtype=np.int64))
    return n.reshape(-1, 3)


# --- partgrasp_drake/observation.py: ObservedCloud.local_frames (as at d6ef519)
def local_frames(self, idx=None, k: int | None = None):
    """Unit normals (facing the camera) and tangents (largest spread) at points ``idx``.

    Computed on demand: matching needs them only at its seed points.
    """
    idx = np.arange(len(self.points)) if idx is None else np.asarray(idx)
    p = self.points[idx]
    _, nn = self.tree.query(p, k=min(k or self.normal_neighbours, len(self.points)))
    nn = nn.reshape(len(p), -1)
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


# --- partgrasp_drake/observation.py: DepthBuffer (as at d6ef519)
class DepthBuffer:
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
        az, el, r = self._polar(q)
        ij = np.floor((np.stack([az, el], axis=-1) - self.lo) / self.bin).astype(int)
        inside = np.all((ij >= 0) & (ij < self.shape), axis=-1)
        ij = np.clip(ij, 0, np.array(self.shape) - 1)
        seen = self.buffer[ij[..., 0], ij[..., 1]]
        return inside & (r > seen + self.margin)


def occluded(obs, q):
    """``ObservedCloud.occluded`` as it was (on the observation's reference buffers)."""
    if not obs.buffers:
        return np.zeros(np.shape(q)[:-1], bool)
    m = obs.buffers[0].occluded(q)
    for b in obs.buffers[1:]:
        m &= b.occluded(q)
    return m


# --- partgrasp_drake/observation.py: ObservedCloud.from_points (as at d6ef519)
def from_points(points, view_points=(), table_z=None, occlusion=True,
                config: ObservationConfig | None = None, n_raw=None) -> "ObservedCloud":
    """An observation of already cleaned, voxel-averaged object points (with the reference
    depth buffers)."""
    config = config or ObservationConfig()
    p = np.asarray(points, float).reshape(-1, 3)
    views = np.asarray(view_points, float).reshape(-1, 3)
    buffers = ([DepthBuffer(p, v, config.occlusion_bin_rad, config.occlusion_margin)
                for v in views] if occlusion and len(p) else [])
    return ObservedCloud(p, p.mean(axis=0), cKDTree(p), views, buffers, table_z,
                         len(p) if n_raw is None else int(n_raw), config.normal_neighbours)


# --- partgrasp_drake/filtering.py: _swept_box_mask (as at fba865d, the numpy code of the
# filter's swept-box counts)
def swept_box_mask(p_G, box, direction, length, margin) -> np.ndarray:
    """Points inside ``box`` (in G) swept by s * direction, s in [0, length], grown by margin.

    For each axis the condition |p - s d - c| <= h is an interval of s; the
    point is swept over iff the intervals and [0, length] intersect.
    """
    d = np.asarray(direction, float)
    c, h = box.center, box.half_extents + margin
    lo = np.zeros(len(p_G))
    hi = np.full(len(p_G), float(length))
    for a in range(3):
        r = p_G[:, a] - c[a]
        if abs(d[a]) < 1e-12:
            bad = np.abs(r) > h[a]
            lo[bad], hi[bad] = 1.0, 0.0
        else:
            s1, s2 = (r - h[a]) / d[a], (r + h[a]) / d[a]
            lo = np.maximum(lo, np.minimum(s1, s2))
            hi = np.minimum(hi, np.maximum(s1, s2))
    return lo <= hi


# --- partgrasp_drake/filtering.py: GraspFilter.check (as at d6ef519)
def check(self, X_WG, width: float, p_W: np.ndarray) -> str | None:
    """The reason to reject the grasp, or None if it passes."""
    cfg, g = self.config, self.gripper
    pregrasp, safe_height = self.motion.pregrasp_distance, self.motion.safe_height
    X_WG = np.asarray(X_WG, float)
    if not 0 < width <= g.stroke + 1e-9:
        return "width_out_of_range"
    R, t = X_WG[:3, :3], X_WG[:3, 3]
    p_G = (np.asarray(p_W, float) - t) @ R
    boxes = g.boxes(width)
    at_grasp = np.zeros(len(p_G), bool)
    for b in boxes:
        at_grasp |= b.contains(p_G, cfg.margin)
    if at_grasp.sum() > cfg.max_points_in_gripper:
        return "collision_at_grasp"
    approach = np.zeros(len(p_G), bool)
    for b in boxes:  # the gripper at the grasp, swept back to the pre-grasp (-z of G)
        approach |= swept_box_mask(p_G, b, [0, 0, -1], pregrasp, cfg.margin)
    if approach.sum() > cfg.max_points_in_gripper:
        return "collision_on_approach"
    pre = X_WG.copy()
    pre[:3, 3] = t - pregrasp * R[:, 2]
    drop = safe_height - pre[2, 3]
    if drop > 0:
        up_G = R.T @ np.array([0.0, 0.0, 1.0])  # from the pre-grasp up to the safe height
        p_pre = p_G + pregrasp * np.array([0, 0, 1.0])  # points in pre-grasp G
        descent = np.zeros(len(p_G), bool)
        for b in boxes:
            descent |= swept_box_mask(p_pre, b, up_G, drop, cfg.margin)
        if descent.sum() > cfg.max_points_in_gripper:
            return "collision_on_descent"
    if g.closing_region(width).contains(p_G).sum() < cfg.min_points_between_pads:
        return "too_few_points_between_pads"
    if self.scene is not None:
        n = max(2, cfg.approach_samples)
        for s in np.linspace(0.0, 1.0, n):
            X = X_WG.copy()
            X[:3, 3] = t - s * pregrasp * R[:, 2]
            if self.scene.collides(X, width):
                return "collision_with_scene"
        if drop > 0:
            top = pre.copy()
            top[2, 3] = safe_height
            if self.scene.collides(top, width):
                return "collision_with_scene"
    return None


# --- partgrasp_drake/observation.py: crop_points (as at d6ef519)
def crop_points(p_WQ, lo=None, hi=None, table_z=None, table_margin=0.0):
    """Finite points inside the box [lo, hi] and above the table: ``(points, counts)``.

    ``counts`` has ``finite`` (finite points), ``in_workspace`` (of those, inside the
    box) and ``object`` (of those, above the table). Comparisons are False for NaN,
    so the box test drops most invalid pixels in the same pass.
    """
    p = np.asarray(p_WQ, dtype=float).reshape(-1, 3)
    finite = np.all(np.isfinite(p), axis=1)
    keep = finite.copy()
    if lo is not None:
        keep &= np.all(p >= np.asarray(lo, float), axis=1)
    if hi is not None:
        keep &= np.all(p <= np.asarray(hi, float), axis=1)
    n_ws = int(keep.sum())
    if table_z is not None:
        keep &= p[:, 2] > table_z + table_margin
    return p[keep], {"finite": int(finite.sum()), "in_workspace": n_ws, "object": int(keep.sum())}


# --- partgrasp_drake/observation.py: voxel_downsample (as at d6ef519)
def voxel_downsample(p, h):
    """Centroid of the points in each occupied cell of the world-aligned h grid (cells
    ``floor(p / h)``: a point far away does not move the others' cells); ordered by cell."""
    if len(p) == 0:
        return p
    ijk = np.floor(np.asarray(p) / h).astype(np.int64)
    ijk -= ijk.min(axis=0)  # for the key only: the cells stay those of the world grid
    key = (ijk[:, 0] * (ijk[:, 1].max() + 1) + ijk[:, 1]) * (ijk[:, 2].max() + 1) + ijk[:, 2]
    _, inv, cnt = np.unique(key, return_inverse=True, return_counts=True)
    # bincount sums per cell ~20x faster than np.add.at on millions of points.
    out = np.column_stack([np.bincount(inv, weights=p[:, a], minlength=len(cnt))
                           for a in range(3)])
    return out / cnt[:, None]


# --- partgrasp_drake/observation.py: remove_large_planes (as at d6ef519; wide in both
# directions since the frying pan's top and handle were taken for a wall)
def remove_large_planes(p, config: ObservationConfig, n_hypotheses: int = 256, seed: int = 0):
    """``p`` without the inliers of planes wider than ``config.max_plane_extent``: the
    points left and how many were dropped. RANSAC, seeded: the same cloud, the same result."""
    rng = np.random.default_rng(seed)
    dropped = 0
    for _ in range(config.max_planes):
        if len(p) < 3 * config.min_points:
            break
        tri = p[rng.integers(0, len(p), (n_hypotheses, 3))]
        n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
        norm = np.linalg.norm(n, axis=1)
        ok = norm > 1e-9
        n, tri = n[ok] / norm[ok, None], tri[ok]
        if not len(n):
            break
        # Inlier counts of every hypothesis on a subsample, the best one on all points.
        sub = p[rng.choice(len(p), min(len(p), 2000), replace=False)]
        counts = (np.abs((sub[None] - tri[:, None, 0]) @ n[..., None])[..., 0]
                  <= config.plane_tolerance).sum(axis=1)
        b = int(np.argmax(counts))
        inl = np.abs((p - tri[b, 0]) @ n[b]) <= config.plane_tolerance
        q = p[inl] - p[inl].mean(axis=0)
        if len(q) < config.min_points:
            break
        _, _, vt = np.linalg.svd(q[:: max(1, len(q) // 2000)], full_matrices=False)
        span = np.percentile(q @ vt[:2].T, 98, axis=0) - np.percentile(q @ vt[:2].T, 2, axis=0)
        if span.min() <= config.max_plane_extent:
            break  # the largest plane left is narrow enough to be (part of) an object
        p, dropped = p[~inl], dropped + int(inl.sum())
    return p, dropped


# --- partgrasp_drake/observation.py: observe (as at d6ef519)
def observe(p_WQ, config: ObservationConfig | None = None, *, table_z=None, workspace=None,
            view_points=(), occlusion: bool = True):
    """The object points of a raw cloud as an ``ObservedCloud``: ``(obs, counts)``.

    ``workspace`` is a (lo, hi) box in W (None: everything); points outside it,
    non-finite points and points at or below the table are dropped, the rest
    voxel-averaged. ``obs`` is None when fewer than ``config.min_points`` remain;
    ``counts`` (see ``crop_points``, plus ``input``) says where the points went.
    """
    config = config or ObservationConfig()
    lo, hi = (None, None) if workspace is None else workspace
    p, counts = crop_points(p_WQ, lo, hi, table_z, config.table_margin)
    counts["input"] = int(np.asarray(p_WQ).size // 3)
    if len(p) < config.min_points:
        return None, counts
    v = voxel_downsample(p, config.voxel_size)
    if config.table_noise_points > 0 and table_z is not None and len(v):
        # Table noise (added after d6ef519, before the outlier test): small groups of low
        # points, none near a higher point, and groups hugging the cut; the groups grown
        # one link at a time.
        z_low = table_z + config.table_margin + config.low_band
        low = [i for i in range(len(v)) if v[i, 2] < z_low]
        high = v[v[:, 2] >= z_low]
        group = {i: None for i in low}
        for start in low:
            if group[start] is not None:
                continue
            group[start], todo = start, [start]
            while todo:
                i = todo.pop()
                for j in low:
                    if group[j] is None and np.linalg.norm(v[i] - v[j]) <= config.outlier_radius:
                        group[j] = start
                        todo.append(j)
        drop = np.zeros(len(v), bool)
        for g in set(group.values()):
            members = [i for i in low if group[i] == g]
            anchored = any(len(high) and np.min(np.linalg.norm(high - v[i], axis=1))
                           <= config.low_radius for i in members)
            hugs = config.table_layer_hug > 0 and len(members) >= config.table_noise_points \
                and np.median(v[members, 2]) < table_z + config.table_margin \
                + config.table_layer_hug
            if (len(members) < config.table_noise_points and not anchored) or hugs:
                drop[members] = True
        counts["table_noise"] = int(drop.sum())
        v = v[~drop]
    if config.outlier_min_points > 1 and len(v):
        n_near = cKDTree(v).query_ball_point(v, config.outlier_radius, return_length=True)
        keep = n_near >= config.outlier_min_points
        counts["outliers"] = int((~keep).sum())
        v = v[keep]
    if config.max_plane_extent > 0 and len(v) >= config.min_points:
        v, counts["background"] = remove_large_planes(v, config)
    if len(v) < config.min_points:
        return None, counts
    return from_points(v, view_points, table_z, occlusion, config, len(p)), counts


# --- partgrasp_drake/observation.py: surface_seeds (as at d6ef519)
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


# --- partgrasp_drake/observation.py: farthest_point_seeds (as at d6ef519)
def farthest_point_seeds(p, n, start=0):
    n = min(n, len(p))
    chosen = [start % len(p)]
    d = np.linalg.norm(p - p[chosen[0]], axis=1)
    for _ in range(n - 1):
        i = int(np.argmax(d))
        chosen.append(i)
        d = np.minimum(d, np.linalg.norm(p - p[i], axis=1))
    return np.array(chosen)


# --- partgrasp_drake/observation.py: DistanceGrid.from_edt
def distance_grid_from_edt(points, T, h, max_cells: int = 2_000_000) -> "DistanceGrid":
    cls = DistanceGrid
    """The same table from a Euclidean distance transform of the points' cells:
    faster to build, distances measured between cell centres (for pre-scores).

    The grid spans the points' box: when that would exceed ``max_cells`` (points
    spread over much of the workspace), the cells grow instead, so that time and
    memory stay bounded whatever the cloud (the pre-score gets coarser; the exact
    score does not use this grid).
    """
    g = object.__new__(cls)
    extent = points.max(axis=0) - points.min(axis=0) + 2 * (T + h)
    h = max(float(h), float(np.prod(extent) / max_cells) ** (1 / 3))
    g.T, g.h = float(T), h
    g.lo = points.min(axis=0) - T - h  # one more cell, so the border is surely f = 1
    g.dims = np.ceil((points.max(axis=0) + T + h - g.lo) / h).astype(int) + 1
    occ = np.ones(tuple(g.dims), bool)
    ijk = np.rint((points - g.lo) / h).astype(int)
    occ[ijk[:, 0], ijk[:, 1], ijk[:, 2]] = False
    d = ndimage.distance_transform_edt(occ, sampling=h)
    g.values = np.minimum(d / T, 1.0).astype(np.float32)
    return g


# --- partgrasp_drake/point_tables.py: DistanceGrid.lookup (as at fba865d; the kernels read
# the table the same way)
def lookup(self, q) -> np.ndarray:
    """f at the points q (..., 3) of a ``DistanceGrid``: the value at the nearest cell centre."""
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


# --- partgrasp_drake/scoring.py: visible (as at d6ef519)
def visible(n_W, p_W, views) -> np.ndarray:
    """Mask of points whose normal faces at least one view point (all, if none are known)."""
    if len(views) == 0:
        return np.ones(p_W.shape[:-1], bool)
    vis = np.zeros(p_W.shape[:-1], bool)
    for v in views:
        vis |= np.einsum("...j,...j->...", n_W, v - p_W) > 0
    return vis


# --- partgrasp_drake/scoring.py: in_gripper (as at d6ef519)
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


# --- partgrasp_drake/scoring.py: prescore_visible (as at d6ef519)
def prescore_visible(pt: PreparedTemplate, view: CoarseView, Rs, ts, config,
                     views) -> np.ndarray:
    """The template-to-cloud half of ``prescore`` alone, per pose: the mean truncated cost
    of the template's visible pre-score points to the observed cloud, plus the upright
    penalty (a cheap ranking of which templates can fit at all)."""
    Rs32, ts32 = Rs.astype(np.float32), ts.astype(np.float32)
    Rt = np.transpose(Rs32, (0, 2, 1))
    p_W = np.matmul(pt.sub_points32[None], Rt) + ts32[:, None, :]
    vis = visible(np.matmul(pt.sub_normals32[None], Rt), p_W, views)
    f = np.where(vis, lookup(view.grid, p_W), 0.0).sum(axis=1)
    n = vis.sum(axis=1)
    return np.where(n > 0, f / np.maximum(n, 1), 1.0) + upright_penalty(pt.template, Rs, config)


# --- partgrasp_drake/scoring.py: prescore_visible_all (as at d6ef519)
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
    f = np.where(vis, lookup(view.grid, p_W), 0.0).sum(axis=2)
    n = vis.sum(axis=2)
    cost = np.where(n > 0, f / np.maximum(n, 1), 1.0)
    if config.upright_weight:
        up_z = (Rs[:, :, 2, :] * stack.up.astype(np.float32)[:, None, :]).sum(axis=2)
        has_up = np.any(stack.up != 0, axis=1)[:, None]
        cost = cost + np.where(has_up, config.upright_weight * (1 - np.abs(up_z)), 0.0)
    return cost


# --- partgrasp_drake/scoring.py: prescore (as at d6ef519)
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
    f_o = np.where(in_roi, lookup(pt.grid, p_G), 0.0).sum(axis=1) * view.weight
    n_o = in_roi.sum(axis=1) * view.weight
    hit = in_gripper(p_G, pt.template.width, gripper).sum(axis=1) * view.weight
    Rt = np.transpose(Rs32, (0, 2, 1))
    p_W = np.matmul(pt.sub_points32[None], Rt) + ts32[:, None, :]
    n_W = np.matmul(pt.sub_normals32[None], Rt)
    vis = visible(n_W, p_W, views)
    scale = len(pt.template.points) / len(pt.sub_points)
    f_p = np.where(vis, lookup(view.grid, p_W), 0.0).sum(axis=1) * scale
    n_v = vis.sum(axis=1) * scale
    denom = n_o + n_v
    cost = (f_o + f_p + config.collision_weight * hit) / np.maximum(denom, 1e-9)
    return np.where(denom > 0, cost, 1.0) + upright_penalty(pt.template, Rs, config)


# --- partgrasp_drake/scoring.py: score_pose (as at d6ef519)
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


# --- partgrasp_drake/scoring.py: collision_free (as at d6ef519)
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


# --- partgrasp_drake/scoring.py: grasp_contacts (as at d6ef519)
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
    alignment = [float(np.mean(np.abs(normals_at(obs, idx) @ R[:, 0]))) for idx in sides]
    return width / 2 - half_span, width, float(np.max(alignment))


# --- partgrasp_drake/scoring.py: CoarseView.sorted_neighbourhoods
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


# --- partgrasp_drake/scoring.py: Neighbourhoods.within (as at fba865d)
def within(self, radius) -> np.ndarray:
    """(S, K) indices within ``radius`` (a prefix of each row), padded with ``far``."""
    inside = self.dist <= radius
    k = max(1, int(inside.sum(axis=1).max()))
    return np.where(inside[:, :k], self.idx[:, :k], self.far)


# --- partgrasp_drake/refinement.py: kabsch (as at d6ef519)
def kabsch(A, B):
    """R, t minimizing sum |R a + t - b|^2."""
    ca, cb = A.mean(axis=0), B.mean(axis=0)
    U, _, Vt = np.linalg.svd((A - ca).T @ (B - cb))
    D = np.diag([1.0, 1.0, np.sign(np.linalg.det(Vt.T @ U.T))])
    R = Vt.T @ D @ U.T
    return R, cb - R @ ca


# --- partgrasp_drake/refinement.py: refine_icp (as at d6ef519)
def refine_icp(pt: PreparedTemplate, obs: ObservedCloud, R, t, config):
    """Truncated symmetric point-to-point ICP from (R, t), on the ICP subsample of the template.

    Correspondences closer than T both ways (observed points in the ROI to the
    template; visible template points to the cloud). Stops after
    ``config.icp_iterations`` or when a step moves less than ``icp_tolerance``.
    """
    T = config.T
    c, he = np.asarray(pt.roi.center), np.asarray(pt.roi.half_extents) + T
    # Only observed points that can come near the ROI during refinement matter.
    near = obs.tree.query_ball_point(R @ c + t, np.linalg.norm(he) + config.icp_reach_margin)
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
        vis = np.flatnonzero(visible(N @ R.T, p_W, obs.view_points))
        d2, j2 = o_tree.query(p_W[vis], k=1, distance_upper_bound=T)
        ok2 = np.isfinite(d2)
        A = np.vstack([pt.template.points[j1[ok1]], P[vis[ok2]]])  # template points, in G
        B = np.vstack([O[o_idx[ok1]], O[j2[ok2]]])                 # their matches, in W
        if len(A) < 6:
            break
        R_new, t_new = kabsch(A, B)
        done = (np.linalg.norm(t_new - t) < config.icp_tolerance
                and np.abs(R_new - R).max() < config.icp_tolerance)
        R, t = R_new, t_new
        if done:
            break
    return R, t


class CoarseView:
    """``scoring.CoarseView`` as it was."""

    def __init__(self, obs: ObservedCloud, config):
        self.points = voxel_downsample(obs.points, config.coarse_voxel_size)
        self.points32 = np.vstack([self.points, [[1e3] * 3]]).astype(np.float32)
        self.tree = cKDTree(self.points)
        self.weight = len(obs.points) / len(self.points)
        self.grid = distance_grid_from_edt(obs.points, config.T, config.observed_grid_size)

    sorted_neighbourhoods = sorted_neighbourhoods


class ReferenceMatcher(PartMatcher):
    """``PartMatcher`` with the old per-candidate code and the reference functions."""

    @staticmethod
    def _seed_frames(obs: ObservedCloud, seeds) -> np.ndarray:
        n, tng = local_frames(obs, seeds)
        tng = tng - np.einsum("ij,ij->i", tng, n)[:, None] * n
        tng /= np.linalg.norm(tng, axis=1, keepdims=True)
        Fs = np.stack([tng, np.cross(n, tng), n], axis=2)            # (S, 3, 3)
        return np.concatenate([Fs @ _rot_z(a) for a in np.arange(4) * np.pi / 2])

    def _shortlist(self, view, frames, seed_points, views) -> list[int]:
        cfg = self.config
        if len(self._templates) <= cfg.shortlist:
            return list(range(len(self._templates)))
        best = prescore_visible_all(self._stack, view, frames, seed_points, cfg, views).min(axis=1)
        return sorted(np.argsort(best, kind="stable")[:cfg.shortlist].tolist())

    def match(self, obs: ObservedCloud) -> list[GraspCandidate]:
        """Ranked grasp candidates on an observation (``observation.observe``)."""
        cfg = self.config
        seeds = surface_seeds(obs, cfg.n_seeds, cfg.seed_shift_radius, cfg.seed)
        view = CoarseView(obs, cfg)
        frames, seed_points = self._seed_frames(obs, seeds), obs.points[seeds]
        # Every hypothesis puts the anchor on its seed: a template's ROI lies within its
        # reach of the seed. The neighbourhoods of the widest reach, nearest first.
        near = view.sorted_neighbourhoods(seed_points, max(p.reach for p in self._templates))
        scored = []  # (cost, template, R, t)
        for ti in self._shortlist(view, frames, seed_points, obs.view_points):
            pt = self._templates[ti]
            Rs, ts = self._hypotheses(frames, seed_points, pt)
            nb = within(near, pt.reach)
            costs = prescore(pt, view, Rs, ts, cfg, obs.view_points, np.tile(nb, (4, 1)),
                             self.gripper)
            order = np.argsort(costs, kind="stable")[:max(cfg.n_refine, cfg.n_alternatives)]
            # A hypothesis whose gripper would sit in the observed surface or in the table
            # is not worth refining: the filter would reject it. Those stay as a last resort.
            free = collision_free(view.points, Rs[order], ts[order], pt.template.width, cfg,
                                  self.gripper, obs.table_z, self.pregrasp_distance)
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
        out = [self._candidate(obs, ti, *refine_icp(self._templates[ti], obs, R, t, cfg))
               for _, ti, R, t in chosen]
        out.sort(key=lambda c: c.rank_key)
        out = [self._polish(obs, c) if i < cfg.n_polish else c for i, c in enumerate(out)]
        # Behind the refined fits, the next best hypotheses as they are: alternatives for
        # when the filter rejects the best ones (a finger would hit the pot beside a handle).
        taken = {id(c) for c in chosen}
        rest = [x for x in scored if id(x) not in taken][:cfg.n_alternatives]
        out += [self._candidate(obs, ti, R, t, prescored=cost) for cost, ti, R, t in rest]
        out.sort(key=lambda c: c.rank_key)
        return out

    def _polish(self, obs, cand: GraspCandidate) -> GraspCandidate:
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
            c = self._candidate(obs, ti, R0 @ _rot_z(np.radians(deg)), t0)
            if c.rank_key < best.rank_key:
                best = c
        R, t = best.X_WG[:3, :3], best.X_WG[:3, 3]
        off = obs.centroid - t
        off -= np.dot(off, R[:, 2]) * R[:, 2]
        dist = np.linalg.norm(off)
        for step in self.config.polish_slides:
            if step >= dist:
                break
            c = self._candidate(obs, ti, R, t + off / dist * step)
            if c.rank_key < best.rank_key:
                best = c
        return best

    def _candidate(self, obs, ti, R, t, prescored=None) -> GraspCandidate:
        cfg, pt, g = self.config, self._templates[ti], self.gripper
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
            return GraspCandidate(X, g.clip_width(pt.template.width), pt.template.index,
                                  float(prescored), float(key), distance_to_centroid=dist,
                                  method=self.method)
        up = float(upright_penalty(pt.template, R[None], cfg)[0])
        clearance, width, alignment = grasp_contacts(pt, obs, R, t, cfg, g)
        fit = score_pose(pt, obs, R, t, cfg, g, width=width)
        deficit = max(0.0, cfg.clearance - clearance) / cfg.clearance
        # Fingers in space no camera saw may meet hidden parts of the object there.
        hidden = 0.0
        if obs.buffers:
            hidden = float(occluded(obs, g.finger_samples(width) @ R.T + t).mean())
        key = (fit.cost + cfg.centroid_weight * dist / 0.1 + cfg.clearance_weight * deficit
               + cfg.occlusion_weight * hidden + cfg.alignment_weight * (1.0 - alignment) + up)
        return GraspCandidate(X, float(width), pt.template.index, fit.cost, float(key),
                              fit.n_obs, fit.n_vis, float(clearance), dist, self.method)


# --- partgrasp_drake/observation.py: unseen_points (as at main f38b793, before its kernels;
# voxel_downsample is observation's, as there), its two steps the kernels replace as functions.
def unseen_points(obs: ObservedCloud, view_points=None, config=None) -> np.ndarray:
    """Points standing for the space behind the observed surface that may hold the object."""
    from partgrasp_drake.plan.observation import voxel_downsample
    from partgrasp_drake.plan.unseen import UnseenConfig, estimated_view_point

    config = config or UnseenConfig()
    views = obs.view_points if view_points is None else np.asarray(view_points, float)
    views = np.asarray(views, float).reshape(-1, 3)
    h = config.voxel_size
    p = voxel_downsample(obs.points, h)
    if len(p) < 3:
        return np.zeros((0, 3))
    cov = neighbourhood_covariances(p, config.radius)
    if not len(views):  # normals of the coarse surface, outward from the centroid
        n = np.linalg.eigh(cov)[1][:, :, 0]
        n *= np.sign(np.einsum("ij,ij->i", n, p - p.mean(axis=0)) + 1e-12)[:, None]
        views = estimated_view_point(p, n, config)[None]
    out = []
    for v in views:
        ray, depth = shadow_depths(p, cov, v, config.max_depth)
        steps = np.arange(1, int(np.ceil(config.max_depth / h)) + 1) * h
        keep = steps[None, :] <= depth[:, None]
        q = p[:, None, :] + ray[:, None, :] * steps[None, :, None]
        out.append(q[keep])
    q = np.concatenate(out) if out else np.zeros((0, 3))
    if obs.table_z is not None:
        q = q[q[:, 2] > obs.table_z + h / 2]
    if len(q) and obs.buffers:  # several cameras: hidden from all of them
        q = q[obs.occluded(q)]
    return voxel_downsample(q, h) if len(q) else q


def neighbourhood_covariances(p, radius):
    tree = cKDTree(p)
    pairs = tree.query_pairs(radius, output_type="ndarray")
    i = np.concatenate([np.arange(len(p)), pairs[:, 0], pairs[:, 1]])
    j = np.concatenate([np.arange(len(p)), pairs[:, 1], pairs[:, 0]])
    count = np.bincount(i, minlength=len(p)).astype(float)
    mean = np.stack([np.bincount(i, p[j, a], len(p)) for a in range(3)], axis=1) / count[:, None]
    d = p[j] - mean[i]
    cov = np.zeros((len(p), 3, 3))
    for a in range(3):
        for b in range(a, 3):
            cov[:, a, b] = cov[:, b, a] = np.bincount(i, d[:, a] * d[:, b], len(p))
    cov /= count[:, None, None]
    return cov


def shadow_depths(p, cov, v, max_depth):
    ray = p - v
    rng = np.linalg.norm(ray, axis=1)
    ray /= np.maximum(rng, 1e-9)[:, None]
    P = np.eye(3)[None] - ray[:, :, None] * ray[:, None, :]  # across the ray
    lam = np.linalg.eigvalsh(P @ cov @ P)  # ascending: ~0 (along the ray), narrow, wide
    return ray, np.minimum(np.sqrt(12.0 * np.maximum(lam[:, 1], 0.0)), max_depth)


# --- partgrasp_drake/filtering.py: GraspFilter.check (as at main f38b793: the fingertips'
# table clearance and the unseen space; the point counts are the masks' of ``check`` above)
def check_unseen(self, X_WG, width: float, p_W: np.ndarray, p_unseen=None) -> str | None:
    """The reason to reject the grasp, or None if it passes. ``p_unseen`` (M, 3):
    points standing for unseen space (``observation.unseen_points``), if any."""
    cfg, g = self.config, self.gripper
    pregrasp, safe_height = self.motion.pregrasp_distance, self.motion.safe_height
    X_WG = np.asarray(X_WG, float)
    if not 0 < width <= g.stroke + 1e-9:
        return "width_out_of_range"
    R, t = X_WG[:3, :3], X_WG[:3, 3]
    if self.table_z is not None and \
            self.tip_height(X_WG, width) < self.table_z + cfg.tip_clearance:
        return "fingertips_at_table"
    p_G = (np.asarray(p_W, float) - t) @ R
    boxes = g.boxes(width)
    if _count_in_boxes(p_G, boxes, cfg.margin) > cfg.max_points_in_gripper:
        return "collision_at_grasp"
    # The gripper at the grasp, swept back to the pre-grasp (-z of G).
    if _count_in_boxes(p_G, boxes, cfg.margin, [0, 0, -1], pregrasp) \
            > cfg.max_points_in_gripper:
        return "collision_on_approach"
    pre = X_WG.copy()
    pre[:3, 3] = t - pregrasp * R[:, 2]
    drop = safe_height - pre[2, 3]
    if drop > 0:
        up_G = R.T @ np.array([0.0, 0.0, 1.0])  # from the pre-grasp up to the safe height
        p_pre = p_G + pregrasp * np.array([0, 0, 1.0])  # points in pre-grasp G
        if _count_in_boxes(p_pre, boxes, cfg.margin, up_G, drop) > cfg.max_points_in_gripper:
            return "collision_on_descent"
    if cfg.check_unseen and p_unseen is not None and len(p_unseen):
        u_G = (np.asarray(p_unseen, float) - t) @ R
        hidden = np.zeros(len(u_G), bool)
        for b in boxes:  # at the grasp and swept back to the pre-grasp
            hidden |= swept_box_mask(u_G, b, [0, 0, -1], pregrasp, 0.0)
        if hidden.sum() > cfg.max_unseen_in_gripper:
            return "collision_with_unseen"
    if g.closing_region(width).contains(p_G).sum() < cfg.min_points_between_pads:
        return "too_few_points_between_pads"
    if self.scene is not None:
        n = max(2, cfg.approach_samples)
        for s in np.linspace(0.0, 1.0, n):
            X = X_WG.copy()
            X[:3, 3] = t - s * pregrasp * R[:, 2]
            if self.scene.collides(X, width):
                return "collision_with_scene"
        if drop > 0:
            top = pre.copy()
            top[2, 3] = safe_height
            if self.scene.collides(top, width):
                return "collision_with_scene"
    return None


# --- partgrasp_drake/bar_pinch.py: the runs of a height profile (written as plain loops,
# the kernel's specification)
def bar_runs(rows, m, window, depth, g_min, tip_z, margin, n_slot, min_bins, max_bins):
    R, C = rows.shape
    out, gs = [], []
    for r in range(1, R - m):
        h = rows[r:r + m].max(axis=0)
        for c in range(C):
            top = h[c]
            if not np.isfinite(top) or (c > 0 and h[c - 1] >= top):
                continue
            if h[max(0, c - window):c + window + 1].max() > top:
                continue
            g = max(top - depth, g_min)
            if g >= top:
                continue
            tip = g - tip_z + margin
            lo, hi = c, c
            while lo > 0 and h[lo - 1] > tip:
                lo -= 1
            while hi < C - 1 and h[hi + 1] > tip:
                hi += 1
            if not (min_bins <= hi - lo + 1 <= max_bins) or lo < n_slot or hi + n_slot >= C:
                continue
            beside = np.r_[lo - n_slot:lo, hi + 1:hi + 1 + n_slot]
            if any((p[beside] > tip).any() for p in (h, rows[r - 1], rows[r + m])):
                continue
            if (rows[r - 1, lo:hi + 1] > tip).any() and (rows[r + m, lo:hi + 1] > tip).any():
                out.append((r, lo, hi))
                gs.append(g)
    return np.array(out, np.int64).reshape(-1, 3), np.array(gs, float)


# --- partgrasp_drake/baselines.py: antipodal_grasps (as at 9f2e9b1, one sample at a time;
# neighbours in index order and the cosines summed term by term, as the kernel does)
def antipodal_grasps(obs, config=None, gripper=None):
    """Normal-based antipodal sampling on the observed cloud (one sample at a time).

    A grasp is a pair (p, q) of observed points with the segment between them
    along both (outward) normals within ``antipodal_max_angle_deg`` and short
    enough for the opening. Each pair gives two approaches perpendicular to the
    closing axis: the one closest to straight down, and the horizontal one from
    the camera's side. Ranked by antipodality, then by distance to the centroid.
    """
    gripper = gripper or DEFAULT_GRIPPER
    config = config or BaselineConfig()
    rng = np.random.default_rng(config.seed)
    pts = obs.points
    nrm, _ = obs.local_frames()
    cos_max = np.cos(np.radians(config.antipodal_max_angle_deg))
    pad = 2 * config.antipodal_finger_clearance
    views = obs.view_points
    toward = (obs.centroid - views.mean(axis=0)) if len(views) else np.array([1.0, 0, 0])
    idx = rng.choice(len(pts), min(config.antipodal_samples, len(pts)), replace=False)
    out = []
    for i in idx:
        p, n = pts[i], nrm[i]
        cand = np.asarray(obs.tree.query_ball_point(p, gripper.stroke - pad,
                                                    return_sorted=True))
        if len(cand) < 2:
            continue
        d = pts[cand] - p
        dist = np.linalg.norm(d, axis=1)
        ok = dist > config.antipodal_min_span
        cand, d, dist = cand[ok], d[ok], dist[ok]
        axis = d / dist[:, None]
        # Both contacts' normals must point out of the part, along the closing axis.
        c1 = -(axis[:, 0] * n[0] + axis[:, 1] * n[1] + axis[:, 2] * n[2])
        m = nrm[cand]
        c2 = axis[:, 0] * m[:, 0] + axis[:, 1] * m[:, 1] + axis[:, 2] * m[:, 2]
        good = (c1 > cos_max) & (c2 > cos_max)
        if not good.any():
            continue
        j = np.argmax((c1 + c2) * good)
        q, x_axis = pts[cand[j]], axis[j]
        width = min(gripper.stroke, float(dist[j]) + pad)
        cost = float(1 - (c1[j] + c2[j]) / 2)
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


# --- partgrasp_drake/baselines.py: edge_pinch_grasps (as at 9f2e9b1, one column at a time)
def edge_pinch_grasps(obs, config=None, gripper=None):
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
    gripper = gripper or DEFAULT_GRIPPER
    config = config or BaselineConfig()
    rng = np.random.default_rng(config.seed)
    pts = obs.points
    hidden = obs.unseen if obs.unseen is not None else package_unseen_points(obs)
    solid = np.concatenate([pts, hidden]) if len(hidden) else pts
    table = obs.table_z if obs.table_z is not None else -np.inf
    pad = 2 * config.edge_finger_clearance
    views = obs.view_points
    toward = (obs.centroid - views.mean(axis=0)) if len(views) else np.array([1.0, 0, 0])
    x_axis = np.array([0.0, 0.0, 1.0])
    idx = rng.choice(len(pts), min(config.edge_samples, len(pts)), replace=False)
    out = []
    for i in idx:
        p = pts[i]
        z = solid[np.sum((solid[:, :2] - p[:2]) ** 2, axis=1) <= config.edge_radius ** 2, 2]
        top, bottom = z.max(), z.min()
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
            # score None: a geometric grasp has no fit cost (the package's since 9cf4a61).
            out.append(GraspCandidate(X, width, -1, None, config.centroid_weight * dc / 0.1,
                                      distance_to_centroid=dc, method="edge-pinch"))
    out.sort(key=lambda c: c.rank_key)
    return _dedupe(out, config)

