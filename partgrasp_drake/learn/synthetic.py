"""Synthetic part clouds for tests and benchmarks.

Parts are gripper-frame surface patches from a few families (plane, cylinder,
sphere, box corner) with random size and a small random pose perturbation,
so that a set of them holds both near-duplicates and clearly different
shapes, as real part candidates do.
"""

from __future__ import annotations

import numpy as np

from ..world.transforms import rotation_from_rpy

FAMILIES = ("plane", "cylinder", "sphere", "corner")


def synthetic_part(family: str, n_points: int, rng: np.random.Generator,
                   size: float = 0.08, jitter: float = 0.01) -> np.ndarray:
    """One patch of ~``size`` metres across, ``n_points`` points, randomly perturbed."""
    u = rng.uniform(-0.5, 0.5, size=(n_points, 2)) * size
    if family == "plane":
        p = np.column_stack([u[:, 0], u[:, 1], np.zeros(n_points)])
    elif family == "cylinder":
        r = rng.uniform(0.02, 0.05)
        th = u[:, 0] / r
        p = np.column_stack([r * np.sin(th), u[:, 1], r * (1 - np.cos(th))])
    elif family == "sphere":
        r = rng.uniform(0.03, 0.06)
        v = rng.normal(size=(n_points, 3))
        v /= np.linalg.norm(v, axis=1, keepdims=True)
        v[:, 2] = -np.abs(v[:, 2])
        p = r * v + [0, 0, r]
    elif family == "corner":
        face = rng.integers(0, 2, n_points)
        p = np.where(face[:, None] == 0,
                     np.column_stack([np.abs(u[:, 0]), u[:, 1], np.zeros(n_points)]),
                     np.column_stack([np.zeros(n_points), u[:, 1], np.abs(u[:, 0])]))
    else:
        raise ValueError(f"unknown family {family!r}; expected one of {FAMILIES}")
    R = rotation_from_rpy(rng.normal(scale=0.15, size=3))
    return p @ R.T + rng.normal(scale=jitter, size=3)


def synthetic_parts(n_parts: int, n_points: int = 300, seed: int = 0) -> list[np.ndarray]:
    """``n_parts`` parts of ``n_points`` points each, cycling through the families."""
    rng = np.random.default_rng(seed)
    return [synthetic_part(FAMILIES[i % len(FAMILIES)], n_points, rng) for i in range(n_parts)]
