"""The whole planning pipeline as plain Python: raw cloud in, ranked collision-free grasps out.

``GraspPlanner(dictionary, config).plan(points, camera_positions)`` observes
the cloud once (``observation.observe``: workspace crop, table removal,
voxel averaging, what each camera saw), runs the configured generator
(``generators``) on that one ``ObservedCloud``, and filters the candidates
(``filtering``) against the same observation and the static scene.
``systems.planner.PartGraspPlanner`` is this in a Drake ``LeafSystem``.

Facts about the world come in the ``PlannerConfig`` (``planner_config``: the
table, the gripper, the executor's motion, the workspace) or, for the cameras,
with each plan; ``systems.planner.planner_config_for`` derives them from a
``SceneConfig``.
"""

from __future__ import annotations

import logging
import time
from dataclasses import replace

import numpy as np

from .contacts import (centred_opening, contact_angle, fits_between,  # noqa: F401 (API)
                       lever_arm, lever_arms, lowered_pose, pad_coverage)
from ..learn.dictionary import PartDictionary
from .filtering import GraspFilter, StaticScene
from .generators import LEARNED, make_generator
from .ranking import FallbackConfig, RankingConfig  # noqa: F401 (re-exported)
from .kernels.warmup import warm_up
from .observation import ObservedCloud, observe
from .config import (INVALID_INPUT, NO_GRASP, PLANNED,  # noqa: F401 (re-exported)
                             PlannerConfig, PlannerStatus, StaticModel, Workspace,
                             planner_config_from_mapping)
from .segmentation import split_observation
from .unseen import guess_view_point, unseen_points

log = logging.getLogger(__name__)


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


def _pose_key(k) -> tuple:
    """What makes two candidates the same grasp: generator, pose and opening."""
    return k.method, np.asarray(k.X_WG, float).tobytes(), float(k.width)


class GraspPlanner:
    """Plans grasps on clouds with one prepared generator and filter (see the module doc).

    ``dictionary`` is a ``PartDictionary``; ``None`` means the shipped default
    (``PartDictionary.default()``) for the methods that need one. Build once;
    ``plan`` per cloud.
    """

    def __init__(self, dictionary=None, config: PlannerConfig | None = None):
        self.config = config or PlannerConfig()
        self.config.validate()
        c = self.config
        if c.method in LEARNED and dictionary is None:
            dictionary = PartDictionary.default()
        self.dictionary = dictionary
        self.generator = make_generator(c.method, dictionary, c.matching, c.baselines,
                                        c.gripper, c.motion.pregrasp_distance)
        # Geometric candidates for when no part fits well (see FallbackConfig).
        self.fallbacks = ([make_generator(m, None, c.matching, c.baselines, c.gripper,
                                          c.motion.pregrasp_distance)
                           for m in c.fallback.methods] if c.method in LEARNED else [])
        scene = None
        if c.check_static_scene:
            scene = StaticScene(c.gripper, c.table_z,
                                [(m.model, m.X_WM()) for m in c.static_models],
                                margin=c.filtering.margin)
        self.filter = GraspFilter(c.filtering, scene, c.gripper, c.motion, c.table_z)
        warm_up()  # compile the planning kernels now (once per process), not in a plan

    def observe(self, cloud, camera_poses=None):
        """``(obs, status)``: the observation of ``cloud``, or None and the status saying why."""
        c = self.config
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
        obs, counts = observe(p, c.observation, table_z=c.table_z,
                              workspace=c.workspace.box(c.table_z), view_points=views,
                              occlusion=c.matching.occlusion_weight > 0)
        base["n_object_points"] = counts["object"]
        if obs is not None and not len(views) and c.unseen.guess_view_when_blind:
            # Blind: plan as if the camera stood where the seen faces turn to.
            view = guess_view_point(obs, c.unseen)
            obs = ObservedCloud.from_points(obs.points, [view], c.table_z,
                                            c.matching.occlusion_weight > 0, c.observation,
                                            obs.n_raw)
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

    def plan(self, cloud, camera_poses=None, avoid=None):
        """``(candidates, status)`` for a cloud in W; never raises on a bad cloud. ``avoid``
        (M, 3): where grasps already failed (clutter: those objects are tried last)."""
        t0 = time.perf_counter()
        try:
            cands, status = self._plan(cloud, camera_poses, avoid)
        except Exception as e:  # never let a bad cloud take a simulation down
            log.warning("planning failed", exc_info=True)
            cands, status = [], PlannerStatus(INVALID_INPUT, f"planning failed: {e}")
        ms = (time.perf_counter() - t0) * 1e3
        return cands, replace(status, planning_ms=ms)

    def _rank(self, candidates, com):
        """Adds the shared preferences (``RankingConfig``) to the rank keys, and sorts."""
        w = self.config.ranking.torque_weight
        if not candidates:
            return []
        arms = lever_arms([c.X_WG for c in candidates], com).tolist()
        out = [replace(c, lever_arm=arm, rank_key=c.rank_key + w * arm / 0.1)
               for c, arm in zip(candidates, arms)]
        return sorted(out, key=lambda c: c.rank_key)

    def _plan(self, cloud, camera_poses, avoid=None):
        obs, status = self.observe(cloud, camera_poses)
        if obs is None:
            return [], status
        if self.config.segmentation.enabled:
            segments = split_observation(obs, self.config.segmentation, avoid)
            if len(segments) > 1:
                return self._plan_segments(obs, segments, status)
        return self._plan_on(obs, obs.points, None, status)

    def _unseen(self, obs):
        return unseen_points(obs, config=self.config.unseen) \
            if self.config.filtering.check_unseen else np.zeros((0, 3))

    def _plan_segments(self, obs, segments, status):
        """Clutter: each segment in turn (most clearance first) is the object, every point
        and the unseen space behind every segment the obstacles. The first segment whose
        best grasp fits well is taken; failing that, the best-ranked grasp of any, an
        object where a grasp already failed only when no other has one."""
        unseen = [self._unseen(seg) for seg, _, _ in segments]
        everywhere = np.concatenate(unseen)
        status = replace(status, n_segments=len(segments))
        good = self.config.fallback.max_score
        best = {False: None, True: None}  # per "near a failed grasp"
        for k, (seg, clear, near) in enumerate(segments):
            cands, st = self._plan_on(seg, obs.points, everywhere, status, unseen[k])
            st = replace(st, segments_planned=k + 1,
                         clearance=None if not np.isfinite(clear) else clear)
            if cands and (self.config.method not in LEARNED or cands[0].score <= good):
                return cands, st
            b = best[near]
            if b is None or (cands and (not b[0] or cands[0].rank_key < b[0][0].rank_key)):
                best[near] = (cands, st)
        chosen = best[False] if best[False] is not None and best[False][0] else (
            best[True] if best[True] is not None and best[True][0] else
            best[False] or best[True])
        return chosen[0], replace(chosen[1], segments_planned=len(segments))

    def _holds(self, obs, k) -> int:
        """Whether ``k``'s contacts can hold: 0 yes (``contacts.pad_coverage`` and
        ``contacts.contact_angle`` within limits, or not checked), 1 cannot say (too few
        observed points face the pads), 2 no."""
        c = self.config
        limit, cover = c.filtering.max_contact_angle_deg, c.filtering.min_pad_coverage
        if cover is not None and pad_coverage(obs, k.X_WG, k.width, c.gripper) < cover:
            return 2
        a = None if limit is None else contact_angle(obs, k.X_WG, k.width, c.gripper)
        if a is None:
            return 0 if limit is None else 1
        return 0 if a <= limit else 2

    def _holding_first(self, obs, candidates, obstacles, unseen_all, body):
        """The filter's result over more candidates (lowered: ``_lower_all``), those whose
        contacts can hold (``_holds``) first, then those it cannot say, then the others,
        each in rank order; and the first one's ``_holds`` (None: none accepted)."""
        c = self.config
        result = self.filter.filter(candidates, obstacles, 4 * c.max_candidates, unseen_all)
        result = replace(result, accepted=self._lower_all(result.accepted, body, obstacles,
                                                          unseen_all))
        tier = [self._holds(obs, k) for k in result.accepted]
        ranked = sorted(zip(tier, range(len(tier)), result.accepted), key=lambda e: e[:2])
        return (replace(result, accepted=[k for _, _, k in ranked][:c.max_candidates]),
                ranked[0][0] if ranked else None)

    def _geometric(self, obs, com):
        """The geometric generators' grasps on ``obs``, ranked (``_rank``) and scaled by
        ``FallbackConfig.weight`` behind ``max_score``: behind the good part fits."""
        fb = self.config.fallback
        extra = self._rank([g for gen in self.fallbacks for g in gen(obs)], com)
        return [replace(g, rank_key=fb.max_score + fb.weight * g.rank_key) for g in extra]

    def _second_look(self, obs, candidates, obstacles, result, com):
        """``result`` with the grasps that are not poor and pass the filter without the
        unseen space put first (``FallbackConfig.second_look``), marked
        ``unseen_ignored``: ``candidates`` and the geometric generators' grasps proposed
        again on the seen points alone (a slot beside a handle is found on them)."""
        c, fb = self.config, self.config.fallback
        hidden, obs.unseen = obs.unseen, np.zeros((0, 3))
        try:
            extra = self._geometric(obs, com)
        finally:
            obs.unseen = hidden
        # A grasp proposed both times is filtered (and listed) once. Without the guess
        # behind, the body seen between the fingers must at least leave them room: one
        # seen reaching the stroke's ends goes on out of sight (a lip, a lamp shade).
        known = {_pose_key(k) for k in candidates}
        f = c.filtering
        good = sorted((k for k in candidates + [g for g in extra if _pose_key(g) not in known]
                       if not fb.poor(k) and fits_between(
                           obs.points, k.X_WG, c.gripper, f.centring_clearance or 0.0,
                           f.max_centring)), key=lambda k: k.rank_key)
        relaxed = self.filter.filter(good, obstacles, c.max_candidates, None) if good else None
        if relaxed is None or not relaxed.accepted:
            return result
        first = [replace(k, unseen_ignored=True) for k in relaxed.accepted]
        return replace(result, accepted=(first + result.accepted)[:c.max_candidates])

    def _lower_all(self, accepted, body, obstacles, unseen_all, seen=None):
        """``accepted`` with each grasp centred on the body between its fingers
        (``_centred``), then lowered (``_lowered``); learned methods only (the baselines
        stay as defined). Grasps accepted without the unseen space (``unseen_ignored``)
        are refined against the ``seen`` points alone."""
        if self.config.method not in LEARNED:
            return accepted
        out = []
        for k in accepted:
            b, u = (seen, None) if k.unseen_ignored and seen is not None else (body, unseen_all)
            out.append(self._lowered(self._centred(k, b, obstacles, u), b, obstacles, u))
        return out

    def _centred(self, k, body, obstacles, unseen_all):
        """``k`` moved along its closing line and opened to clear both ends of ``body``
        between its fingers (``contacts.centred_opening``), if the filter passes it there;
        failing that opened alone; else ``k``."""
        c, f = self.config.filtering, self.filter
        if c.centring_clearance is None:
            return k
        for max_shift in (c.max_centring, 0.0):
            got = centred_opening(body, k.X_WG, k.width, self.config.gripper,
                                  c.centring_clearance, max_shift)
            if got is None:
                continue
            shift, width = got
            X = np.array(k.X_WG, float)
            X[:3, 3] += shift * X[:3, 0]
            if f.check(X, width, obstacles, unseen_all) is None:
                return replace(k, X_WG=X, width=width, centred=shift)
        return k

    def _lowered(self, k, body, obstacles, unseen_all):
        c, f = self.config, self.filter
        if c.filtering.max_lowering <= 0:
            return k
        got = lowered_pose(k.X_WG, k.width, body,
                           lambda X: f.check(X, k.width, obstacles, unseen_all) is None,
                           f.tip_height(k.X_WG, k.width), c.table_z,
                           c.filtering.tip_clearance, c.filtering.max_lowering, c.gripper)
        return k if got is None else replace(k, X_WG=got[0], lowered=got[1])

    def _plan_on(self, obs, obstacles, unseen_all, status, unseen=None):
        """Candidates on ``obs`` filtered against ``obstacles`` (observed points) and the
        unseen space (``unseen_all``; default: ``obs``'s own)."""
        c = self.config
        # Space no camera saw behind the object: an obstacle for fingers and palm, and
        # (with what was seen) the estimate of where the mass is.
        if unseen is None:
            unseen = self._unseen(obs)
        alone = unseen_all is None  # one object, not a segment among others
        if alone:
            unseen_all = unseen
        obs.unseen = unseen  # for generators that reason about thickness (edge-pinch)
        com = np.concatenate([obs.points, unseen]).mean(axis=0)
        candidates = self._rank(self.generator(obs), com)
        result = self.filter.filter(candidates, obstacles, c.max_candidates, unseen_all)
        fb = c.fallback

        poor = fb.poor

        def join(candidates):
            # Geometric grasps join in, ranked behind the good part fits, all through the
            # same filter; the poor go behind those that are not (``fb.penalty``).
            scored = [(k, fb.penalty(k)) for k in candidates + self._geometric(obs, com)]
            return sorted([replace(k, rank_key=k.rank_key + d) if d else k for k, d in scored],
                          key=lambda k: k.rank_key)

        joined = False
        if self.fallbacks and (not result.accepted or poor(result.accepted[0])):
            # No part fits well, the best one levers the object about the pads, or every
            # part grasp collides.
            candidates, joined = join(candidates), True
            result = self.filter.filter(candidates, obstacles, c.max_candidates, unseen_all)
        if not candidates:
            return [], replace(status, code=NO_GRASP,
                                message="no grasp hypothesis fits the cloud")
        body = np.concatenate([obs.points, unseen])
        judged = (c.filtering.max_contact_angle_deg is not None
                  or c.filtering.min_pad_coverage is not None)
        if self.fallbacks and fb.second_look and alone and not judged and len(unseen) and \
                (not result.accepted or poor(result.accepted[0])):
            result = self._second_look(obs, candidates, obstacles, result, com)
        if result.accepted and judged:
            result, first = self._holding_first(obs, candidates, obstacles, unseen_all, body)
            if self.fallbacks and not joined and first == 2:
                # No part grasp's contacts can hold (objects lying in a pile, met by
                # prototypes of upright ones): the geometric grasps join in too.
                candidates = join(candidates)
                result, _ = self._holding_first(obs, candidates, obstacles, unseen_all, body)
        elif result.accepted:
            result = replace(result, accepted=self._lower_all(result.accepted, body,
                                                              obstacles, unseen_all,
                                                              obs.points))
        n = len(candidates)
        if not result.accepted:
            counts = ", ".join(f"{k} {v}" for k, v in sorted(result.counts.items()))
            return [], replace(status, code=NO_GRASP, n_candidates=n, rejections=result.counts,
                                message=f"all {n} candidates rejected ({counts})")
        return result.accepted, replace(status, code=PLANNED, n_candidates=n,
                                         rejections=result.counts,
                                         message=f"{len(result.accepted)} grasps",
                                         chosen_method=result.accepted[0].method)
