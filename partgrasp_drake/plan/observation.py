"""The observed cloud, as every grasp generator and the filter see it: cropped to
the workspace, cleaned of the table and invalid points, voxel-averaged, with
normals on demand, what each camera could see, seeds to start fits from, and a
guess of the space behind the seen surface (the unseen space). The tables it
queries (point grids, depth buffers, distance grids) are in ``point_tables``.

``observe`` builds one ``ObservedCloud`` per plan; matching, the baselines
and the collision filter all read that one. Its loops over points are
compiled (``kernels``): the raw cloud is cropped and voxel-averaged in
one pass, so that the rest costs the same whatever the camera's resolution.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.spatial import cKDTree

import partgrasp_drake.plan.kernels as K
from .background import remove_large_planes, table_noise  # noqa: F401 (also exported)
from .point_tables import DepthBuffer, DistanceGrid, PointGrid  # noqa: F401 (also exported)

#: Cells per point of an observation's point grids.
GRID_CELLS_PER_POINT = 1.0
_EYE3, _ZERO3 = np.eye(3), np.zeros(3)  # the identity pose, for the occlusion kernel


@dataclass
class ObservationConfig:
    """How a raw cloud becomes an ``ObservedCloud`` (lengths in metres)."""

    #: Observed points are averaged on this voxel grid: a dense snapshot costs no more
    #: to match than a sparse one.
    voxel_size: float = 0.005
    #: Points below the table top + this are the table, not the object (depth noise).
    table_margin: float = 0.006
    #: Fewer object points than this: nothing to plan on.
    min_points: int = 30
    #: Radius outlier removal after voxel averaging: a point with fewer than this many
    #: points (itself included) within ``outlier_radius`` is a stray return, not surface.
    outlier_radius: float = 0.012
    outlier_min_points: int = 3
    #: Table noise: the points lower than the table top + ``table_margin`` +
    #: ``low_band``, in groups linked within ``outlier_radius``; a group of fewer than
    #: ``table_noise_points`` none of which has a higher point within ``low_radius`` is
    #: dropped. A noisy depth camera leaves returns of the table scattered just above any
    #: margin, in twos and threes that pass the outlier test, up to the edge of the view:
    #: they would widen the object to the whole table. An object's bottom (a foot ring
    #: wider than the body included) joins a group with the wall above it, a flat object
    #: makes a large group; a return of the table is alone. 0: off.
    low_band: float = 0.006
    low_radius: float = 0.015
    table_noise_points: int = 30
    #: ... and a larger low group whose median height is within this of the margin is the
    #: table's layer of returns of a noisier camera (at 3 mm noise the margin is 2 sigma:
    #: hundreds of returns hug it), however large: an object's low points stand higher
    #: (the bottom of a wall spreads over the band, a 1 cm slab's top is 4 mm above the
    #: margin). 0: off.
    table_layer_hug: float = 0.002
    #: Background removal: a plane holding points spread wider than this in both of its
    #: directions (a wall, a floor, a shelf board: no gripper takes it) is not the
    #: object; its points within ``plane_tolerance`` are dropped (up to ``max_planes``
    #: of them). Wide in one direction only is an object: a pan's top and its long
    #: handle, a board, a broom. 0: keep all.
    max_plane_extent: float = 0.35
    plane_tolerance: float = 0.005
    max_planes: int = 3
    #: Neighbours used to estimate a normal (PCA of the neighbourhood).
    normal_neighbours: int = 12
    #: What each camera saw is rebuilt as a depth buffer over directions binned this
    #: finely (radians); a point farther than the seen surface by ``occlusion_margin``
    #: lies in space the camera could not see.
    occlusion_bin_rad: float = 0.01
    occlusion_margin: float = 0.01

    def validate(self, where: str = "observation") -> None:
        for name in ("voxel_size", "occlusion_bin_rad"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{where}.{name}: expected > 0, got {getattr(self, name)}")
        for name in ("table_margin", "occlusion_margin", "low_band", "low_radius",
                     "table_layer_hug"):
            if not getattr(self, name) >= 0:
                raise ValueError(f"{where}.{name}: expected >= 0, got {getattr(self, name)}")
        if not (isinstance(self.table_noise_points, int) and self.table_noise_points >= 0):
            raise ValueError(f"{where}.table_noise_points: expected an integer >= 0, "
                             f"got {self.table_noise_points!r}")
        if self.min_points < 3 or self.normal_neighbours < 3:
            raise ValueError(f"{where}.min_points/normal_neighbours: expected >= 3")


@dataclass
class ObservedCloud:
    """The preprocessed observation: voxel-averaged object points in W and what is known
    of how they were seen (camera positions, their depth buffers, the table height)."""

    points: np.ndarray
    centroid: np.ndarray
    #: A KD-tree of the points, or None: built when first asked for (``tree``).
    _tree: cKDTree | None = field(repr=False, default=None)
    view_points: np.ndarray = field(repr=False, default_factory=lambda: np.zeros((0, 3)))
    buffers: list = field(repr=False, default_factory=list)  # a DepthBuffer per view point
    #: World height of the table top (None: no table known).
    table_z: float | None = None
    #: Object points before voxel averaging (after cropping and removing the table).
    n_raw: int = 0
    normal_neighbours: int = 12
    _normals: dict = field(repr=False, default_factory=dict)  # "n", "known": the memo
    _grids: dict = field(repr=False, default_factory=dict)    # the memo: radius -> PointGrid, ...
    #: The guess of the space behind the seen surface (``unseen_points``), once a planner
    #: made it (None: not made); generators that reason about thickness read it.
    unseen: np.ndarray | None = field(repr=False, default=None)

    @classmethod
    def from_points(cls, points, view_points=(), table_z=None, occlusion=True,
                    config: ObservationConfig | None = None, n_raw=None) -> "ObservedCloud":
        """An observation of already cleaned, voxel-averaged object points."""
        config = config or ObservationConfig()
        p = np.asarray(points, float).reshape(-1, 3)
        views = np.asarray(view_points, float).reshape(-1, 3)
        buffers = ([DepthBuffer(p, v, config.occlusion_bin_rad, config.occlusion_margin)
                    for v in views] if occlusion and len(p) else [])
        return cls(p, p.mean(axis=0), None, views, buffers, table_z,
                   len(p) if n_raw is None else int(n_raw), config.normal_neighbours)

    @property
    def tree(self) -> cKDTree:
        """A KD-tree of the points (built on first use: the compiled kernels use grids)."""
        if self._tree is None:
            self._tree = cKDTree(self.points)
        return self._tree

    @property
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Lowest and highest corner of the points' axis-aligned box."""
        return self.points.min(axis=0), self.points.max(axis=0)

    def normals_at(self, idx) -> np.ndarray:
        """Normals at points ``idx``, each estimated once per observation (memoized)."""
        idx = np.asarray(idx, dtype=np.int64).reshape(-1)
        n, known = self.normal_memo()
        new = np.unique(idx[~known[idx]])
        if len(new):
            n[new], _ = self.local_frames(new)
            known[new] = True
        return n[idx]

    def _any_grid(self) -> "PointGrid":
        """A point grid of the points (any radius: for k nearest neighbours)."""
        return next((g for g in self._grids.values() if isinstance(g, PointGrid)), None) \
            or self.point_grid(0.02)

    def normal_memo(self):
        """(normals (N, 3), known (N,)): the memo of ``normals_at`` (the kernels fill it too)."""
        memo = self._normals
        if "n" not in memo:
            memo["n"] = np.zeros((len(self.points), 3))
            memo["known"] = np.zeros(len(self.points), bool)
        return memo["n"], memo["known"]

    def memo(self, key, make):
        """``make()``, made once per observation: what is built from the points for the
        kernels (point grids, their arguments), kept under ``key``."""
        hit = self._grids.get(key)
        if hit is None:
            hit = self._grids[key] = make()
        return hit

    def point_grid(self, radius: float) -> "PointGrid":
        """The points in a ``PointGrid`` for exact neighbours within ``radius`` (memoized)."""
        return self.memo(radius, lambda: PointGrid(self.points, radius,
                                                   cells_per_point=GRID_CELLS_PER_POINT))

    def occluded(self, q) -> np.ndarray:
        """Mask of points hidden from every camera (unknown space); none without cameras."""
        if not self.buffers:
            return np.zeros(np.shape(q)[:-1], bool)
        s = np.ascontiguousarray(q, float).reshape(-1, 3)
        if not np.isfinite(s).all():  # the kernel's pose (identity) would turn inf to NaN
            m = self.buffers[0].occluded(q)
            for b in self.buffers[1:]:
                m &= b.occluded(q)
            return m
        m = None
        for b in self.buffers:  # DepthBuffer.occluded, compiled
            o = K.occluded(s, _EYE3, _ZERO3, *b.kernel_args())
            m = o if m is None else m & o
        return m.reshape(np.shape(q)[:-1])

    def hidden_fraction(self, samples, R, t) -> float:
        """``occluded(samples @ R.T + t).mean()`` (0 without cameras), compiled."""
        if not self.buffers or not len(samples):
            return 0.0
        s = np.ascontiguousarray(samples, float)
        R, t = np.ascontiguousarray(R, float), np.ascontiguousarray(t, float)
        m = None
        for b in self.buffers:
            o = K.occluded(s, R, t, *b.kernel_args())
            m = o if m is None else m & o
        return float(m.mean())

    def local_frames(self, idx=None, k: int | None = None):
        """Unit normals (facing the camera) and tangents (largest spread) at points ``idx``.

        Computed on demand: matching needs them only at its seed points.
        """
        k = min(k or self.normal_neighbours, len(self.points))
        if idx is not None and len(np.atleast_1d(idx)) <= 256:
            # A few points (seeds, contacts): compiled, the same numbers (tests check).
            g = self._any_grid()
            sp, lo, cell, dims, starts, _, _, _ = g.args()
            return K.knn_frames(g.points, np.asarray(idx, np.int64).reshape(-1), k, sp, lo,
                                cell, dims, starts,
                                np.ascontiguousarray(self.view_points, float).reshape(-1, 3),
                                np.asarray(self.centroid, float))
        idx = np.arange(len(self.points)) if idx is None else np.asarray(idx)
        p = self.points[idx]
        _, nn = self.tree.query(p, k=k)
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


def voxel_downsample(p, h):
    """Centroid of the points in each occupied cell of the world-aligned h grid (cells
    ``floor(p / h)``: a point far away does not move the others' cells); ordered by cell."""
    if len(p) == 0:
        return p
    a = _as_kernel_points(p)
    v, keys, n_finite, _, _, ok = K.crop_voxelize(a, _NO_BOX, _NO_BOX, False, False, False,
                                                  0.0, float(h))
    if ok and n_finite == len(a):
        return v[np.argsort(keys)]
    return _voxel_downsample_numpy(p, h)


def _voxel_downsample_numpy(p, h):
    ijk = np.floor(np.asarray(p) / h).astype(np.int64)
    ijk -= ijk.min(axis=0)  # for the key only: the cells stay those of the world grid
    key = (ijk[:, 0] * (ijk[:, 1].max() + 1) + ijk[:, 1]) * (ijk[:, 2].max() + 1) + ijk[:, 2]
    _, inv, cnt = np.unique(key, return_inverse=True, return_counts=True)
    # bincount sums per cell ~20x faster than np.add.at on millions of points.
    out = np.column_stack([np.bincount(inv, weights=p[:, a], minlength=len(cnt))
                           for a in range(3)])
    return out / cnt[:, None]


_NO_BOX = np.zeros(3)


def _as_kernel_points(p) -> np.ndarray:
    """(N, 3) C-ordered float32 or float64 points (no copy when they are already)."""
    a = np.asarray(p)
    if a.dtype not in (np.float32, np.float64):
        a = a.astype(float)
    return np.ascontiguousarray(a.reshape(-1, 3))


def crop_and_voxelize(p_WQ, lo=None, hi=None, table_z=None, table_margin=0.0, h=0.005):
    """``voxel_downsample(crop_points(...)[0], h)`` in one pass over the raw points:
    ``(voxels, counts, n_object_points)`` with ``counts`` as ``crop_points`` gives them.

    The raw cloud may be float32 (a Drake ``PointCloud``'s ``xyzs().T``): it is read as
    it is, never copied to float64.
    """
    a = _as_kernel_points(p_WQ)
    use_lo, use_hi, use_table = lo is not None, hi is not None, table_z is not None
    v, keys, n_fin, n_box, n_obj, ok = K.crop_voxelize(
        a, np.asarray(lo, float).reshape(3) if use_lo else _NO_BOX,
        np.asarray(hi, float).reshape(3) if use_hi else _NO_BOX, use_lo, use_hi, use_table,
        float(table_z) + float(table_margin) if use_table else 0.0, float(h))
    if not ok:  # a cell index of 2**20 or more (no workspace given): the numpy code
        p, counts = crop_points(p_WQ, lo, hi, table_z, table_margin)
        return _voxel_downsample_numpy(p, h) if len(p) else p, counts, counts["object"]
    counts = {"finite": int(n_fin), "in_workspace": int(n_box), "object": int(n_obj)}
    return v[np.argsort(keys)], counts, int(n_obj)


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
    # Crop and voxel-average in one pass: nothing else reads the raw points.
    v, counts, n_object = crop_and_voxelize(p_WQ, lo, hi, table_z, config.table_margin,
                                            config.voxel_size)
    counts["input"] = int(np.asarray(p_WQ).size // 3)
    if n_object < config.min_points:
        return None, counts
    # The table's returns first: a stray point they alone kept company goes with them.
    if config.table_noise_points > 0 and table_z is not None and len(v):
        cut = float(table_z) + config.table_margin
        drop = table_noise(v, cut + config.low_band, config.outlier_radius, config.low_radius,
                           config.table_noise_points, cut, config.table_layer_hug)
        counts["table_noise"] = int(drop.sum())
        v = v[~drop]
    if config.outlier_min_points > 1 and len(v):
        n_near = K.count_within(v, float(config.outlier_radius))
        keep = n_near >= config.outlier_min_points
        counts["outliers"] = int((~keep).sum())
        v = v[keep]
    if config.max_plane_extent > 0 and len(v) >= config.min_points:
        v, counts["background"] = remove_large_planes(v, config)
    if len(v) < config.min_points:
        return None, counts
    return ObservedCloud.from_points(v, view_points, table_z, occlusion, config, n_object), counts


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
    out = K.shift_seeds(np.ascontiguousarray(obs.points, float), seeds, float(shift_radius))
    return np.array(list(dict.fromkeys(out.tolist())))


def farthest_point_seeds(p, n, start=0):
    """Greedy farthest-point sampling of ``n`` of the points, from point ``start``."""
    n = min(n, len(p))
    return K.farthest_points(np.ascontiguousarray(p, float), n, start % len(p))
