"""Convex-hull meshes and their mass properties, for the scripts that generate our object
models (``library/make_library.py``, ``novel/make_objects.py``)."""

from __future__ import annotations

import numpy as np
from scipy.spatial import ConvexHull


def hull_mesh(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Vertices and outward triangles of the convex hull of ``points``."""
    hull = ConvexHull(points)
    used = np.unique(hull.simplices)
    v = points[used]
    remap = {int(o): i for i, o in enumerate(used)}
    t = np.array([[remap[int(a)] for a in tri] for tri in hull.simplices])
    c = v.mean(axis=0)
    n = np.cross(v[t[:, 1]] - v[t[:, 0]], v[t[:, 2]] - v[t[:, 0]])
    flip = np.einsum("ij,ij->i", n, v[t[:, 0]] - c) < 0
    t[flip] = t[flip][:, [0, 2, 1]]
    return v, t


def polyhedron_mass_properties(v, t):
    """Volume, centroid and central inertia per unit density (3x3) of a closed mesh."""
    a, b, c = v[t[:, 0]], v[t[:, 1]], v[t[:, 2]]
    vol6 = np.einsum("ij,ij->i", a, np.cross(b, c))
    vol = vol6.sum() / 6
    com = ((a + b + c) * vol6[:, None]).sum(axis=0) / (24 * vol)
    s = a + b + c
    C = sum(np.einsum("i,ij,ik->jk", vol6 / 6 / 20, x, x) for x in (a, b, c, s))
    C = C - vol * np.outer(com, com)  # second moment about the centroid
    J = np.trace(C) * np.eye(3) - C
    return float(vol), com, J
