"""``antipodal``: pairs of observed points with opposing normals that fit between the fingers.

No learning: the classic normal-based sampling, for comparison with the part
dictionary. Each sample's partner is searched by compiled kernels (``kernels.pairs``:
``kernels.antipodal_pairs`` in two passes, normals estimated only where it reads them).
"""

from __future__ import annotations

import math

import numpy as np

import partgrasp_drake.plan.kernels.pairs as KP
from ..candidates import GraspCandidate
from ..matching import CENTROID_DISTANCE_UNIT
from ..observation import ObservedCloud
from ...world.gripper import DEFAULT_GRIPPER, GripperModel
from ...world.transforms import look_at_rotation
from .common import BaselineConfig, camera_heading, horizontal_approaches


def antipodal_grasps(obs: ObservedCloud, config: BaselineConfig | None = None,
                     gripper: GripperModel = DEFAULT_GRIPPER) -> list[GraspCandidate]:
    """Normal-based antipodal sampling on the observed cloud.

    A grasp is a pair (p, q) of observed points with the segment between them
    along both (outward) normals within ``antipodal_max_angle_deg`` and short
    enough for the opening. Each pair gives two approaches perpendicular to the
    closing axis: the one closest to straight down, and the horizontal one from
    the camera's side. Ranked by antipodality, then by distance to the centroid.
    """
    config = config or BaselineConfig()
    rng = np.random.default_rng(config.seed)
    pts = np.ascontiguousarray(obs.points, float)
    cos_max = np.cos(np.radians(config.antipodal_max_angle_deg))
    pad = 2 * config.antipodal_finger_clearance
    toward = camera_heading(obs)
    idx = rng.choice(len(pts), min(config.antipodal_samples, len(pts)), replace=False)
    # ``kernels.antipodal_pairs`` in two passes (``kernels.pairs``): the partners that pass
    # the sample's own test first, then their normals, then the best of them. Normals are
    # estimated (and memoised: ``normals_at``, the numbers of ``local_frames``) only where
    # the search reads them, fewer than half the points.
    starts, qs, c1_rows, d_rows, axes = KP.first_contacts(pts, _normals(obs, idx), idx,
                                                          gripper.stroke - pad,
                                                          config.antipodal_min_span, cos_max)
    nrm = np.zeros_like(pts)
    read = np.unique(qs)
    nrm[read] = _normals(obs, read)
    js, c1s, c2s, dists = KP.best_partners(starts, qs, c1_rows, d_rows, axes, nrm, cos_max)
    # Each pair's approaches are ranked first and turned into candidates (a rotation, a
    # pose) only as the dedupe keeps them: of the hundreds ranked, a few dozen are read.
    # Every number is computed by the same numpy operations as before, in the same order
    # (``_norm`` is ``np.linalg.norm`` of a 3-vector without its Python overhead), so
    # the candidates are those of ``tests/plan_reference.py``'s loop, bit for bit.
    ranked = []
    down = np.array([0.0, 0.0, -1.0])
    up = np.array([0.0, 0.0, 1.0])
    centroid = obs.centroid
    for i, j, c1, c2, dist in zip(idx, js, c1s, c2s, dists):
        if j < 0:
            continue
        p, q = pts[i], pts[j]
        x_axis = (q - p) / dist
        width = min(gripper.stroke, float(dist) + pad)
        cost = float(1 - (c1 + c2) / 2)
        side = _cross(x_axis, up)
        if _norm(side) >= config.min_approach_sin:
            side = side if side.dot(toward) >= 0 else -side
            approaches = (down - down.dot(x_axis) * x_axis, side)
        else:  # closing line (near) vertical: horizontal approaches only
            approaches = horizontal_approaches(x_axis, (p + q) / 2, centroid, toward)
        centre = (p + q) / 2
        for z in approaches:
            if _norm(z) < config.min_approach_sin:
                continue  # approach (near) along the closing axis: not a grasp
            z_col = _column(np.asarray(z, dtype=float) / _norm(z))  # look_at_rotation's z
            off = centroid - centre
            dc = float(_norm(off - np.dot(off, z_col) * z_col))
            ranked.append((cost + config.centroid_weight * dc / CENTROID_DISTANCE_UNIT,
                           centre, z_col, z, x_axis, width, cost, dc))
    ranked.sort(key=lambda e: e[0])  # stable: ties keep their order, as the list sort did
    return _kept(ranked, config)  # so the list offers real alternatives


def _normals(obs: ObservedCloud, idx) -> np.ndarray:
    """``obs.normals_at(idx)``, asked for at most 256 points at a time: ``local_frames``
    then takes its compiled path (``kernels.knn_frames``, the numbers of its numpy path:
    ``tests/test_plan_kernels.py``), several times faster per point."""
    return np.concatenate([obs.normals_at(idx[i:i + 256]) for i in range(0, len(idx), 256)]
                          or [np.zeros((0, 3))])


def _norm(v) -> float:
    """``np.linalg.norm`` of a float vector: ``sqrt(v.dot(v))``, the same number."""
    v = v.ravel(order="K")  # as norm does: a strided vector is dotted contiguous
    return math.sqrt(v.dot(v))


def _column(v) -> np.ndarray:
    """``v`` as a pose's column ``X[:3, k]`` is laid out (every 4th number): numpy's dot
    of a strided vector takes another BLAS loop than of a contiguous one, which may round
    differently, and the reference dotted the poses' columns."""
    buf = np.empty(12)
    buf[::4] = v
    return buf[::4]


def _cross(a, b) -> np.ndarray:
    """``np.cross`` of two 3-vectors: its products and differences (no fused multiply-add),
    in Python floats, without its broadcasting machinery."""
    a0, a1, a2 = a.tolist()
    b0, b1, b2 = b.tolist()
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


#: Relative margin of the vectorized dedupe test: a pair its rounding could misjudge is
#: judged again by the reference's own expressions.
_SURE = 1e-9


def _kept(ranked, config: BaselineConfig) -> list[GraspCandidate]:
    """``common.dedupe`` of the ranked approaches, each made a candidate only when kept.

    A kept grasp ``k`` rejects an approach when ``norm(centre - k) <= dedupe_distance``
    and ``|z . z_k| >= dedupe_cos``. Both are computed for every pair of the first
    approaches at once (``_relations``: numpy sums, which may round differently from the
    reference's BLAS dot); only a pair within ``_SURE`` of either threshold is tested
    again with the reference's expressions (``np.linalg.norm``, ``np.dot`` of the poses'
    columns), so every verdict is the reference's."""
    n_best = config.antipodal_n_best
    if not ranked:
        return []
    centres = np.array([e[1] for e in ranked])
    axes = np.array([e[2] for e in ranked])
    kept, cols, out = np.empty(len(ranked), np.int64), [], []
    m = 0  # the first m approaches' relations are known
    for j, (key, centre, z_col, z, x_axis, width, cost, dc) in enumerate(ranked):
        if j >= m:  # most plans keep n_best among the first hundred or so
            m = min(len(ranked), max(128, 4 * m))
            dup, unsure = _relations(centres[:m], axes[:m], config)
        k = kept[:len(out)]
        if len(k) and dup[j, k].any():
            continue
        if len(k) and any(not (_norm(centre - cols[i][0]) > config.dedupe_distance
                               or abs(np.dot(z_col, cols[i][1])) < config.dedupe_cos)
                          for i in np.flatnonzero(unsure[j, k])):
            continue
        X = np.eye(4)
        X[:3, :3], X[:3, 3] = look_at_rotation(z, x_axis), centre
        cols.append((X[:3, 3], X[:3, 2]))  # the kept pose's own columns, as dedupe reads
        kept[len(out)] = j
        out.append(GraspCandidate(X, width, -1, cost, key, distance_to_centroid=dc,
                                  method="antipodal"))
        if len(out) == n_best:
            break
    return out


def _relations(centres, axes, config: BaselineConfig):
    """``(dup, unsure)`` (M, M): pairs of approaches surely near-duplicates (nearer than
    ``dedupe_distance``, approaches within ``dedupe_cos``) by ``_SURE`` of both, and pairs
    that rounding could put on either side."""
    d2_max, c_min = config.dedupe_distance ** 2, config.dedupe_cos
    off = centres[:, None, :] - centres[None, :, :]
    d2 = np.einsum("ijk,ijk->ij", off, off)
    cos = np.abs(axes @ axes.T)
    dup = (d2 < d2_max * (1 - _SURE)) & (cos > c_min + _SURE)
    apart = (d2 > d2_max * (1 + _SURE)) | (cos < c_min - _SURE)
    return dup, ~(dup | apart)
