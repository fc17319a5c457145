"""How well a template fits the observed cloud at a gripper pose (paper Sec. V, made
one-sided where the view is partial).

    cost = [ sum_{o in ROI} f(o, P) + sum_{p in P visible} f(p, O)
             + w_c * #(observed points inside the fingers or palm) ]
           / (#o in ROI + #p visible)

``f = min(d / T, 1)``; ``o`` are observed points inside the template's ROI at
the pose; a template point ``p`` counts only if its normal faces one of the
view points (all count when none is known: the paper's symmetric d).
``prescore`` estimates it for many poses at once on tabulated fields;
``score_pose`` computes it for one. ``grasp_contacts`` looks at where the
pads would close. The loops over points and poses are compiled
(``kernels``; tests/plan_reference.py keeps the numpy code they replaced).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

import partgrasp_drake.plan.kernels as K
from ..world.gripper import GripperModel
from .observation import ObservedCloud, voxel_downsample
from .point_tables import DistanceGrid
from .templates import PreparedTemplate, Template

#: A point far outside every ROI and gripper: pads neighbourhood lists to equal length.
_FAR = 1e3


def view_array(obs: ObservedCloud) -> np.ndarray:
    """The observation's view points as the kernels take them: (V, 3) float64, C-ordered."""
    return np.ascontiguousarray(obs.view_points, float).reshape(-1, 3)


@lru_cache(maxsize=4096)
def _gripper_boxes(gripper: GripperModel, width: float) -> np.ndarray:
    """The solid gripper's boxes at ``width`` packed for the kernels' point-in-gripper tests
    (the boxes are axis-aligned in G, the fingers mirror each other in x): palm half
    extents, palm centre z, finger centre |x|, finger half extents, finger centre z."""
    palm, finger, _ = gripper.boxes(gripper.clip_width(width))
    out = np.array([*palm.half_extents, palm.center[2], abs(finger.center[0]),
                    *finger.half_extents, finger.center[2]], float)
    out.setflags(write=False)
    return out


@lru_cache(maxsize=4096)
def _gripper_corners(gripper: GripperModel, width: float) -> np.ndarray:
    """The corners (24, 3) of the palm and finger boxes at ``width`` (clipped)."""
    out = np.vstack([b.corners() for b in gripper.boxes(gripper.clip_width(width))])
    out.setflags(write=False)
    return out


@lru_cache(maxsize=64)
def _gripper_scalars(gripper: GripperModel) -> np.ndarray:
    out = np.array([gripper.pad_width_y, gripper.finger_base_z, gripper.tip_z, gripper.stroke,
                    gripper.pad_length_z, gripper.pad_inset, gripper.finger_thickness_x], float)
    out.setflags(write=False)
    return out


class CoarseView:
    """The observation for the pre-score: a coarse point subset and f to the fine cloud."""

    def __init__(self, obs: ObservedCloud, config):
        self.points = voxel_downsample(obs.points, config.coarse_voxel_size)
        self.points32 = np.vstack([self.points, [[_FAR] * 3]]).astype(np.float32)
        # Each coarse point stands for this many fine ones (keeps the score's balance).
        self.weight = len(obs.points) / len(self.points)
        self.grid = DistanceGrid.from_edt(obs.points, config.T, config.observed_grid_size)

    def sorted_neighbourhoods(self, centres, radius) -> "Neighbourhoods":
        """The coarse points within ``radius`` of each centre, nearest first."""
        idx, dist = K.sorted_neighbourhoods(
            self.points, np.ascontiguousarray(centres, float).reshape(-1, 3), float(radius))
        return Neighbourhoods(idx, dist, len(self.points))


@dataclass
class Neighbourhoods:
    """Per centre, point indices sorted by distance (padded with ``far``, at distance inf):
    those within a radius are a prefix of each row."""

    idx: np.ndarray
    dist: np.ndarray
    far: int


def upright_penalty(template: Template, Rs, config) -> np.ndarray:
    """``upright_weight * (1 - |cos|)`` of the tilt of the demonstrated up, per pose."""
    if template.up is None or config.upright_weight == 0:
        return np.zeros(len(Rs))
    up_W = np.asarray(Rs) @ template.up  # (H, 3)
    return config.upright_weight * (1.0 - np.abs(up_W[:, 2]))


@dataclass
class TemplateStack:
    """All templates' pre-score points, normals and anchors stacked, for batched scoring.

    Templates with fewer pre-score points repeat their own (``weight`` keeps each
    template's mean as it is)."""

    points: np.ndarray    # (T, P, 3) float32, in G
    normals: np.ndarray   # (T, P, 3) float32
    weight: np.ndarray    # (T, P) 1 for a real point, 0 for a repeat
    anchors: np.ndarray   # (T, 3)
    frames: np.ndarray    # (T, 3, 3) anchor frames
    up: np.ndarray        # (T, 3) demonstrated up in G (zeros: none)

    @classmethod
    def of(cls, templates: list[PreparedTemplate], n_points: int | None = None
           ) -> "TemplateStack":
        """The first ``n_points`` pre-score points of each template (all: None)."""
        P = max(len(t.sub_points) for t in templates)
        P = min(P, n_points) if n_points else P
        pts = np.zeros((len(templates), P, 3), np.float32)
        nrm = np.zeros_like(pts)
        w = np.zeros((len(templates), P), np.float32)
        for i, t in enumerate(templates):
            k = min(len(t.sub_points), P)
            rep = np.arange(P) % k
            pts[i], nrm[i], w[i, :k] = t.sub_points32[rep], t.sub_normals32[rep], 1.0
        up = np.array([t.template.up if t.template.up is not None else np.zeros(3)
                       for t in templates], float)
        return cls(pts, nrm, w, np.array([t.anchor for t in templates]),
                   np.array([t.anchor_frame for t in templates]), up)


def prescore_visible_all(stack: TemplateStack, view: CoarseView, frames, seed_points, config,
                         views) -> np.ndarray:
    """The template-to-cloud half of ``prescore`` alone, of every template at every seed
    hypothesis at once: (T, H), the mean truncated cost of the template's visible pre-score
    points to the observed cloud, plus the upright penalty (a cheap ranking of which
    templates can fit at all).

    ``frames`` (H, 3, 3) are the seed frames (``PartMatcher``'s, per seed) and
    ``seed_points`` (H/4, 3) the seeds; a template's hypothesis h has rotation
    ``frames[h] @ anchor_frame.T`` and puts its anchor on the seed.
    """
    f32 = np.float32
    return K.prescore_visible_all(
        np.ascontiguousarray(frames, f32), np.ascontiguousarray(stack.frames, f32),
        np.ascontiguousarray(seed_points, f32), np.ascontiguousarray(stack.anchors, f32),
        stack.points, stack.normals, stack.weight, np.ascontiguousarray(views, float).reshape(-1, 3),
        *view.grid.kernel_args(), float(config.upright_weight),
        np.ascontiguousarray(stack.up, f32), np.any(stack.up != 0, axis=1))


def prescore(pt: PreparedTemplate, view: CoarseView, Rs, ts, config, views, neighbours,
             gripper: GripperModel) -> np.ndarray:
    """Approximate fit cost of template ``pt`` for H poses at once (Rs (H,3,3), ts (H,3)).

    ``neighbours`` (H, K) are the coarse observed points that can fall in the
    ROI (or the gripper) of each pose (index ``len(view.points)``: none); the others
    cannot change its score. ``neighbours`` may also have one row per seed (S, K), used
    by hypotheses h, h + S, ... (the four turns of ``PartMatcher._seed_frames``).
    """
    f32 = np.float32
    c, he = pt.roi.center, pt.roi.half_extents
    scale = len(pt.template.points) / len(pt.sub_points)
    nb = np.ascontiguousarray(neighbours, np.int64)
    return K.prescore(
        view.points32, nb, np.zeros(nb.shape), np.inf,
        np.ascontiguousarray(Rs, f32), np.ascontiguousarray(ts, f32),
        np.array([f32(c[0]), f32(c[1]), f32(c[2])]), np.array([f32(he[0]), f32(he[1]), f32(he[2])]),
        *pt.grid.kernel_args(), _gripper_boxes(gripper, pt.template.width), float(view.weight),
        pt.sub_points32, pt.sub_normals32, np.ascontiguousarray(views, float).reshape(-1, 3),
        *view.grid.kernel_args(), float(scale), float(config.collision_weight),
        np.ascontiguousarray(upright_penalty(pt.template, Rs, config), float))


@dataclass
class Fit:
    cost: float
    n_obs: int
    n_vis: int


def score_pose(pt: PreparedTemplate, obs: ObservedCloud, R, t, config, gripper: GripperModel,
               width=None) -> Fit:
    """The exact fit cost of template ``pt`` with G at (R, t) in W (see the module doc)."""
    width = pt.template.width if width is None else width
    return fit_with_contacts(pt, obs, R, t, config, gripper, float(width))[0]


def fit_with_contacts(pt: PreparedTemplate, obs: ObservedCloud, R, t, config,
                      gripper: GripperModel, score_width: float = -1.0):
    """``(Fit, clearance, width, alignment)``: ``grasp_contacts`` and then ``score_pose`` at
    ``score_width`` (< 0: at the width ``grasp_contacts`` opens to), in one compiled pass."""
    T = float(config.T)
    tpre, tpost = _template_args(pt, T, gripper)
    points, views, grid, memo = observation_args(obs, T)
    fit, n_o, n_vis, clearance, width, alignment = K.fit_pose(
        points, np.ascontiguousarray(R, float), np.ascontiguousarray(t, float), *tpre, views,
        *grid, T, float(config.collision_weight), *tpost, float(config.clearance),
        float(config.contact_tolerance), bool(config.adapt_width), float(score_width), *memo)
    return (Fit(float(fit), int(n_o), int(round(n_vis))), float(clearance), float(width),
            float(alignment))


def _template_args(pt: PreparedTemplate, T: float, gripper: GripperModel):
    """What ``fit_pose`` and ``refine_icp`` take of a template, computed once per template
    (and gripper): ROI, point grid, ICP subsample, scale; the gripper's boxes."""
    def make():
        # The template side is estimated on its ICP subsample, scaled to all its points.
        scale = len(pt.template.points) / len(pt.icp_points)
        tpre = (np.asarray(pt.roi.center, float), np.asarray(pt.roi.half_extents, float),
                *pt.point_grid(T).args(), pt.icp_points, pt.icp_normals, float(scale))
        tpost = (_gripper_boxes(gripper, pt.template.width), _gripper_scalars(gripper),
                 gripper.clip_width(pt.template.width))
        return gripper, tpre, tpost

    # Keyed by the gripper's identity: the value keeps the gripper alive, so that no other
    # gripper takes its id while the memo lives.
    hit = pt.memo(("kernel_args", T, id(gripper)), make)
    return hit[1], hit[2]


def template_bank(templates: list[PreparedTemplate], config, gripper: GripperModel) -> tuple:
    """Every template's arrays end to end, with offsets, for the kernels that score many
    templates or poses in one call (the layout is listed in ``kernels.matching``)."""
    T = float(config.T)
    f32 = np.float32

    def cat(arrays, dtype, shape=(0, 3)):
        arrays = [np.asarray(a, dtype) for a in arrays]
        off = np.cumsum([0] + [len(a) for a in arrays]).astype(np.int64)
        out = np.concatenate(arrays) if arrays else np.zeros(shape, dtype)
        return np.ascontiguousarray(out), off

    sub, sub_off = cat([t.sub_points32 for t in templates], f32)
    subn, _ = cat([t.sub_normals32 for t in templates], f32)
    roi64 = np.array([[*t.roi.center, *t.roi.half_extents] for t in templates], float)
    roi32 = np.array([[f32(v) for v in row] for row in roi64.tolist()], f32)
    grids = [t.grid.kernel_args() for t in templates]
    tvals, tv_off = cat([g[0] for g in grids], f32, (0,))
    pgs = [t.point_grid(T).args() for t in templates]
    pg_sp, pg_off = cat([g[0] for g in pgs], float)
    pg_order, _ = cat([g[5] for g in pgs], np.int64, (0,))
    pg_starts, st_off = cat([g[4] for g in pgs], np.int64, (0,))
    pg_emin, c_off = cat([g[6] for g in pgs], np.int16, (0,))
    pg_dlow, _ = cat([g[7] for g in pgs], float, (0,))
    icp_p, icp_off = cat([t.icp_points for t in templates], float)
    icp_n, _ = cat([t.icp_normals for t in templates], float)
    he_icp = [np.asarray(t.roi.half_extents, float) + T for t in templates]
    return (sub, subn, sub_off, roi32, roi64, tvals, tv_off,
            np.array([g[1] for g in grids], f32), np.array([g[2] for g in grids], f32),
            np.array([g[3] for g in grids], np.int64),
            np.array([_gripper_boxes(gripper, t.template.width) for t in templates], float),
            np.array([_gripper_corners(gripper, t.template.width) for t in templates], float),
            np.array([gripper.clip_width(t.template.width) for t in templates], float),
            np.array([len(t.template.points) / len(t.sub_points) for t in templates], float),
            np.array([len(t.template.points) / len(t.icp_points) for t in templates], float),
            pg_sp, pg_order, pg_off, np.array([g[1] for g in pgs], float),
            np.array([g[2] for g in pgs], float), np.array([g[3] for g in pgs], np.int64),
            pg_starts, st_off, pg_emin, pg_dlow, c_off, icp_p, icp_n, icp_off,
            np.asarray(_gripper_scalars(gripper), float),
            np.array([t.reach for t in templates], float),
            np.array([float(np.linalg.norm(he) + config.icp_reach_margin) for he in he_icp]))


def observation_args(obs: ObservedCloud, T: float):
    """What the kernels take of an observation: points, view points, the point grid and the
    normals' memo (normals, known, neighbours, centroid); once per observation."""
    def make():
        g = obs.point_grid(T)
        n, known = obs.normal_memo()
        return (g.points, view_array(obs), g.args(),
                (n, known, int(min(obs.normal_neighbours, len(obs.points))),
                 np.asarray(obs.centroid, float)))

    return obs.memo(("kernel_args", T), make)


def collision_free(points, Rs, ts, width, config, gripper: GripperModel, table_z,
                   pregrasp_distance: float) -> np.ndarray:
    """Mask of poses whose gripper holds (almost) no observed point and clears the table,
    at the grasp and at the pre-grasp (a cheap version of the filter's main checks)."""
    # World z of the box corners at the grasp and the pre-grasp: q . (row z of R) + t_z.
    return K.collision_free(np.ascontiguousarray(points, float), np.ascontiguousarray(Rs, float),
                            np.ascontiguousarray(ts, float), _gripper_boxes(gripper, width),
                            int(config.max_points_in_gripper), table_z is not None,
                            float(table_z) if table_z is not None else 0.0,
                            _gripper_corners(gripper, width), float(pregrasp_distance))


def grasp_contacts(pt: PreparedTemplate, obs: ObservedCloud, R, t, config,
                   gripper: GripperModel):
    """Where the pads would close: (clearance per side, opening to use, contact alignment).

    Clearance is the free space beside the observed part between the open
    fingers; with ``adapt_width`` the opening grows (up to the stroke) to keep
    ``config.clearance``. Alignment is the mean |n . x_G| of the observed
    surface where a pad would first touch it, on the better-seen side: 1 when
    the pads close square onto the surface, small when they would squeeze an
    edge or a corner.
    """
    _, clearance, width, alignment = fit_with_contacts(pt, obs, R, t, config, gripper)
    return clearance, width, alignment
