"""A grasp-success model: ``GraspRanker`` predicts, from a candidate's features
(``grasp_features``), the probability that the grasp lifts and holds the object.

Two kinds (scikit-learn's estimator conventions: ``fit``, ``predict_proba``, fitted
attributes ending in ``_``):

- ``"boosting"`` (the default): gradient-boosted trees (scikit-learn's
  ``HistGradientBoostingClassifier``, log loss), which read interactions the rules wrote
  by hand (an opening that is fine on a small body and not on a wide one) and take a
  missing feature (``fit_cost`` of the geometric generators, ``contact_angle_deg`` when
  too few points face the pads) as its own branch. Chosen over the logistic regression on
  grouped cross-validation (ROC AUC 0.91 against 0.88 on the first 2 324 rows) and on
  the validation objects (``docs/results.md``).
- ``"logistic"``: a logistic regression on standardized features; a missing feature is
  filled with its training median and gets an indicator column.

A fitted ranker is saved as arrays in an ``.npz`` (no pickle; ``RANKER_FORMAT``, see
``docs/formats.md#ranker``): the feature names, the kind, its arrays (the trees as node
tables, ``_trees``; or the fill values, standardization and coefficients) and metadata.
``GraspRanker.default()`` is the one shipped in ``partgrasp_drake/data/`` (``make
ranker`` rebuilds it from ``out/experience/``).

The rank stage that uses it is ``ranked_stages.PredictedRank`` (``rank:predicted``).
"""

from __future__ import annotations

import json
from functools import lru_cache
from pathlib import Path

import numpy as np
from sklearn.base import BaseEstimator, ClassifierMixin

from ..errors import ConfigError
from . import _trees
from .grasp_features import FEATURE_NAMES

#: 2: the kind and boosted trees; 1 (logistic only) still loads.
RANKER_FORMAT = 2
KINDS = ("boosting", "logistic")
#: The shipped default ranker.
DEFAULT_RANKER = Path(__file__).resolve().parents[1] / "data" / "default_ranker.npz"
_LOGISTIC = ("fill", "missing", "mean", "scale", "coef", "intercept")


def feature_matrix(rows, names=FEATURE_NAMES) -> np.ndarray:
    """(N, F) float array of ``rows`` (mappings with the ``names``, or an array as is)."""
    if isinstance(rows, np.ndarray):
        return np.asarray(rows, float)
    return np.array([[float(r.get(n, np.nan)) for n in names] for r in rows], float)


class GraspRanker(BaseEstimator, ClassifierMixin):
    """Probability that a grasp holds, from its features (see the module doc).

    ``kind``: ``"boosting"`` or ``"logistic"``. Boosting: ``learning_rate``, ``max_iter``
    (trees), ``max_leaf_nodes``, ``min_samples_leaf``, ``l2_regularization``; logistic:
    ``C`` (inverse L2 strength). ``random_state``: the solver's seed (fits are
    deterministic by it). Fitted: ``feature_names_``, ``classes_`` and, boosting,
    ``trees_`` (``_trees`` arrays); logistic, ``fill_``, ``missing_`` (columns with an
    indicator), ``mean_``, ``scale_``, ``coef_``, ``intercept_``.
    """

    def __init__(self, kind: str = "boosting", *, C: float = 1.0, learning_rate: float = 0.05,
                 max_iter: int = 200, max_leaf_nodes: int = 15, min_samples_leaf: int = 20,
                 l2_regularization: float = 1.0, random_state: int | None = 0):
        self.kind = kind
        self.C = C
        self.learning_rate = learning_rate
        self.max_iter = max_iter
        self.max_leaf_nodes = max_leaf_nodes
        self.min_samples_leaf = min_samples_leaf
        self.l2_regularization = l2_regularization
        self.random_state = random_state

    def _design(self, X):
        X = np.asarray(X, float)
        nan = np.isnan(X)
        X = np.where(nan, self.fill_, X)
        Z = (X - self.mean_) / self.scale_
        return np.hstack([Z, nan[:, self.missing_].astype(float)])

    def fit(self, X, y, feature_names=FEATURE_NAMES):
        if self.kind not in KINDS:
            raise ValueError(f"GraspRanker.kind: expected one of {list(KINDS)}, got "
                             f"{self.kind!r}")
        X = feature_matrix(X, feature_names)
        y = np.asarray(y, bool)
        if len(X) != len(y) or len(X) < 2 or y.all() or not y.any():
            raise ValueError("GraspRanker.fit: expected rows with both outcomes, one label "
                             f"each (got {len(X)} rows, {int(y.sum())} successes)")
        self.feature_names_ = tuple(feature_names)
        self.classes_ = np.array([False, True])
        if self.kind == "boosting":
            return self._fit_boosting(X, y)
        return self._fit_logistic(X, y)

    def _fit_boosting(self, X, y):
        from sklearn.ensemble import HistGradientBoostingClassifier

        model = HistGradientBoostingClassifier(
            learning_rate=self.learning_rate, max_iter=self.max_iter,
            max_leaf_nodes=self.max_leaf_nodes, min_samples_leaf=self.min_samples_leaf,
            l2_regularization=self.l2_regularization, early_stopping=False,
            random_state=self.random_state)
        model.fit(X, y)
        self.trees_ = _trees.export_trees(model)
        return self

    def _fit_logistic(self, X, y):
        from sklearn.linear_model import LogisticRegression

        nan = np.isnan(X)
        self.fill_ = np.array([np.nanmedian(c) if (~np.isnan(c)).any() else 0.0
                               for c in X.T])
        self.missing_ = nan.any(axis=0)
        filled = np.where(nan, self.fill_, X)
        self.mean_ = filled.mean(axis=0)
        self.scale_ = np.where(filled.std(axis=0) > 1e-12, filled.std(axis=0), 1.0)
        model = LogisticRegression(C=self.C, max_iter=2000, random_state=self.random_state)
        model.fit(self._design(X), y)
        self.coef_, self.intercept_ = model.coef_[0].copy(), float(model.intercept_[0])
        return self

    def decision_function(self, X) -> np.ndarray:
        X = feature_matrix(X, self.feature_names_)
        if self.kind == "boosting":
            return _trees.raw_score(self.trees_, X)
        return self._design(X) @ self.coef_ + self.intercept_

    def predict_proba(self, X) -> np.ndarray:
        p = 1.0 / (1.0 + np.exp(-self.decision_function(X)))
        return np.column_stack([1 - p, p])

    def predict(self, X) -> np.ndarray:
        return self.predict_proba(X)[:, 1] >= 0.5

    @classmethod
    def default(cls) -> "GraspRanker":
        """The ranker shipped with the package (``DEFAULT_RANKER``), loaded once."""
        return _load_default(str(DEFAULT_RANKER))

    # -- files -----------------------------------------------------------------------------
    def save(self, path, metadata: dict | None = None) -> Path:
        """Writes the fitted ranker to ``path`` (``.npz``, atomically) and returns it."""
        import os

        path = Path(path)
        tmp = path.with_name(f".{path.name}.tmp.npz")
        arrays = {"format_version": RANKER_FORMAT, "kind": np.array(self.kind),
                  "feature_names": np.array(self.feature_names_),
                  "metadata": np.array(json.dumps(metadata or {}, sort_keys=True)),
                  "params": np.array(json.dumps(self.get_params(), sort_keys=True))}
        if self.kind == "boosting":
            arrays.update({f"tree_{k}": v for k, v in self.trees_.items()})
        else:
            arrays.update(fill=self.fill_, missing=self.missing_, mean=self.mean_,
                          scale=self.scale_, coef=self.coef_,
                          intercept=np.array(self.intercept_))
        np.savez(tmp, **arrays)
        os.replace(tmp, path)
        return path

    @classmethod
    def load(cls, path) -> "GraspRanker":
        """A ranker saved by ``save``, or a ``ConfigError`` naming the file and field."""
        path = Path(path)
        try:
            with np.load(path, allow_pickle=False) as f:
                data = {k: f[k] for k in f.files}
        except (OSError, ValueError) as e:
            raise ConfigError(f"{path}: not a ranker file ({e})") from None
        for k in ("format_version", "feature_names"):
            if k not in data:
                raise ConfigError(f"{path}: {k}: missing (not a ranker file)")
        version = int(data["format_version"])
        if version not in (1, RANKER_FORMAT):
            raise ConfigError(f"{path}: format_version: expected {RANKER_FORMAT} (or 1), got "
                              f"{version}")
        kind = str(data["kind"]) if version > 1 and "kind" in data else "logistic"
        if kind not in KINDS:
            raise ConfigError(f"{path}: kind: expected one of {list(KINDS)}, got {kind!r}")
        r = cls(kind)
        try:
            r.set_params(**json.loads(str(data["params"])))
        except (KeyError, ValueError, TypeError):
            r.C = float(data.get("C", 1.0))
        r.kind = kind
        r.feature_names_ = tuple(str(n) for n in data["feature_names"])
        r.classes_ = np.array([False, True])
        problem = (_load_trees if kind == "boosting" else _load_logistic)(r, data)
        if problem:
            raise ConfigError(f"{path}: {problem}")
        return r


def _load_trees(r: GraspRanker, data: dict) -> str | None:
    keys = [f"tree_{k}" for k in _trees.TREE_ARRAYS] + ["tree_baseline"]
    for k in keys:
        if k not in data:
            return f"{k}: missing (not a boosted ranker)"
    t = {k[len("tree_"):]: data[k] for k in keys}
    t = {"feature": t["feature"].astype(np.int64), "threshold": t["threshold"].astype(float),
         "missing_left": t["missing_left"].astype(bool), "left": t["left"].astype(np.int64),
         "right": t["right"].astype(np.int64), "value": t["value"].astype(float),
         "roots": t["roots"].astype(np.int64), "baseline": float(t["baseline"])}
    problem = _trees.check_trees(t, len(r.feature_names_))
    r.trees_ = t
    return f"tree_{problem}" if problem else None


def _load_logistic(r: GraspRanker, data: dict) -> str | None:
    for k in _LOGISTIC:
        if k not in data:
            return f"{k}: missing (not a ranker file)"
    F = len(r.feature_names_)
    for k in ("fill", "missing", "mean", "scale"):
        if data[k].shape != (F,):
            return f"{k}: expected {F} values, got {data[k].shape}"
    r.fill_, r.missing_ = data["fill"].astype(float), data["missing"].astype(bool)
    r.mean_, r.scale_ = data["mean"].astype(float), data["scale"].astype(float)
    r.coef_, r.intercept_ = data["coef"].astype(float), float(data["intercept"])
    if r.coef_.shape != (F + int(r.missing_.sum()),) or not np.all(np.isfinite(r.coef_)):
        return f"coef: expected {F + int(r.missing_.sum())} finite values, got {r.coef_.shape}"
    return None


@lru_cache(maxsize=2)
def _load_default(path: str) -> GraspRanker:
    if not Path(path).is_file():
        raise ConfigError(f"{path}: the default ranker is missing from this installation "
                          "(rebuild it with `make ranker`)")
    return GraspRanker.load(path)


def load_ranker(spec) -> GraspRanker:
    """``PlannerConfig.ranker``'s model: ``"default"`` (the shipped one), a file path, or a
    ``GraspRanker`` as is."""
    if isinstance(spec, GraspRanker):
        return spec
    return GraspRanker.default() if spec == "default" else GraspRanker.load(spec)


def ranker_report(ranker: GraspRanker, X, y) -> dict:
    """How well ``ranker`` predicts outcomes ``y``: rows, success rate, log loss, Brier
    score, ROC AUC (None with a single outcome)."""
    from sklearn.metrics import brier_score_loss, log_loss, roc_auc_score

    p = ranker.predict_proba(X)[:, 1]
    both = bool(y.any() and not y.all())
    return {"rows": int(len(y)), "success_rate": float(y.mean()) if len(y) else None,
            "log_loss": float(log_loss(y, p, labels=[False, True])) if len(y) else None,
            "brier": float(brier_score_loss(y, p)) if len(y) else None,
            "auc": float(roc_auc_score(y, p)) if both else None}
