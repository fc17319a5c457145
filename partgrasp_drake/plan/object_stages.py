"""The planner's object stages, run once per target (see ``state`` for the contract):

- ``propose:<method>``: one generator's grasp hypotheses (``generators``). The geometric
  generators of ``planner.fallback`` propose only when no part grasp that passes the
  filter is good (``FallbackConfig.poor``);
- ``rank``: the preferences every grasp shares (``planner.ranking``: gravity's lever arm)
  added to the rank keys; geometric grasps that joined go behind the good part fits and
  the poor behind those that are not (``planner.fallback``); sorted;
- ``filter``: collision and contact checks in rank order, the first
  ``planner.max_candidates`` that pass kept (``filtering``); verdicts memoised per plan;
- ``second-look``: when every grasp that passes is poor, those refused only for the
  guessed unseen space go first (``FallbackConfig.second_look``);
- ``refine``: fingers centred on the body between them, then lowered toward its widest
  section (``planner.filtering.centring_clearance``, ``max_lowering``);
- ``contacts``: grasps whose contacts can hold first (clutter: ``planner.filtering.
  max_contact_angle_deg``, ``min_pad_coverage``), refined, over a wider pool.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from .contacts import centred_openings, contact_angle, fits_between, lever_arms, lowered_pose
from .contacts import pad_coverage
from .filtering import GraspFilter
from .generators import LEARNED
from .state import PlanState, Stage, with_unseen

_MISSING = object()


class PlanFilter(GraspFilter):
    """A ``GraspFilter`` whose verdicts are memoised for one plan: the same grasp is checked
    against the same obstacles once, however many stages ask."""

    def __init__(self, base: GraspFilter):
        self.__dict__.update({k: v for k, v in base.__dict__.items() if k != "check"})
        self._check = base.check  # the base's own verdict (a subclass's or a patched one)
        self._memo, self._alive = {}, {}

    def check(self, X_WG, width, p_W, p_unseen=None):
        X = np.asarray(X_WG, float)
        key = (X.tobytes(), float(width), id(p_W), None if p_unseen is None else id(p_unseen))
        got = self._memo.get(key, _MISSING)
        if got is _MISSING:
            got = self._memo[key] = self._check(X, width, p_W, p_unseen)
            # The ids in the key stay unique while the arrays live: keep them alive.
            self._alive[id(p_W)], self._alive[id(p_unseen)] = p_W, p_unseen
        return got


def propose(state: PlanState, method: str, unseen=None) -> list:
    """``method``'s grasps on the state's target (with its unseen space, or ``unseen``)."""
    t = state.target
    return state.context.generators[method](t.obs if unseen is None
                                            else with_unseen(t.obs, unseen))


def with_torque(candidates, com, ranking) -> list:
    """``candidates`` with gravity's lever arm about their closing line, and
    ``ranking.torque_weight`` per ``ranking.lever_unit`` of it added to their rank keys."""
    if not candidates:
        return []
    w, unit = ranking.torque_weight, ranking.lever_unit
    arms = lever_arms([c.X_WG for c in candidates], com).tolist()
    return [replace(c, lever_arm=arm, rank_key=c.rank_key + w * arm / unit)
            for c, arm in zip(candidates, arms)]


def behind(geometric, fallback) -> list:
    """Geometric grasps (ranked) placed behind the good part fits: rank keys scaled by
    ``fallback.weight`` behind ``fallback.max_score``, in rank order."""
    ranked = sorted(geometric, key=lambda c: c.rank_key)
    return [replace(g, rank_key=fallback.max_score + fallback.weight * g.rank_key)
            for g in ranked]


def needs_fallback(state: PlanState) -> bool:
    """No grasp passed the filter, or the best that did is poor."""
    return not state.accepted or state.config.fallback.poor(state.accepted[0])


class Propose(Stage):
    """One generator's hypotheses added to the candidates. ``fallback``: a geometric
    generator that proposes only when the part grasps need it (``needs_fallback``), and
    that the second look and the contact judgement ask again. ``generator``: a callable
    ``ObservedCloud -> list[GraspCandidate]`` (``obs.unseen`` is the target's unseen
    guess); None: the registry's generator for ``method`` (``generators``)."""

    def __init__(self, method: str, fallback: bool = False, generator=None):
        self.method, self.fallback, self.generator = method, fallback, generator
        self.name = f"propose:{method}"

    def run(self, state: PlanState) -> PlanState:
        if self.fallback and not needs_fallback(state):
            return state
        new = tuple(propose(state, self.method))
        at = state.joined_at
        if self.fallback and at is None:
            at = len(state.candidates)
        return state.but(candidates=state.candidates + new, joined_at=at)


class Rank(Stage):
    """The candidates not ranked yet get the shared preferences (``with_torque``); those of
    geometric generators that joined go ``behind`` the part fits, and every poor grasp
    behind those that are not (``FallbackConfig.penalty``); all sorted by rank key."""

    name = "rank"

    def run(self, state: PlanState) -> PlanState:
        return rank(state)


def rank(state: PlanState) -> PlanState:
    """``state`` with its candidates ranked (see ``Rank``)."""
    c, n, at = state.config, state.ranked, state.joined_at
    cands = list(state.candidates)
    join = at is not None and not state.joined_ranked
    if n >= len(cands) and not join:
        return state
    com = state.target.com
    if not join:
        out = sorted(cands[:n] + with_torque(cands[n:], com, c.ranking),
                     key=lambda k: k.rank_key)
        return state.but(candidates=tuple(out), ranked=len(out))
    part = cands[:min(n, at)] + with_torque(cands[min(n, at):at], com, c.ranking)
    geometric = behind(with_torque(cands[at:], com, c.ranking), c.fallback)
    scored = [(k, c.fallback.penalty(k)) for k in part + geometric]
    out = sorted([replace(k, rank_key=k.rank_key + d) if d else k for k, d in scored],
                 key=lambda k: k.rank_key)
    return state.but(candidates=tuple(out), ranked=len(out), joined_ranked=True)


class Filter(Stage):
    """The first ``keep`` (default ``max_candidates``) candidates, in rank order, that pass
    the filter against every observed point and the unseen space (skipped when the
    candidates are those the last filter saw)."""

    name = "filter"

    def __init__(self, keep: int | None = None):
        self.keep = keep

    def run(self, state: PlanState) -> PlanState:
        if state.filtered is state.candidates:
            return state
        t = state.target
        res = state.context.filter.filter(list(state.candidates), t.obstacles,
                                          self.keep or state.config.max_candidates,
                                          t.unseen_all)
        return state.but(accepted=tuple(res.accepted), rejections=res.counts,
                         filtered=state.candidates)

    def counts(self, before, after):
        return len(after.candidates), len(after.accepted)


def _pose_key(k) -> tuple:
    """What makes two candidates the same grasp: generator, pose and opening."""
    return k.method, np.asarray(k.X_WG, float).tobytes(), float(k.width)


class SecondLook(Stage):
    """When every grasp that passes is poor (or none passes), the grasps that are not
    poor and pass the filter without the guessed unseen space go first, marked
    ``unseen_ignored``: the candidates and the geometric generators' grasps proposed
    again on the seen points alone. A single object with an unseen guess only."""

    name = "second-look"

    def run(self, state: PlanState) -> PlanState:
        c, t = state.config, state.target
        fb, f = c.fallback, c.filtering
        if not (state.context.fallbacks and fb.second_look and t.alone and len(t.unseen)
                and state.candidates and needs_fallback(state)):
            return state
        none = np.zeros((0, 3))
        extra = behind(with_torque([g for m in state.context.fallbacks
                                    for g in propose(state, m, none)], t.com, c.ranking), fb)
        # A grasp proposed both times is filtered (and listed) once. Without the guess
        # behind, the body seen between the fingers must at least leave them room: one
        # seen reaching the stroke's ends goes on out of sight (a lip, a lamp shade).
        known = {_pose_key(k) for k in state.candidates}
        pool = list(state.candidates) + [g for g in extra if _pose_key(g) not in known]
        good = sorted((k for k in pool if not fb.poor(k) and fits_between(
            t.obs.points, k.X_WG, c.gripper, f.centring_clearance or 0.0, f.max_centring)),
            key=lambda k: k.rank_key)
        relaxed = state.context.filter.filter(good, t.obstacles, c.max_candidates, None) \
            if good else None
        if relaxed is None or not relaxed.accepted:
            return state
        first = [replace(k, unseen_ignored=True) for k in relaxed.accepted]
        return state.but(accepted=tuple((first + list(state.accepted))[:c.max_candidates]))

    def counts(self, before, after):
        return len(before.accepted), len(after.accepted)


class Refine(Stage):
    """Each accepted grasp centred on the body between its fingers, then lowered toward its
    widest section, where the filter passes it there (learned methods only: the
    baselines stay as defined). Grasps accepted without the unseen space are refined
    against the seen points alone."""

    name = "refine"

    def run(self, state: PlanState) -> PlanState:
        if state.config.method not in LEARNED or not state.accepted:
            return state
        return state.but(accepted=tuple(refined(state, state.accepted, seen=True)))

    def counts(self, before, after):
        return len(before.accepted), len(after.accepted)


def refined(state: PlanState, grasps, seen: bool) -> list:
    """``grasps`` centred and lowered (see ``Refine``); ``seen``: those marked
    ``unseen_ignored`` against the seen points alone."""
    if state.config.method not in LEARNED:
        return list(grasps)
    t, out = state.target, []
    for k in grasps:
        b, u = (t.obs.points, None) if seen and k.unseen_ignored else (t.body, t.unseen_all)
        out.append(lowered(state, centred(state, k, b, u), b, u))
    return out


def centred(state, k, body, unseen_all):
    """``k`` moved along its closing line and opened to clear both ends of ``body``
    between its fingers (``contacts.centred_opening``), if the filter passes it there;
    failing that opened alone; else ``k``."""
    c, f = state.config.filtering, state.context.filter
    if c.centring_clearance is None:
        return k
    # Both tries (shifted, then opened alone) from one look at the body between the
    # fingers (``centred_openings``): the numbers of two ``centred_opening`` calls.
    for got in centred_openings(body, k.X_WG, k.width, state.config.gripper,
                                c.centring_clearance, (c.max_centring, 0.0)):
        if got is None:
            continue
        shift, width = got
        X = np.array(k.X_WG, float)
        X[:3, 3] += shift * X[:3, 0]
        if f.check(X, width, state.target.obstacles, unseen_all) is None:
            return replace(k, X_WG=X, width=width, centred=shift)
    return k


def lowered(state, k, body, unseen_all):
    c, f, obstacles = state.config, state.context.filter, state.target.obstacles
    if c.filtering.max_lowering <= 0:
        return k
    got = lowered_pose(k.X_WG, k.width, body,
                       lambda X: f.check(X, k.width, obstacles, unseen_all) is None,
                       f.tip_height(k.X_WG, k.width), c.table_z,
                       c.filtering.tip_clearance, c.filtering.max_lowering, c.gripper)
    return k if got is None else replace(k, X_WG=got[0], lowered=got[1])


class Contacts(Stage):
    """Grasps whose contacts can hold first (``holds``), then those it cannot judge, then
    the others, each in rank order, over ``planner.contacts.pool`` times
    ``max_candidates`` filtered and refined grasps. When no grasp can hold and the
    geometric generators have not joined, they join and the judgement runs again."""

    name = "contacts"

    def run(self, state: PlanState) -> PlanState:
        if not state.accepted:
            return state
        out, first = holding_first(state)
        if state.context.fallbacks and not out.joined and first == 2:
            # No part grasp's contacts can hold (objects lying in a pile, met by
            # prototypes of upright ones): the geometric grasps join in too.
            joined = tuple(g for m in state.context.fallbacks for g in propose(out, m))
            out = out.but(joined_at=len(out.candidates), candidates=out.candidates + joined)
            out, _ = holding_first(rank(out))
        return out

    def counts(self, before, after):
        return len(after.candidates), len(after.accepted)


def holds(state: PlanState, k) -> int:
    """Whether ``k``'s contacts can hold: 0 yes (``contacts.pad_coverage`` and
    ``contacts.contact_angle`` within limits, or not checked), 1 cannot say (too few
    observed points face the pads), 2 no."""
    c = state.config
    limit, cover = c.filtering.max_contact_angle_deg, c.filtering.min_pad_coverage
    obs = state.target.obs
    if cover is not None and pad_coverage(obs, k.X_WG, k.width, c.gripper) < cover:
        return 2
    a = None if limit is None else contact_angle(obs, k.X_WG, k.width, c.gripper,
                                                 c.contacts.band, c.contacts.max_facing_deg,
                                                 c.contacts.min_facing_points)
    if a is None:
        return 0 if limit is None else 1
    return 0 if a <= limit else 2


def holding_first(state: PlanState):
    """``(state, tier)``: the filter's result over the wider pool, refined, ordered by
    ``holds`` then rank; and the first grasp's tier (None: none accepted)."""
    c, t = state.config, state.target
    res = state.context.filter.filter(list(state.candidates), t.obstacles,
                                      c.contacts.pool * c.max_candidates, t.unseen_all)
    accepted = refined(state, res.accepted, seen=False)
    tier = [holds(state, k) for k in accepted]
    ranked = sorted(zip(tier, range(len(tier)), accepted), key=lambda e: e[:2])
    return (state.but(accepted=tuple(k for _, _, k in ranked[:c.max_candidates]),
                      rejections=res.counts, filtered=state.candidates),
            ranked[0][0] if ranked else None)
