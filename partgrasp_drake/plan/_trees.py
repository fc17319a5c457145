"""Boosted decision trees as plain arrays: exported from a fitted scikit-learn
``HistGradientBoostingClassifier`` and evaluated with numpy, so that a ranker file holds no
pickle and loading it needs no scikit-learn model object.

The arrays (one row per node of every tree, trees concatenated): ``feature`` (int, -1 at a
leaf), ``threshold`` (go left when ``x[feature] <= threshold``), ``missing_left`` (where a
NaN goes), ``left`` and ``right`` (absolute node indices), ``value`` (a leaf's raw score),
``roots`` (each tree's first node) and the ``baseline`` raw score. ``raw_score`` is
scikit-learn's ``decision_function`` of the same model (``tests/test_ranker.py`` checks it
against the fitted estimator to 1e-9).
"""

from __future__ import annotations

import numpy as np

TREE_ARRAYS = ("feature", "threshold", "missing_left", "left", "right", "value", "roots")


def export_trees(model) -> dict:
    """The arrays of a fitted binary ``HistGradientBoostingClassifier`` (numeric features)."""
    trees = [p[0] for p in model._predictors]
    feature, threshold, missing, left, right, value, roots = [], [], [], [], [], [], []
    offset = 0
    for tree in trees:
        n = tree.nodes
        if np.any(n["is_categorical"]):
            raise ValueError("export_trees: categorical splits are not supported")
        leaf = n["is_leaf"].astype(bool)
        roots.append(offset)
        feature.append(np.where(leaf, -1, n["feature_idx"]).astype(np.int64))
        threshold.append(n["num_threshold"].astype(float))
        missing.append(n["missing_go_to_left"].astype(bool))
        left.append(np.where(leaf, 0, n["left"].astype(np.int64) + offset))
        right.append(np.where(leaf, 0, n["right"].astype(np.int64) + offset))
        value.append(n["value"].astype(float))
        offset += len(n)
    out = {k: np.concatenate(v) for k, v in zip(TREE_ARRAYS[:-1], (
        feature, threshold, missing, left, right, value))}
    out["roots"] = np.asarray(roots, np.int64)
    out["baseline"] = float(np.ravel(model._baseline_prediction)[0])
    return out


def check_trees(trees: dict, n_features: int) -> str | None:
    """What is wrong with tree arrays (a message naming the array), or None."""
    n = len(trees["feature"])
    for k in TREE_ARRAYS[:-1]:
        if trees[k].shape != (n,):
            return f"{k}: expected {n} values, got shape {trees[k].shape}"
    inner = trees["feature"] >= 0
    if np.any(trees["feature"] >= n_features):
        return f"feature: expected indices below {n_features}"
    for k in ("left", "right"):
        idx = trees[k][inner]
        if np.any(idx <= np.flatnonzero(inner)) or np.any(idx >= n):
            return f"{k}: expected children after their node, within the {n} nodes"
    r = trees["roots"]
    if r.ndim != 1 or len(r) == 0 or np.any(r < 0) or np.any(r >= n):
        return "roots: expected tree starts within the nodes"
    if not (np.all(np.isfinite(trees["value"])) and np.isfinite(trees["baseline"])):
        return "value: expected finite leaf scores"
    return None


def raw_score(trees: dict, X: np.ndarray) -> np.ndarray:
    """The summed raw score of every tree for each row of ``X`` (N, F), NaN = missing."""
    X = np.asarray(X, float)
    n = len(X)
    node = np.repeat(trees["roots"][:, None], n, axis=1)  # (trees, rows)
    rows = np.broadcast_to(np.arange(n), node.shape)
    feature, thr, miss = trees["feature"], trees["threshold"], trees["missing_left"]
    while True:
        f = feature[node]
        inner = f >= 0
        if not inner.any():
            break
        x = X[rows[inner], f[inner]]
        nd = node[inner]
        go_left = np.where(np.isnan(x), miss[nd], x <= thr[nd])
        node[inner] = np.where(go_left, trees["left"][nd], trees["right"][nd])
    return trees["baseline"] + trees["value"][node].sum(axis=0)
