"""Rigid transforms as 4x4 numpy arrays, named in Drake's monogram notation.

``X_AB`` is frame B's pose in frame A, ``p_AQ`` a point Q measured in A, and
``X_AC = X_AB @ X_BC``. Rotations from roll-pitch-yaw follow Drake's
``RollPitchYaw`` (extrinsic x-y-z: ``R = Rz(yaw) @ Ry(pitch) @ Rx(roll)``), so
``make_pose(p, rpy)`` equals ``RigidTransform(RollPitchYaw(rpy), p)``.
"""

from __future__ import annotations

import numpy as np


def rotation_from_rpy(rpy) -> np.ndarray:
    """3x3 rotation matrix of roll, pitch, yaw in radians."""
    r, p, y = (float(a) for a in rpy)
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array([
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ])


def rpy_from_rotation(R) -> np.ndarray:
    """Roll, pitch, yaw (radians) of a rotation matrix (inverse of ``rotation_from_rpy``)."""
    R = np.asarray(R, dtype=float)
    pitch = np.arctan2(-R[2, 0], np.hypot(R[0, 0], R[1, 0]))
    if np.hypot(R[0, 0], R[1, 0]) < 1e-9:  # gimbal lock: put all of the yaw into roll
        return np.array([np.arctan2(-R[1, 2], R[1, 1]), pitch, 0.0])
    return np.array([np.arctan2(R[2, 1], R[2, 2]), pitch, np.arctan2(R[1, 0], R[0, 0])])


def make_pose(translation=(0.0, 0.0, 0.0), rpy=None, R=None) -> np.ndarray:
    """4x4 pose from a translation and either ``rpy`` (radians) or a rotation ``R``."""
    X = np.eye(4)
    if rpy is not None and R is not None:
        raise ValueError("give rpy or R, not both")
    if rpy is not None:
        X[:3, :3] = rotation_from_rpy(rpy)
    elif R is not None:
        X[:3, :3] = np.asarray(R, dtype=float)
    X[:3, 3] = np.asarray(translation, dtype=float)
    return X


def invert(X) -> np.ndarray:
    """Inverse of a rigid transform: ``X_BA`` from ``X_AB``."""
    X = np.asarray(X, dtype=float)
    Xi = np.eye(4)
    Xi[:3, :3] = X[:3, :3].T
    Xi[:3, 3] = -X[:3, :3].T @ X[:3, 3]
    return Xi


def transform_points(X_AB, p_BQ) -> np.ndarray:
    """Points measured in B, re-expressed in A: ``p_AQ = X_AB * p_BQ`` for an (N, 3) array."""
    X_AB = np.asarray(X_AB, dtype=float)
    p_BQ = np.asarray(p_BQ, dtype=float).reshape(-1, 3)
    return p_BQ @ X_AB[:3, :3].T + X_AB[:3, 3]


def rotate_vectors(X_AB, v_B) -> np.ndarray:
    """Free vectors (e.g. normals) expressed in B, re-expressed in A."""
    return np.asarray(v_B, dtype=float).reshape(-1, 3) @ np.asarray(X_AB)[:3, :3].T


def is_rigid(X, atol: float = 1e-6) -> bool:
    X = np.asarray(X, dtype=float)
    if X.shape != (4, 4) or not np.all(np.isfinite(X)):
        return False
    R = X[:3, :3]
    return (np.allclose(R.T @ R, np.eye(3), atol=atol) and abs(np.linalg.det(R) - 1) < atol
            and np.allclose(X[3], [0, 0, 0, 1]))


def rotation_angle(R_a, R_b) -> float:
    """Angle (radians) of the rotation taking ``R_a`` to ``R_b``."""
    c = (np.trace(np.asarray(R_a).T @ np.asarray(R_b)) - 1.0) / 2.0
    return float(np.arccos(np.clip(c, -1.0, 1.0)))


def look_at_rotation(z_axis, x_hint) -> np.ndarray:
    """Rotation whose z axis is ``z_axis`` and whose x axis is ``x_hint`` made orthogonal to it.

    Columns are the frame's x, y, z axes, with y = z × x (the gripper-frame
    convention of this package).
    """
    z = np.asarray(z_axis, dtype=float)
    z = z / np.linalg.norm(z)
    x = np.asarray(x_hint, dtype=float) - np.dot(x_hint, z) * z
    n = np.linalg.norm(x)
    if n < 1e-9:
        raise ValueError("x_hint is parallel to z_axis")
    x = x / n
    return np.column_stack([x, np.cross(z, x), z])
