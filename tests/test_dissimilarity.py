"""The paper's dissimilarity: exact reference against brute force, fast path against exact."""

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.spatial import cKDTree

from partgrasp_drake.learn import dissimilarity as dm
from partgrasp_drake.learn.synthetic import synthetic_parts


def _brute_directed(P, Q, T):
    d = np.linalg.norm(P[:, None, :] - Q[None, :, :], axis=2).min(axis=1)
    return float(np.minimum(d / T, 1.0).sum())


def test_exact_matches_brute_force_definition():
    rng = np.random.default_rng(0)
    parts = [rng.normal(scale=0.02, size=(n, 3)) for n in (5, 40, 17, 60)]
    S = dm.directed_matrix_exact(parts, T=0.02)
    for i, P in enumerate(parts):
        for j, Q in enumerate(parts):
            assert S[i, j] == pytest.approx(_brute_directed(P, Q, 0.02), rel=1e-12)
    D = dm.distance_matrix_exact(parts)
    assert D[1, 2] == pytest.approx(dm.dissimilarity(parts[1], parts[2]))
    np.testing.assert_allclose(D, D.T)
    assert np.all(np.diag(D) == 0)


def test_properties_of_d():
    rng = np.random.default_rng(1)
    P = rng.uniform(-0.05, 0.05, size=(200, 3))
    assert dm.dissimilarity(P, P) == 0
    far = P + [1.0, 0, 0]
    assert dm.dissimilarity(P, far) == pytest.approx(400)  # every point costs 1 both ways
    # f saturates at T: a shift of T/2 costs ~1/2 per point, a shift of 2T costs 1.
    line = np.column_stack([np.linspace(0, 1, 500), np.zeros(500), np.zeros(500)])
    assert dm.directed_dissimilarity(line, line + [0, 0.01, 0]) == pytest.approx(250, rel=1e-9)
    assert dm.directed_dissimilarity(line, line + [0, 0.04, 0]) == pytest.approx(500)
    assert dm.directed_dissimilarity(line[:10], line, T=0.5) == 0


@pytest.fixture(scope="module")
def synthetic_pair():
    parts = synthetic_parts(160, 300, seed=7)
    return parts, dm.distance_matrix_exact(parts)


@pytest.mark.parametrize("taylor, max_rel, max_abs", [(True, 0.10, 0.03), (False, 0.25, 0.08)])
def test_fast_path_agrees_with_exact(synthetic_pair, taylor, max_rel, max_abs):
    parts, De = synthetic_pair
    Df = dm.distance_matrix_fast(parts, taylor=taylor, block_size=50)
    off = ~np.eye(len(parts), dtype=bool)
    rel = np.abs(Df - De)[off] / De[off]
    assert rel.mean() < 0.01
    assert rel.max() < max_rel
    np.testing.assert_allclose(Df, Df.T)
    assert np.all(np.diag(Df) == 0)
    # The errors that matter for clustering: relative to the scale of D.
    assert np.abs(Df - De).max() < max_abs * np.median(De[off])


def test_fast_path_first_order_correction_helps(synthetic_pair):
    parts, De = synthetic_pair
    off = ~np.eye(len(parts), dtype=bool)
    err = {t: np.abs(dm.distance_matrix_fast(parts, taylor=t) - De)[off].mean()
           for t in (False, True)}
    assert err[True] < 0.8 * err[False]


def test_fast_path_converges_with_voxel_size(synthetic_pair):
    parts, De = synthetic_pair
    off = ~np.eye(len(parts), dtype=bool)
    errs = [np.abs(dm.distance_matrix_fast(parts, voxel_size=h) - De)[off].mean()
            for h in (0.008, 0.004)]
    assert errs[1] < 0.6 * errs[0]


def test_fast_path_on_the_poc_candidates(poc_learner):
    parts = [c.points for c in poc_learner.candidates_]
    De = poc_learner.distance_matrix_  # the learner used the exact path (27 < 64 parts)
    Df = dm.distance_matrix(parts, method="fast")
    pos = De > 0  # the PoC holds identical candidates (an ROI larger than its object)
    assert (np.abs(Df - De)[pos] / De[pos]).mean() < 0.02
    # Identical parts are near 0 in the fast path too (each point's own cell).
    same = ~pos & ~np.eye(len(parts), dtype=bool)
    assert same.any() and np.all(Df[same] < 0.05 * np.median(De[pos]))


def _scipy_fast_path(parts, T=0.02, h=0.004, taylor=True):
    """The fast path as first written with scipy: field values from a KD-tree at every occupied
    cell centre (float64, rounded to float32), and one float32 sparse x dense product."""
    points = np.vstack(parts)
    origin = points.min(axis=0) - h
    ijk = np.floor((points - origin) / h).astype(np.int64)
    dims = tuple(ijk.max(axis=0) + 1)
    uniq, cell = np.unique(np.ravel_multi_index(ijk.T, dims), return_inverse=True)
    centres = origin + (np.column_stack(np.unravel_index(uniq, dims)) + 0.5) * h
    part_of = np.repeat(np.arange(len(parts)), [len(p) for p in parts])
    nb = 4 if taylor else 1
    rows, cols, vals = [part_of], [nb * cell], [np.ones(len(points))]
    for ax in range(nb - 1):
        rows.append(part_of)
        cols.append(nb * cell + ax + 1)
        vals.append((points - centres[cell])[:, ax])
    A = sp.csr_matrix((np.concatenate(vals).astype(np.float32),
                       (np.concatenate(rows), np.concatenate(cols))), shape=(len(parts), nb * len(uniq)))
    A.sum_duplicates()
    B = np.zeros((nb * len(uniq), len(parts)), dtype=np.float32)
    for k, Q in enumerate(parts):
        dist, idx = cKDTree(Q).query(centres, distance_upper_bound=T)
        near = np.flatnonzero(dist < T)
        B[nb * near, k] = dist[near] / T - 1.0
        for ax in range(nb - 1):
            B[nb * near + ax + 1, k] = ((centres[near, ax] - Q[idx[near], ax])
                                        / (np.maximum(dist[near], 1e-12) * T))
    counts = np.array([len(p) for p in parts], dtype=float)
    return np.clip(counts[:, None] + (A @ B).astype(np.float64), 0.0, counts[:, None])


@pytest.mark.parametrize("taylor", [True, False])
def test_compiled_kernels_compute_the_scipy_formulation_bit_for_bit(taylor):
    """The numba kernels (splatted fields, product by cell) change the speed, not the numbers:
    the learned dictionaries stay byte-identical."""
    rng = np.random.default_rng(5)
    parts = (synthetic_parts(45, 150, seed=11) + [rng.normal(scale=0.02, size=(1, 3))]
             + [rng.normal(scale=0.03, size=(7, 3)) + [0.3, 0, 0]])  # 1-point, far part
    np.testing.assert_array_equal(dm.directed_matrix_fast(parts, taylor=taylor),
                                  _scipy_fast_path(parts, taylor=taylor))


def test_fast_path_is_deterministic_and_slabs_do_not_change_it():
    from partgrasp_drake.learn import _dissimilarity_kernels as kernels

    parts = synthetic_parts(40, 120, seed=12)
    S = dm.directed_matrix_fast(parts)
    np.testing.assert_array_equal(dm.directed_matrix_fast(parts), S)
    np.testing.assert_array_equal(dm.directed_matrix_fast(parts, block_size=33), S)
    # A part's splat box is cut in slabs past a memory bound: 200 cells is one i-slice here.
    grid = dm._build_grid(parts, 0.004, True)
    counts = np.array([len(p) for p in parts], dtype=float)
    qoff = np.cumsum([0] + [len(p) for p in parts])
    out = np.empty((len(parts), len(parts)))
    kernels.fast_columns(grid.lut, grid.origin, grid.h, 0.02, grid.cell_ptr, grid.ent_part,
                         grid.ent_val, np.vstack(parts), qoff, counts, out, 200)
    np.testing.assert_array_equal(np.clip(out, 0.0, counts[:, None]), S)


def test_fast_path_on_one_point_parts():
    rng = np.random.default_rng(3)
    parts = [rng.uniform(-0.03, 0.03, size=(1, 3)) for _ in range(70)]
    parts[1] = parts[0].copy()
    De, Df = dm.distance_matrix_exact(parts), dm.distance_matrix_fast(parts)
    np.testing.assert_array_equal(Df, Df.T)
    assert np.all(np.diag(Df) == 0) and Df[0, 1] == 0  # the same point: 0
    assert np.all((Df >= 0) & (Df <= 2))
    # Within T the field of one point is a cone: the first-order estimate is good to a
    # fraction of a point's cost. Where both cell centres are beyond T too (T + 4 mm apart
    # is enough), the estimate is exactly 1 + 1.
    assert np.abs(Df - De).max() < 0.25
    apart = np.linalg.norm(np.vstack(parts)[:, None] - np.vstack(parts)[None], axis=2) > 0.024
    np.testing.assert_array_equal(Df[apart], 2.0)


def test_fast_path_on_parts_far_apart_is_exact():
    rng = np.random.default_rng(4)
    parts = [rng.normal(scale=0.01, size=(int(rng.integers(1, 60)), 3)) + [0.1 * i, 0, 0]
             for i in range(70)]
    n = np.array([len(p) for p in parts], dtype=float)
    expected = n[:, None] + n[None, :]  # every point costs 1 both ways
    np.fill_diagonal(expected, 0)
    np.testing.assert_array_equal(dm.distance_matrix_fast(parts), expected)
    np.testing.assert_array_equal(dm.distance_matrix_exact(parts), expected)
    np.testing.assert_array_equal(dm.distance_matrix(parts), expected)  # auto: fast at 70


@pytest.mark.slow  # about 6-9 s on 2 cores
def test_blocks_and_workers_do_not_change_the_result(synthetic_pair):
    parts = synthetic_pair[0][:60]
    ref = dm.directed_matrix_fast(parts, block_size=60)
    np.testing.assert_allclose(dm.directed_matrix_fast(parts, block_size=7), ref)
    np.testing.assert_allclose(dm.directed_matrix_fast(parts, block_size=16, n_jobs=2), ref)
    calls = []
    dm.directed_matrix_exact(parts, block_size=25, progress=lambda *a: calls.append(a))
    assert [c[:2] for c in calls] == [(1, 3), (2, 3), (3, 3)]


@pytest.mark.slow  # about 6-9 s on 2 cores
def test_runs_on_a_dask_cluster_unchanged(synthetic_pair):
    distributed = pytest.importorskip("distributed")
    import joblib

    parts = synthetic_pair[0][:48]
    ref = dm.distance_matrix_fast(parts, block_size=12)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        with joblib.parallel_config(backend="dask"), distributed.get_task_stream(client) as ts:
            D = dm.distance_matrix_fast(parts, block_size=12)
    # The four column blocks really ran as Dask tasks on the cluster's workers.
    keys = [str(t["key"]) for t in ts.data]
    assert sum("_fast_columns" in k for k in keys) >= 1, keys
    np.testing.assert_allclose(D, ref)


@pytest.mark.parametrize("bad, message", [
    ([np.zeros((0, 3))], "part 0: expected a non-empty"),
    ([np.zeros((4, 2))], r"part 0: expected a non-empty \(n, 3\) array"),
    ([np.full((3, 3), np.nan)], "NaN"),
    ([], "no parts"),
])
def test_bad_parts_give_clear_errors(bad, message):
    with pytest.raises(ValueError, match=message):
        dm.distance_matrix(bad)


def test_bad_parameters():
    P = [np.zeros((3, 3)), np.ones((3, 3))]
    with pytest.raises(ValueError, match="T must be > 0"):
        dm.distance_matrix(P, T=0)
    with pytest.raises(ValueError, match="method must be"):
        dm.distance_matrix(P, method="magic")
    with pytest.raises(ValueError, match="voxel_size"):
        dm.distance_matrix_fast(P, voxel_size=-1)
    with pytest.raises(ValueError, match="voxel grid would need"):
        dm.distance_matrix_fast([np.zeros((3, 3)), np.full((3, 3), 100.0)])
