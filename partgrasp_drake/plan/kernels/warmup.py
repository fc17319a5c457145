"""Compiling the planning kernels before the first plan: ``warm_up()``.

numba compiles a kernel on its first call (and caches it on disk, so that later
processes only load it). ``GraspPlanner`` calls ``warm_up`` once per process,
which runs every kernel on a small synthetic scene -- a cylinder on a table
seen by one camera, one template fitted to it, the filter's point tests --
with the argument types planning uses (a Drake cloud's read-only float32
points, float64 arrays), so that no plan pays for compilation.
"""

from __future__ import annotations

import numpy as np

_done = False


def _cylinder(n_around=48, n_up=20, radius=0.03, height=0.1):
    a = np.linspace(0, 2 * np.pi, n_around, endpoint=False)
    z = np.linspace(0.005, height, n_up)
    A, Z = np.meshgrid(a, z)
    p = np.column_stack([radius * np.cos(A.ravel()), radius * np.sin(A.ravel()), Z.ravel()])
    n = np.column_stack([np.cos(A.ravel()), np.sin(A.ravel()), np.zeros(A.size)])
    return p, n


def warm_up() -> None:
    """Compiles (or loads from numba's cache) every planning kernel, once per process."""
    global _done
    if _done:
        return
    _done = True
    from ..filtering import GraspFilter
    from ...world.gripper import DEFAULT_GRIPPER
    from ..matching import MatchingConfig, PartMatcher
    from ..observation import ObservationConfig, crop_and_voxelize, observe, voxel_downsample
    from ..unseen import unseen_points
    from ...learn.parts import ROI
    from ..scoring import (CoarseView, TemplateStack, collision_free, grasp_contacts,
                          prescore_visible_all, score_pose)
    from ..templates import Template, prepare_template

    view = np.array([[0.45, 0.0, 0.45]])
    p, _ = _cylinder()
    table = np.column_stack([np.repeat(np.linspace(-0.1, 0.1, 30), 30),
                             np.tile(np.linspace(-0.1, 0.1, 30), 30), np.zeros(900)])
    raw = np.vstack([p, table, [[np.nan, 0, 0]]])
    lo, hi = np.full(3, -0.6), np.full(3, 0.6)
    # A Drake cloud's points (read-only float32) and plain arrays, through observe.
    drake_like = np.ascontiguousarray(raw, np.float32)
    drake_like.setflags(write=False)
    for cloud in (drake_like, raw):
        crop_and_voxelize(cloud, lo, hi, 0.0, 0.006, 0.005)
    obs, _ = observe(drake_like, ObservationConfig(min_points=10), table_z=0.0,
                     workspace=(lo, hi), view_points=view)
    voxel_downsample(obs.points, 0.008)
    # A matcher of one template: the cylinder's side as seen by a gripper closing across it.
    tp, tn = _cylinder(24, 10, 0.03, 0.06)
    tp = tp[:, [0, 2, 1]] - [0.0, 0.03, 0.0]            # its axis along y of G, in front
    tn = tn[:, [0, 2, 1]]
    roi = ROI("warm_up", (0.0, 0.0, 0.0), (0.04, 0.04, 0.04))
    t = Template(tp, tn, roi, 0.07, 0, "parallel", "warm-up", np.array([0.0, -1.0, 0.0]))
    cfg = MatchingConfig()
    m = PartMatcher([t], cfg, DEFAULT_GRIPPER)
    cands = m.match(obs)
    pt = prepare_template(t, cfg, np.random.default_rng(cfg.seed))  # the matcher's, again
    # The batched shortlist (run only with many templates) and single-pose scores.
    view_c = CoarseView(obs, cfg)
    seeds = np.arange(min(4, len(obs.points)))
    frames = np.repeat(np.eye(3)[None], 4 * len(seeds), axis=0)  # seed frames' type, (4S, 3, 3)
    prescore_visible_all(TemplateStack.of([pt], cfg.shortlist_points), view_c, frames,
                         obs.points[seeds], cfg, obs.view_points)
    R, tr = (cands[0].X_WG[:3, :3], cands[0].X_WG[:3, 3]) if cands else (np.eye(3), obs.centroid)
    score_pose(pt, obs, R, tr, cfg, DEFAULT_GRIPPER)
    grasp_contacts(pt, obs, R, tr, cfg, DEFAULT_GRIPPER)
    collision_free(view_c.points, R[None], tr[None], 0.07, cfg, DEFAULT_GRIPPER, None, 0.1)
    obs.local_frames(seeds)
    obs.normals_at(seeds)
    # The filter's point tests, with the table and the unseen space.
    X = np.eye(4)
    X[:3, :3], X[:3, 3] = R, tr
    GraspFilter().check(X, 0.07, obs.points)
    GraspFilter(table_z=-1.0).check(X, 0.07, obs.points, unseen_points(obs))
    from ..filtering import StaticScene

    scene = StaticScene()
    scene.collides(X, 0.07)
    scene.all_clear([X, X], 0.07)
    # The filter's bracketed counts (``filter_counts``; the unseen one runs only when the
    # checks before it pass) and the refine stage's and the features' pre-selection.
    from ..contacts import near_indices
    import partgrasp_drake.plan.kernels.posed as KP

    KP.posed_swept_counts(obs.points, np.ascontiguousarray(R, float),
                          np.ascontiguousarray(tr, float), np.zeros((1, 3)), np.ones((1, 3)),
                          np.array([0.0, 0.0, -1.0]), 0.1, 1e-9)
    near_indices(obs.points, R, tr, np.zeros(3), np.full(3, 0.05))
    # The geometric generators' loops.
    from ..generators.bar_pinch import bar_pinch_grasps
    from ..generators.antipodal import antipodal_grasps
    from ..generators.edge_pinch import edge_pinch_grasps

    bar_pinch_grasps(obs)
    antipodal_grasps(obs)
    edge_pinch_grasps(obs)
