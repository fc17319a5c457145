"""Baseline grasp generators."""

import numpy as np
import pytest

from partgrasp_drake.baselines import (METHODS, antipodal_grasps, centroid_grasps, make_generator,
                                       per_example_templates, whole_object_templates)
from partgrasp_drake.matching import MatchingConfig

from test_filtering import box_cloud
from test_matching import CAMERA, single_view


def test_centroid_grasp_is_top_down_at_the_box_centre_across_the_narrow_side():
    cloud = box_cloud([0.01, -0.02, 0.06], [0.05, 0.09, 0.12])
    (g,) = centroid_grasps(cloud, MatchingConfig())
    X = g.X_WG
    np.testing.assert_allclose(X[:2, 3], [0.01, -0.02], atol=2e-3)
    assert X[2, 3] == pytest.approx(0.12 - 0.02, abs=1e-6)
    np.testing.assert_allclose(X[:3, 2], [0, 0, -1], atol=1e-9)
    assert abs(X[0, 0]) > 0.99  # closing along x: the 5 cm side
    assert g.width == pytest.approx(0.11)


def test_antipodal_pairs_close_across_opposite_faces():
    cloud, X_WO = single_view("package://partgrasp_drake/objects/poc/cylinder_medium.sdf",
                              spacing=0.002)
    cands = antipodal_grasps(cloud, MatchingConfig(view_points=(tuple(CAMERA),)))
    assert cands
    best = cands[0]
    # The closing axis is horizontal and the grasp centre on the cylinder's axis.
    assert abs(best.X_WG[2, 0]) < 0.3
    assert np.linalg.norm(best.X_WG[:2, 3] - X_WO[:2, 3]) < 0.01
    assert 0.07 < best.width <= 0.11


def test_template_baselines_come_from_the_training_experience(poc_learner):
    d = poc_learner.dictionary_
    per = per_example_templates(d)
    whole = whole_object_templates(d)
    assert len(per) == len(d.candidates) and len(whole) == len(d.grasps)
    w = whole[0]
    # The whole-object ROI spans the object, wider than the finger opening.
    assert np.all(w.roi.bounded(w.width).contains(w.points))
    assert np.ptp(w.points[:, 0]) > 0 and w.roi.bounded(0.01).half_extents == w.roi.half_extents
    for m in METHODS:
        gen = make_generator(m, d, MatchingConfig(view_points=(tuple(CAMERA),)))
        assert callable(gen)
    with pytest.raises(ValueError, match="needs a dictionary"):
        make_generator("part", None)
    with pytest.raises(ValueError, match="planner must be one of"):
        make_generator("random", d)
