"""The stages of planning with a grasp-success model (``PlannerConfig.ranker``):

    observe -> segment -> unseen -> propose:<every proposer> -> rank -> rank:interleave
            -> filter (``ranker_pool``) -> refine -> rank:predicted -> choose

Every generator proposes, none gated by another; the candidates are taken in turn from
each generator (its own order kept) so that the ``ranker_pool`` grasps that pass the
filter include every generator's best; the ranker scores them after refinement (as the
experience it learned from was: ``sim.experience``) and the most likely to hold is chosen.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from .grasp_features import FEATURE_NAMES, grasp_features_batch
from .object_stages import Filter, Propose, Rank, Refine
from .ranker import GraspRanker, load_ranker
from .scene_stages import Choose, Observe, Segment, Unseen
from .state import PlanState, Stage


def ranked_stages(config, ranker=None, propose=None) -> list:
    """The stage list of ``config`` with a ranker (see the module doc). ``ranker``: a
    ``GraspRanker`` (default: ``config.ranker``'s); ``propose``: the proposing stages
    (default: one per ``config.proposers``, or ``method`` and ``RANKED_GEOMETRIC``)."""
    from .config import RANKED_GEOMETRIC

    ranker = load_ranker(ranker if ranker is not None else config.ranker)
    if propose is None:
        names = config.proposers or (config.method, *RANKED_GEOMETRIC)
        propose = [Propose(m) for m in dict.fromkeys(names)]
    # With an arm the reachability stage (``pipeline``) walks the whole ranked pool, most
    # likely first: an unreachable best grasp gives way to the next most likely one, not to
    # the filter's further grasps, which the model has not ordered.
    keep = None if config.reachability is not None else config.max_candidates
    return [Observe(), Segment(), Unseen(), *propose, Rank(), Interleave(),
            Filter(keep=config.ranker_pool), Refine(), PredictedRank(ranker, keep=keep),
            Choose()]


class Interleave(Stage):
    """The candidates taken in turn from each generator (the best of each, then the second
    of each, ...), each generator's own order kept, generators in order of first
    appearance."""

    name = "rank:interleave"

    def run(self, state: PlanState) -> PlanState:
        by = {}
        for k in state.candidates:
            by.setdefault(k.method, []).append(k)
        out, n = [], max((len(v) for v in by.values()), default=0)
        for i in range(n):
            out += [v[i] for v in by.values() if i < len(v)]
        return state.but(candidates=tuple(out))


class PredictedRank(Stage):
    """The accepted grasps ordered by the ranker's predicted success, most likely first,
    the first ``keep`` kept (None: all); each carries it
    (``GraspCandidate.predicted_success``)."""

    name = "rank:predicted"

    def __init__(self, ranker: GraspRanker, keep: int | None = None):
        self.ranker, self.keep = ranker, keep

    def run(self, state):
        if not state.accepted:
            return state
        p = self.predict(state, state.accepted)
        ranked = sorted(zip(-p, range(len(p)), state.accepted), key=lambda e: e[:2])
        return state.but(accepted=tuple(replace(k, predicted_success=float(-q))
                                        for q, _, k in ranked[:self.keep]))

    def predict(self, state: PlanState, candidates) -> np.ndarray:
        """The ranker's predicted success of each of ``candidates`` (grasps on the state's
        target), in their order."""
        # All grasps' features at once (``grasp_features_batch``: the numbers of
        # ``grasp_features``), as columns in the order the ranker was fitted with; a name
        # it knows that the features lack is missing (NaN), as a mapping row reads it.
        F = grasp_features_batch(state, candidates)
        names = getattr(self.ranker, "feature_names_", FEATURE_NAMES)
        column = {n: i for i, n in enumerate(FEATURE_NAMES)}
        cols = [column.get(n) for n in names]
        X = F[:, cols] if None not in cols else np.column_stack(
            [F[:, j] if j is not None else np.full(len(F), np.nan) for j in cols])
        return self.ranker.predict_proba(X)[:, 1]

    def counts(self, before, after):
        return len(before.accepted), len(after.accepted)
