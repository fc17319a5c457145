"""The planner as a pipeline of named stages: the stages each preset runs, what they
record, a user's own stage, the filter's memo, and the presets."""

import json
from dataclasses import replace

import numpy as np
import pytest

from partgrasp_drake.plan.config import PRESETS, RANKED_GEOMETRIC, PlannerConfig, preset_config
from partgrasp_drake.plan.object_stages import PlanFilter, Propose
from partgrasp_drake.plan.pipeline import GraspPlanner, stages_for
from partgrasp_drake.plan.state import Stage
from partgrasp_drake.errors import ConfigError

from conftest import CAMERA, single_view

CAN = "package://partgrasp_drake/objects/poc/cylinder_medium.sdf"


def _pose(p):
    X = np.eye(4)
    X[:3, 3] = p
    return X


@pytest.fixture(scope="module")
def can_cloud():
    return single_view(CAN)[0]


@pytest.fixture(scope="module")
def default_planner():
    return GraspPlanner(None, PlannerConfig.default(view_points=(tuple(CAMERA),)))


def test_each_preset_runs_the_stages_it_names():
    names = {p: [s.name for s in stages_for(PRESETS[p]())] for p in PRESETS}
    geometric = [f"propose:{m}" for m in PlannerConfig().fallback.methods]
    assert names["paper"] == ["observe", "segment", "unseen", "propose:part", "rank",
                              "filter", "refine", "choose"]
    assert names["rules"] == (["observe", "segment", "unseen", "propose:part", "rank",
                               "filter"] + geometric
                              + ["rank", "filter", "second-look", "refine", "choose"])
    assert names["clutter"] == names["rules"][:-3] + ["contacts", "choose"]
    # The default: every generator proposes, none gated, and the ranker chooses.
    ranked = [f"propose:{m}" for m in ("part",) + RANKED_GEOMETRIC]
    assert names["default"] == (["observe", "segment", "unseen"] + ranked
                                + ["rank", "rank:interleave", "filter", "refine",
                                   "rank:predicted", "choose"])


def test_the_status_lists_every_stage_that_ran_with_times_and_counts(default_planner,
                                                                      can_cloud):
    cands, status = default_planner.plan(can_cloud, [_pose(CAMERA)])
    assert status.code == "planned" and cands
    ran = [r.name for r in status.stages]
    assert ran[:4] == ["observe", "segment", "unseen", "propose:part"] and ran[-1] == "choose"
    by = {r.name: r for r in status.stages}
    assert by["observe"].n_in == len(can_cloud) and by["observe"].n_out == status.n_points
    assert by["propose:part"].n_out > 0 and by["choose"].n_out == len(cands)
    assert all(r.ms >= 0 for r in status.stages)
    assert sum(r.ms for r in status.stages) <= status.planning_ms
    d = json.loads(json.dumps(status.to_dict()))  # JSON-ready, as in trial records
    assert [s["name"] for s in d["stages"]] == ran and d["bounds_max"] == list(status.bounds_max)


class DropAbove(Stage):
    """A user's stage: drop every accepted grasp whose G is above ``z`` (m)."""

    name = "drop-high"

    def __init__(self, z):
        self.z = z

    def run(self, state):
        return state.but(accepted=tuple(k for k in state.accepted if k.X_WG[2, 3] <= self.z))


def test_a_stage_inserted_by_the_user_drops_every_grasp_above_a_height(default_planner,
                                                                         can_cloud):
    cands, _ = default_planner.plan(can_cloud, [_pose(CAMERA)])
    heights = sorted(k.X_WG[2, 3] for k in cands)
    assert heights[-1] > heights[0], "the test needs grasps at several heights"
    z = (heights[0] + heights[-1]) / 2
    stages = stages_for(default_planner.config)
    stages.insert([s.name for s in stages].index("choose"), DropAbove(z))
    mine = GraspPlanner(None, default_planner.config, stages=stages)
    got, status = mine.plan(can_cloud, [_pose(CAMERA)])
    assert got and all(k.X_WG[2, 3] <= z for k in got)
    assert len(got) == sum(k.X_WG[2, 3] <= z for k in cands)
    assert "drop-high" in [r.name for r in status.stages]
    # Removing a stage works the same way: without refine, nothing is centred or lowered.
    bare = GraspPlanner(None, default_planner.config,
                        stages=[s for s in stages_for(default_planner.config)
                                if s.name != "refine"])
    got, _ = bare.plan(can_cloud, [_pose(CAMERA)])
    assert got and all(k.lowered == 0.0 and k.centred == 0.0 for k in got)


def test_a_replaced_generator_proposes_the_grasps(default_planner, can_cloud):
    from partgrasp_drake.plan.candidates import GraspCandidate

    obs, _ = default_planner.observe(can_cloud, [_pose(CAMERA)])
    X = np.eye(4)
    X[:3, :3] = np.diag([1.0, -1.0, -1.0])  # top-down, closing along x
    X[:3, 3] = obs.points.mean(axis=0)
    mine = GraspCandidate(X, 0.1, -1, None, 0.0, method="mine")
    p = GraspPlanner(None, default_planner.config,
                     stages=stages_for(default_planner.config,
                                       [Propose("mine", generator=lambda o: [mine])]))
    got, status = p.plan(can_cloud, [_pose(CAMERA)])
    assert [r.name for r in status.stages][3] == "propose:mine"
    assert all(k.method == "mine" for k in got)


def test_the_filter_checks_a_grasp_once_per_plan_whoever_asks(default_planner, can_cloud):
    calls = []
    base = default_planner.filter
    real = type(base).check

    class Counting(type(base)):
        def check(self, X_WG, width, p_W, p_unseen=None):
            calls.append((np.asarray(X_WG, float).tobytes(), float(width), id(p_W),
                          id(p_unseen)))
            return real(self, X_WG, width, p_W, p_unseen)

    counting = Counting.__new__(Counting)
    counting.__dict__.update(base.__dict__)
    memo = PlanFilter(counting)
    obs, _ = default_planner.observe(can_cloud, [_pose(CAMERA)])
    cands = default_planner.generator_for("part")(obs)
    a = memo.filter(cands, obs.points, 5)
    b = memo.filter(cands, obs.points, 5)
    assert [k.X_WG.tobytes() for k in a.accepted] == [k.X_WG.tobytes() for k in b.accepted]
    assert calls and len(calls) == len(set(calls))  # the second filter asked nothing new
    plain = base.filter(cands, obs.points, 5)
    assert [k.X_WG.tobytes() for k in a.accepted] == [k.X_WG.tobytes() for k in plain.accepted]


def test_geometric_generators_have_no_fit_cost_and_the_rules_say_what_none_means():
    from partgrasp_drake.plan.candidates import GraspCandidate
    from partgrasp_drake.plan.ranking import FallbackConfig

    fb = FallbackConfig(max_score=0.2)
    X = np.eye(4)
    X[:3, :3] = np.diag([1.0, -1.0, -1.0])
    level = GraspCandidate(X, 0.05, -1, None, 0.0, method="top-down")
    assert not fb.poor(level) and fb.penalty(level) == 0.0
    assert fb.poor(GraspCandidate(X, 0.05, 0, 0.3, 0.3, method="part"))
    from partgrasp_drake.plan.generators import make_generator
    from partgrasp_drake.plan.observation import observe

    obs = observe(single_view(CAN)[0], table_z=0.0, view_points=np.reshape(CAMERA, (1, 3)))[0]
    for m in ("centroid", "top-down"):
        got = make_generator(m)(obs)
        assert got and all(k.score is None for k in got), m


def test_the_clutter_preset_is_what_evaluate_clutter_used():
    c = PlannerConfig.clutter()
    assert c.segmentation.enabled and c.ranking.torque_weight == 0.5
    assert (c.filtering.max_contact_angle_deg, c.filtering.min_pad_coverage) == (25.0, 0.6)
    d = PlannerConfig.default(table_z=0.3)
    assert d == PlannerConfig(table_z=0.3) and d.ranker == "default"
    # The rules are the default without the ranker and the top-down generator's top
    # pinches (which came with the ranked default), as they were.
    assert PlannerConfig.rules(table_z=0.3) == replace(
        d, ranker=None, baselines=replace(d.baselines, topdown_top_bands=()))
    assert d.baselines.topdown_top_bands and not c.baselines.topdown_top_bands
    assert c.ranker is None  # the ranker is not validated in clutter


def test_the_paper_preset_is_the_fit_and_the_collision_filter_alone(can_cloud):
    c = PlannerConfig.paper(view_points=(tuple(CAMERA),))
    c.validate()
    assert c.fallback.methods == () and not c.filtering.check_unseen
    assert c.filtering.repair_offsets == () and c.filtering.max_lowering == 0.0
    assert c.ranking.torque_weight == 0.0 and c.matching.n_polish == 0
    cands, status = GraspPlanner(None, c).plan(can_cloud, [_pose(CAMERA)])
    assert status.code == "planned" and all(k.method == "part" for k in cands)
    # Ranked by the fit cost alone (the matcher's preferences off).
    assert [k.rank_key for k in cands] == sorted(k.rank_key for k in cands)
    assert all(k.lowered == 0.0 and k.centred == 0.0 for k in cands)


def test_an_unknown_preset_is_refused_naming_the_presets():
    with pytest.raises(ConfigError, match="preset: expected one of"):
        preset_config("fast")


@pytest.mark.parametrize("args, kwargs, named", [
    ((3.0,), {}, "dictionary"), ((PlannerConfig(),), {}, "dictionary"),
    ((None, {"table_z": 0.0}), {}, "config"), ((None, None), {"stages": [object()]}, "stages")])
def test_the_planner_names_an_argument_it_cannot_take(args, kwargs, named):
    with pytest.raises(TypeError, match=f"GraspPlanner: {named}: expected"):
        GraspPlanner(*args, **kwargs)
