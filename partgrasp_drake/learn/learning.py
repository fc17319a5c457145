"""Learning a part dictionary from demonstrations (paper Sec. III-IV).

``PartDictionaryLearner(...).fit(demos)`` cuts part candidates, computes
their distance matrix, clusters them, and keeps each cluster's medoid as a
*prototype* together with its grasp; the fitted ``dictionary_`` is a
``dictionary.PartDictionary``. ``learn_dictionary`` is the ``partgrasp learn``
command as one call (fit, save, figures).
"""

from __future__ import annotations

import hashlib
import logging
import math
import os
import time
from numbers import Integral, Real
from pathlib import Path

import numpy as np
from sklearn.base import BaseEstimator
from sklearn.utils import check_random_state

from .._io import check_output_path
from .._progress import progress
from .clustering import (auto_n_clusters, default_n_components, default_sigma,
                         gram_matrix, kernel_pca, low_rank_affinity, medoids, normalized_cuts)
from .demos import Demonstrations, load_demos
from .dictionary import DemoGrasp, PartDictionary, Prototype
from .dissimilarity import T_DEFAULT, distance_matrix
from ..errors import ConfigError, PartGraspError
from .descriptors import descriptor_distance_matrix
from .features import block_count, descriptor_settings, part_descriptors
from ..world.objects import DEFAULT_SPACING
from .parts import DEFAULT_MIN_POINTS, ROIConfig, extract_candidates, load_roi_config

log = logging.getLogger(__name__)


class InvalidParameterError(ValueError, TypeError):
    """A learner parameter of the wrong type or out of range (a ValueError and a TypeError,
    as scikit-learn's estimators raise them)."""


# Parameter checks of ``PartDictionaryLearner``: (what the message says, test) pairs.
_NONE = ("None", lambda v: v is None)
_BOOLEAN = ("a bool", lambda v: isinstance(v, (bool, np.bool_)))
#: A real number in (0, inf): not NaN, not inf.
_POSITIVE = ("a float in the range (0.0, inf)",
             lambda v: isinstance(v, Real) and 0 < v < math.inf)


def _int_from(lo: int, hi: int | None = None):
    """An integer in [lo, hi] (hi None: no bound)."""
    what = f"an int in the range [{lo}, {'inf)' if hi is None else f'{hi}]'}"
    return what, lambda v: isinstance(v, Integral) and lo <= v and (hi is None or v <= hi)


def _one_of(*options: str):
    what = "a str among {" + ", ".join(repr(o) for o in options) + "}"
    return what, lambda v: isinstance(v, str) and v in options


def _instance_of(kind: type, name: str | None = None):
    return f"an instance of {name or kind.__name__!r}", lambda v: isinstance(v, kind)


def learn_dictionary(demos_path, output, clusters="auto", figures=None, seed=0, rois=None,
                     spacing=0.004, distance="auto", show_progress=False, compact=False,
                     scheduler=None, dissimilarity="paper"):
    """Fits on ``demos_path``, saves to ``output``; returns the learner and the figure paths.

    Bad parameters and data that cannot be clustered raise ``ConfigError``
    (one line), so that callers such as the CLI need to catch only
    ``PartGraspError``.
    """
    learner = PartDictionaryLearner(rois=rois, spacing=spacing, n_clusters=clusters,
                                    distance=distance, random_state=seed,
                                    progress=show_progress, dissimilarity=dissimilarity)
    check_output_path(output, ".npz")  # before any work: a bad path fails in a second
    try:
        if scheduler:
            # The distance blocks go through joblib: on the cluster with its Dask backend.
            from distributed import Client
            from joblib import parallel_config

            with Client(scheduler), parallel_config(backend="dask"):
                learner.fit(demos_path)
        else:
            learner.fit(demos_path)
    except InvalidParameterError as e:
        raise ConfigError(str(e)) from None
    except ValueError as e:
        if isinstance(e, PartGraspError):
            raise
        raise ConfigError(f"{demos_path}: {e}") from None
    dictionary = learner.dictionary_
    dictionary.save(output, compact=compact)
    written: list[Path] = []
    if figures:
        # matplotlib only when figures are asked for.
        from .figures import write_learning_figures

        written = write_learning_figures(dictionary, figures)
    return learner, written


class PartDictionaryLearner(BaseEstimator):
    """Learns a ``PartDictionary`` from demonstrated grasps (scikit-learn style).

    Parameters
    ----------
    rois : ROIConfig, path or None
        ROI sets per grasp type; ``None`` uses the packaged ``rois.yaml``.
    spacing : float
        Mean spacing of the surface samples, metres (default 4 mm).
    T : float
        Truncation threshold of the dissimilarity, metres (the paper's 2 cm).
    sigma : "auto" or float
        Kernel width of ``K = exp(-D**2 / sigma)``; ``auto`` is the median
        squared distance of the candidates to their 4th-nearest neighbour.
    n_components : "auto" or int
        Kernel-PCA dimension d; ``auto`` keeps 95 % of the centred kernel's
        positive spectrum, and at least as many dimensions as clusters.
    n_clusters : "auto" or int
        Number of prototypes; ``auto`` is the largest eigengap of the
        normalized Gram matrix among the counts of prototypes that cover every
        candidate within a mean truncated cost of 0.35 and of 0.25
        (``clustering.auto_n_clusters``).
    max_clusters : int or None
        Upper bound for ``auto`` (default: none).
    min_points : int
        Candidates with fewer surface points are dropped (with a warning).
    distance : "auto", "exact" or "fast"
        Distance-matrix implementation (see ``dissimilarity``).
    n_jobs : int or None
        joblib workers for the distance matrix (None: the active joblib config).
    dissimilarity : "paper" or "fpfh"
        What the distance matrix holds: the paper's truncated nearest-point
        dissimilarity (Sec. IV-A; default), or the scale-robust descriptor
        distance of ``features`` (mean FPFH histogram plus global moments, the
        paper's Sec. VII proposal; ``T``, ``distance`` and ``n_jobs`` then do not
        apply). Its values read like the paper's mean truncated cost per point, so
        that ``sigma="auto"`` and the coverage window of ``n_clusters="auto"``
        keep their meaning.
    progress : bool
        Progress bars (tqdm on a terminal, plain lines otherwise) on the long stages:
        candidates, distance matrix, clustering.
    random_state : int, RandomState or None
        Seed for surface sampling and clustering: same inputs, same int seed,
        same dictionary. A ``RandomState`` or ``None`` draws the seed (it is
        recorded in ``seed_`` and the dictionary's ``params``).

    Fitted attributes (after ``fit``): ``candidates_``, ``distance_matrix_``,
    ``sigma_``, ``gram_``, ``n_components_``, ``embedding_``, ``affinity_``,
    ``n_clusters_``, ``labels_``, ``medoid_indices_``, ``dictionary_``,
    ``seed_``, ``timings_`` (seconds per stage); with ``dissimilarity="fpfh"`` also
    ``descriptors_`` (N, 42) and ``timings_["descriptors"]`` (included in
    ``timings_["distance_matrix"]``).
    """

    #: What each parameter may be: (description, test) pairs, any one of them.
    _PARAMETERS: dict = {
        "rois": [_NONE, _instance_of(str), _instance_of(os.PathLike), _instance_of(ROIConfig)],
        "spacing": [_POSITIVE],
        "T": [_POSITIVE],
        "sigma": [_one_of("auto"), _POSITIVE],
        "n_components": [_one_of("auto"), _int_from(1)],
        "n_clusters": [_one_of("auto"), _int_from(1)],
        "max_clusters": [_NONE, _int_from(2)],
        "min_points": [_int_from(1)],
        "distance": [_one_of("auto", "exact", "fast")],
        "n_jobs": [_NONE, _instance_of(Integral, "int")],
        "progress": [_BOOLEAN],
        "dissimilarity": [_one_of("paper", "fpfh")],
        # Seeds feed numpy's default_rng too, which takes no negative ints.
        "random_state": [_NONE, _int_from(0, 2 ** 32 - 1),
                         _instance_of(np.random.RandomState, "numpy.random.RandomState")],
    }

    def __init__(self, rois=None, spacing: float = DEFAULT_SPACING, T: float = T_DEFAULT,
                 sigma="auto", n_components="auto", n_clusters="auto",
                 max_clusters: int | None = None, min_points: int = DEFAULT_MIN_POINTS,
                 distance: str = "auto", n_jobs: int | None = None, random_state=0,
                 progress: bool = False, dissimilarity: str = "paper"):
        self.rois = rois
        self.spacing = spacing
        self.T = T
        self.sigma = sigma
        self.n_components = n_components
        self.n_clusters = n_clusters
        self.max_clusters = max_clusters
        self.min_points = min_points
        self.distance = distance
        self.n_jobs = n_jobs
        self.random_state = random_state
        self.progress = progress
        self.dissimilarity = dissimilarity

    def _check_params(self) -> None:
        """Raises ``InvalidParameterError`` naming the first parameter that is not as
        ``_PARAMETERS`` says (before any work)."""
        for name, value in self.get_params(deep=False).items():
            allowed = self._PARAMETERS[name]
            if not any(test(value) for _, test in allowed):
                words = [what for what, _ in allowed]
                expected = words[0] if len(words) == 1 else \
                    f"{', '.join(words[:-1])} or {words[-1]}"
                raise InvalidParameterError(f"The {name!r} parameter of {type(self).__name__} "
                                            f"must be {expected}. Got {value!r} instead.")

    def _seed(self) -> int:
        """The integer seed of this fit: an int ``random_state`` as is (so that a seed keeps
        giving the same dictionary), else one draw from ``check_random_state``."""
        if isinstance(self.random_state, Integral):
            return int(self.random_state)
        return int(check_random_state(self.random_state).randint(np.iinfo(np.int32).max))

    def _descriptor_matrix(self, cands, show, timings) -> np.ndarray:
        """The descriptor distance matrix of the candidates (``features``); sets
        ``descriptors_`` and ``timings["descriptors"]``."""
        t0 = time.perf_counter()
        n_blocks = block_count([c.points for c in cands])
        with progress(n_blocks, f"learn: descriptors ({len(cands)} parts)", enabled=show) as bar:
            desc = part_descriptors([c.points for c in cands], [c.normals for c in cands],
                                    progress=lambda done, total: bar.update())
        timings["descriptors"] = time.perf_counter() - t0
        self.descriptors_ = desc
        return descriptor_distance_matrix(desc)

    def fit(self, demos: Demonstrations | str | Path, y=None) -> "PartDictionaryLearner":
        """Learns the dictionary; returns ``self`` (the result is ``self.dictionary_``).

        ``y`` is ignored (scikit-learn's signature for unsupervised estimators).
        """
        self._check_params()
        if not isinstance(demos, Demonstrations):
            demos = load_demos(demos)
        rois = self.rois if isinstance(self.rois, ROIConfig) else load_roi_config(self.rois)
        seed = self._seed()
        timings = {}

        show = bool(self.progress)
        t0 = time.perf_counter()
        with progress(len(demos.objects) + len(demos), "learn: candidates", enabled=show) as bar:
            cands, whole = extract_candidates(demos, rois, self.spacing, seed, self.min_points,
                                              progress=bar.update)
        timings["candidates"] = time.perf_counter() - t0
        log.info("%d part candidates from %d grasps on %d objects", len(cands), len(demos),
                 len(demos.objects))
        if len(cands) < 2:
            raise ValueError(f"only {len(cands)} part candidate(s): clustering needs at least 2")
        if self.n_clusters != "auto" and not self.n_clusters <= len(cands):
            # Before the distance matrix, the long stage: fail in seconds, not minutes.
            raise ValueError(f"n_clusters={self.n_clusters} but there are only {len(cands)} "
                             "part candidates")

        t0 = time.perf_counter()
        # The coverage rule of auto_n_clusters reads D / (n_i + n_j) as a mean cost per
        # point; descriptor distances are per part already: sizes of 1/2 make it read D.
        sizes = [len(c) for c in cands]
        if self.dissimilarity == "fpfh":
            D, sizes = self._descriptor_matrix(cands, show, timings), [0.5] * len(cands)
        else:
            n_blocks = -(-len(cands) // 64)
            with progress(n_blocks, f"learn: distance matrix ({len(cands)} parts)",
                          enabled=show) as bar:
                D = distance_matrix([c.points for c in cands], self.T, method=self.distance,
                                    n_jobs=self.n_jobs, block_size=64,
                                    progress=lambda done, total, s: bar.update())
        timings["distance_matrix"] = time.perf_counter() - t0

        t0 = time.perf_counter()
        with progress(4, "learn: clustering", enabled=show) as bar:
            sigma = default_sigma(D) if self.sigma == "auto" else float(self.sigma)
            K = gram_matrix(D, sigma)
            if self.n_clusters == "auto":
                k, window = auto_n_clusters(K, D, sizes)
                if self.max_clusters:
                    k = min(k, self.max_clusters)
                log.info("clusters: %d (largest eigengap among %d..%d)", k, *window)
            else:
                k = int(self.n_clusters)
            if not 1 <= k <= len(cands):
                raise ValueError(f"n_clusters={k} but there are {len(cands)} candidates")
            bar.update(note=f"{k} clusters")
            d = (max(default_n_components(K, variance=0.95), k) if self.n_components == "auto"
                 else int(self.n_components))
            X, _ = kernel_pca(K, d, random_state=seed)
            W = low_rank_affinity(K, X)
            bar.update(note=f"kernel PCA d = {d}")
            labels = normalized_cuts(W, k, random_state=seed)
            if labels.max() + 1 < k:
                log.warning("normalized cuts returned %d non-empty clusters of the %d asked for",
                            labels.max() + 1, k)
                k = int(labels.max() + 1)
            bar.update(note="normalized cuts")
            labels, med = _order_by_support(D, labels, cands)
            bar.update()
        timings["clustering"] = time.perf_counter() - t0

        grasps = []
        for gi, g in enumerate(demos.grasps):
            width = g.width if g.width is not None else rois[g.grasp_type].default_width
            grasps.append(DemoGrasp(g.object, g.grasp_type, width, g.X_OG, whole[gi].points,
                                    whole[gi].normals))
        protos = []
        for i, m in enumerate(med):
            members = np.flatnonzero(labels == i)
            c = cands[m]
            protos.append(Prototype(i, c.points, c.normals, c.grasp_type, c.width, c.roi,
                                    len(members),
                                    len({cands[j].object for j in members}), c.object,
                                    c.grasp_index, int(m)))
        params = {"spacing": self.spacing, "T": self.T, "sigma": sigma, "n_components": X.shape[1],
                  "n_clusters": k, "min_points": self.min_points, "random_state": seed,
                  "distance": self.distance,
                  # The file's name and content hash, not its path: the same demonstrations
                  # give the same bytes wherever they are.
                  "demos": Path(demos.source).name if demos.source else None,
                  "demos_sha256": _sha256(demos.source) if demos.source else None}
        if self.dissimilarity != "paper":
            # Only then: a default dictionary's parameters (and file bytes) stay as they were.
            params.update(dissimilarity=self.dissimilarity, descriptor=descriptor_settings())
        self.candidates_ = cands
        self.distance_matrix_ = D
        self.sigma_ = sigma
        self.gram_ = K
        self.n_components_ = X.shape[1]
        self.embedding_ = X
        self.affinity_ = W
        self.n_clusters_ = k
        self.labels_ = labels
        self.medoid_indices_ = med
        self.seed_ = seed
        self.timings_ = timings
        self.dictionary_ = PartDictionary(protos, grasps, cands, labels, X, D, params)
        return self


def _sha256(path) -> str | None:
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError:
        return None


def _order_by_support(D, labels, cands):
    """Renumbers clusters by support (distinct objects, then size); returns labels, medoids."""
    med = medoids(D, labels)
    keys = []
    for c in range(labels.max() + 1):
        members = np.flatnonzero(labels == c)
        keys.append((-len({cands[j].object for j in members}), -len(members), members[0]))
    order = sorted(range(len(keys)), key=lambda c: keys[c])
    new = np.empty(len(order), dtype=int)
    new[order] = np.arange(len(order))
    return new[labels], med[order]
