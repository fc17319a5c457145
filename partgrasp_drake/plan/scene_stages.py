"""The planner's scene stages, run once per plan (see ``state`` for the contract):

- ``observe``: the raw cloud cropped to the workspace, the table removed, voxel-averaged,
  with what each camera saw (``observation.observe``); blind, the view is guessed;
- ``segment``: clutter, the observation split into objects (``segmentation``);
- ``unseen``: the space no camera saw behind each object (``unseen.unseen_points``);
- ``choose``: the grasps of the object to grasp, and the plan's status.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from .config import INVALID_INPUT, NO_GRASP, PLANNED, PlannerStatus
from .generators import LEARNED
from .observation import ObservedCloud, observe
from .segmentation import split_observation
from .state import PlanState, Stage, Target, with_unseen
from .unseen import guess_view_point, unseen_points


def points_array(cloud) -> np.ndarray:
    """(N, 3) points of a Drake ``PointCloud`` (anything with ``xyzs()``) or an array-like.

    A Drake cloud's points are a view of its float32 storage, not a float64 copy:
    ``observe`` reads them once, as they are (2 million points: 24 MB, not 48 more).
    """
    if hasattr(cloud, "xyzs"):
        return np.asarray(cloud.xyzs()).T
    a = np.asarray(cloud, dtype=float)
    if a.ndim != 2 or a.shape[1] != 3:
        raise ValueError(f"expected an (N, 3) array of points, got shape {a.shape}")
    return a


def camera_positions(camera_poses) -> np.ndarray:
    """(K, 3) positions of cameras given as ``RigidTransform``s or 4x4 poses ``X_WC``."""
    out = []
    for X in camera_poses:
        if hasattr(X, "translation"):
            out.append(np.asarray(X.translation(), float))
        else:
            X = np.asarray(X, float)
            if X.shape != (4, 4):
                raise ValueError(f"a camera pose must be a RigidTransform or 4x4, got {X.shape}")
            out.append(X[:3, 3])
    p = np.asarray(out, float).reshape(-1, 3)
    if not np.all(np.isfinite(p)):
        raise ValueError("a camera pose is not finite")
    return p


class Observe(Stage):
    """The object points of the cloud, or a status saying why there are none."""

    name, scope = "observe", "scene"

    def run(self, state: PlanState) -> PlanState:
        obs, status = observe_cloud(state.config, state.cloud, state.camera_poses)
        return state.but(obs=obs, status=status, done=obs is None)

    def counts(self, before, after):
        return after.status.n_input, after.status.n_points


def observe_cloud(c, cloud, camera_poses):
    """``(obs, status)`` for planner config ``c``: the observation, or None and why."""
    try:
        p = points_array(cloud)
        views, source = (camera_positions(camera_poses), "camera_poses") \
            if camera_poses is not None else (np.asarray(c.view_points, float), "config")
    except ValueError as e:
        return None, PlannerStatus(INVALID_INPUT, str(e))
    views = views.reshape(-1, 3)
    source = source if len(views) else "none"
    base = dict(n_input=len(p), view_source=source)
    if len(p) == 0:
        return None, PlannerStatus(INVALID_INPUT, "the point cloud is empty", **base)
    occlusion = c.matching.occlusion_weight > 0
    obs, counts = observe(p, c.observation, table_z=c.table_z,
                          workspace=c.workspace.box(c.table_z), view_points=views,
                          occlusion=occlusion)
    base["n_object_points"] = counts["object"]
    if obs is not None and not len(views) and c.unseen.guess_view_when_blind:
        # Blind: plan as if the camera stood where the seen faces turn to.
        view = guess_view_point(obs, c.unseen)
        obs = ObservedCloud.from_points(obs.points, [view], c.table_z, occlusion,
                                        c.observation, obs.n_raw)
        base["view_source"] = "estimated"
    if obs is not None:
        lo, hi = obs.bounds
        return obs, PlannerStatus(PLANNED, "", n_points=len(obs.points),
                                  bounds_min=tuple(lo), bounds_max=tuple(hi), **base)
    if counts["finite"] == 0:
        return None, PlannerStatus(INVALID_INPUT,
                                   f"all {len(p)} points are NaN or infinite", **base)
    if counts["in_workspace"] == 0:
        lo, hi = c.workspace.box(c.table_z)
        return None, PlannerStatus(
            NO_GRASP, f"the cloud lies outside the workspace (none of its "
            f"{counts['finite']} finite points within {np.round(lo, 3).tolist()} .. "
            f"{np.round(hi, 3).tolist()} m)", **base)
    return None, PlannerStatus(
        NO_GRASP, f"only {counts['object']} object points above the table in the "
        f"workspace (need {c.observation.min_points})", **base)


def whole(state: PlanState) -> tuple:
    """The targets of ``state``: the whole observation as one object when none are set."""
    return state.targets or (Target(state.obs, state.obs.points),)


class Segment(Stage):
    """Clutter: one target per segment, most clearance first, those near a failed grasp
    last; every observed point stays an obstacle (``segmentation.split_observation``).
    One segment, or segmentation off: the whole observation is the target."""

    name, scope = "segment", "scene"

    def run(self, state: PlanState) -> PlanState:
        cfg = state.config.segmentation
        if not cfg.enabled:
            return state
        segments = split_observation(state.obs, cfg, state.avoid)
        if len(segments) <= 1:
            return state
        pts = state.obs.points
        targets = tuple(Target(seg, pts, alone=False, clearance=clear, near_failure=near)
                        for seg, clear, near in segments)
        return state.but(targets=targets,
                         status=replace(state.status, n_segments=len(segments)))

    def counts(self, before, after):
        return 1, len(whole(after))


class Unseen(Stage):
    """Each target's guessed unseen space (``planner.unseen``), an obstacle for fingers and
    palm and, with what was seen, the estimate of where the mass is. Among segments every
    segment's unseen space is an obstacle to each. ``filtering.check_unseen`` off: none."""

    name, scope = "unseen", "scene"

    def run(self, state: PlanState) -> PlanState:
        c = state.config
        targets = whole(state)
        unseen = [unseen_points(t.obs, config=c.unseen) if c.filtering.check_unseen
                  else np.zeros((0, 3)) for t in targets]
        everywhere = np.concatenate(unseen) if not targets[0].alone else None
        return state.but(targets=tuple(
            replace(t, obs=with_unseen(t.obs, u), unseen=u,
                    unseen_all=u if t.alone else everywhere)
            for t, u in zip(targets, unseen)))

    def counts(self, before, after):
        return len(whole(after)), sum(len(t.unseen) for t in after.targets)


def outcome(state: PlanState, status: PlannerStatus):
    """``(grasps, status)`` of one target's final state."""
    n = len(state.candidates)
    if not n:
        return [], replace(status, code=NO_GRASP, message="no grasp hypothesis fits the cloud")
    if not state.accepted:
        counts = ", ".join(f"{k} {v}" for k, v in sorted(state.rejections.items()))
        return [], replace(status, code=NO_GRASP, n_candidates=n,
                           rejections=dict(state.rejections),
                           message=f"all {n} candidates rejected ({counts})")
    return list(state.accepted), replace(
        status, code=PLANNED, n_candidates=n, rejections=dict(state.rejections),
        message=f"{len(state.accepted)} grasps", chosen_method=state.accepted[0].method)


class Choose(Stage):
    """The grasps of the target to grasp. One object: its grasps. Segments: the first whose
    best grasp fits well (fit cost at most ``fallback.max_score``; a grasp with no fit cost,
    ``score`` None, counts as fitting: it was ranked first over the part fits); failing
    that, the best-ranked grasp of any, a segment near a failed grasp only when no other
    has one."""

    name, scope = "choose", "scene"

    def settles(self, result: PlanState) -> bool:
        """Whether planning may stop at this target (later segments are not planned)."""
        if result.target.alone or not result.accepted:
            return result.target.alone
        best = result.accepted[0]
        return best.score is None or best.score <= result.config.fallback.max_score \
            or result.config.method not in LEARNED

    def run(self, state: PlanState) -> PlanState:
        outcomes = []
        for r in state.results:
            st = state.status
            if not r.target.alone:
                st = replace(st, segments_planned=r.index + 1,
                             clearance=r.target.clearance
                             if np.isfinite(r.target.clearance) else None)
            outcomes.append(outcome(r, st))
        if len(state.results) == 1 and state.results[0].target.alone:
            return _chosen(state, *outcomes[0])
        if self.settles(state.results[-1]) and outcomes[-1][0]:
            return _chosen(state, *outcomes[-1])
        best = {False: None, True: None}  # per "near a failed grasp"
        for r, (cands, st) in zip(state.results, outcomes):
            b = best[r.target.near_failure]
            if b is None or (cands and (not b[0] or cands[0].rank_key < b[0][0].rank_key)):
                best[r.target.near_failure] = (cands, st)
        chosen = best[False] if best[False] is not None and best[False][0] else (
            best[True] if best[True] is not None and best[True][0] else
            best[False] or best[True])
        return _chosen(state, chosen[0], replace(chosen[1],
                                                 segments_planned=len(state.results)))

    def counts(self, before, after):
        return sum(len(r.accepted) for r in before.results), len(after.accepted)


def _chosen(state, grasps, status):
    return state.but(accepted=tuple(grasps), status=status)
