"""Baseline grasp generators and the generator registry."""

import numpy as np
import pytest

from partgrasp_drake.plan.generators.antipodal import antipodal_grasps
from partgrasp_drake.plan.generators.centroid import centroid_grasps
from partgrasp_drake.plan.generators import METHODS, make_generator
from partgrasp_drake.world.gripper import GripperModel
from partgrasp_drake.plan.templates import per_example_templates, whole_object_templates

from conftest import box_cloud, observed, single_view


def test_centroid_grasp_is_top_down_at_the_box_centre_across_the_narrow_side():
    obs = observed(box_cloud([0.01, -0.02, 0.06], [0.05, 0.09, 0.12]))
    (g,) = centroid_grasps(obs)
    X = g.X_WG
    np.testing.assert_allclose(X[:2, 3], [0.01, -0.02], atol=2e-3)
    # 2 cm below the top of the (voxel-averaged) cloud.
    assert X[2, 3] == pytest.approx(obs.points[:, 2].max() - 0.02, abs=1e-9)
    assert obs.points[:, 2].max() == pytest.approx(0.12, abs=3e-3)
    np.testing.assert_allclose(X[:3, 2], [0, 0, -1], atol=1e-9)
    assert abs(X[0, 0]) > 0.99  # closing along x: the 5 cm side
    assert g.width == pytest.approx(0.11) and g.method == "centroid"


def test_antipodal_pairs_close_across_opposite_faces():
    cloud, X_WO = single_view("package://partgrasp_drake/objects/poc/cylinder_medium.sdf",
                              spacing=0.002)
    cands = antipodal_grasps(observed(cloud))
    assert cands
    best = cands[0]
    # The closing axis is horizontal and the grasp centre on the cylinder's axis.
    assert abs(best.X_WG[2, 0]) < 0.3
    assert np.linalg.norm(best.X_WG[:2, 3] - X_WO[:2, 3]) < 0.01
    assert 0.07 < best.width <= 0.11


def test_geometric_generators_respect_a_smaller_gripper():
    # All faces seen: normals point away from the centroid. 25 mm across fits a 70 mm stroke.
    obs = observed(box_cloud([0.0, 0.0, 0.06], [0.025, 0.09, 0.12]), views=np.zeros((0, 3)))
    small = GripperModel(stroke=0.07)
    assert centroid_grasps(obs, gripper=small)[0].width == pytest.approx(0.07)
    cands = antipodal_grasps(obs, gripper=small)
    assert cands and max(c.width for c in cands) <= 0.07 + 1e-12


def test_template_baselines_come_from_the_training_experience(poc_learner):
    d = poc_learner.dictionary_
    per = per_example_templates(d)
    whole = whole_object_templates(d)
    assert len(per) == len(d.candidates) and len(whole) == len(d.grasps)
    w = whole[0]
    # The whole-object ROI spans the object, wider than the finger opening, and is not clipped.
    assert np.all(w.roi.contains(w.points)) and not w.clip_roi
    assert np.ptp(w.points[:, 0]) > 0


def test_every_method_generates_ranked_candidates_of_its_own(poc_learner):
    d = poc_learner.dictionary_
    cloud, X_WO = single_view("package://partgrasp_drake/objects/poc/cylinder_medium.sdf")
    obs = observed(cloud)
    for m in METHODS:
        cands = make_generator(m, d)(obs)
        if m == "edge-pinch":  # a cylinder has no thin part
            assert cands == []
            continue
        assert cands, m
        assert {c.method for c in cands} == {m}
        keys = [c.rank_key for c in cands]
        assert keys == sorted(keys), m
        # Every method finds the cylinder (within its radius of the axis, horizontally).
        assert np.linalg.norm(cands[0].X_WG[:2, 3] - X_WO[:2, 3]) < 0.05, m
    with pytest.raises(ValueError, match="needs a dictionary"):
        make_generator("part", None)
    with pytest.raises(ValueError, match="planner must be one of"):
        make_generator("random", d)


@pytest.mark.parametrize("camera", [(0.45, 0.0, 0.45), (0.0, 0.5, 0.4), (-0.35, -0.35, 0.4)])
def test_edge_pinch_takes_a_pots_handles_not_its_body(camera):
    """The stock pot (novel set): a body wider than the opening with two side handles.
    Edge pinches close vertically on the handles (outside the body's 9 cm radius),
    never on the rim or the lid; a plain bottle or a tumbler offers no thin part."""
    from partgrasp_drake.plan.generators.edge_pinch import edge_pinch_grasps

    camera = np.array(camera)
    pot, X_WO = single_view("package://partgrasp_drake/objects/novel/stock_pot.sdf",
                            camera=camera)
    cands = edge_pinch_grasps(observed(pot, views=(camera,)))
    assert cands
    for c in cands:
        assert c.method == "edge-pinch"
        np.testing.assert_allclose(c.X_WG[:3, 0], [0, 0, 1], atol=1e-9)   # closing vertically
        assert abs(c.X_WG[2, 2]) < 1e-9                                   # approaching level
        assert np.linalg.norm(c.X_WG[:2, 3] - X_WO[:2, 3]) > 0.095
        assert c.width < 0.08
    for name in ("thermos", "tumbler"):
        cloud, _ = single_view(f"package://partgrasp_drake/objects/novel/{name}.sdf",
                               camera=camera)
        assert edge_pinch_grasps(observed(cloud, views=(camera,))) == []


def test_antipodal_offers_level_approaches_for_a_vertical_closing_line():
    """A slab held up in the air, seen from above and from below: its faces' normals are
    vertical, so antipodal pairs close vertically and can only be approached horizontally
    (before, none were made)."""
    slab = box_cloud([0.0, 0.0, 0.045], [0.08, 0.08, 0.02])
    cands = antipodal_grasps(observed(slab, views=((0.05, 0.03, 0.5), (0.05, 0.03, -0.4))))
    vertical = [c for c in cands if abs(c.X_WG[2, 0]) > 0.95]
    assert vertical
    assert all(abs(c.X_WG[2, 2]) < 1e-9 for c in vertical)
    assert all(0.02 < c.width < 0.08 for c in vertical)
