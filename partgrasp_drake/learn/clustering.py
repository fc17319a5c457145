"""Clustering part candidates (paper Sec. IV-B): Gram matrix, kernel PCA, normalized cuts.

1. Gram matrix ``K = exp(-D**2 / sigma)`` (Eq. 5).
2. Kernel PCA of K to ``d`` dimensions (scikit-learn, precomputed kernel): the
   embedding ``X`` (N, d) drawn in the paper's Fig. 7 and 8.
3. The graph's edge weights are the rank-``d`` approximation of K (Eq. 6)
   that kernel PCA yields: ``C = X X^T`` approximates the *centred* kernel,
   so the row/column means that centring removed are added back,
   ``C = X X^T + k_i + k_j - k``, with ``k_i`` the row means of K and ``k`` its
   grand mean. Truncation can leave small negative entries; weights must be
   non-negative for normalized cuts, so they are clipped to 0 (a missing edge).
4. Normalized cuts (Shi & Malik) on that graph: the spectral relaxation
   (scikit-learn's ``spectral_embedding``), rounded by k-means and by Yu &
   Shi's multiclass discretization from several starts; the partition with
   the lowest k-way normalized cut wins.
5. Each cluster's prototype is its medoid under D.

The number of clusters is given or chosen by the eigengap of the normalized
affinity ``L = Deg^-1/2 C Deg^-1/2``: with k well-separated clusters, L has k
eigenvalues near 1 and a gap after them.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import eigh
from sklearn.cluster import KMeans
from sklearn.decomposition import KernelPCA
from sklearn.manifold import spectral_embedding

SIGMA_NEIGHBOUR = 4  # the default sigma is set by each candidate's 4th-nearest neighbour


def _check_D(D) -> np.ndarray:
    D = np.asarray(D, dtype=float)
    if D.ndim != 2 or D.shape[0] != D.shape[1] or len(D) < 2:
        raise ValueError(f"distance matrix must be square with at least 2 rows, got {D.shape}")
    if not np.all(np.isfinite(D)) or np.any(D < 0) or not np.allclose(D, D.T):
        raise ValueError("distance matrix must be finite, non-negative and symmetric")
    return D


def default_sigma(D, k: int = SIGMA_NEIGHBOUR) -> float:
    """Data-driven sigma: the median over candidates of (distance to the k-th nearest)².

    A candidate's near neighbours then get kernel values around exp(-1), so
    the kernel separates groups of similar parts without depending on the
    units or point counts of D.
    """
    D = _check_D(D)
    k = min(k, len(D) - 1)
    kth = np.sort(D, axis=1)[:, k]  # column 0 is the candidate itself
    sigma = float(np.median(kth) ** 2)
    if sigma <= 0:
        sigma = float(np.median(D[D > 0]) ** 2) if np.any(D > 0) else 1.0
    return sigma


def gram_matrix(D, sigma: float) -> np.ndarray:
    """``K = exp(-D**2 / sigma)`` (paper Eq. 5)."""
    if not (np.isfinite(sigma) and sigma > 0):
        raise ValueError(f"sigma must be > 0, got {sigma}")
    return np.exp(-_check_D(D) ** 2 / sigma)


def positive_components(K, rtol: float = 1e-6) -> int:
    """Number of clearly positive eigenvalues of the centred kernel.

    ``exp(-d**2 / sigma)`` of a non-Euclidean dissimilarity is not always
    positive semi-definite; kernel PCA can only use the positive part.
    """
    w = np.linalg.eigvalsh(_centre(np.asarray(K, float)))
    return int(np.sum(w > rtol * max(w.max(), 0.0))) if w.max() > 0 else 0


def default_n_components(K, variance: float = 0.9, bounds=(2, 20)) -> int:
    """Smallest d whose kernel principal components hold ``variance`` of the centred
    kernel's positive spectrum, within ``bounds`` and the number of positive eigenvalues."""
    w = np.linalg.eigvalsh(_centre(np.asarray(K, float)))[::-1]
    w = w[w > 1e-6 * max(w.max(), 0.0)] if w.max() > 0 else w[:0]
    if len(w) == 0:
        return 1
    d = int(np.searchsorted(np.cumsum(w) / w.sum(), variance) + 1)
    return int(max(1, min(max(d, bounds[0]), bounds[1], len(w))))


def _centre(K):
    r = K.mean(axis=0)
    return K - r[None, :] - r[:, None] + K.mean()


def kernel_pca(K, n_components: int, random_state: int = 0):
    """Kernel-PCA embedding ``X`` (N, d) of a precomputed Gram matrix, and the fitted model.

    ``n_components`` is capped at the number of positive eigenvalues.
    """
    n_components = max(1, min(int(n_components), positive_components(K)))
    kpca = KernelPCA(n_components=n_components, kernel="precomputed", eigen_solver="dense",
                     random_state=random_state)
    X = kpca.fit_transform(np.asarray(K, float))
    # Fix each component's sign (eigenvectors are defined up to sign) for reproducible figures.
    flip = np.sign(X[np.argmax(np.abs(X), axis=0), np.arange(X.shape[1])])
    return X * np.where(flip == 0, 1, flip), kpca


def low_rank_affinity(K, X) -> np.ndarray:
    """Edge weights: the rank-d approximation of K from its kernel-PCA embedding, clipped at 0."""
    K = np.asarray(K, float)
    r = K.mean(axis=0)
    C = X @ X.T + r[None, :] + r[:, None] - K.mean()
    C = np.clip((C + C.T) / 2, 0.0, None)
    return C


def normalized_affinity_spectrum(W) -> np.ndarray:
    """Eigenvalues, largest first, of ``Deg^-1/2 W Deg^-1/2``."""
    W = np.asarray(W, float)
    deg = W.sum(axis=1)
    s = 1.0 / np.sqrt(np.maximum(deg, 1e-300))
    return eigh(s[:, None] * W * s[None, :], eigvals_only=True)[::-1]


def coverage_n_clusters(D, sizes, tau: float) -> int:
    """How many prototypes cover every candidate within a mean truncated cost ``tau``.

    ``D / (n_i + n_j)`` is the mean per-point truncated cost between two parts (0: the
    same surface, 1: nothing within T); greedily pick the candidate that covers the most
    uncovered ones within ``tau`` until all are covered.
    """
    n = np.asarray(sizes, float)
    near = (np.asarray(D, float) / (n[:, None] + n[None, :])) <= tau
    covered = np.zeros(len(n), bool)
    k = 0
    while not covered.all():
        i = int(np.argmax((near & ~covered[None, :]).sum(axis=1)))
        covered |= near[i]
        k += 1
    return k


def auto_n_clusters(K, D, sizes, tau_range=(0.25, 0.35)) -> tuple[int, tuple[int, int]]:
    """The number of clusters: the largest eigengap of the normalized Gram matrix ``K``
    among the counts between the coverage of every candidate within a mean truncated cost
    ``tau_range[1]`` and within ``tau_range[0]`` (``coverage_n_clusters``); and that window.

    The eigengap alone is the rule of a small, well-separated set (it picks 8 on the
    proof of concept); on a library of ~2000 candidates the spectrum decays smoothly
    and its largest gap sits among near-duplicate groups (491 clusters for 1745
    candidates). The coverage window brings the geometric scale of "the same part"
    (surfaces 5-7 mm apart on average, for T = 2 cm) to the choice.
    """
    lo = coverage_n_clusters(D, sizes, tau_range[1])
    hi = max(lo, coverage_n_clusters(D, sizes, tau_range[0]))
    lo = max(2, min(lo, len(K) - 1))
    hi = max(lo, min(hi, len(K) - 1))
    lam = normalized_affinity_spectrum(K)
    gaps = lam[lo - 1:hi] - lam[lo:hi + 1]  # gap after the k-th eigenvalue, k = lo..hi
    return lo + int(np.argmax(gaps)), (lo, hi)


def ncut_value(W, labels) -> float:
    """The k-way normalized cut: sum over clusters A of cut(A, V - A) / assoc(A, V) (Eq. 8)."""
    W = np.array(W, dtype=float)
    np.fill_diagonal(W, 0.0)
    labels = np.asarray(labels)
    total = 0.0
    for c in np.unique(labels):
        m = labels == c
        assoc = W[m].sum()
        total += W[np.ix_(m, ~m)].sum() / assoc if assoc > 0 else 1.0
    return float(total)


def _discretize(V, rng, n_iter: int = 50) -> np.ndarray:
    """Yu & Shi's multiclass rounding: the indicator matrix nearest to a rotation of V."""
    n, k = V.shape
    X = V / np.maximum(np.linalg.norm(V, axis=1, keepdims=True), 1e-12)
    R = np.zeros((k, k))
    R[:, 0] = X[rng.integers(n)]
    c = np.zeros(n)
    for j in range(1, k):
        c += np.abs(X @ R[:, j - 1])
        R[:, j] = X[np.argmin(c)]
    last = np.inf
    labels = np.zeros(n, dtype=int)
    for _ in range(n_iter):
        labels = np.argmax(X @ R, axis=1)
        Xd = np.zeros((n, k))
        Xd[np.arange(n), labels] = 1.0
        U, S, Vh = np.linalg.svd(Xd.T @ X)
        value = 2.0 * (n - S.sum())
        if abs(value - last) < 1e-12:
            break
        last = value
        R = Vh.T @ U.T
    return labels


def normalized_cuts(W, n_clusters: int, random_state: int = 0, n_restarts: int = 6
                    ) -> np.ndarray:
    """Labels (N,) of a normalized-cut partition of the graph with weights W.

    The k-way normalized cut (Shi & Malik; the paper's Eq. 8 generalized to k
    sets) is relaxed to the leading eigenvectors of the normalized affinity.
    Several roundings of that embedding -- k-means, and Yu & Shi's
    discretization from ``n_restarts`` seeded starts -- are computed, and the
    partition with the lowest normalized cut and exactly ``n_clusters``
    non-empty clusters is returned: the objective decides, not the rounding.
    """
    W = np.asarray(W, float)
    if n_clusters < 1 or n_clusters > len(W):
        raise ValueError(f"n_clusters must be in [1, {len(W)}], got {n_clusters}")
    if n_clusters == 1:
        return np.zeros(len(W), dtype=int)
    if n_clusters == len(W):
        return np.arange(len(W))
    V = spectral_embedding(W, n_components=n_clusters, drop_first=False,
                           random_state=random_state)
    rng = np.random.default_rng(random_state)
    candidates = [KMeans(n_clusters, n_init=50, random_state=random_state).fit_predict(V)]
    candidates += [_discretize(V, rng) for _ in range(n_restarts)]
    full = [c for c in candidates if len(np.unique(c)) == n_clusters] or candidates
    best = min(full, key=lambda c: ncut_value(W, c))  # min keeps the first of equals
    return relabel_by_first_member(best)


def relabel_by_first_member(labels) -> np.ndarray:
    """Renumbers clusters 0, 1, ... in order of their first member (stable output)."""
    labels = np.asarray(labels)
    _, first = np.unique(labels, return_index=True)
    order = labels[np.sort(first)]
    mapping = {old: new for new, old in enumerate(order)}
    return np.array([mapping[x] for x in labels], dtype=int)


def medoids(D, labels) -> np.ndarray:
    """Per cluster (in label order), the member with the least summed distance to the others."""
    D = _check_D(D)
    labels = np.asarray(labels)
    out = []
    for c in range(labels.max() + 1):
        members = np.flatnonzero(labels == c)
        out.append(members[np.argmin(D[np.ix_(members, members)].sum(axis=1))])
    return np.array(out, dtype=int)
