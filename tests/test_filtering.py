"""Collision and support checks of grasp candidates."""

import numpy as np
import pytest

import plan_reference as REF
from partgrasp_drake.plan.candidates import GraspCandidate
from partgrasp_drake.plan.filtering import FilterConfig, GraspFilter, StaticScene
from partgrasp_drake.world.gripper import DEFAULT_GRIPPER, Box, GripperModel
from partgrasp_drake.world.models import TABLE_URI
from partgrasp_drake.world.transforms import make_pose

from conftest import TOP_DOWN, box_cloud


@pytest.fixture(scope="module")
def grasp_filter():
    return GraspFilter(FilterConfig(), StaticScene())


def test_swept_box_matches_sampled_sweep():
    rng = np.random.default_rng(0)
    box = Box("b", np.array([0.01, -0.02, 0.03]), np.array([0.02, 0.01, 0.015]))
    d = np.array([0.3, -0.5, 0.8])
    d /= np.linalg.norm(d)
    pts = rng.uniform(-0.02, 0.12, size=(20000, 3))
    exact = REF.swept_box_mask(pts, box, d, 0.1, 0.0)
    sampled = np.zeros(len(pts), bool)
    for s in np.linspace(0, 0.1, 801):
        sampled |= np.all(np.abs(pts - s * d - box.center) <= box.half_extents, axis=1)
    assert exact.sum() > 100
    assert np.sum(exact != sampled) <= 3  # only points within a sampling step of the border


def test_a_good_top_grasp_on_a_box_passes(grasp_filter):
    cloud = box_cloud([0, 0, 0.06], [0.05, 0.08, 0.12])
    X = make_pose([0, 0, 0.10], rpy=TOP_DOWN)  # 2 cm below the top, closing across 5 cm
    assert grasp_filter.check(X, 0.08, cloud) is None


@pytest.mark.parametrize("X, width, reason", [
    (make_pose([0, 0, 0.10], rpy=TOP_DOWN), 0.04, "collision_at_grasp"),      # fingers in it
    (make_pose([0, 0, 0.10], rpy=TOP_DOWN), 0.2, "width_out_of_range"),
    (make_pose([0, 0, 0.10], rpy=[np.pi, 0, np.pi / 2]), 0.08, "collision_at_grasp"),  # 8 cm side
    (make_pose([0.3, 0, 0.10], rpy=TOP_DOWN), 0.08, "too_few_points_between_pads"),
    (make_pose([0, 0, 0.015], rpy=TOP_DOWN), 0.11, "collision_at_grasp"),  # palm in the box
])
def test_bad_grasps_are_rejected_with_their_reason(grasp_filter, X, width, reason):
    cloud = box_cloud([0, 0, 0.06], [0.05, 0.08, 0.12])
    assert grasp_filter.check(X, width, cloud) == reason


def test_an_obstacle_on_the_approach_is_rejected(grasp_filter):
    cloud = box_cloud([0, 0, 0.06], [0.05, 0.08, 0.12])
    X = make_pose([0, 0, 0.10], rpy=TOP_DOWN)
    # Small blocks at 24 cm, where the open fingers pass on the way down from the
    # pre-grasp (fingers from 18.2 to 26.2 cm there) but above the whole gripper at the
    # grasp (palm top at 22.2 cm).
    bars = np.vstack([box_cloud([sx * 0.0485, 0, 0.24], [0.01, 0.01, 0.01], 0.002)
                      for sx in (-1, 1)])
    assert grasp_filter.check(X, 0.08, cloud) is None
    assert grasp_filter.check(X, 0.08, np.vstack([cloud, bars])) == "collision_on_approach"


def test_descent_through_an_overhang_is_rejected(grasp_filter):
    # A side grasp on a post under a shelf: the approach is clear, but coming down to the
    # pre-grasp (10 cm back along -z of G) the gripper passes through the shelf.
    post = box_cloud([0, 0, 0.06], [0.04, 0.04, 0.12])
    shelf = box_cloud([-0.10, 0, 0.20], [0.12, 0.12, 0.01])
    X = make_pose([0, 0, 0.06], rpy=[np.pi / 2, 0, np.pi / 2])  # z_G = +x_W, x_G = +y_W
    np.testing.assert_allclose(X[:3, 2], [1, 0, 0], atol=1e-12)
    X[:3, 3] = [0, 0, 0.06]
    # Approach from -x: z_G = +x_W means the pre-grasp is at x = -0.10, under the shelf.
    assert grasp_filter.check(X, 0.07, post) is None
    assert grasp_filter.check(X, 0.07, np.vstack([post, shelf])) == "collision_on_descent"


def test_fingers_below_the_table_collide_with_the_scene(grasp_filter):
    cloud = box_cloud([0, 0, 0.02], [0.05, 0.08, 0.04])
    X = make_pose([0, 0, 0.005], rpy=TOP_DOWN)  # fingertips 13 mm below the table top
    assert grasp_filter.check(X, 0.08, cloud) == "collision_with_scene"
    X[2, 3] = 0.03  # tips 12 mm above it
    assert grasp_filter.check(X, 0.08, cloud) is None


@pytest.mark.parametrize("models", [(), ((TABLE_URI, np.eye(4)),)], ids=["slab", "table_model"])
def test_static_scene_agrees_with_the_table_plane(models):
    scene = StaticScene(table_z=0.0, models=models, margin=0.0)
    rng = np.random.default_rng(2)
    checked = 0
    for _ in range(30):
        # Within the table model's 1 m x 1 m top, away from its edges.
        X = make_pose([*rng.uniform(-0.2, 0.2, 2), rng.uniform(0.0, 0.15)],
                      rpy=rng.uniform(-np.pi, np.pi, 3))
        width = rng.uniform(0.02, 0.11)
        lowest = min((b.corners() @ X[:3, :3].T + X[:3, 3])[:, 2].min()
                     for b in DEFAULT_GRIPPER.boxes(width))
        # The studs stand 1.5 mm out of the finger boxes: ambiguous within that band.
        if abs(lowest) > 0.004:
            assert scene.collides(X, width) == (lowest < 0), (lowest, X)
            checked += 1
    assert checked > 15


def test_a_smaller_gripper_is_checked_with_its_own_stroke():
    cloud = box_cloud([0, 0, 0.06], [0.05, 0.08, 0.12])
    X = make_pose([0, 0, 0.10], rpy=TOP_DOWN)
    small = GraspFilter(FilterConfig(), None, GripperModel(stroke=0.08))
    assert small.check(X, 0.075, cloud) is None
    assert small.check(X, 0.09, cloud) == "width_out_of_range"
    assert GraspFilter(FilterConfig(), None).check(X, 0.09, cloud) is None


def test_filter_stops_after_enough_accepted(grasp_filter):
    cloud = box_cloud([0, 0, 0.06], [0.05, 0.08, 0.12])
    good = make_pose([0, 0, 0.10], rpy=TOP_DOWN)
    c = [GraspCandidate(good, 0.04, 0, 0.1, 0.1, 0, 0, 0, 0)] + \
        [GraspCandidate(good, 0.08, i, 0.1, 0.1, 0, 0, 0, 0) for i in range(1, 6)]
    r = grasp_filter.filter(c, cloud, max_accepted=2)
    assert [x.prototype for x in r.accepted] == [1, 2]
    assert r.counts == {"collision_at_grasp": 1}
    inside = REF.in_gripper(np.array([[0, 0, -0.09], [0, 0, 0.0], [0.051, 0, 0.0]]), 0.08,
                            DEFAULT_GRIPPER)
    assert inside.tolist() == [True, False, True]  # palm, between the pads, a finger


def test_a_near_miss_is_repaired_by_a_small_shift(grasp_filter):
    cloud = box_cloud([0, 0, 0.06], [0.05, 0.08, 0.12])
    # Off by 5 mm along x (closing): a finger grazes the box at this opening.
    X = make_pose([0.0055, 0, 0.10], rpy=TOP_DOWN)
    assert grasp_filter.check(X, 0.062, cloud) == "collision_at_grasp"
    r = grasp_filter.filter([GraspCandidate(X, 0.062, 0, 0.1, 0.1, 0, 0, 0, 0)], cloud)
    assert len(r.accepted) == 1
    fixed = r.accepted[0].X_WG
    assert grasp_filter.check(fixed, 0.062, cloud) is None
    assert np.linalg.norm(fixed[:3, 3] - X[:3, 3]) <= 0.0101
    np.testing.assert_array_equal(fixed[:3, :3], X[:3, :3])
