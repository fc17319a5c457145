"""Checks of a dictionary file's contents: each raises ``BadField`` naming the array or
metadata field and what was expected (``dictionary`` turns it into ``DictionaryFileError``)."""

from __future__ import annotations

import math

import numpy as np

from .parts import ROI


class BadField(Exception):
    """A field of the file is not as expected: ``str(e)`` names it."""


def check_unpack(pts, off, what):
    if pts.ndim != 2 or pts.shape[1] != 3 or pts.dtype.kind != "f":
        raise BadField(f"{what}_points: expected an (n, 3) float array, got shape {pts.shape}")
    if not np.all(np.isfinite(pts)):
        raise BadField(f"{what}_points: expected finite values")
    if (off.ndim != 1 or off.dtype.kind not in "iu" or len(off) < 1 or off[0] != 0
            or off[-1] != len(pts) or np.any(off[1:] < off[:-1])):
        raise BadField(f"{what}_offsets: do not partition {what}_points")
    pts = pts.astype(float)
    return [pts[a:b] for a, b in zip(off[:-1], off[1:])]


def check_finite_number(v, where, lo=-math.inf, hi=math.inf) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not _isfinite(v) \
            or not lo <= v <= hi:
        raise BadField(f"{where}: expected a finite number in [{lo}, {hi}], got {v!r}")
    return float(v)


def _isfinite(v) -> bool:
    try:
        return math.isfinite(v)
    except OverflowError:  # an int too large for a float
        return False


def check_index(v, n, where) -> int:
    if isinstance(v, bool) or not isinstance(v, int) or not 0 <= v < n:
        raise BadField(f"{where}: expected an integer in [0, {n}), got {v!r}")
    return v


def check_pose(v, where) -> np.ndarray:
    try:
        X = np.asarray(v, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise BadField(f"{where}: expected a 4x4 pose") from None
    if X.shape != (4, 4) or not np.all(np.isfinite(X)):
        raise BadField(f"{where}: expected a finite 4x4 pose, got shape {X.shape}")
    R = X[:3, :3]
    if not (np.allclose(R.T @ R, np.eye(3), atol=1e-6) and np.linalg.det(R) > 0
            and np.allclose(X[3], [0, 0, 0, 1])):
        raise BadField(f"{where}: not a rigid transform")
    return X


def check_roi(v, where) -> ROI:
    if not isinstance(v, dict) or not isinstance(v.get("name"), str):
        raise BadField(f"{where}: expected a mapping with name, center and half_extents")
    c = [check_finite_number(x, f"{where}.center")
         for x in check_list3(v.get("center"), where + ".center")]
    h = [check_finite_number(x, f"{where}.half_extents", 0.0)
         for x in check_list3(v.get("half_extents"), where + ".half_extents")]
    return ROI(v["name"], tuple(c), tuple(h))


def check_list3(v, where):
    if not isinstance(v, list) or len(v) != 3:
        raise BadField(f"{where}: expected a list of 3 numbers, got {v!r}")
    return v
