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
the (cells x parts) matrix of field values and gradients, the whole matrix of
d* is ``n_P`` plus the product ``A @ B``, computed in column blocks, where
``B`` holds ``g_Q - 1`` and ``grad g_Q``: exact at the cell centres (distance to
Q's nearest point), zero beyond T. Only cells occupied by some part are ever
evaluated. The work is done by compiled kernels (numba,
``_dissimilarity_kernels``): each part's field is splatted from its points
onto the cells within T of them, and the product runs cell by cell over the
parts that have points in the cell, for 32 columns at a time. They reproduce
the float32 arithmetic of the earlier scipy version (KD-tree field, sparse
product) bit for bit. Column blocks are dispatched with joblib, so
``joblib.parallel_config(backend="dask")`` runs them on a Dask cluster
unchanged.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np
import scipy.sparse as sp
from joblib import Parallel, delayed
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
    """The voxel grid shared by all parts, and the per-part cell statistics by cell."""

    origin: np.ndarray
    h: float
    lut: np.ndarray           # dense (I, J, K): index of the occupied cell there, or -1
    cell_centres: np.ndarray  # (V, 3) centres of the cells occupied by some part
    # The (parts x cells) statistics, by cell: the entries of cell v are
    # cell_ptr[v]:cell_ptr[v + 1], with their part and float32 values (count, then
    # x/y/z first moments; count only without the first-order correction).
    cell_ptr: np.ndarray      # (V + 1,) int64
    ent_part: np.ndarray      # (E,) int32
    ent_val: np.ndarray       # (E, 4 or 1) float32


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
    # The occupied cells in increasing order of key, and each point's (np.unique without a sort).
    lut = np.zeros(int(np.prod(dims)), dtype=np.int32)
    lut[keys] = 1
    uniq = np.flatnonzero(lut)
    V = len(uniq)
    lut.fill(-1)
    lut[uniq] = np.arange(V, dtype=np.int32)
    cell = lut[keys].astype(np.int64)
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
    # scipy sums the float32 values of the points of a part in a cell: kept, so that the
    # sums (and the matrix) are bit for bit those of the earlier sparse-product version.
    A = sp.csr_matrix((np.concatenate(vals).astype(np.float32),
                       (np.concatenate(rows), np.concatenate(cols))),
                      shape=(len(parts), nb * V))
    A.sum_duplicates()
    # Every (part, cell) has its nb entries (zeros are kept), sorted: regroup them by cell.
    j = A.indices.reshape(-1, nb)
    ent_cell = j[:, 0] // nb
    if not np.array_equal(j, nb * ent_cell[:, None] + np.arange(nb)):
        raise AssertionError("distance matrix: unexpected layout of the cell statistics")
    ent_part = np.repeat(np.arange(len(parts), dtype=np.int32), np.diff(A.indptr) // nb)
    order = np.argsort(ent_cell, kind="stable")
    cell_ptr = np.zeros(V + 1, dtype=np.int64)
    np.cumsum(np.bincount(ent_cell, minlength=V), out=cell_ptr[1:])
    return _Grid(origin, h, lut.reshape(tuple(dims)), centres, cell_ptr,
                 np.ascontiguousarray(ent_part[order]),
                 np.ascontiguousarray(A.data.reshape(-1, nb)[order]))


def _fast_columns(grid: _Grid, counts: np.ndarray, cols_parts, T, taylor):
    """Columns of S (before clipping) for the parts Q in ``cols_parts`` (compiled kernel).

    sum_i g(x_i) ~ n_P + sum_c n_P(c) (g(c) - 1) + sum_c m_P(c) . grad g(c), where g - 1
    and grad g are exact at the occupied cell centres within T of Q, and zero elsewhere.
    """
    from ._dissimilarity_kernels import fast_columns

    qpts = np.ascontiguousarray(np.vstack(cols_parts), dtype=np.float64)
    qoff = np.zeros(len(cols_parts) + 1, dtype=np.int64)
    np.cumsum([len(p) for p in cols_parts], out=qoff[1:])
    out = np.empty((len(counts), len(cols_parts)))
    fast_columns(grid.lut, grid.origin, float(grid.h), float(T), grid.cell_ptr, grid.ent_part,
                 grid.ent_val, qpts, qoff, counts, out)
    return out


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
