"""Scale-robust part descriptors (FPFH + moments) and the "fpfh" options of learner and matcher."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from partgrasp_drake import PartDictionary, PartDictionaryLearner
from partgrasp_drake.learn import descriptors as DS
from partgrasp_drake.learn import features as F
from partgrasp_drake.learn import fpfh as FP
from partgrasp_drake.learn.learning import InvalidParameterError
from partgrasp_drake.learn.dissimilarity import dissimilarity
from partgrasp_drake.errors import ConfigError
from partgrasp_drake.plan.matching import MatchingConfig, PartMatcher
from partgrasp_drake.plan.observation import ObservedCloud
from partgrasp_drake.learn.parts import ROI
from partgrasp_drake.plan.templates import Template, prepare_template, prototype_templates

from conftest import observed, single_view


def cylinder_patch(radius=0.03, height=0.06, n=400, arc=np.pi, seed=0):
    """Points and outward normals on a half cylinder about z (through the origin of G)."""
    rng = np.random.default_rng(seed)
    a, z = rng.uniform(-arc / 2, arc / 2, n), rng.uniform(-height / 2, height / 2, n)
    return (np.column_stack([radius * np.cos(a), radius * np.sin(a), z]),
            np.column_stack([np.cos(a), np.sin(a), np.zeros(n)]))


def box_edge(size=0.06, n=400, seed=0):
    """Two faces of a box meeting at an edge along z."""
    rng = np.random.default_rng(seed)
    m, u = n // 2, rng.uniform(-size / 2, size / 2, (n, 2))
    p = np.vstack([np.column_stack([np.full(m, size / 2), u[:m]]),
                   np.column_stack([u[m:, 0], np.full(n - m, size / 2), u[m:, 1]])])
    nrm = np.vstack([np.tile([1.0, 0, 0], (m, 1)), np.tile([0, 1.0, 0], (n - m, 1))])
    return p, nrm


def random_pose(seed):
    R = Rotation.random(random_state=seed).as_matrix()
    return R, np.random.default_rng(seed).uniform(-0.5, 0.5, 3)


def estimate_normals(points, reference):
    """The PCA normals of one part, oriented to agree with ``reference``."""
    i, j, dist = FP.point_pairs(points, points, FP.NORMAL_RADIUS)
    return FP.pca_normals(points, np.zeros(len(points), int), i, j, dist, FP.NORMAL_RADIUS,
                          reference)


def fpfh(points, normals):
    """(n, 33) FPFH of each point of one part."""
    i, j, dist = FP.point_pairs(points, points, FP.FPFH_RADIUS)
    return FP.fpfh_from_pairs(points, normals, i, j, dist, FP.FPFH_RADIUS)


def part_descriptor(points, normals=None, **settings):
    """The (42,) descriptor of one part."""
    return F.part_descriptors([points], None if normals is None else [normals], **settings)[0]


# --- FPFH and the descriptor --------------------------------------------------------------

@pytest.mark.parametrize("seed", [1, 2, 3])
def test_fpfh_and_descriptor_are_invariant_to_rigid_transforms(seed):
    p, n = cylinder_patch(seed=seed)
    R, t = random_pose(seed)
    q, m = p @ R.T + t, n @ R.T
    # Normals (PCA, oriented by the reference) turn with the part; FPFH does not change.
    np.testing.assert_allclose(estimate_normals(q, m), estimate_normals(p, n) @ R.T,
                               atol=1e-9)
    np.testing.assert_allclose(fpfh(q, estimate_normals(q, m)),
                               fpfh(p, estimate_normals(p, n)), atol=1e-6)
    a, b = part_descriptor(p, n), part_descriptor(q, m)
    # Histogram, proportions and skewness: invariant to every rigid transform.
    np.testing.assert_allclose(b[:F.FRAME.start], a[:F.FRAME.start], atol=1e-6)
    assert DS.descriptor_distance(a, b, weights={"frame": 0.0}) < 1e-6
    # The spread along the gripper's axes turns with the part (on purpose), not with
    # a translation.
    np.testing.assert_allclose(part_descriptor(p + t, n), a, atol=1e-6)


def test_descriptor_distance_is_robust_to_scale_where_the_papers_is_not():
    p, n = cylinder_patch()
    big = p * 1.3            # the same patch 1.3x larger (radius 3.9 cm)
    box, box_n = box_edge()
    cyl, scaled, edge = (part_descriptor(x, y) for x, y in ((p, n), (big, n), (box, box_n)))
    d_scaled, d_box = DS.descriptor_distance(cyl, scaled), DS.descriptor_distance(cyl, edge)
    assert d_scaled < 0.2 * d_box
    # The paper's dissimilarity, as a mean truncated cost per point: the scaled patch is
    # far (its surface is 9 mm off and stretched), farther than half its range.
    paper_scaled = dissimilarity(p, big) / (2 * len(p))
    assert paper_scaled > 0.3
    assert paper_scaled > 2 * d_scaled


def test_distances_are_symmetric_non_negative_and_zero_on_the_diagonal():
    parts = [cylinder_patch(r, seed=s) for r, s in ((0.02, 0), (0.03, 1), (0.05, 2))]
    parts += [box_edge(seed=3), box_edge(0.04, seed=4)]
    A = F.part_descriptors([p for p, _ in parts], [n for _, n in parts])
    assert A.shape == (5, F.DESCRIPTOR_SIZE) and np.isfinite(A).all()
    np.testing.assert_allclose(A[:, F.HIST].sum(axis=1), 1.0)
    np.testing.assert_allclose(A[:, F.SHAPE].sum(axis=1), 1.0)
    D = DS.descriptor_distance_matrix(A)
    np.testing.assert_array_equal(D, D.T)
    np.testing.assert_array_equal(np.diag(D), 0.0)
    assert (D[~np.eye(5, dtype=bool)] > 0).all()
    for i in range(5):
        assert DS.descriptor_distance(A[i], A[i]) == 0.0
        for j in range(5):
            assert DS.descriptor_distance(A[i], A[j]) == DS.descriptor_distance(A[j], A[i])
            assert DS.descriptor_distance(A[i], A[j]) == pytest.approx(D[i, j], abs=1e-6)
    # The batch gives each part what it gives alone (parts never see each other's points).
    np.testing.assert_allclose(part_descriptor(*parts[2]), A[2], atol=1e-9)


def test_a_part_of_too_few_points_has_no_descriptor_and_is_far_from_all():
    p, n = cylinder_patch()
    A = F.part_descriptors([p, p[:F.MIN_POINTS - 1]], [n, n[:F.MIN_POINTS - 1]])
    assert np.isnan(A[1]).all()
    assert DS.descriptor_distance(A[0], A[1]) == F.SCALE
    D = DS.descriptor_distance_matrix(A)
    assert D[0, 1] == D[1, 0] == F.SCALE and D[1, 1] == 0.0


def test_large_parts_are_subsampled_for_the_histogram_only():
    p, n = cylinder_patch(n=3 * F.MAX_POINTS)
    desc, per_point = F.part_descriptors([p], [n], return_fpfh=True)
    assert per_point[0].shape == (F.MAX_POINTS, F.HIST_SIZE)
    full = F.part_descriptors([p], [n], max_points=len(p))[0]
    np.testing.assert_allclose(desc[0][F.HIST_SIZE:], full[F.HIST_SIZE:])  # moments: all
    assert DS.descriptor_distance(desc[0], full) < 0.05


@pytest.mark.parametrize("call, words", [
    (lambda: F.part_descriptors([np.zeros((10, 2))]), "(n, 3)"),
    (lambda: F.part_descriptors([np.full((10, 3), np.nan)]), "NaN"),
    (lambda: F.part_descriptors([]), "no parts"),
    (lambda: part_descriptor(np.zeros((10, 3)), radius=0.0), "radius"),
    (lambda: F.part_descriptors([np.zeros((10, 3))], [np.zeros((9, 3))]), "normals"),
    (lambda: DS.descriptor_distance_matrix(np.zeros((2, 5))), "shape"),
    (lambda: DS.descriptor_distance_matrix(np.zeros((2, 42)), weights={"colour": 1}), "colour"),
    (lambda: DS.descriptor_distance_matrix(np.zeros((2, 42)), weights={"hist": -1}),
     "non-negative"),
    (lambda: F.check_dissimilarity("spin-images"), "'paper', 'fpfh'"),
])
def test_bad_inputs_give_clear_errors(call, words):
    with pytest.raises(ValueError, match=None) as e:
        call()
    assert words in str(e.value)


# --- the learner ----------------------------------------------------------------------------

@pytest.fixture(scope="module")
def fpfh_learner(poc_demos_path):
    return PartDictionaryLearner(random_state=0, dissimilarity="fpfh").fit(poc_demos_path)


def test_learner_with_fpfh_gives_a_valid_dictionary(fpfh_learner, poc_learner, tmp_path):
    L = fpfh_learner
    n = len(L.candidates_)
    assert L.descriptors_.shape == (n, F.DESCRIPTOR_SIZE)
    np.testing.assert_allclose(L.distance_matrix_, DS.descriptor_distance_matrix(L.descriptors_))
    assert 2 <= L.n_clusters_ < n and sorted(set(L.labels_)) == list(range(L.n_clusters_))
    assert L.timings_["descriptors"] <= L.timings_["distance_matrix"]
    d = L.dictionary_
    assert d.params["dissimilarity"] == "fpfh"
    assert d.params["descriptor"]["weights"] == F.DEFAULT_WEIGHTS
    path = d.save(tmp_path / "fpfh.npz")
    back = PartDictionary.load(path)
    assert len(back) == len(d) and back.params == d.params
    np.testing.assert_array_equal(back.labels, d.labels)
    # The paper's dissimilarity (the default) records no such key: its files stay as they were.
    assert "dissimilarity" not in poc_learner.dictionary_.params
    assert "descriptor" not in poc_learner.dictionary_.params


def test_learner_rejects_an_unknown_dissimilarity(poc_demos_path):
    with pytest.raises(InvalidParameterError, match="'dissimilarity' parameter"):
        PartDictionaryLearner(dissimilarity="spin").fit(poc_demos_path)


def test_cli_learn_takes_the_dissimilarity(poc_demos_path, tmp_path, capsys):
    from partgrasp_drake.cli import main

    out = tmp_path / "d.npz"
    assert main(["learn", str(poc_demos_path), "-o", str(out), "--dissimilarity", "fpfh",
                 "--clusters", "3", "--no-progress"]) == 0
    text = capsys.readouterr().out
    assert "3 prototypes from 27 part candidates" in text and "descriptors" in text
    assert PartDictionary.load(out).params["dissimilarity"] == "fpfh"
    with pytest.raises(SystemExit) as e:
        main(["learn", str(poc_demos_path), "-o", str(out), "--dissimilarity", "spin"])
    assert e.value.code == 2
    assert "--dissimilarity" in capsys.readouterr().err


# --- the matcher ----------------------------------------------------------------------------

def test_matcher_with_fpfh_reranks_the_same_fits(poc_learner):
    templates = prototype_templates(poc_learner.dictionary_)
    cloud, _ = single_view("package://partgrasp_drake/objects/poc/cylinder_medium.sdf")
    paper = PartMatcher(templates, MatchingConfig()).match(observed(cloud))
    fpfh = PartMatcher(templates, MatchingConfig(dissimilarity="fpfh")).match(observed(cloud))
    assert fpfh and fpfh == sorted(fpfh, key=lambda c: c.rank_key)
    # The same fits (poses, fit costs): only their ranking keys moved.
    def fits(cands):
        return sorted((c.prototype, round(c.score, 12), tuple(np.round(c.X_WG, 9).ravel()))
                      for c in cands)
    assert fits(paper) == fits(fpfh)
    moved = {(c.prototype, round(c.score, 12)): c.rank_key for c in paper}
    assert any(abs(moved[(c.prototype, round(c.score, 12))] - c.rank_key) > 1e-6 for c in fpfh)


def test_rerank_blends_the_descriptor_distance_and_favours_the_same_shape_at_another_size():
    cfg = MatchingConfig()
    roi = ROI("band", (0.0, 0.0, 0.0), (0.06, 0.06, 0.04))
    p, n = cylinder_patch(0.03, arc=2 * np.pi, n=900)  # a band around z in G
    band = prepare_template(Template(p, n, roi, 0.09, 0), cfg, np.random.default_rng(0))
    box, box_n = box_edge(0.05, n=900)
    edge = prepare_template(Template(box, box_n, roi, 0.09, 1), cfg, np.random.default_rng(0))
    td = DS.TemplateDescriptors.of([band, edge])
    # Seen from +x: the camera-facing half of a band 1.3x larger, G at its axis.
    big, big_n = cylinder_patch(0.039, 0.08, n=900, seed=5)
    views = np.array([[0.5, 0.0, 0.0]])
    obs = ObservedCloud.from_points(big[big_n @ [1.0, 0, 0] > 0], views)
    I = np.eye(3)
    same_shape, other_shape = td.distances(obs, [(0, I, np.zeros(3)), (1, I, np.zeros(3))])
    assert same_shape < 0.5 * other_shape
    from partgrasp_drake.plan.candidates import GraspCandidate

    X = np.eye(4)
    cands = [GraspCandidate(X, 0.09, 0, 0.4, 0.5), GraspCandidate(X, 0.09, 1, 0.3, 0.4)]
    out = td.rerank(obs, cands, 0.5)
    assert out[0].rank_key == pytest.approx(0.5 + 0.5 * (same_shape - 0.4))
    assert out[1].rank_key == pytest.approx(0.4 + 0.5 * (other_shape - 0.3))
    assert out[0].rank_key < out[1].rank_key       # the band of another size now ranks first
    assert [c.score for c in out] == [0.4, 0.3]    # the paper's fit cost is kept


def test_matcher_rejects_bad_options(poc_learner):
    from partgrasp_drake.plan.config import planner_config_from_mapping

    templates = prototype_templates(poc_learner.dictionary_)
    with pytest.raises(ValueError, match="matching.dissimilarity: expected one of"):
        PartMatcher(templates, MatchingConfig(dissimilarity="spin"))
    with pytest.raises(ValueError, match="matching.descriptor_weight"):
        PartMatcher(templates, MatchingConfig(dissimilarity="fpfh", descriptor_weight=2.0))
    with pytest.raises(ConfigError, match="matching.dissimilarity"):
        planner_config_from_mapping({"matching": {"dissimilarity": "spin"}})
    assert planner_config_from_mapping(
        {"matching": {"dissimilarity": "fpfh"}}).matching.dissimilarity == "fpfh"
