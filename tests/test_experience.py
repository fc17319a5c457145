"""Experience: the grasps executed per snapshot, their features, and the grasp-success
model fitted to them."""

import json

import numpy as np
import pytest

from partgrasp_drake.errors import ConfigError
from partgrasp_drake.plan.candidates import GraspCandidate
from partgrasp_drake.plan.config import PlannerConfig
from partgrasp_drake.plan.grasp_features import FEATURE_NAMES, grasp_features
from partgrasp_drake.plan.pipeline import GraspPlanner, stages_for
from partgrasp_drake.plan.ranker import GraspRanker
from partgrasp_drake.plan.ranked_stages import PredictedRank
from partgrasp_drake.sim.experience import pick

from conftest import CAMERA, single_view

CAN = "package://partgrasp_drake/objects/poc/cylinder_medium.sdf"


def _k(method, x):
    X = np.eye(4)
    X[0, 3] = x
    return GraspCandidate(X, 0.05, -1, None, x, method=method)


def test_pick_takes_each_generator_in_turn_and_no_grasp_twice():
    acc = [_k("part", 0.0), _k("part", 0.1), _k("part", 0.0), _k("top-down", 0.2),
           _k("bar-pinch", 0.3), _k("top-down", 0.4)]
    got = pick(acc, 4)
    assert [(c.method, r) for c, r in got] == [("part", 0), ("top-down", 0), ("bar-pinch", 0),
                                                ("part", 1)]
    assert [c.method for c, _ in pick(acc, 2, start=1)] == ["top-down", "bar-pinch"]
    assert len(pick(acc, 10)) == 5  # the repeated part grasp is taken once


@pytest.fixture(scope="module")
def planned():
    c = PlannerConfig.default(view_points=(tuple(CAMERA),))
    state = GraspPlanner(None, c).run(single_view(CAN)[0])
    return state.results[0]


def test_the_features_of_every_grasp_are_named_finite_or_missing(planned):
    assert planned.accepted
    for k in planned.accepted:
        f = grasp_features(planned, k)
        assert tuple(f) == FEATURE_NAMES
        assert all(np.isfinite(v) for n, v in f.items()
                   if n not in ("fit_cost", "contact_angle_deg"))
        assert f[f"method={k.method}"] == 1.0 and 0 < f["opening_frac"] <= 1.0
        assert np.isnan(f["fit_cost"]) == (k.score is None)
        # The default gripper's pad friction is not known: the features assume worn pads.
        assert f["pad_friction"] == 0.5


def _rows(n=200, seed=0):
    rng = np.random.default_rng(seed)
    X = rng.normal(size=(n, len(FEATURE_NAMES)))
    X[rng.random(n) < 0.3, 0] = np.nan  # a feature that is sometimes missing
    y = X[:, 3] + 0.5 * rng.normal(size=n) > 0
    return X, y


@pytest.mark.parametrize("kind", ["boosting", "logistic"])
def test_the_ranker_learns_a_signal_and_saves_and_loads_exactly(tmp_path, kind):
    X, y = _rows()
    r = GraspRanker(kind, random_state=0).fit(X, y)
    p = r.predict_proba(X)[:, 1]
    assert ((p > 0.5) == y).mean() > 0.8 and np.all((0 <= p) & (p <= 1))
    back = GraspRanker.load(r.save(tmp_path / "r.npz", {"note": "test"}))
    assert back.kind == kind and back.get_params() == r.get_params()
    np.testing.assert_array_equal(back.predict_proba(X), r.predict_proba(X))
    again = GraspRanker(kind, random_state=0).fit(X, y)
    np.testing.assert_array_equal(again.predict_proba(X), r.predict_proba(X))  # by seed


@pytest.mark.parametrize("kind, field, cut", [("logistic", "mean", "mean"),
                                              ("boosting", "tree_left", "tree_left")])
def test_a_bad_ranker_file_is_refused_naming_the_field(tmp_path, kind, field, cut):
    X, y = _rows()
    path = GraspRanker(kind).fit(X, y).save(tmp_path / "r.npz")
    with np.load(path) as f:
        data = {k: f[k] for k in f.files}
    data[field] = data[field][:3]
    np.savez(tmp_path / "bad.npz", **data)
    with pytest.raises(ConfigError, match=f"bad.npz: {cut}: expected"):
        GraspRanker.load(tmp_path / "bad.npz")
    (tmp_path / "junk.npz").write_bytes(b"not a zip")
    with pytest.raises(ConfigError, match="not a ranker file"):
        GraspRanker.load(tmp_path / "junk.npz")
    with pytest.raises(ValueError, match="both outcomes"):
        GraspRanker(kind).fit(X, np.ones(len(X), bool))


def test_the_predicted_rank_puts_the_likeliest_grasp_first(planned):
    feats = [grasp_features(planned, k) for k in planned.accepted]
    X = np.array([[f[n] for n in FEATURE_NAMES] for f in feats])
    # A ranker that prefers wide openings: fitted on rows whose outcome is the opening.
    rng = np.random.default_rng(1)
    T = np.repeat(np.nan_to_num(X, nan=0.0), 20, axis=0) + rng.normal(scale=1e-3,
                                                                      size=(20 * len(X),
                                                                            X.shape[1]))
    col = FEATURE_NAMES.index("opening_frac")
    r = GraspRanker().fit(T, T[:, col] > np.median(T[:, col]))
    out = PredictedRank(r).run(planned)
    ps = [k.predicted_success for k in out.accepted]
    assert ps == sorted(ps, reverse=True) and all(0 <= p <= 1 for p in ps)
    stages = stages_for(planned.config, ranker=r)
    assert [s.name for s in stages][-2:] == ["rank:predicted", "choose"]


@pytest.mark.sim
def test_collect_experience_writes_rows_resumes_and_refuses_other_parameters(tmp_path,
                                                                             write_yaml):
    from partgrasp_drake.cli import main
    from partgrasp_drake.sim.experience import experience_xy

    objects = write_yaml({"objects": [
        {"name": "jar", "model": "package://partgrasp_drake/objects/novel/spice_jar.sdf"}]},
        "objects.yaml")
    out = tmp_path / "exp"
    args = ["collect-experience", "--objects", str(objects), "--snapshots-per-object", "1",
            "--candidates", "2", "-o", str(out), "--no-progress"]
    assert main(args) == 0
    X, y = experience_xy([out])
    assert X.shape == (2, len(FEATURE_NAMES)) and len(y) == 2
    # The pads' friction feature is the snapshot's drawn friction, not what the planner
    # of the snapshot was told (our gripper's 1.0).
    from partgrasp_drake.sim.experience import PAD_FRICTION, read_experience as _read

    drawn = [r["pad_friction"] for r in _read(out).to_pylist()]
    mu = X[:, FEATURE_NAMES.index("pad_friction")]
    np.testing.assert_array_equal(mu, drawn)
    assert np.all((mu >= PAD_FRICTION[0]) & (mu < 1.0))
    manifest = json.loads((out / "_manifest.json").read_text())
    assert manifest["format_version"] == 1 and manifest["candidates"] == 2
    assert main(args + ["--resume"]) == 0  # nothing left to run
    assert len(list(out.glob("part-*.parquet"))) == 1
    other = [a if a != "2" else "3" for a in args]  # --candidates 3
    assert main(other + ["--resume"]) == 2  # made with other parameters
    assert "depth_noise_max" not in manifest  # noise-free runs keep their old manifest
    # With noise: drawn per object, recorded per row and in the manifest.
    noisy = tmp_path / "noisy"
    assert main([a if a != str(out) else str(noisy) for a in args]
                + ["--depth-noise-max", "0.003", "--dropout-max", "0.1",
                   "--object-friction", "0.4", "0.6"]) == 0
    from partgrasp_drake.sim.experience import read_experience, snapshot_noise

    rows = read_experience(noisy).to_pylist()
    assert {(r["depth_noise"], r["dropout"]) for r in rows} == {snapshot_noise(0, "jar", 0.003,
                                                                              0.1)}
    made = json.loads((noisy / "_manifest.json").read_text())
    assert made["depth_noise_max"] == 0.003 and made["dropout_max"] == 0.1
    # The object's friction: drawn per snapshot in the range, recorded, in the manifest.
    assert all(0.4 <= r["object_friction"] <= 0.6 for r in rows)
    assert made["object_friction"] == [0.4, 0.6] and "object_friction" not in manifest
    assert all(r["object_friction"] is None for r in _read(out).to_pylist())


def test_snapshot_noise_is_drawn_per_object_within_the_maxima(tmp_path, write_yaml):
    from partgrasp_drake.cli import main
    from partgrasp_drake.sim.experience import snapshot_noise

    assert snapshot_noise(3, "jar", 0.0, 0.0) == (0.0, 0.0)
    draws = [snapshot_noise(3, f"obj{i}", 0.003, 0.1) for i in range(50)]
    assert draws == [snapshot_noise(3, f"obj{i}", 0.003, 0.1) for i in range(50)]
    sigma, dropout = np.array(draws).T
    assert 0 <= sigma.min() and sigma.max() <= 0.003 and 0 <= dropout.min()
    assert dropout.max() <= 0.1 and np.ptp(sigma) > 0.002  # spread over the range
    assert snapshot_noise(4, "obj0", 0.003, 0.1) != draws[0]  # another seed, another draw
    objects = write_yaml({"objects": [
        {"name": "jar", "model": "package://partgrasp_drake/objects/novel/spice_jar.sdf"}]},
        "objects.yaml")
    base = ["collect-experience", "--objects", str(objects), "--snapshots-per-object", "1",
            "--candidates", "1", "-o", str(tmp_path / "exp"), "--no-progress"]
    assert main(base + ["--depth-noise-max", "0.5"]) == 2  # refused: one-line error
    assert main(base + ["--dropout-max", "1.0"]) == 2
    assert main(base + ["--object-friction", "0.8", "0.4"]) == 2  # LO > HI
    assert main(base + ["--object-friction", "0", "0.4"]) == 2
    assert not (tmp_path / "exp").exists()


@pytest.mark.sim
def test_evaluate_with_a_ranker_orders_by_predicted_success(tmp_path, write_yaml):
    from partgrasp_drake.sim.evaluate import evaluate
    from partgrasp_drake.sim.results import read_records

    X, y = _rows()
    ranker = GraspRanker().fit(X, y).save(tmp_path / "r.npz")
    objects = write_yaml({"objects": [
        {"name": "jar", "model": "package://partgrasp_drake/objects/novel/spice_jar.sdf"}]},
        "objects.yaml")
    evaluate(None, objects, 1, output=tmp_path / "r.jsonl", show_progress=False,
             ranker_path=ranker)
    (rec,) = read_records(tmp_path / "r.jsonl")
    assert rec["plan_status"] == "planned" and "rank:predicted" in [s["name"]
                                                                    for s in rec["stages"]]
    assert rec["run"]["ranker_sha256"]
