"""The filter's point counts (``filtering.GraspFilter.check``), two ways.

``ExactCounts`` is their definition: the points moved into the gripper's frame G by numpy
((p - t) @ R) and counted in the gripper's boxes by ``kernels.filter``. ``PosedCounts``
moves them inside the kernel (``kernels.posed``), one pass for every box test and no
(N, 3) temporaries; that move rounds differently from numpy's BLAS, so it brackets each
count (half extents less and more ``TOL``) and ``GraspFilter.check`` asks the definition
whenever a bracket straddles a limit (``UNSURE``). Same verdicts, a fraction of the time:
moving every point into G was most of a check, and a ranked plan makes a few hundred.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

import partgrasp_drake.plan.kernels as K
import partgrasp_drake.plan.kernels.posed as KP
from ..world.gripper import GripperModel


def shapes_at(cache: dict, gripper: GripperModel, width: float, margin: float) -> "Shapes":
    """``Shapes`` at ``width`` and ``margin``, built once per opening in ``cache``: a plan
    checks the same few openings hundreds of times, and building the boxes in Python cost
    more than counting the points in them."""
    key = (float(width), margin)
    got = cache.get(key)
    if got is None or got.gripper is not gripper:
        if len(cache) >= 1024:  # refined openings are new numbers: keep it bounded
            cache.clear()
        got = cache[key] = Shapes(gripper, width, margin)
    return got


@lru_cache(maxsize=8)
def approach_steps(n: int) -> tuple:
    """``np.linspace(0, 1, n)``: where along the approach the scene is queried."""
    return tuple(np.linspace(0.0, 1.0, n))


def _count_in_boxes(p_G, boxes, margin, direction=None, length=0.0) -> int:
    """How many points lie in the union of ``boxes`` grown by ``margin`` (swept by
    s * direction, s in [0, length], when a direction is given): ``Box.contains``, and per
    axis the interval of s where |p - s d - c| <= h, the point swept over iff those
    intervals and [0, length] meet; compiled (``kernels``)."""
    p = np.ascontiguousarray(p_G, float)
    centers = np.array([b.center for b in boxes], float)
    halves = np.array([b.half_extents + margin for b in boxes], float)
    if direction is None:
        return int(K.count_in_boxes(p, centers, halves))
    return int(K.count_in_swept_boxes(p, centers, halves, np.asarray(direction, float),
                                      float(length)))


class Shapes:
    """The gripper at one opening as the checks read it: the boxes' corners (for the tip
    height), centres, half extents grown by the margin and bare (for the counts, as
    ``_count_in_boxes`` builds them), the closing region's half extents."""

    def __init__(self, gripper: GripperModel, width: float, margin: float):
        boxes = gripper.boxes(width)
        self.gripper = gripper
        self.corners = np.concatenate([b.corners() for b in boxes])
        self.centers = np.array([b.center for b in boxes], float)
        self.grown = np.array([b.half_extents + margin for b in boxes], float)
        self.bare = np.array([b.half_extents + 0.0 for b in boxes], float)
        self.region = np.array([gripper.closing_region(width).half_extents], float)


class ExactCounts:
    """The filter's counts by definition: the points moved into G by numpy ((p - t) @ R),
    counted by ``kernels.filter`` (``_count_in_boxes``' arrays, cached); each count is its
    own bracket. ``points(k)``: 0 at the grasp, 1 swept back, 2 down from the safe height,
    3 in the closing region."""

    def __init__(self, shapes, X_WG, p_W, pregrasp, drop, most=None):
        self.sh, self.X, self.pregrasp, self.drop = shapes, X_WG, pregrasp, drop
        self.p_G = (np.asarray(p_W, float) - X_WG[:3, 3]) @ X_WG[:3, :3]

    def points(self, k):
        sh, p_G, pregrasp = self.sh, self.p_G, self.pregrasp
        if k == 0:
            n = K.count_in_boxes(p_G, sh.centers, sh.grown)
        elif k == 1:
            n = K.count_in_swept_boxes(p_G, sh.centers, sh.grown, _BACK, float(pregrasp))
        elif k == 2:
            up_G = self.X[:3, :3].T @ np.array([0.0, 0.0, 1.0])
            p_pre = p_G + pregrasp * np.array([0, 0, 1.0])  # points in pre-grasp G
            n = K.count_in_swept_boxes(p_pre, sh.centers, sh.grown, up_G, float(self.drop))
        else:  # ``closing_region(width).contains(p_G).sum()``: the same comparisons
            n = K.count_in_boxes(p_G, _ORIGIN, sh.region)
        return n, n

    def unseen(self, p_unseen):
        X = self.X
        u_G = (np.asarray(p_unseen, float) - X[:3, 3]) @ X[:3, :3]
        n = K.count_in_swept_boxes(u_G, self.sh.centers, self.sh.bare, _BACK,
                                   float(self.pregrasp))
        return n, n


class PosedCounts:
    """The same counts bracketed by ``TOL``, by kernels that move the points into G
    themselves (``kernels.posed``): one pass over the observed points for all four."""

    def __init__(self, shapes, X_WG, p_W, pregrasp, drop, most):
        self.sh, self.pregrasp = shapes, float(pregrasp)
        self.R = np.ascontiguousarray(X_WG[:3, :3])
        self.t = np.ascontiguousarray(X_WG[:3, 3])
        up_G = X_WG[:3, :3].T @ np.array([0.0, 0.0, 1.0])
        self.n = KP.posed_counts(np.ascontiguousarray(p_W, float), self.R, self.t,
                                 shapes.centers, shapes.grown, shapes.region[0], _BACK,
                                 self.pregrasp, up_G, float(drop) if drop > 0 else 0.0, TOL,
                                 int(most))

    def points(self, k):
        return self.n[k, 0], self.n[k, 1]

    def unseen(self, p_unseen):
        u = KP.posed_swept_counts(np.ascontiguousarray(p_unseen, float), self.R, self.t,
                                  self.sh.centers, self.sh.bare, _BACK, self.pregrasp, TOL)
        return u[0], u[1]


#: Swept back along -z of G (the approach from the pre-grasp).
_BACK = np.array([0.0, 0.0, -1.0])
#: How far (m) the fast counts bracket each box face: far more than their rounding of the
#: move into G (~1e-16 m), far less than any point's distance to a face but a few.
TOL = 1e-9
#: ``_verdict``: a point near a face could decide; ask the reference.
UNSURE = object()
_ORIGIN = np.zeros((1, 3))
