"""Templates: the parts the matcher fits to a cloud, and their once-per-dictionary preparation.

A template is a cloud with normals in the gripper frame G, its ROI and the
grasp it predicts. The part planner's templates are the dictionary's
prototypes; the template baselines use every training candidate
(``per-example``) or each demonstrated grasp's whole object
(``whole-object``). ``prepare_template`` builds what matching needs of a
template (KD-tree, point grid, distance field, subsamples, anchor): once per
planner, never per plan.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from .point_tables import DistanceGrid, PointGrid
from ..learn.parts import ROI


@dataclass(frozen=True)
class Template:
    """A part to fit: points and outward normals in G, its ROI, and its grasp."""

    points: np.ndarray
    normals: np.ndarray
    roi: ROI
    width: float
    index: int
    grasp_type: str = ""
    name: str = ""
    #: Unit "up" (against gravity) in G when the grasp was demonstrated, or None.
    up: np.ndarray | None = None
    #: Clip the ROI's x half-extent to the opening (False: the whole object is the part).
    clip_roi: bool = True


def demonstrated_up(X_OG) -> np.ndarray:
    """Up in G for a grasp demonstrated on an object resting with its z axis up."""
    return np.asarray(X_OG, float)[:3, :3].T @ np.array([0.0, 0.0, 1.0])


def prototype_templates(dictionary) -> list[Template]:
    """The dictionary's prototypes as templates (index = prototype index)."""
    return [Template(p.points, p.normals, p.roi, p.width, p.index, p.grasp_type,
                     f"prototype {p.index}",
                     demonstrated_up(dictionary.grasps[p.source_grasp].X_OG))
            for p in dictionary.prototypes]


def per_example_templates(dictionary) -> list[Template]:
    """Every training candidate as a template (index = candidate index)."""
    out = []
    for i, c in enumerate(dictionary.candidates):
        g = dictionary.grasps[c.grasp_index]
        out.append(Template(c.points, c.normals, c.roi, g.width, i, g.grasp_type,
                            f"candidate {i}", demonstrated_up(g.X_OG)))
    return out


#: How much a whole-object template's ROI is grown beyond the object's box (about one 5 mm
#: observation voxel), so that the voxel-averaged points of its surface lie inside.
WHOLE_OBJECT_MARGIN = 0.005


def whole_object_templates(dictionary, margin: float = WHOLE_OBJECT_MARGIN) -> list[Template]:
    """Each demonstrated grasp's whole object as one template (index = grasp index); its ROI
    is the object's box grown by ``margin``, not clipped to the opening."""
    out = []
    for i, g in enumerate(dictionary.grasps):
        lo, hi = g.whole_object.min(axis=0), g.whole_object.max(axis=0)
        roi = ROI("whole_object", tuple((lo + hi) / 2), tuple((hi - lo) / 2 + margin))
        out.append(Template(g.whole_object, g.whole_object_normals, roi, g.width, i,
                            g.grasp_type, f"grasp {i}", demonstrated_up(g.X_OG),
                            clip_roi=False))
    return out


#: Cells per template point of the templates' point grids (coarse cells: a query near the
#: part scans a few runs of points rather than many small cells).
GRID_CELLS_PER_POINT = 0.25


@dataclass
class PreparedTemplate:
    """What matching needs of a template, computed once."""

    template: Template
    roi: ROI                      # as matched (clipped to the opening unless told not to)
    tree: cKDTree                 # all template points, in G
    grid: DistanceGrid            # f to the template, in G
    sub_points: np.ndarray        # subsample for the pre-score
    sub_normals: np.ndarray
    icp_points: np.ndarray        # larger subsample for ICP and the exact score
    icp_normals: np.ndarray
    anchor: np.ndarray            # point, in G
    anchor_frame: np.ndarray      # columns: tangent, normal x tangent, normal (normal faces palm)

    def __post_init__(self):
        self.sub_points32 = np.ascontiguousarray(self.sub_points, np.float32)
        self.sub_normals32 = np.ascontiguousarray(self.sub_normals, np.float32)
        self.icp_points = np.ascontiguousarray(self.icp_points, float)
        self.icp_normals = np.ascontiguousarray(self.icp_normals, float)
        self._grids = {}
        self._memo = {}
        # Farthest ROI corner from the anchor. (The pre-score sees collisions with the
        # gripper only inside this reach; the exact score and the filter see all.)
        signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
        pts = np.asarray(self.roi.center) + signs * np.asarray(self.roi.half_extents)
        self.reach = float(np.max(np.linalg.norm(pts - self.anchor, axis=1)))

    def memo(self, key, make):
        """``make()`` computed once per ``key`` for this template (what the kernels take of
        it, per scale and gripper: ``scoring``)."""
        if key not in self._memo:
            self._memo[key] = make()
        return self._memo[key]

    def point_grid(self, radius: float) -> PointGrid:
        """All template points in a ``PointGrid`` (exact neighbours within ``radius``), built
        once: ``prepare_template`` builds the one for its config's T."""
        g = self._grids.get(radius)
        if g is None:
            g = self._grids[radius] = PointGrid(self.template.points, radius, bounds=True,
                                                cells_per_point=GRID_CELLS_PER_POINT)
        return g


#: A template normal faces the palm when its z in G is below this (within 60 degrees of
#: -z of G: the approach meets that surface head on, not along it).
FACING_PALM_MAX_Z = -0.5


def template_anchor(points, normals, axis_tolerance: float = 0.01, radius: float = 0.025):
    """The template point where the approach axis first meets the part, and a frame there.

    Among the points whose normal faces the palm, those within ``axis_tolerance``
    of the nearest distance to the z axis; of those the one nearest the palm. The
    frame's normal is the mean normal within ``radius``, its tangent the
    direction of largest spread there.
    """
    facing = normals[:, 2] < FACING_PALM_MAX_Z
    cand = np.flatnonzero(facing) if facing.any() else np.arange(len(points))
    r2 = points[cand, 0] ** 2 + points[cand, 1] ** 2
    near_axis = cand[r2 <= r2.min() + axis_tolerance ** 2]
    i = near_axis[np.argmin(points[near_axis, 2])]
    nb = np.linalg.norm(points - points[i], axis=1) < radius
    n = normals[nb].mean(axis=0)
    n /= np.linalg.norm(n)
    q = points[nb] - points[nb].mean(axis=0)
    q -= np.outer(q @ n, n)
    _, v = np.linalg.eigh(q.T @ q)
    t = v[:, 2] - np.dot(v[:, 2], n) * n
    t /= np.linalg.norm(t)
    return points[i], np.column_stack([t, np.cross(n, t), n])


def prepare_template(t: Template, config, rng) -> PreparedTemplate:
    """Prepares ``t`` for matching with a ``MatchingConfig`` (subsamples drawn from ``rng``)."""
    roi = t.roi.bounded(t.width) if t.clip_roi else t.roi
    order = rng.permutation(len(t.points))
    sub = order[:min(config.n_template_points, len(t.points))]
    icp = order[:min(config.n_icp_points, len(t.points))]
    a, F = template_anchor(t.points, t.normals, config.anchor_axis_tolerance,
                           config.anchor_radius)
    tree = cKDTree(t.points)
    grid = DistanceGrid(t.points, config.T, config.grid_size, tree)
    pt = PreparedTemplate(t, roi, tree, grid, t.points[sub], t.normals[sub],
                          t.points[icp], t.normals[icp], a, F)
    pt.point_grid(config.T)  # exact nearest template points for ICP and the exact score
    return pt
