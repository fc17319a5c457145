"""Gram matrix, kernel PCA, low-rank affinity, normalized cuts, eigengap, medoids."""

import numpy as np
import pytest
from sklearn.metrics import adjusted_rand_score

from partgrasp_drake.learn import clustering as cl
from partgrasp_drake.learn.dissimilarity import distance_matrix_exact
from partgrasp_drake.learn.synthetic import synthetic_part


def eigengap_n_clusters(W, max_clusters: int | None = None) -> int:
    """Number of clusters at the largest eigengap of the normalized affinity (k >= 2): the
    rule of ``auto_n_clusters`` without its coverage window.

    Give it the full Gram matrix K, not its rank-d approximation: the latter
    has at most d + 2 non-zero eigenvalues, hence a spurious gap there.
    """
    lam = cl.normalized_affinity_spectrum(W)
    kmax = min(max_clusters or len(lam) - 1, len(lam) - 1)
    if kmax < 2:
        return 1
    gaps = lam[1:kmax] - lam[2:kmax + 1]  # gap after the k-th eigenvalue, k = 2..kmax
    return int(np.argmax(gaps) + 2)


@pytest.fixture(scope="module")
def four_families():
    """Four clearly different shapes, six noisy instances each: the right count is 4."""
    rng = np.random.default_rng(3)
    parts, truth = [], []
    for k, fam in enumerate(["plane", "cylinder", "sphere", "corner"]):
        base = synthetic_part(fam, 250, rng, jitter=0.0)
        for _ in range(6):
            noisy = base + rng.normal(scale=0.002, size=base.shape)
            parts.append(noisy[rng.permutation(len(noisy))[:220]])
            truth.append(k)
    # Spread the families apart in G so that they cannot be confused.
    for i, k in enumerate(truth):
        parts[i] = parts[i] + [0.0, 0.0, 0.04 * k]
    return distance_matrix_exact(parts), np.array(truth)


def test_eigengap_finds_the_number_of_families_and_ncuts_recovers_them(four_families):
    D, truth = four_families
    K = cl.gram_matrix(D, cl.default_sigma(D))
    k = eigengap_n_clusters(K, max_clusters=12)
    assert k == 4
    X, _ = cl.kernel_pca(K, max(cl.default_n_components(K, 0.95), k))
    labels = cl.normalized_cuts(cl.low_rank_affinity(K, X), k)
    assert adjusted_rand_score(truth, labels) == 1.0
    med = cl.medoids(D, labels)
    assert sorted(truth[med]) == [0, 1, 2, 3]


def test_gram_matrix_and_sigma():
    D = np.array([[0, 1, 4], [1, 0, 3], [4, 3, 0]], float)
    K = cl.gram_matrix(D, 2.0)
    np.testing.assert_allclose(K, np.exp(-D ** 2 / 2.0))
    # 2nd-nearest neighbour distances 4, 3, 4 (capped at N-1 = 2): median 4 -> sigma 16.
    assert cl.default_sigma(D, k=4) == pytest.approx(16.0)
    with pytest.raises(ValueError, match="sigma"):
        cl.gram_matrix(D, 0)
    with pytest.raises(ValueError, match="symmetric"):
        cl.gram_matrix(D + np.triu(np.ones((3, 3)), 1), 1.0)


def test_low_rank_affinity_is_the_kpca_reconstruction_of_K(four_families):
    D, _ = four_families
    K = cl.gram_matrix(D, cl.default_sigma(D))
    n_pos = cl.positive_components(K)
    X, _ = cl.kernel_pca(K, n_pos)
    W = cl.low_rank_affinity(K, X)
    assert np.all(W >= 0) and np.allclose(W, W.T)
    # With every positive component, the reconstruction equals K up to K's (small)
    # non-PSD part, which clipping and the missing negative eigenvalues account for.
    assert np.abs(W - K).max() < 0.05
    X2, _ = cl.kernel_pca(K, 2)
    assert np.abs(cl.low_rank_affinity(K, X2) - K).mean() > np.abs(W - K).mean()


def test_kernel_pca_caps_components_at_the_positive_spectrum(four_families):
    D, _ = four_families
    K = cl.gram_matrix(D, cl.default_sigma(D))
    X, _ = cl.kernel_pca(K, 10_000)
    assert X.shape == (len(K), cl.positive_components(K))
    X1, _ = cl.kernel_pca(K, 3)
    X2, _ = cl.kernel_pca(K, 3)
    np.testing.assert_array_equal(X1, X2)


def test_medoid_is_the_member_closest_to_the_others():
    pts = np.array([0.0, 1.0, 2.0, 10.0, 11.0])
    D = np.abs(pts[:, None] - pts[None, :])
    assert cl.medoids(D, np.array([0, 0, 0, 1, 1])).tolist() == [1, 3]


def test_relabel_is_by_first_member():
    assert cl.relabel_by_first_member([5, 5, 2, 9, 2]).tolist() == [0, 0, 1, 2, 1]
