"""The part dictionary: learned from demonstrations, saved and loaded as ``.npz``.

``PartDictionaryLearner(...).fit(demos)`` runs the whole learning side of the
paper (Sec. III-IV): cut part candidates, compute their distance matrix,
cluster them, and keep each cluster's medoid as a *prototype* together with
its grasp. The fitted ``dictionary_`` is a ``PartDictionary``, which also keeps
the training experience (demonstrated grasps, all candidates, and each
grasp's whole object cloud in G) so that baselines can be built from the same
data later.

File format (``PartDictionary.save``): one ``.npz`` read with
``allow_pickle=False``, holding numeric arrays plus a ``metadata`` JSON string
with ``format`` = ``"partgrasp_drake.PartDictionary"`` and ``format_version``.
See the README for the list of arrays.
"""

from __future__ import annotations

import json
import logging
import os
import time
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from sklearn.base import BaseEstimator
from sklearn.utils import check_random_state
from sklearn.utils._param_validation import Integral, Interval, Real, StrOptions

from ._version import __version__
from ._io import atomic_path
from .clustering import (default_n_components, default_sigma, eigengap_n_clusters,
                         gram_matrix, kernel_pca, low_rank_affinity, medoids, normalized_cuts)
from .demos import Demonstrations, load_demos
from .dissimilarity import T_DEFAULT, distance_matrix
from .errors import DictionaryFileError
from .objects import DEFAULT_SPACING
from .parts import (DEFAULT_MIN_POINTS, ROI, PartCandidate, ROIConfig, extract_candidates,
                    load_roi_config)

log = logging.getLogger(__name__)

FORMAT = "partgrasp_drake.PartDictionary"
FORMAT_VERSION = 1


@dataclass(frozen=True)
class DemoGrasp:
    """A demonstrated grasp as kept in the training experience."""

    object: str
    grasp_type: str
    width: float
    X_OG: np.ndarray
    whole_object: np.ndarray          # (n, 3): the object's whole surface cloud, in G
    whole_object_normals: np.ndarray  # (n, 3)


@dataclass(frozen=True)
class Prototype:
    """A cluster's central part, with the grasp it predicts.

    ``points`` are in the gripper frame G; executing the prototype's grasp on a
    matched object means putting G where the part was matched, opened to
    ``width``. ``cluster_size`` and ``n_objects`` are its support: how many
    candidates, from how many distinct objects, its cluster holds.
    """

    index: int
    points: np.ndarray
    normals: np.ndarray
    grasp_type: str
    width: float
    roi: ROI
    cluster_size: int
    n_objects: int
    source_object: str
    source_grasp: int
    candidate_index: int

    def __len__(self) -> int:
        return len(self.points)


@dataclass
class PartDictionary:
    """Prototypes (the dictionary proper) plus the experience they were learned from."""

    prototypes: list[Prototype]
    grasps: list[DemoGrasp]
    candidates: list[PartCandidate]
    labels: np.ndarray            # cluster (= prototype index) of each candidate
    embedding: np.ndarray         # (n_candidates, d) kernel-PCA coordinates
    distance_matrix: np.ndarray   # (n_candidates, n_candidates)
    params: dict = field(default_factory=dict)

    def __len__(self) -> int:
        return len(self.prototypes)

    def __iter__(self):
        return iter(self.prototypes)

    def __getitem__(self, i) -> Prototype:
        return self.prototypes[i]

    # -- reporting ---------------------------------------------------------------------------
    def summary_table(self) -> str:
        rows = [("id", "type", "width", "ROI", "source", "points", "members", "objects")]
        for p in self.prototypes:
            rows.append((str(p.index), p.grasp_type, f"{p.width:.3f}", p.roi.name,
                         f"{p.source_object}#{p.source_grasp + 1}", str(len(p)),
                         str(p.cluster_size), str(p.n_objects)))
        widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
        lines = ["  ".join(c.ljust(w) for c, w in zip(r, widths)).rstrip() for r in rows]
        lines.insert(1, "  ".join("-" * w for w in widths))
        return "\n".join(lines)

    # -- persistence -------------------------------------------------------------------------
    def save(self, path: str | Path) -> Path:
        """Writes the dictionary atomically to ``path`` (``.npz``)."""
        path = Path(path)
        if path.suffix != ".npz":
            raise DictionaryFileError(f"{path}: a dictionary file must end in .npz")
        meta = {
            "format": FORMAT,
            "format_version": FORMAT_VERSION,
            "written_by": f"partgrasp_drake {__version__}",
            "params": self.params,
            "prototypes": [{"candidate_index": p.candidate_index, "cluster_size": p.cluster_size,
                            "n_objects": p.n_objects} for p in self.prototypes],
            "grasps": [{"object": g.object, "grasp_type": g.grasp_type, "width": g.width,
                        "X_OG": g.X_OG.tolist()} for g in self.grasps],
            "candidates": [{"grasp_index": c.grasp_index, "roi": _roi_to_json(c.roi)}
                           for c in self.candidates],
        }
        cand_pts, cand_off = _pack([c.points for c in self.candidates])
        cand_nrm, _ = _pack([c.normals for c in self.candidates])
        whole_pts, whole_off = _pack([g.whole_object for g in self.grasps])
        whole_nrm, _ = _pack([g.whole_object_normals for g in self.grasps])
        arrays = {
            "metadata": np.array(json.dumps(meta)),
            "candidate_points": cand_pts, "candidate_normals": cand_nrm,
            "candidate_offsets": cand_off,
            "whole_object_points": whole_pts, "whole_object_normals": whole_nrm,
            "whole_object_offsets": whole_off,
            "labels": np.asarray(self.labels, dtype=np.int64),
            "embedding": np.asarray(self.embedding, dtype=float),
            "distance_matrix": np.asarray(self.distance_matrix, dtype=float),
        }
        with atomic_path(path, suffix=".npz") as tmp:
            with open(tmp, "wb") as f:
                np.savez_compressed(f, **arrays)
        return path

    @classmethod
    def load(cls, path: str | Path) -> "PartDictionary":
        """Reads a dictionary written by ``save``; a clear error for anything else."""
        path = Path(path)
        if not path.is_file():
            raise DictionaryFileError(f"{path}: dictionary file not found")
        try:
            with np.load(path, allow_pickle=False) as z:
                arrays = {k: z[k] for k in z.files}
        except (zipfile.BadZipFile, OSError, ValueError, EOFError) as e:
            raise DictionaryFileError(f"{path}: not a readable .npz dictionary ({e})") from None
        return _from_arrays(path, arrays)


def _roi_to_json(roi: ROI) -> dict:
    return {"name": roi.name, "center": list(roi.center), "half_extents": list(roi.half_extents)}


def _pack(clouds):
    offsets = np.cumsum([0] + [len(c) for c in clouds]).astype(np.int64)
    pts = np.vstack(clouds) if clouds else np.zeros((0, 3))
    return np.asarray(pts, dtype=float), offsets


def _unpack(path, pts, off, what):
    if pts.ndim != 2 or pts.shape[1] != 3 or not np.all(np.isfinite(pts)):
        raise DictionaryFileError(f"{path}: {what}_points must be a finite (n, 3) array")
    if off.ndim != 1 or len(off) < 1 or off[0] != 0 or off[-1] != len(pts) or np.any(np.diff(off) < 0):
        raise DictionaryFileError(f"{path}: {what}_offsets do not partition {what}_points")
    return [pts[a:b] for a, b in zip(off[:-1], off[1:])]


def _candidate(c, points, normals, grasps) -> PartCandidate:
    # The file keeps only the grasp index; the rest comes from that grasp.
    g = grasps[int(c["grasp_index"])]
    roi = ROI(c["roi"]["name"], tuple(c["roi"]["center"]), tuple(c["roi"]["half_extents"]))
    return PartCandidate(points, normals, int(c["grasp_index"]), g.object, g.grasp_type, roi,
                         g.width, g.X_OG)


def _from_arrays(path, a) -> PartDictionary:
    need = ["metadata", "candidate_points", "candidate_normals", "candidate_offsets",
            "whole_object_points", "whole_object_normals",
            "whole_object_offsets", "labels", "embedding", "distance_matrix"]
    missing = [k for k in need if k not in a]
    if "metadata" in missing:
        raise DictionaryFileError(f"{path}: not a partgrasp_drake dictionary (no metadata)")
    try:
        meta = json.loads(str(a["metadata"]))
    except (json.JSONDecodeError, TypeError) as e:
        raise DictionaryFileError(f"{path}: metadata is not valid JSON ({e})") from None
    if not isinstance(meta, dict) or meta.get("format") != FORMAT:
        raise DictionaryFileError(f"{path}: not a partgrasp_drake dictionary "
                                  f"(format {meta.get('format') if isinstance(meta, dict) else None!r})")
    if meta.get("format_version") != FORMAT_VERSION:
        raise DictionaryFileError(
            f"{path}: dictionary format version {meta.get('format_version')!r}; this "
            f"partgrasp_drake ({__version__}) reads version {FORMAT_VERSION}: re-learn it with "
            "`partgrasp learn`")
    if missing:
        raise DictionaryFileError(f"{path}: missing array(s) {missing}")
    try:
        cand_clouds = _unpack(path, a["candidate_points"], a["candidate_offsets"], "candidate")
        if a["candidate_normals"].shape != a["candidate_points"].shape:
            raise ValueError("candidate_normals do not match candidate_points")
        cand_normals = _unpack(path, a["candidate_normals"], a["candidate_offsets"], "candidate")
        whole = _unpack(path, a["whole_object_points"], a["whole_object_offsets"], "whole_object")
        if a["whole_object_normals"].shape != a["whole_object_points"].shape:
            raise ValueError("whole_object_normals do not match whole_object_points")
        whole_n = _unpack(path, a["whole_object_normals"], a["whole_object_offsets"],
                          "whole_object")
        grasps = [DemoGrasp(g["object"], g["grasp_type"], float(g["width"]),
                            np.asarray(g["X_OG"], dtype=float), w, wn)
                  for g, w, wn in zip(meta["grasps"], whole, whole_n, strict=True)]
        candidates = [_candidate(c, p, n, grasps)
                      for c, p, n in zip(meta["candidates"], cand_clouds, cand_normals,
                                         strict=True)]
        labels = np.asarray(a["labels"], dtype=int)
        if labels.shape != (len(candidates),):
            raise ValueError("labels do not match the candidates")
        protos = []
        for i, p in enumerate(meta["prototypes"]):
            c = candidates[int(p["candidate_index"])]
            g = grasps[c.grasp_index]
            protos.append(Prototype(i, c.points, c.normals, g.grasp_type, g.width, c.roi,
                                    int(p["cluster_size"]), int(p["n_objects"]), g.object,
                                    c.grasp_index, int(p["candidate_index"])))
        D = np.asarray(a["distance_matrix"], float)
        if D.shape != (len(candidates),) * 2:
            raise ValueError("distance_matrix does not match the candidates")
    except (KeyError, TypeError, ValueError, IndexError) as e:
        raise DictionaryFileError(f"{path}: inconsistent dictionary contents ({e})") from None
    return PartDictionary(protos, grasps, candidates, labels, np.asarray(a["embedding"], float),
                          D, meta.get("params", {}))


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
        normalized Gram matrix, between 2 and ``max_clusters``.
    max_clusters : int or None
        Upper bound for ``auto`` (default: half the number of candidates).
    min_points : int
        Candidates with fewer surface points are dropped (with a warning).
    distance : "auto", "exact" or "fast"
        Distance-matrix implementation (see ``dissimilarity``).
    n_jobs : int or None
        joblib workers for the distance matrix (None: the active joblib config).
    random_state : int, RandomState or None
        Seed for surface sampling and clustering: same inputs, same int seed,
        same dictionary. A ``RandomState`` or ``None`` draws the seed (it is
        recorded in ``seed_`` and the dictionary's ``params``).

    Fitted attributes (after ``fit``): ``candidates_``, ``distance_matrix_``,
    ``sigma_``, ``gram_``, ``n_components_``, ``embedding_``, ``affinity_``,
    ``n_clusters_``, ``labels_``, ``medoid_indices_``, ``dictionary_``,
    ``seed_``, ``timings_`` (seconds per stage).
    """

    _parameter_constraints: dict = {
        "rois": [None, str, os.PathLike, ROIConfig],
        "spacing": [Interval(Real, 0, None, closed="neither")],
        "T": [Interval(Real, 0, None, closed="neither")],
        "sigma": [StrOptions({"auto"}), Interval(Real, 0, None, closed="neither")],
        "n_components": [StrOptions({"auto"}), Interval(Integral, 1, None, closed="left")],
        "n_clusters": [StrOptions({"auto"}), Interval(Integral, 1, None, closed="left")],
        "max_clusters": [None, Interval(Integral, 2, None, closed="left")],
        "min_points": [Interval(Integral, 1, None, closed="left")],
        "distance": [StrOptions({"auto", "exact", "fast"})],
        "n_jobs": [None, Integral],
        # Seeds feed numpy's default_rng too, which takes no negative ints.
        "random_state": [None, Interval(Integral, 0, 2 ** 32 - 1, closed="both"),
                         np.random.RandomState],
    }

    def __init__(self, rois=None, spacing: float = DEFAULT_SPACING, T: float = T_DEFAULT,
                 sigma="auto", n_components="auto", n_clusters="auto",
                 max_clusters: int | None = None, min_points: int = DEFAULT_MIN_POINTS,
                 distance: str = "auto", n_jobs: int | None = None, random_state=0):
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

    def _seed(self) -> int:
        """The integer seed of this fit: an int ``random_state`` as is (so that a seed keeps
        giving the same dictionary), else one draw from ``check_random_state``."""
        if isinstance(self.random_state, Integral):
            return int(self.random_state)
        return int(check_random_state(self.random_state).randint(np.iinfo(np.int32).max))

    def fit(self, demos: Demonstrations | str | Path, y=None) -> "PartDictionaryLearner":
        """Learns the dictionary; returns ``self`` (the result is ``self.dictionary_``).

        ``y`` is ignored (scikit-learn's signature for unsupervised estimators).
        """
        self._validate_params()
        if not isinstance(demos, Demonstrations):
            demos = load_demos(demos)
        rois = self.rois if isinstance(self.rois, ROIConfig) else load_roi_config(self.rois)
        seed = self._seed()
        timings = {}

        t0 = time.perf_counter()
        cands, whole = extract_candidates(demos, rois, self.spacing, seed, self.min_points)
        timings["candidates"] = time.perf_counter() - t0
        log.info("%d part candidates from %d grasps on %d objects", len(cands), len(demos),
                 len(demos.objects))
        if len(cands) < 2:
            raise ValueError(f"only {len(cands)} part candidate(s): clustering needs at least 2")

        t0 = time.perf_counter()
        D = distance_matrix([c.points for c in cands], self.T, method=self.distance,
                            n_jobs=self.n_jobs)
        timings["distance_matrix"] = time.perf_counter() - t0

        t0 = time.perf_counter()
        sigma = default_sigma(D) if self.sigma == "auto" else float(self.sigma)
        K = gram_matrix(D, sigma)
        max_k = self.max_clusters or max(2, len(cands) // 2)
        k = eigengap_n_clusters(K, max_k) if self.n_clusters == "auto" else int(self.n_clusters)
        if not 1 <= k <= len(cands):
            raise ValueError(f"n_clusters={k} but there are {len(cands)} candidates")
        d = (max(default_n_components(K, variance=0.95), k) if self.n_components == "auto"
             else int(self.n_components))
        X, _ = kernel_pca(K, d, random_state=seed)
        W = low_rank_affinity(K, X)
        labels = normalized_cuts(W, k, random_state=seed)
        if labels.max() + 1 < k:
            log.warning("normalized cuts returned %d non-empty clusters of the %d asked for",
                        labels.max() + 1, k)
            k = int(labels.max() + 1)
        labels, med = _order_by_support(D, labels, cands)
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
                  "demos": str(demos.source) if demos.source else None}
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
