"""The default dictionary: learned from the training library, shipped, used when none is given."""

import numpy as np
import pytest

from partgrasp_drake import PartGraspPlanner
from partgrasp_drake.dictionary import DEFAULT_DICTIONARY, PartDictionary
from partgrasp_drake.planning import PLANNED

from conftest import ROOT
from test_matching import single_view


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
def test_make_dictionary_rebuilds_it_byte_identical(tmp_path):
    """What `make dictionary` runs, from the checked-in demonstrations (about a minute)."""
    from partgrasp_drake.learning import learn_dictionary

    out = tmp_path / "default.npz"
    learner, _ = learn_dictionary(ROOT / "examples/library/demos.yaml", out, seed=0,
                                  compact=True)
    assert out.read_bytes() == DEFAULT_DICTIONARY.read_bytes()
    assert learner.timings_["distance_matrix"] + learner.timings_["clustering"] < 300
    np.testing.assert_array_equal(learner.dictionary_.labels, PartDictionary.default().labels)
