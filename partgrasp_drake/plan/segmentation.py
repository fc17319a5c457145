"""Splitting an observed cloud of several objects into segments, from the cloud alone.

In clutter the planner plans on one object at a time while every other point
stays an obstacle. Segments are the connected components of the observed
points under a distance threshold (Euclidean clustering): objects that touch
merge into one segment, which the planner then treats as one object (the
filter still keeps the gripper off every point). Segments are ordered by
*clearance*, the distance to the nearest point of another segment: the most
isolated object is the one a gripper reaches with least risk to the others.
No ground-truth labels are used.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from .observation import ObservedCloud


@dataclass
class SegmentationConfig:
    """Whether and how the planner splits the cloud into objects (lengths in metres)."""

    #: Off: the cloud is one object (the single-object protocol); on: clutter.
    enabled: bool = False
    #: Points closer than this belong to one segment (observed points are voxel-averaged
    #: on 5 mm, so neighbours on one surface are ~5-7 mm apart).
    radius: float = 0.009
    #: Smaller segments are stray returns or slivers: obstacles, never planned on.
    min_points: int = 30
    #: Segments planned on, most clearance first; later ones only when the earlier ones give
    #: no grasp that fits well.
    max_segments: int = 8
    #: Segments within this of a grasp that already failed (``avoid`` points given with the
    #: plan: the robot's own record, not labels) are tried last: the same object seen again
    #: from a new view tends to fail the same way.
    avoid_radius: float = 0.03

    def validate(self, where: str = "segmentation") -> None:
        """Raises ValueError naming the field when a value has the wrong type or is out of
        range."""
        if not isinstance(self.enabled, bool):
            raise ValueError(f"{where}.enabled: expected true or false, got {self.enabled!r}")
        if not (_is_real(self.radius) and self.radius > 0):
            raise ValueError(f"{where}.radius: expected a length > 0 m, got {self.radius!r}")
        if not (_is_real(self.avoid_radius) and self.avoid_radius >= 0):
            raise ValueError(f"{where}.avoid_radius: expected a length >= 0 m, got "
                             f"{self.avoid_radius!r}")
        # Fewer than 3 points span no surface: such a segment is never an object.
        for name, least in (("min_points", 3), ("max_segments", 1)):
            v = getattr(self, name)
            if not (isinstance(v, numbers.Integral) and not isinstance(v, bool) and v >= least):
                raise ValueError(f"{where}.{name}: expected an integer >= {least}, got {v!r}")


def _is_real(v) -> bool:
    """A finite number, not a bool."""
    return isinstance(v, numbers.Real) and not isinstance(v, bool) and math.isfinite(v)


def segment_labels(points: np.ndarray, radius: float) -> np.ndarray:
    """(N,) segment label of each point: connected components at distance ``radius``."""
    p = np.asarray(points, float).reshape(-1, 3)
    if len(p) == 0:
        return np.zeros(0, np.int64)
    pairs = cKDTree(p).query_pairs(radius, output_type="ndarray")
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])),
                       shape=(len(p), len(p)))
    return connected_components(graph, directed=False)[1].astype(np.int64)


def clearances(points: np.ndarray, labels: np.ndarray, segments) -> np.ndarray:
    """Distance from each of ``segments`` (labels) to the nearest point of any other
    segment (inf when alone)."""
    out = np.full(len(segments), np.inf)
    for k, s in enumerate(segments):
        mine = labels == s
        if mine.all():
            continue
        d, _ = cKDTree(points[~mine]).query(points[mine])
        out[k] = float(d.min())
    return out


def split_observation(obs: ObservedCloud, config: SegmentationConfig, avoid=None):
    """``[(segment's ObservedCloud, clearance, near)]``, most clearance first (ties:
    larger segment first), those ``near`` an ``avoid`` point ((M, 3) in W) last. Each segment keeps
    the whole observation's cameras and depth buffers: a neighbour that hides part of an
    object hides it from the matching too."""
    labels = segment_labels(obs.points, config.radius)
    ids, counts = np.unique(labels, return_counts=True)
    big = ids[counts >= config.min_points]
    clear = clearances(obs.points, labels, big)
    sizes = counts[np.searchsorted(ids, big)]
    near = np.zeros(len(big), bool)
    avoid = np.zeros((0, 3)) if avoid is None else np.asarray(avoid, float).reshape(-1, 3)
    if len(avoid):
        d, _ = cKDTree(avoid).query(obs.points)
        near = np.array([d[labels == b].min() < config.avoid_radius for b in big], bool)
    order = np.lexsort((-sizes, -clear, near))
    out = []
    for k in order[:config.max_segments]:
        p = obs.points[labels == big[k]]
        seg = ObservedCloud(p, p.mean(axis=0), None, obs.view_points, obs.buffers, obs.table_z,
                            len(p), obs.normal_neighbours)
        out.append((seg, float(clear[k]), bool(near[k])))
    return out
