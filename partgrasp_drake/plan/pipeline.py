"""The whole planning pipeline as plain Python: raw cloud in, ranked collision-free grasps out.

``GraspPlanner(dictionary, config).plan(points, camera_poses)`` runs an ordered list of
named stages (``stages_for(config)``; ``state`` states their contract):

    observe -> segment -> unseen -> propose:<method> -> rank -> filter
            -> propose:<geometric>... (when no part grasp is good) -> rank -> filter
            -> second-look | contacts -> refine -> choose

Each stage reads the ``PlanState`` and returns a new one; ``PlannerStatus.stages`` lists
those that ran with their time and candidate counts. A user may pass their own list
(``GraspPlanner(..., stages=[...])``): insert, remove or replace stages.
``systems.planner.PartGraspPlanner`` is this in a Drake ``LeafSystem``.

Facts about the world come in the ``PlannerConfig`` (``config``: the table, the gripper,
the executor's motion, the workspace) or, for the cameras, with each plan;
``systems.planner.planner_config_for`` derives them from a ``SceneConfig``.
"""

from __future__ import annotations

import logging
import time
from dataclasses import replace


from ..learn.dictionary import PartDictionary
from .config import INVALID_INPUT, PlannerConfig, PlannerStatus
from .filtering import GraspFilter, StaticScene
from .generators import LEARNED, make_generator
from .kernels.warmup import warm_up
from .object_stages import (Contacts, Filter, PlanFilter, Propose, Rank, Refine,
                            SecondLook)
from .scene_stages import Choose, Observe, Segment, Unseen, observe_cloud, whole
from .state import PlanState, StageRecord

log = logging.getLogger(__name__)


def stages_for(config: PlannerConfig, propose=None, ranker=None) -> list:
    """The stages that plan with ``config``, in order (see the module doc). ``propose``:
    the proposing stages to use instead of those ``config`` names (its method, then the
    fallback's geometric methods): e.g. ``[Propose("part", generator=my_generator)]``.
    ``ranker``: a ``ranker.GraspRanker``; the accepted grasps are then ordered by its
    predicted success before ``choose`` (``ranked_stages.PredictedRank``). With
    ``config.ranker`` set (the default) and a learned ``method`` (or ``proposers``), the
    learned pipeline (``ranked_stages``), with ``ranker`` in place of ``config.ranker``'s."""
    c = config
    if c.ranks():
        from .ranked_stages import ranked_stages

        return _with_reachability(c, ranked_stages(c, ranker, propose))
    if propose is None:
        fallbacks = c.fallback.methods if c.method in LEARNED else ()
        propose = [Propose(c.method)] + [Propose(m, fallback=True) for m in fallbacks]
    first = [s for s in propose if not s.fallback]
    later = [s for s in propose if s.fallback]
    judged = (c.filtering.max_contact_angle_deg is not None
              or c.filtering.min_pad_coverage is not None)
    out = [Observe(), Segment(), Unseen(), *first, Rank(), Filter()]
    if later:
        out += later + [Rank(), Filter()]
    if judged:
        out.append(Contacts())
    else:
        if later and c.fallback.second_look:
            out.append(SecondLook())
        out.append(Refine())
    if ranker is not None:
        from .ranked_stages import PredictedRank

        out.append(PredictedRank(ranker))
    return _with_reachability(c, out + [Choose()])


def _with_reachability(config: PlannerConfig, stages: list) -> list:
    """``stages`` with the ``reachability`` stage (``reach.stage``: the arm's collision-free
    IK, Drake) just before ``choose`` when ``config.reachability`` is set."""
    if config.reachability is None:
        return stages
    from ..reach.stage import Reachability
    from .ranked_stages import PredictedRank

    # Turned grasps (``ReachabilityConfig.turns_deg``) are scored by the plan's ranker.
    scorer = next((s for s in stages if isinstance(s, PredictedRank)), None)
    return stages[:-1] + [Reachability(scorer=scorer), stages[-1]]


class PlanContext:
    """What every stage of one plan shares: the config, the generators of the planner's
    proposing stages (``fallbacks``: the names of the geometric ones), the plan's
    memoised filter (``object_stages.PlanFilter``)."""

    def __init__(self, planner: "GraspPlanner"):
        self.config = planner.config
        propose = [s for s in planner.stages if isinstance(s, Propose)]
        self.generators = {s.method: s.generator or planner.generator_for(s.method)
                           for s in propose}
        self.fallbacks = tuple(s.method for s in propose if s.fallback)
        self.filter = PlanFilter(planner.filter)


class GraspPlanner:
    """Plans grasps on clouds with prepared generators and filter (see the module doc).

    ``dictionary`` is a ``PartDictionary``; ``None`` means the shipped default
    (``PartDictionary.default()``) for the methods that need one. ``stages``: the
    ordered stages to run (default ``stages_for(config)``). Build once; ``plan`` per
    cloud.
    """

    def __init__(self, dictionary=None, config: PlannerConfig | None = None, *,
                 stages=None):
        _check_arguments(dictionary, config, stages)
        self.config = config or PlannerConfig()
        self.config.validate()
        c = self.config
        if c.method in LEARNED and dictionary is None:
            dictionary = PartDictionary.default()
        self.dictionary = dictionary
        self._generators = {}
        scene = None
        if c.check_static_scene:
            scene = StaticScene(c.gripper, c.table_z,
                                [(m.model, m.X_WM()) for m in c.static_models],
                                margin=c.filtering.margin)
        self.filter = GraspFilter(c.filtering, scene, c.gripper, c.motion, c.table_z)
        self.stages = list(stages_for(c) if stages is None else stages)
        for s in self.stages:
            if isinstance(s, Propose) and s.generator is None:
                self.generator_for(s.method)  # a bad method fails here, not in a plan
        warm_up()  # compile the planning kernels now (once per process), not in a plan

    def generator_for(self, method: str):
        """The registry's generator for ``method`` (``generators.make_generator``), built
        once: the dictionary's templates for the learned methods."""
        if method not in self._generators:
            c = self.config
            self._generators[method] = make_generator(
                method, self.dictionary if method in LEARNED else None, c.matching,
                c.baselines, c.gripper, c.motion.pregrasp_distance)
        return self._generators[method]

    def observe(self, cloud, camera_poses=None):
        """``(obs, status)``: the observation of ``cloud``, or None and the status saying why."""
        return observe_cloud(self.config, cloud, camera_poses)

    def plan(self, cloud, camera_poses=None, avoid=None):
        """``(candidates, status)`` for a cloud in W; never raises on a bad cloud. ``avoid``
        (M, 3): where grasps already failed (clutter: those objects are tried last)."""
        t0 = time.perf_counter()
        try:
            state = self.run(cloud, camera_poses, avoid)
            cands, status = list(state.accepted), replace(state.status, stages=state.stages)
        except Exception as e:  # never let a bad cloud take a simulation down
            log.warning("planning failed", exc_info=True)
            cands, status = [], PlannerStatus(INVALID_INPUT, f"planning failed: {e}")
        ms = (time.perf_counter() - t0) * 1e3
        return cands, replace(status, planning_ms=ms)

    def run(self, cloud, camera_poses=None, avoid=None) -> PlanState:
        """The final ``PlanState`` of a plan (``plan`` without the error guard)."""
        state = PlanState(PlanContext(self), PlannerStatus("planned", ""), cloud=cloud,
                          camera_poses=camera_poses, avoid=avoid)
        i, n = 0, len(self.stages)
        while i < n and self.stages[i].scope == "scene" and not state.done:
            state = _timed(self.stages[i], state)
            i += 1
        j = i
        while j < n and self.stages[j].scope == "object":
            j += 1
        if state.done:
            return state
        state = self._plan_targets(state, self.stages[i:j])
        for stage in self.stages[j:]:
            if stage.scope == "object":
                raise ValueError(f"stage {stage.name!r}: object stages must be consecutive")
            state = _timed(stage, state)
        return state

    def _plan_targets(self, state, stages):
        """The object stages on each target in turn, until a ``settles`` rule of a later
        stage (``Choose``) says a target's grasps will do."""
        settle = [s.settles for s in self.stages if hasattr(s, "settles")]
        results, records = [], state.stages
        for k, target in enumerate(whole(state)):
            r = state.but(target=target, index=k, stages=records)
            for stage in stages:
                r = _timed(stage, r)
            records = r.stages
            results.append(r)
            if any(f(r) for f in settle):
                break
        return state.but(results=tuple(results), stages=records,
                         accepted=results[-1].accepted if len(results) == 1 else ())


def _check_arguments(dictionary, config, stages) -> None:
    """A ``TypeError`` naming the argument that is not what ``GraspPlanner`` takes."""
    if dictionary is not None and not isinstance(dictionary, PartDictionary):
        raise TypeError(f"GraspPlanner: dictionary: expected a PartDictionary or None (the "
                        f"default), got {type(dictionary).__name__}")
    if config is not None and not isinstance(config, PlannerConfig):
        raise TypeError(f"GraspPlanner: config: expected a PlannerConfig or None, got "
                        f"{type(config).__name__} (a mapping: planner_config_from_mapping)")
    for s in stages or ():
        if not (callable(getattr(s, "run", None)) and isinstance(getattr(s, "name", None), str)
                and getattr(s, "scope", None) in ("scene", "object")):
            raise TypeError(f"GraspPlanner: stages: expected stages (a name, a scope 'scene' "
                            f"or 'object' and run(state)), got {s!r}")


def _timed(stage, state: PlanState) -> PlanState:
    t0 = time.perf_counter()
    out = stage.run(state)
    n_in, n_out = stage.counts(state, out)
    rec = StageRecord(stage.name, (time.perf_counter() - t0) * 1e3, int(n_in), int(n_out),
                      state.index)
    return out.but(stages=state.stages + (rec,))
