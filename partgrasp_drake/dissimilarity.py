"""Part dissimilarity (paper Sec. IV-A) and the distance matrix, exact and fast.

    d*(P, Q) = sum_i min_j f(x_i, y_j),   f(x, y) = min(||x - y|| / T, 1)
    d(P, Q)  = d*(P, Q) + d*(Q, P)                      T = 2 cm

``distance_matrix_exact`` is the reference: KD-tree nearest neighbours, one
tree per part queried with every point of every part.

``distance_matrix_fast`` uses the fact that all parts live in the same frame
G. Every point is assigned to a cell of one voxel grid shared by all parts;
``d*(P, Q)`` then becomes a sum over cells of P's points weighted by Q's
truncated cost field ``g_Q(c) = f(c, Q)`` evaluated at the cell centre c, with
a first-order correction for where each point sits inside its cell:

    d*(P, Q) ~ sum_c [ n_P(c) g_Q(c) + m_P(c) . grad g_Q(c) ],
    n_P(c) = #points of P in c,  m_P(c) = sum over them of (x - c).

With ``A`` the sparse (parts x cells) matrix of the counts and moments and ``B``
the dense (cells x parts) matrix of field values and gradients, the whole
matrix of d* is the product ``A @ B``, computed in column blocks. ``g_Q`` and
its gradient are exact at the cell centres (KD-tree distance to Q's nearest
point); only cells occupied by some part are ever evaluated. Column blocks are
dispatched with joblib, so ``joblib.parallel_config(backend="dask")`` runs them
on a Dask cluster unchanged.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np
import scipy.sparse as sp
from joblib import Parallel, delayed
from scipy import ndimage
from scipy.spatial import cKDTree

T_DEFAULT = 0.02  # metres, the paper's truncation threshold


def _as_parts(parts: Sequence[np.ndarray], what: str = "part") -> list[np.ndarray]:
    out = []
    for i, p in enumerate(parts):
        a = np.asarray(p, dtype=float)
        if a.ndim != 2 or a.shape[1] != 3 or len(a) == 0:
            raise ValueError(f"{what} {i}: expected a non-empty (n, 3) array of points, "
                             f"got shape {a.shape}")
        if not np.all(np.isfinite(a)):
            raise ValueError(f"{what} {i}: contains NaN or infinite coordinates")
        out.append(a)
    if not out:
        raise ValueError(f"no {what}s given")
    return out


def _check_T(T: float) -> float:
    if not (np.isfinite(T) and T > 0):
        raise ValueError(f"truncation threshold T must be > 0 metres, got {T}")
    return float(T)


def truncated_cost(dist: np.ndarray, T: float) -> np.ndarray:
    """f as a function of the distance: ``min(dist / T, 1)`` (``inf`` -> 1)."""
    return np.minimum(np.asarray(dist) / T, 1.0)


def directed_dissimilarity(P, Q, T: float = T_DEFAULT) -> float:
    """d*(P, Q): for each point of P, the truncated distance to its nearest point in Q."""
    P, Q = _as_parts([P, Q])
    dist, _ = cKDTree(Q).query(P, k=1, distance_upper_bound=_check_T(T))
    return float(truncated_cost(dist, T).sum())


def dissimilarity(P, Q, T: float = T_DEFAULT) -> float:
    """d(P, Q) = d*(P, Q) + d*(Q, P) (symmetric)."""
    return directed_dissimilarity(P, Q, T) + directed_dissimilarity(Q, P, T)


# --- exact reference -----------------------------------------------------------------------------

def _exact_columns(points, offsets, cols_parts, T):
    """Columns of S with S[i, j] = d*(P_i, Q_j) for the parts Q_j in ``cols_parts``."""
    out = np.empty((len(offsets), len(cols_parts)))
    for k, Q in enumerate(cols_parts):
        dist, _ = cKDTree(Q).query(points, k=1, distance_upper_bound=T)
        out[:, k] = np.add.reduceat(truncated_cost(dist, T), offsets)
    return out


def _blocks(n: int, block_size: int):
    if block_size < 1:
        raise ValueError(f"block_size must be >= 1, got {block_size}")
    return [(s, min(s + block_size, n)) for s in range(0, n, block_size)]


def _run_blocks(fn, args, n_jobs, progress):
    """Runs ``fn(*a)`` for each ``a`` in ``args`` through joblib, reporting progress.

    ``n_jobs=None`` defers to the active ``joblib.parallel_config`` (so a
    ``parallel_config(backend="dask")`` block runs the blocks on Dask).
    """
    t0 = time.perf_counter()
    out = []
    for k, r in enumerate(Parallel(n_jobs=n_jobs, return_as="generator")(
            delayed(fn)(*a) for a in args)):
        out.append(r)
        if progress is not None:
            progress(k + 1, len(args), time.perf_counter() - t0)
    return out


def directed_matrix_exact(parts, T: float = T_DEFAULT, block_size: int = 64,
                          n_jobs: int | None = None, progress: Callable | None = None
                          ) -> np.ndarray:
    """The exact (N, N) matrix S with ``S[i, j] = d*(P_i, P_j)``.

    ``progress(done, total, seconds)`` is called after each column block.
    """
    parts, T = _as_parts(parts), _check_T(T)
    points = np.vstack(parts)
    offsets = np.cumsum([0] + [len(p) for p in parts[:-1]])
    args = [(points, offsets, parts[a:b], T) for a, b in _blocks(len(parts), block_size)]
    return np.hstack(_run_blocks(_exact_columns, args, n_jobs, progress))


def distance_matrix_exact(parts, T: float = T_DEFAULT, **kw) -> np.ndarray:
    """Exact ``D[i, j] = d(P_i, P_j)`` (reference implementation)."""
    S = directed_matrix_exact(parts, T, **kw)
    D = S + S.T
    np.fill_diagonal(D, 0.0)
    return D


# --- fast path -------------------------------------------------------------------------------------

@dataclass
class _Grid:
    """The voxel grid shared by all parts, and the sparse per-part cell statistics."""

    origin: np.ndarray
    h: float
    lut: np.ndarray           # dense (I, J, K): index of the occupied cell there, or -1
    cell_centres: np.ndarray  # (V, 3) centres of the cells occupied by some part
    A: sp.csr_matrix          # (N, 4V) float32, per cell: count, then x/y/z first moments


_MAX_LUT_CELLS = 64_000_000  # 256 MB of int32


def _build_grid(parts: list[np.ndarray], h: float, taylor: bool) -> _Grid:
    points = np.vstack(parts)
    origin = points.min(axis=0) - h
    ijk = np.floor((points - origin) / h).astype(np.int64)
    dims = ijk.max(axis=0) + 1
    if np.prod(dims) > _MAX_LUT_CELLS:
        raise ValueError(f"the parts span {np.ptp(points, axis=0).round(3)} m: a {h} m voxel "
                         f"grid would need {int(np.prod(dims))} cells; use a larger voxel_size, "
                         "or check that all parts are expressed in the gripper frame")
    keys = np.ravel_multi_index(ijk.T, tuple(dims))
    uniq, cell = np.unique(keys, return_inverse=True)
    V = len(uniq)
    lut = np.full(int(np.prod(dims)), -1, dtype=np.int32)
    lut[uniq] = np.arange(V, dtype=np.int32)
    centres = origin + (np.column_stack(np.unravel_index(uniq, tuple(dims))) + 0.5) * h
    part_of = np.repeat(np.arange(len(parts)), [len(p) for p in parts])
    nb = 4 if taylor else 1
    rows, cols, vals = [part_of], [nb * cell], [np.ones(len(points))]
    if taylor:
        offs = points - centres[cell]
        for ax in range(3):
            rows.append(part_of)
            cols.append(nb * cell + ax + 1)
            vals.append(offs[:, ax])
    A = sp.csr_matrix((np.concatenate(vals).astype(np.float32),
                       (np.concatenate(rows), np.concatenate(cols))),
                      shape=(len(parts), nb * V))
    A.sum_duplicates()
    return _Grid(origin, h, lut.reshape(tuple(dims)), centres, A)


def _field_block(grid: _Grid, cols_parts, T: float, taylor: bool) -> np.ndarray:
    """Dense (4V or V, b) block: g_Q - 1 and grad g_Q at the occupied cells, for each Q.

    Returned as the transpose of a row-major (b, 4V) array, so that each Q's
    values are written contiguously. Both are exact at the cell centres (KD-tree nearest point of Q). Only the
    cells that can lie within T of Q are queried: a Euclidean distance
    transform over Q's bounding box gives each cell's distance to the nearest
    cell holding points of Q, which is at most h*sqrt(3)/2 less than the
    distance to Q itself. Cells farther than T have g = 1 and zero gradient:
    they stay 0 here. Rows are interleaved per cell: (g - 1, grad_x, grad_y, grad_z).
    """
    V = len(grid.cell_centres)
    nb = 4 if taylor else 1
    Bt = np.zeros((len(cols_parts), nb * V), dtype=np.float32)  # one contiguous row per Q
    h = grid.h
    dims = np.array(grid.lut.shape)
    reach = T + h * np.sqrt(3) / 2
    for k, Q in enumerate(cols_parts):
        a = np.maximum(np.floor((Q.min(axis=0) - reach - grid.origin) / h).astype(int), 0)
        b = np.minimum(np.floor((Q.max(axis=0) + reach - grid.origin) / h).astype(int) + 1, dims)
        cells = grid.lut[a[0]:b[0], a[1]:b[1], a[2]:b[2]]
        free = np.ones(cells.shape, dtype=bool)
        free[tuple((np.floor((Q - grid.origin) / h).astype(int) - a).T)] = False
        edt = ndimage.distance_transform_edt(free, sampling=h)
        col = cells[(edt <= reach) & (cells >= 0)]
        if len(col) == 0:
            continue
        c = grid.cell_centres[col]
        dist, idx = cKDTree(Q, leafsize=16).query(c, k=1, distance_upper_bound=T)
        near = dist < T
        col, c, dist, idx = col[near], c[near], dist[near], idx[near]
        if taylor:
            vals = np.empty((len(col), 4))
            vals[:, 0] = dist / T - 1.0
            vals[:, 1:] = (c - Q[idx]) / (np.maximum(dist, 1e-12)[:, None] * T)
            Bt[k, (4 * col[:, None] + np.arange(4)).ravel()] = vals.ravel()
        else:
            Bt[k, col] = dist / T - 1.0
    return Bt.T


def _fast_columns(grid: _Grid, counts: np.ndarray, cols_parts, T, taylor):
    """Columns of S for the parts Q in ``cols_parts``: one sparse x dense product."""
    B = _field_block(grid, cols_parts, T, taylor)
    # sum_i g(x_i) = n_P + sum_c n_P(c) (g(c) - 1) + sum_c m_P(c) . grad g(c)
    return counts[:, None] + (grid.A @ B).astype(np.float64)


def directed_matrix_fast(parts, T: float = T_DEFAULT, voxel_size: float | None = None,
                         taylor: bool = True, block_size: int = 128,
                         n_jobs: int | None = None, progress: Callable | None = None
                         ) -> np.ndarray:
    """Approximate (N, N) matrix S with ``S[i, j] ~ d*(P_i, P_j)`` on a shared voxel grid.

    ``voxel_size`` defaults to ``T / 5`` (4 mm for the paper's T); ``taylor``
    adds the first-order correction for where points sit in their cell. See
    ``benchmarks/distance_matrix.py`` for the speed and error this gives.
    """
    parts, T = _as_parts(parts), _check_T(T)
    h = float(voxel_size) if voxel_size is not None else T / 5
    if not (np.isfinite(h) and h > 0):
        raise ValueError(f"voxel_size must be > 0 metres, got {voxel_size}")
    grid = _build_grid(parts, h, taylor)
    counts = np.array([len(p) for p in parts], dtype=float)
    args = [(grid, counts, parts[a:b], T, taylor) for a, b in _blocks(len(parts), block_size)]
    S = np.hstack(_run_blocks(_fast_columns, args, n_jobs, progress))
    # The first-order correction can push a sum of per-point costs slightly out
    # of [0, n_P]; clip it back to the range of the exact value.
    return np.clip(S, 0.0, counts[:, None])


def distance_matrix_fast(parts, T: float = T_DEFAULT, **kw) -> np.ndarray:
    """Approximate ``D[i, j] = d(P_i, P_j)`` (see the module docstring)."""
    S = directed_matrix_fast(parts, T, **kw)
    D = S + S.T
    np.fill_diagonal(D, 0.0)
    return D


def distance_matrix(parts, T: float = T_DEFAULT, method: str = "auto", **kw) -> np.ndarray:
    """``D[i, j] = d(P_i, P_j)`` for all parts; ``method`` is exact, fast or auto.

    ``auto`` uses the exact reference below 64 parts (where it costs about a
    second or less) and the fast path above. Keyword arguments go to the
    chosen implementation (``block_size``, ``n_jobs``, ``progress``; and
    ``voxel_size``, ``taylor`` for the fast path).
    """
    if method == "auto":
        method = "exact" if len(parts) < 64 else "fast"
    if method == "exact":
        kw = {k: v for k, v in kw.items() if k in ("block_size", "n_jobs", "progress")}
        return distance_matrix_exact(parts, T, **kw)
    if method == "fast":
        return distance_matrix_fast(parts, T, **kw)
    raise ValueError(f"method must be 'auto', 'exact' or 'fast', got {method!r}")
