"""A grasp-success model: ``GraspRanker`` predicts, from a candidate's features
(``grasp_features``), the probability that the grasp lifts and holds the object.

It is a logistic regression on standardized features (scikit-learn's estimator
conventions: ``fit``, ``predict_proba``, fitted attributes ending in ``_``). A feature the
planner cannot always compute (``fit_cost`` for the geometric generators,
``contact_angle_deg`` when too few points face the pads) is filled with its training median
and gets a ``missing`` indicator column. A fitted ranker is saved as arrays in an ``.npz``
(no pickle; ``RANKER_FORMAT``): the feature names, the fill values, the standardization,
the coefficients.

The rank stage that uses it is ``PredictedRank`` (``predict:<file>`` in the stage list).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from sklearn.base import BaseEstimator, ClassifierMixin

from ..errors import ConfigError
from .grasp_features import FEATURE_NAMES, grasp_features
from .state import Stage

RANKER_FORMAT = 1


def feature_matrix(rows, names=FEATURE_NAMES) -> np.ndarray:
    """(N, F) float array of ``rows`` (mappings with the ``names``, or an array as is)."""
    if isinstance(rows, np.ndarray):
        return np.asarray(rows, float)
    return np.array([[float(r.get(n, np.nan)) for n in names] for r in rows], float)


class GraspRanker(BaseEstimator, ClassifierMixin):
    """Probability that a grasp holds, from its features (see the module doc).

    ``C``: inverse L2 regularization strength; ``random_state``: the solver's seed.
    Fitted: ``feature_names_``, ``fill_``, ``missing_`` (columns with an indicator),
    ``mean_``, ``scale_``, ``coef_``, ``intercept_``, ``classes_``.
    """

    def __init__(self, C: float = 1.0, random_state: int | None = 0):
        self.C = C
        self.random_state = random_state

    def _design(self, X):
        X = np.asarray(X, float)
        nan = np.isnan(X)
        X = np.where(nan, self.fill_, X)
        Z = (X - self.mean_) / self.scale_
        return np.hstack([Z, nan[:, self.missing_].astype(float)])

    def fit(self, X, y, feature_names=FEATURE_NAMES):
        from sklearn.linear_model import LogisticRegression

        X = feature_matrix(X, feature_names)
        y = np.asarray(y, bool)
        if len(X) != len(y) or len(X) < 2 or y.all() or not y.any():
            raise ValueError("GraspRanker.fit: expected rows with both outcomes, one label "
                             f"each (got {len(X)} rows, {int(y.sum())} successes)")
        self.feature_names_ = tuple(feature_names)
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
        self.classes_ = np.array([False, True])
        return self

    def decision_function(self, X) -> np.ndarray:
        return self._design(feature_matrix(X, self.feature_names_)) @ self.coef_ \
            + self.intercept_

    def predict_proba(self, X) -> np.ndarray:
        p = 1.0 / (1.0 + np.exp(-self.decision_function(X)))
        return np.column_stack([1 - p, p])

    def predict(self, X) -> np.ndarray:
        return self.predict_proba(X)[:, 1] >= 0.5

    # -- files -----------------------------------------------------------------------------
    def save(self, path, metadata: dict | None = None) -> Path:
        """Writes the fitted ranker to ``path`` (``.npz``, atomically) and returns it."""
        import os

        path = Path(path)
        tmp = path.with_name(f".{path.name}.tmp.npz")
        np.savez(tmp, format_version=RANKER_FORMAT,
                 feature_names=np.array(self.feature_names_), fill=self.fill_,
                 missing=self.missing_, mean=self.mean_, scale=self.scale_, coef=self.coef_,
                 intercept=np.array(self.intercept_), C=np.array(float(self.C)),
                 metadata=np.array(json.dumps(metadata or {}, sort_keys=True)))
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
        need = ("format_version", "feature_names", "fill", "missing", "mean", "scale", "coef",
                "intercept")
        for k in need:
            if k not in data:
                raise ConfigError(f"{path}: {k}: missing (not a ranker file)")
        if int(data["format_version"]) != RANKER_FORMAT:
            raise ConfigError(f"{path}: format_version: expected {RANKER_FORMAT}, got "
                              f"{int(data['format_version'])}")
        names = tuple(str(n) for n in data["feature_names"])
        F = len(names)
        for k in ("fill", "missing", "mean", "scale"):
            if data[k].shape != (F,):
                raise ConfigError(f"{path}: {k}: expected {F} values, got {data[k].shape}")
        r = cls(C=float(data.get("C", 1.0)))
        r.feature_names_, r.fill_ = names, data["fill"].astype(float)
        r.missing_ = data["missing"].astype(bool)
        r.mean_, r.scale_ = data["mean"].astype(float), data["scale"].astype(float)
        r.coef_, r.intercept_ = data["coef"].astype(float), float(data["intercept"])
        if r.coef_.shape != (F + int(r.missing_.sum()),) or not np.all(np.isfinite(r.coef_)):
            raise ConfigError(f"{path}: coef: expected {F + int(r.missing_.sum())} finite "
                              f"values, got {r.coef_.shape}")
        r.classes_ = np.array([False, True])
        return r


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


class PredictedRank(Stage):
    """The accepted grasps ordered by the ranker's predicted success, most likely first;
    each carries it (``GraspCandidate.predicted_success``)."""

    name = "rank:predicted"

    def __init__(self, ranker: GraspRanker):
        self.ranker = ranker

    def run(self, state):
        from dataclasses import replace

        if not state.accepted:
            return state
        p = self.ranker.predict_proba([grasp_features(state, k) for k in state.accepted])[:, 1]
        ranked = sorted(zip(-p, range(len(p)), state.accepted), key=lambda e: e[:2])
        return state.but(accepted=tuple(replace(k, predicted_success=float(-q))
                                        for q, _, k in ranked))

    def counts(self, before, after):
        return len(before.accepted), len(after.accepted)
