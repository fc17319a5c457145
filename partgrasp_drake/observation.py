"""The observed cloud, as matching sees it: cleaned, voxel-averaged, with normals on
demand, what each camera could see, seeds to start fits from, and tabulated
distance fields.

Part of the matching stage (``matching``); pure numpy/scipy. Functions that
take a ``config`` read the fields of a ``matching.MatchingConfig``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np
from scipy import ndimage
from scipy.spatial import cKDTree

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


def clean_points(p_WQ, config) -> np.ndarray:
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


def preprocess(p_WQ, config) -> ObservedCloud | None:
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

    @classmethod
    def from_edt(cls, points, T, h) -> "DistanceGrid":
        """The same table from a Euclidean distance transform of the points' cells:
        faster to build, distances measured between cell centres (for pre-scores)."""
        g = object.__new__(cls)
        g.T, g.h = float(T), float(h)
        g.lo = points.min(axis=0) - T - h  # one more cell, so the border is surely f = 1
        g.dims = np.ceil((points.max(axis=0) + T + h - g.lo) / h).astype(int) + 1
        occ = np.ones(tuple(g.dims), bool)
        ijk = np.rint((points - g.lo) / h).astype(int)
        occ[ijk[:, 0], ijk[:, 1], ijk[:, 2]] = False
        d = ndimage.distance_transform_edt(occ, sampling=h)
        g.values = np.minimum(d / T, 1.0).astype(np.float32)
        return g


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
