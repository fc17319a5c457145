"""Tables over point sets that planning queries many times: ``PointGrid`` (points in cubic
cells, the compiled kernels' exact neighbours within a radius), ``DistanceGrid`` (the
truncated distance to a point set, tabulated) and ``DepthBuffer`` (what one camera saw,
by direction). Built with the compiled kernels (``kernels``), which also query them;
``observation`` builds them for an observed cloud, ``templates`` for the templates.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

import partgrasp_drake.plan.kernels as K


class PointGrid:
    """Points sorted into cubic cells: exact nearest neighbours within ``radius`` for the
    compiled kernels (their KD-tree), built in one pass. ``bounds``: also a lower bound
    per cell on the distance to the points, which answers far queries at once (worth its
    cost for grids queried often: the templates')."""

    def __init__(self, points, radius: float, bounds: bool = False,
                 cells_per_point: float = 1.0):
        self.points = np.ascontiguousarray(points, dtype=float).reshape(-1, 3)
        self.radius = float(radius)
        # About this many cells per point in the points' box (the fastest queries on
        # clouds and templates).
        cell = K.grid_cell(self.points, self.radius, float(cells_per_point))
        # Shells a query within radius looks at: ceil(radius / cell) + 1 (see nearest).
        cap = int(np.ceil(self.radius / cell)) + 2
        sp, lo, cell, dims, starts, order, emin = K.build_grid(self.points, cell, K.MAX_CELLS,
                                                               cap)
        dlow = (K.cell_lower_bounds(sp, lo, cell, dims, starts, emin, self.radius) if bounds
                else np.zeros(0))
        self._args = (sp, lo, cell, dims, starts, order, emin, dlow)
        self.cell = cell

    def args(self) -> tuple:
        """(sorted points, lo, cell, dims, starts, order, emin, dlow): what kernels take."""
        return self._args


# --- distance grids -------------------------------------------------------------------------------

class DistanceGrid:
    """Truncated cost ``f = min(d / T, 1)`` to a point set, tabulated on a grid.

    Built once (for a template, or per observed cloud) so that scoring many
    poses is a gather instead of a nearest-neighbour search. Values are exact
    at the cell centres; the kernels read them at the nearest centre (error below
    ``h * sqrt(3) / 2`` in distance), clamped onto the grid, whose border cells
    (T beyond every point) hold f = 1.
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

    @classmethod
    def from_edt(cls, points, T, h, max_cells: int = 2_000_000) -> "DistanceGrid":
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
        ijk = np.rint((points - g.lo) / h).astype(np.int64)
        # scipy's EDT of the empty cells, truncated at T: only cells within T of a point
        # are visited (the same distances, between cell centres).
        g.values = K.truncated_edt(ijk, g.dims.astype(np.int64), h, g.T)
        return g

    def kernel_args(self) -> tuple:
        """(values (flat), lo, h, dims) as the compiled lookups take them (float32)."""
        k = getattr(self, "_kernel_args", None)
        if k is None:
            k = self._kernel_args = (self.values.ravel(), self.lo.astype(np.float32),
                                     np.float32(self.h), np.asarray(self.dims, np.int64))
        return k


class DepthBuffer:
    """What a camera at ``view`` saw: the nearest observed range in each direction.

    Rebuilt from the cloud itself (directions binned by azimuth and elevation,
    holes of a bin closed by a 3x3 minimum), so that any point can be asked
    whether it lies behind the observed surface -- in space the camera could
    not see, where hidden parts of the object may be.
    """

    def __init__(self, points, view, bin_rad: float = 0.01, margin: float = 0.01):
        self.view, self.bin, self.margin = np.asarray(view, float), float(bin_rad), float(margin)
        # Compiled: the bins and ranges of the numpy code (_polar, np.minimum.at, a 3x3
        # ndimage.minimum_filter), the same numbers.
        lo, shape, self.buffer = K.depth_buffer(np.ascontiguousarray(points, float),
                                                np.ascontiguousarray(self.view), self.bin)
        self.lo, self.shape = lo, (int(shape[0]), int(shape[1]))

    def kernel_args(self) -> tuple:
        """(view, lo, bin, shape, buffer, margin) as ``kernels.occluded`` takes them."""
        k = self.__dict__.get("_kernel_args")
        if k is None:
            k = self._kernel_args = (self.view, np.asarray(self.lo, float), self.bin,
                                     np.asarray(self.shape, np.int64),
                                     np.ascontiguousarray(self.buffer, float), self.margin)
        return k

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
