"""The boosted ranker's own tree evaluation against scikit-learn's (the exact reference),
the shipped default, and the learned pipeline's stages."""

import numpy as np
import pytest

from partgrasp_drake.errors import ConfigError
from partgrasp_drake.plan import _trees
from partgrasp_drake.plan.config import RANKED_GEOMETRIC, PlannerConfig
from partgrasp_drake.plan.grasp_features import FEATURE_NAMES
from partgrasp_drake.plan.ranked_stages import Interleave
from partgrasp_drake.plan.ranker import GraspRanker, load_ranker
from partgrasp_drake.plan.candidates import GraspCandidate


def _data(seed, n=2000, f=6, missing=0.15):
    rng = np.random.default_rng(seed)
    X = rng.normal(size=(n, f))
    X[rng.random(X.shape) < missing] = np.nan
    z = np.nan_to_num(X)
    y = z[:, 0] + z[:, 1] * z[:, 2] - (np.isnan(X[:, 3])) + rng.normal(scale=0.5, size=n) > 0
    return X, y


@pytest.mark.parametrize("seed", [0, 1])
def test_the_exported_trees_score_exactly_as_scikit_learn_does(seed):
    from sklearn.ensemble import HistGradientBoostingClassifier

    X, y = _data(seed)
    model = HistGradientBoostingClassifier(max_iter=60, max_leaf_nodes=15,
                                           random_state=seed).fit(X, y)
    trees = _trees.export_trees(model)
    assert _trees.check_trees(trees, X.shape[1]) is None
    T, _ = _data(seed + 10, n=700, missing=0.3)  # NaNs where training had none too
    T[:, 5] = np.nan
    np.testing.assert_allclose(_trees.raw_score(trees, T), model.decision_function(T),
                               rtol=0, atol=1e-9)


def test_tree_arrays_with_children_out_of_range_are_named():
    from sklearn.ensemble import HistGradientBoostingClassifier

    X, y = _data(0, n=300)
    trees = _trees.export_trees(HistGradientBoostingClassifier(max_iter=3).fit(X, y))
    trees["left"] = np.where(trees["feature"] >= 0, 10 ** 6, 0)
    assert _trees.check_trees(trees, X.shape[1]).startswith("left:")
    assert "feature" in _trees.check_trees(trees | {"feature": trees["feature"] + 50}, 6)


def test_the_default_ranker_ships_and_reads_every_feature():
    r = GraspRanker.default()
    assert r.feature_names_ == FEATURE_NAMES
    assert load_ranker("default") is r  # loaded once
    p = r.predict_proba(np.full((3, len(FEATURE_NAMES)), np.nan))[:, 1]
    assert np.all((p >= 0) & (p <= 1))


def test_a_missing_ranker_file_is_named(tmp_path):
    with pytest.raises(ConfigError, match="nothing.npz: not a ranker file"):
        load_ranker(str(tmp_path / "nothing.npz"))
    with pytest.raises(ConfigError, match="planner.ranker: expected"):
        PlannerConfig(ranker="").validate()
    with pytest.raises(ConfigError, match="planner.proposers: expected"):
        PlannerConfig(proposers=("part", "nope")).validate()


def test_interleave_takes_each_generator_in_turn_keeping_its_order():
    from types import SimpleNamespace

    def k(m, i):
        return GraspCandidate(np.eye(4), 0.05, -1, None, float(i), method=m)

    cands = (k("part", 0), k("part", 1), k("part", 2), k("box", 0), k("antipodal", 0),
             k("box", 1))

    class S(SimpleNamespace):
        def but(self, **kw):
            return S(**{**self.__dict__, **kw})

    out = Interleave().run(S(candidates=cands)).candidates
    assert [(c.method, c.rank_key) for c in out] == [
        ("part", 0), ("box", 0), ("antipodal", 0), ("part", 1), ("box", 1), ("part", 2)]


def test_the_default_planner_orders_every_generators_grasps_by_predicted_success():
    from conftest import CAMERA, single_view
    from partgrasp_drake.plan.pipeline import GraspPlanner

    cloud = single_view("package://partgrasp_drake/objects/poc/cylinder_medium.sdf")[0]
    X = np.eye(4)
    X[:3, 3] = CAMERA
    planner = GraspPlanner(None, PlannerConfig.default(view_points=(tuple(CAMERA),)))
    cands, status = planner.plan(cloud, [X])
    assert status.code == "planned" and 1 <= len(cands) <= planner.config.max_candidates
    ps = [k.predicted_success for k in cands]
    assert all(p is not None and 0 <= p <= 1 for p in ps) and ps == sorted(ps, reverse=True)
    assert status.chosen_method == cands[0].method
    ran = {r.name: r for r in status.stages}
    proposed = [n for n in ran if n.startswith("propose:")]
    assert proposed == [f"propose:{m}" for m in ("part",) + RANKED_GEOMETRIC]
    assert ran["rank:predicted"].n_out == len(cands)
    # The grasps scored come from several generators (taken in turn), not one.
    assert ran["filter"].n_out > len(cands)
    # The rules preset plans without predictions.
    rules = GraspPlanner(None, PlannerConfig.rules(view_points=(tuple(CAMERA),)))
    r_cands, _ = rules.plan(cloud, [X])
    assert r_cands and all(k.predicted_success is None for k in r_cands)
