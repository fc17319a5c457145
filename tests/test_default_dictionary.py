"""The default dictionary: learned from the training library, shipped, used when none is given."""

import numpy as np
import pytest

from partgrasp_drake import PartGraspPlanner
from partgrasp_drake.learn.dictionary import DEFAULT_DICTIONARY, PartDictionary
from partgrasp_drake.plan.config import PLANNED

from conftest import ROOT, single_view


@pytest.fixture(scope="module")
def default():
    return PartDictionary.default()


def test_the_shipped_dictionary_is_small_and_summarizes_the_library(default):
    assert DEFAULT_DICTIONARY.stat().st_size < 20e6
    assert default.distance_matrix is None  # compact: only what the planners need
    n = len(default.candidates)
    assert len(default) >= 20 and n / len(default) >= 5  # much smaller than the experience
    # Every family of the library is in the experience, and handles and lids have parts.
    families = {g.object.rsplit("_", 1)[0] for g in default.grasps}
    assert {"can", "bottle", "jar", "box", "mug", "jug", "pot", "pan", "hammer", "tool",
            "pebble"} <= families
    assert {p.grasp_type for p in default} == {"cylindrical", "parallel", "pinch"}
    assert PartDictionary.default() is default  # loaded once per process


def test_a_planner_without_arguments_plans_with_it(default):
    planner = PartGraspPlanner()
    assert planner.dictionary is default and planner.config.method == "part"
    cands, status = planner.plan(single_view(
        "package://partgrasp_drake/objects/poc/cylinder_medium.sdf")[0])
    assert status.code == PLANNED and cands[0].prototype < len(default)


@pytest.mark.slow
def test_make_dictionary_rebuilds_it(tmp_path):
    """What `make dictionary` runs, from the checked-in demonstrations (about a minute).

    The part candidates are cut bit for bit as shipped. The kernel-PCA embedding comes
    from LAPACK, whose OpenBLAS kernels are picked per CPU: on another processor it
    differs by ~1e-12, and the normalized cut's k-means over 126 clusters can settle
    differently from there (adjusted Rand index 0.96 between an AMD EPYC and the
    machine that made the shipped file). On the machine that made it, the rebuild is
    byte-identical; anywhere, the same data, the same number of prototypes and nearly
    the same clusters."""
    from sklearn.metrics import adjusted_rand_score

    from partgrasp_drake.learn.learning import learn_dictionary

    out = tmp_path / "default.npz"
    learner, _ = learn_dictionary(ROOT / "examples/library/demos.yaml", out, seed=0,
                                  compact=True)
    assert learner.timings_["distance_matrix"] + learner.timings_["clustering"] < 300
    built, shipped = np.load(out), np.load(DEFAULT_DICTIONARY)
    assert sorted(built.files) == sorted(shipped.files)
    for key in ("object_points", "object_normals", "object_offsets",
                "candidate_point_indices", "candidate_offsets"):
        np.testing.assert_array_equal(built[key], shipped[key], err_msg=key)
    np.testing.assert_allclose(built["embedding"], shipped["embedding"], rtol=0, atol=1e-8)
    labels, default = learner.dictionary_.labels, PartDictionary.default()
    assert len(learner.dictionary_) == len(default)
    assert adjusted_rand_score(labels, default.labels) > 0.9
    if np.array_equal(labels, default.labels):
        assert out.read_bytes() == DEFAULT_DICTIONARY.read_bytes()