"""Unseen space behind the object, the table clearance of the real fingertips, the lever arm
of gravity about the closing line, and the top-down fallback generator."""

import numpy as np
import pytest

from partgrasp_drake.plan.generators.top_down import topdown_grasps
from partgrasp_drake.plan.filtering import FilterConfig, GraspFilter
from partgrasp_drake.world.gripper import DEFAULT_GRIPPER
from partgrasp_drake.plan.observation import ObservedCloud
from partgrasp_drake.plan.unseen import UnseenConfig, estimated_view_point, unseen_points
from partgrasp_drake.plan.contacts import lever_arm
from partgrasp_drake.world.transforms import make_pose

from conftest import TOP_DOWN


def visible_cylinder(view, radius=0.07, height=0.12, spacing=0.004):
    """The points of an upright cylinder (axis z through the origin, base on z = 0) that a
    camera at ``view`` sees: side points facing it and the top disc."""
    view = np.asarray(view, float)
    n_a = int(2 * np.pi * radius / spacing)
    a = np.linspace(0, 2 * np.pi, n_a, endpoint=False)
    z = np.arange(spacing, height, spacing)
    A, Z = np.meshgrid(a, z)
    side = np.column_stack([radius * np.cos(A.ravel()), radius * np.sin(A.ravel()), Z.ravel()])
    normal = np.column_stack([np.cos(A.ravel()), np.sin(A.ravel()), np.zeros(A.size)])
    side = side[np.einsum("ij,ij->i", normal, view - side) > 0]
    g = np.arange(-radius, radius + 1e-9, spacing)
    X, Y = np.meshgrid(g, g)
    top = np.column_stack([X.ravel(), Y.ravel(), np.full(X.size, height)])
    top = top[np.linalg.norm(top[:, :2], axis=1) <= radius]
    return np.vstack([side, top])


def test_unseen_space_fills_the_far_side_of_a_wide_body():
    view = np.array([0.6, 0.0, 0.5])
    obs = ObservedCloud.from_points(visible_cylinder(view), [view], table_z=0.0)
    q = unseen_points(obs)
    assert len(q) > 100
    assert np.all(q[:, 2] > 0.0)  # never below the table top
    assert np.all(obs.occluded(q))  # only where the camera could not see
    # Rays enter through the top and run down-away: the top of the hidden back half is
    # covered to the far wall; lower down, behind the front wall, at least to the axis.
    for z0, z1, reach in ((0.08, 0.12, -0.06), (0.0, 0.08, 0.01)):
        layer = q[(q[:, 2] >= z0) & (q[:, 2] < z1)]
        assert layer[:, 0].min() < reach, (z0, z1)
    # ... and the guess stays near the body: never farther than max_depth behind it.
    assert np.linalg.norm(q[:, :2], axis=1).max() < 0.07 + UnseenConfig().max_depth


def test_the_guessed_camera_lies_on_the_seen_side():
    for view in ([0.6, 0.0, 0.5], [-0.3, 0.4, 0.35], [0.0, -0.7, 0.3]):
        view = np.asarray(view, float)
        p = visible_cylinder(view)
        obs = ObservedCloud.from_points(p, (), table_z=0.0)
        n, _ = obs.local_frames()
        guess = estimated_view_point(p, n)
        d_true = (view - p.mean(axis=0))[:2]
        d_guess = (guess - p.mean(axis=0))[:2]
        cos = d_true @ d_guess / np.linalg.norm(d_true) / np.linalg.norm(d_guess)
        assert cos > np.cos(np.radians(35)), view
        assert len(unseen_points(obs)) > 50  # blind, the guess still makes a shadow


def test_a_grasp_with_a_finger_inside_the_unseen_back_is_rejected():
    view = np.array([0.6, 0.0, 0.5])
    p = visible_cylinder(view)
    obs = ObservedCloud.from_points(p, [view], table_z=0.0)
    q = unseen_points(obs)
    f = GraspFilter(FilterConfig(), None, DEFAULT_GRIPPER, table_z=0.0)
    # A top-down grasp across x at the body's middle, 8 cm open: fingers at x = +-4 cm,
    # the far one (x = -4 cm) inside the hidden back of the 14 cm-wide body.
    X = make_pose([0.0, 0.0, 0.10], rpy=TOP_DOWN)
    # Without the guess the seen points alone decide, for what they show (the top disc in
    # the fingers): nothing tells them of the space behind the body.
    assert f.check(X, 0.08, p) == "collision_at_grasp"
    assert f.check(X, 0.08, p, q) in ("collision_with_unseen", "collision_at_grasp",
                                      "collision_on_approach")
    # Unseen points alone decide it where the observed ones say nothing: drop the seen
    # points from the finger's path and keep only the guess.
    far = q[q[:, 0] < -0.02]
    assert f.check(X, 0.08, np.zeros((0, 3)), far) == "collision_with_unseen"
    assert f.config.check_unseen


def test_fingertips_keep_clear_of_the_table_and_are_lifted_by_repair():
    f = GraspFilter(FilterConfig(), None, DEFAULT_GRIPPER, table_z=0.0)
    # A flat bar 2 cm high: the naive top-down grasp with G 1 cm up presses the tips in.
    g = np.arange(-0.05, 0.05, 0.004)
    X_, Y_ = np.meshgrid(g, np.arange(-0.012, 0.012, 0.004))
    bar = np.column_stack([X_.ravel(), Y_.ravel(), np.full(X_.size, 0.02)])
    X = make_pose([0.0, 0.0, 0.01], rpy=[np.pi, 0, np.pi / 2])  # close across y
    tip = f.tip_height(X, 0.05)
    assert tip < 0.0
    assert f.check(X, 0.05, bar) == "fingertips_at_table"
    fixed = f.repair(X, 0.05, bar, reason="fingertips_at_table")
    assert fixed is not None
    assert f.tip_height(fixed, 0.05) >= f.config.tip_clearance - 1e-9
    assert f.tip_height(fixed, 0.05) < f.config.tip_clearance + 2e-3  # just enough
    np.testing.assert_allclose(fixed[:2, 3], X[:2, 3], atol=1e-12)  # straight up, no sideways shift


def test_tip_height_is_the_lowest_gripper_corner():
    f = GraspFilter(FilterConfig(), None, DEFAULT_GRIPPER, table_z=0.0)
    X = make_pose([0.0, 0.0, 0.2], rpy=TOP_DOWN)
    boxes = DEFAULT_GRIPPER.boxes(0.06)
    tip_z = max(b.center[2] + b.half_extents[2] for b in boxes)  # farthest along +z of G
    assert f.tip_height(X, 0.06) == pytest.approx(0.2 - tip_z)


def test_lever_arm_about_the_closing_line():
    X = make_pose([0.0, 0.0, 0.1], rpy=TOP_DOWN)  # closing along x of W
    assert lever_arm(X, [0.0, 0.0, 0.0]) == pytest.approx(0.0)       # mass below: none
    assert lever_arm(X, [0.3, 0.0, 0.1]) == pytest.approx(0.0)       # along the closing line
    assert lever_arm(X, [0.0, 0.12, 0.05]) == pytest.approx(0.12)    # across it: all of it
    assert lever_arm(X, [0.05, -0.08, 0.3]) == pytest.approx(0.08)


def test_topdown_grasps_close_across_the_minor_axis():
    rng = np.random.default_rng(0)
    # A 30 x 6 cm slab 4 cm high, turned 30 deg: too long for the opening, narrow across.
    p = np.column_stack([rng.uniform(-0.15, 0.15, 3000), rng.uniform(-0.03, 0.03, 3000),
                         np.full(3000, 0.04)])
    c, s = np.cos(np.radians(30)), np.sin(np.radians(30))
    p[:, :2] = p[:, :2] @ np.array([[c, s], [-s, c]])
    obs = ObservedCloud.from_points(p, (), table_z=0.0)
    grasps = topdown_grasps(obs)
    assert len(grasps) >= 5
    minor = np.array([-s, c, 0.0])
    for g in grasps:
        assert abs(abs(g.X_WG[:3, 0] @ minor) - 1) < 1e-3          # closing across
        assert g.X_WG[:3, 2] @ [0, 0, -1.0] > 0.999                 # approaching down
        assert 0.06 < g.width <= DEFAULT_GRIPPER.stroke
        assert g.X_WG[2, 3] == pytest.approx(0.02)
    keys = [g.rank_key for g in grasps]
    assert keys == sorted(keys) and grasps[0].distance_to_centroid < 0.03


def _lidded(knob_height: float, rng):
    """A 15 x 12 cm body 4 cm high (beyond the 110 mm stroke both ways; x its major axis)
    with a 3 cm square knob on its lid, as a camera above sees it: the lid, the knob's top
    and a side."""
    top = 0.04 + knob_height
    lid = np.column_stack([rng.uniform(-0.075, 0.075, 3000), rng.uniform(-0.06, 0.06, 3000),
                           np.full(3000, 0.04)])
    lid = lid[(np.abs(lid[:, 0]) > 0.016) | (np.abs(lid[:, 1]) > 0.016)]
    knob = np.column_stack([rng.uniform(-0.015, 0.015, (300, 2)), np.full(300, top)])
    side = np.column_stack([np.full(200, 0.015), rng.uniform(-0.015, 0.015, 200),
                            rng.uniform(0.04, top, 200)])
    return np.vstack([lid, knob, side]), top


def test_topdown_pinches_a_knob_above_a_body_beyond_the_stroke():
    from partgrasp_drake.plan.generators.common import BaselineConfig

    rng = np.random.default_rng(0)
    p, top = _lidded(0.025, rng)
    obs = ObservedCloud.from_points(p, (), table_z=0.0)
    grasps = topdown_grasps(obs)
    assert grasps and all(g.width < DEFAULT_GRIPPER.stroke for g in grasps)
    cfg = BaselineConfig()
    for g in grasps:
        # Across the knob (3 cm, opened by the clearance), the fingertips clear of the lid.
        assert g.width == pytest.approx(0.03 + 2 * cfg.antipodal_finger_clearance, abs=2e-3)
        # On the knob: centred across it, its slice overlapping it along the major axis.
        assert abs(g.X_WG[1, 3]) < 2e-3 and abs(g.X_WG[0, 3]) < 0.015 + cfg.topdown_slice
        z_tips = g.X_WG[2, 3] - DEFAULT_GRIPPER.tip_z
        assert z_tips == pytest.approx(0.04 + cfg.topdown_tip_clearance, abs=1e-9)
        assert g.X_WG[2, 3] <= top
    # Without the top pinches (the rules' top-down) a body beyond the stroke gets none.
    assert topdown_grasps(obs, BaselineConfig(topdown_top_bands=())) == []
    # A knob too low for the fingertips to clear the lid gets none either.
    low, _ = _lidded(0.01, rng)
    assert topdown_grasps(ObservedCloud.from_points(low, (), table_z=0.0)) == []
    with pytest.raises(ValueError, match="topdown_top_bands"):
        BaselineConfig(topdown_top_bands=(0.02, -1.0)).validate()
