"""The planner's ``reachability`` stage: only grasps the robot arm can reach go on.

``Reachability`` is an object stage that runs last, just before ``choose``
(``plan.pipeline.stages_for`` adds it when ``PlannerConfig.reachability`` is set). For
each accepted grasp in rank order it asks the arm (``ik.ArmKinematics``, built from the
``ReachabilityConfig`` on first use) for collision-free joint positions at the grasp, the
pre-grasp and the lift (``PlannerConfig.motion``: ``pregrasp_distance``,
``lift_height``) and, with ``line_spacing``, the straight moves between them,
warm-started from the last grasp it reached in this plan and from home; the grasp's
half-turn twin is tried when the grasp is not reachable (``use_gripper_symmetry``: the
twin replaces it). A grasp with no solution is rejected as ``unreachable``; one whose arm
links come within ``cloud_clearance`` of the observed points as ``arm_collision``; both
counts join the filter's in ``status.rejections``.

A rejected grasp is not given up yet: the same grasp turned about its closing line
(``turns_deg``) keeps its contacts and moves the hand; turned about the vertical through
G (``yaw_turns_deg``) the hand comes from another side of the same place (a stem, a
neck: from the arm's side). The turns the planner's filter accepts join the grasps still
to check: with a ranker (``scorer``: the plan's ``PredictedRank``) each is scored and
checked in order of predicted success among the others, the most likely to hold that the
arm reaches first; without one, right after the grasp they turn. Every grasp checked, a
turn as much as a candidate, counts toward ``max_checks``, so the stage's cost stays
bounded. It stops at ``keep`` reachable grasps; when the filter's accepted grasps run out
first, it asks the filter (memoised) for more, refined as ``refine`` refines them.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..plan.state import PlanState, Stage
from .config import ReachabilityConfig

_FLIP = np.diag([-1.0, -1.0, 1.0, 1.0])  # half turn about z of G


def turned_about_vertical(X_WG, angle_deg: float) -> np.ndarray:
    """``X_WG`` turned by ``angle_deg`` about the world's vertical through G's origin."""
    a = np.radians(angle_deg)
    c, s = np.cos(a), np.sin(a)
    X = np.array(X_WG, float)
    X[:3, :3] = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]) @ X[:3, :3]
    return X


def turned_about_closing_line(X_WG, angle_deg: float) -> np.ndarray:
    """``X_WG`` turned by ``angle_deg`` about x of G through its origin: the pads stay on
    the closing line, the approach direction z turns toward -y of G (positive angles)."""
    a = np.radians(angle_deg)
    c, s = np.cos(a), np.sin(a)
    R = np.eye(4)
    R[1:3, 1:3] = [[c, -s], [s, c]]
    return np.asarray(X_WG, float) @ R


class Reachability(Stage):
    """Rejects the grasps the arm cannot reach (see the module doc). ``config``: the robot
    (default: the plan's ``PlannerConfig.reachability``); ``kinematics``: a prepared
    ``ArmKinematics`` to use instead of building one; ``scorer``: what scores turned
    grasps (``predict(state, candidates)``: their predicted success), or None."""

    name = "reachability"

    def __init__(self, config: ReachabilityConfig | None = None, kinematics=None,
                 scorer=None):
        self.config, self._kinematics, self.scorer = config, kinematics, scorer

    def kinematics(self, planner_config):
        """The ``ArmKinematics`` for ``planner_config`` (built once)."""
        if self._kinematics is None:
            from .ik import ArmKinematics

            rc = self.config or planner_config.reachability
            self._kinematics = ArmKinematics(
                rc, static_models=[(m.model, m.X_WM()) for m in planner_config.static_models],
                table_z=planner_config.table_z, gripper=planner_config.gripper)
        return self._kinematics

    def run(self, state: PlanState) -> PlanState:
        c = state.config
        rc = self.config or c.reachability
        if rc is None or not state.accepted:
            return state
        kin = self.kinematics(c)
        obstacles = state.target.obstacles
        kept, seen, counts, last = [], set(), {"unreachable": 0, "arm_collision": 0}, None
        # The grasps to check, in order, each with whether it is a turn of another.
        pool, asked, checks = [(k, False) for k in state.accepted], False, 0
        while len(kept) < rc.keep and checks < rc.max_checks:
            if not pool:
                if asked:
                    break
                pool = [(k, False) for k in self._more(state, seen, rc.max_checks)]
                asked = True
                continue
            k, turn = pool.pop(0)
            checks += 1
            if not turn:
                seen.add(_key(k))
            got, why = self._reach(kin, rc, c.motion, k, obstacles, last)
            if got is None:
                counts[why] += 1
                if not turn and (rc.turns_deg or rc.yaw_turns_deg):
                    pool = self._with_turns(state, rc, k, pool)
                continue
            kept.append(got[0])
            last = got[1].grasp
        rejections = dict(state.rejections)
        for why, n in counts.items():
            if n:
                rejections[why] = rejections.get(why, 0) + n
        return state.but(accepted=tuple(kept), rejections=rejections)

    def _with_turns(self, state: PlanState, rc, k, pool: list) -> list:
        """``pool`` with the turns of ``k`` that pass the plan's filter (see the module
        doc)."""
        t = state.target
        unseen = None if k.unseen_ignored else t.unseen_all
        turns = []
        poses = [turned_about_closing_line(k.X_WG, s * a) for a in rc.turns_deg
                 for s in (1, -1)]
        poses += [turned_about_vertical(k.X_WG, s * a) for a in rc.yaw_turns_deg
                  for s in ((1,) if a >= 180 else (1, -1))]
        for X in poses:
            if state.context.filter.check(X, k.width, t.obstacles, unseen) is None:
                turns.append(replace(k, X_WG=X))
        if not turns:
            return pool
        if self.scorer is None:
            return [(v, True) for v in turns] + pool
        p = self.scorer.predict(state, turns)
        turns = [replace(v, predicted_success=float(q)) for v, q in zip(turns, p)]
        turns.sort(key=lambda v: -v.predicted_success)  # stable: smaller turns first on ties
        out, i = [], 0
        for entry in pool:
            q = entry[0].predicted_success
            while i < len(turns) and (q is None or turns[i].predicted_success > q):
                out.append((turns[i], True))
                i += 1
            out.append(entry)
        return out + [(v, True) for v in turns[i:]]

    def counts(self, before, after):
        return len(before.accepted), len(after.accepted)

    @staticmethod
    def _reach(kin, rc, motion, k, obstacles, last):
        """((candidate, Reach), None) or (None, reason) for candidate ``k``."""
        twins = [np.asarray(k.X_WG, float)]
        if rc.use_gripper_symmetry:
            twins.append(twins[0] @ _FLIP)
        why = "unreachable"
        for X in twins:
            r = kin.reach(X, motion.pregrasp_distance, motion.lift_height, seeds=[last],
                          line_spacing=rc.line_spacing)
            if r is None:
                continue
            if rc.cloud_clearance is not None and any(
                    kin.hits_points(q, obstacles) for q in (r.grasp, r.pregrasp, r.lift)):
                why = "arm_collision"
                continue
            return (k if X is twins[0] else replace(k, X_WG=X), r), None
        return None, why

    @staticmethod
    def _more(state: PlanState, seen: set, n: int) -> list:
        """Up to ``n`` filtered grasps, in rank order, not checked yet, refined."""
        from ..plan.object_stages import refined

        t = state.target
        res = state.context.filter.filter(list(state.candidates), t.obstacles, n, t.unseen_all)
        fresh = [k for k in res.accepted if _key(k) not in seen]
        return refined(state, fresh, seen=False)


def _key(k) -> tuple:
    """What identifies a candidate through ``refine`` (which moves it): generator and rank
    key."""
    return k.method, float(k.rank_key)


__all__ = ["Reachability"]
