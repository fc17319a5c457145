"""Fitting prototypes to partial single-view clouds."""

import numpy as np
import pytest
from scipy.spatial import cKDTree

import plan_reference as REF
from partgrasp_drake.world.gripper import DEFAULT_GRIPPER
from partgrasp_drake.plan.matching import MatchingConfig, PartMatcher
from partgrasp_drake.plan.observation import DistanceGrid, observe
from partgrasp_drake.plan.scoring import grasp_contacts, score_pose, upright_penalty
from partgrasp_drake.plan.templates import prepare_template, prototype_templates
from partgrasp_drake.world.objects import load_object
from partgrasp_drake.world.transforms import make_pose

from conftest import CAMERA, observed, single_view  # noqa: F401 (CAMERA: test_planner's)


@pytest.fixture(scope="module")
def dictionary(poc_learner):
    return poc_learner.dictionary_


def test_distance_grid_matches_kd_tree():
    rng = np.random.default_rng(0)
    pts = rng.uniform(-0.03, 0.03, size=(300, 3))
    grid = DistanceGrid(pts, 0.02, 0.004)
    q = rng.uniform(-0.06, 0.06, size=(2000, 3))
    d, _ = cKDTree(pts).query(q)
    exact = np.minimum(d / 0.02, 1)
    assert np.abs(REF.lookup(grid, q) - exact).max() <= 0.004 * np.sqrt(3) / 2 / 0.02 + 1e-6


def test_upright_cylinder_is_grasped_around_its_axis(matcher, dictionary):
    cloud, X_WO = single_view("package://partgrasp_drake/objects/poc/cylinder_medium.sdf")
    cands = matcher.match(observed(cloud))
    assert cands and cands == sorted(cands, key=lambda c: c.rank_key)
    best = cands[0]
    assert best.score < 0.2
    X = best.X_WG
    axis_xy = X_WO[:2, 3]
    z_G, x_G = X[:3, 2], X[:3, 0]
    if dictionary[best.prototype].grasp_type == "parallel":   # from the side
        assert abs(z_G[2]) < 0.2 and abs(x_G[2]) < 0.2
        assert np.linalg.norm(X[:2, 3] - axis_xy) < 0.01    # G on the axis
        assert 0.02 < X[2, 3] < 0.14                          # and along the body
    else:                                                     # from the top
        assert z_G[2] < -0.9 and np.linalg.norm(X[:2, 3] - axis_xy) < 0.01


def _prototype_on_its_object(dictionary, poc_demos_path, index):
    """The prototype's own training object in W, posed so that G is at a known X_WG."""
    from partgrasp_drake.learn.demos import load_demos
    p = dictionary[index]
    demos = load_demos(poc_demos_path)
    g = dictionary.grasps[p.source_grasp]
    model = demos.objects[g.object]
    X_WO = np.eye(4)
    X_WO[2, 3] = -load_object(model).lowest_point_z(np.eye(3))
    return p, model, X_WO, X_WO @ g.X_OG


def test_unseen_back_of_a_part_is_not_punished(dictionary, poc_demos_path):
    p, model, X_WO, X_WG = _prototype_on_its_object(dictionary, poc_demos_path, 0)
    cloud, _ = single_view(model, X_WO)
    cfg = MatchingConfig()
    obs_p, obs_s = observed(cloud), observed(cloud, views=np.zeros((0, 3)))
    rng = np.random.default_rng(0)
    tp = prepare_template(prototype_templates(dictionary)[0], cfg, rng)
    R, t = X_WG[:3, :3], X_WG[:3, 3]
    with_views = score_pose(tp, obs_p, R, t, cfg, DEFAULT_GRIPPER)
    without = score_pose(tp, obs_s, R, t, cfg, DEFAULT_GRIPPER)
    assert with_views.cost < 0.15
    assert without.cost > with_views.cost + 0.2   # the hidden half of the band costs 1 a point
    assert with_views.n_vis < 0.7 * len(p.points)


def test_observed_points_inside_the_fingers_are_punished(dictionary, poc_demos_path):
    p, model, X_WO, X_WG = _prototype_on_its_object(dictionary, poc_demos_path, 0)
    cloud, _ = single_view(model, X_WO)
    cfg = MatchingConfig()
    obs = observed(cloud)
    tp = prepare_template(prototype_templates(dictionary)[0], cfg, np.random.default_rng(0))
    R, t = X_WG[:3, :3], X_WG[:3, 3]
    g = DEFAULT_GRIPPER
    base = score_pose(tp, obs, R, t, cfg, g, width=p.width)
    # The same pose with the fingers closed to 2 cm: they are now inside the cylinder.
    squeezed = score_pose(tp, obs, R, t, cfg, g, width=0.02)
    free = score_pose(tp, obs, R, t, MatchingConfig(collision_weight=0.0), g, width=0.02)
    assert squeezed.cost > base.cost + 0.1
    assert free.cost == pytest.approx(base.cost, abs=1e-9)


def test_matching_is_deterministic_and_accepts_drake_clouds(matcher):
    from pydrake.perception import PointCloud
    cloud, _ = single_view("package://partgrasp_drake/objects/poc/box.sdf")
    a = matcher.match(observed(cloud))
    b = matcher.match(observed(cloud))
    pc = PointCloud(len(cloud))
    pc.mutable_xyzs()[:] = cloud.T
    from_drake = np.asarray(pc.xyzs(), dtype=float).T.copy()  # as the planner's port reads it
    c = matcher.match(observed(from_drake))
    np.testing.assert_array_equal(from_drake, cloud.astype(np.float32))
    assert [x.prototype for x in a] == [x.prototype for x in b]
    np.testing.assert_array_equal(a[0].X_WG, b[0].X_WG)
    np.testing.assert_allclose(a[0].X_WG, c[0].X_WG, atol=1e-5)


def test_too_few_points_and_junk_give_no_observation():
    assert observed(np.zeros((0, 3))) is None
    assert observed(np.full((500, 3), np.nan)) is None
    assert observed(np.random.default_rng(0).normal(size=(10, 3)) * 0.01 + 0.1) is None
    # The table alone (everything at its height) is removed, leaving nothing.
    flat = np.column_stack([np.random.default_rng(1).uniform(-0.1, 0.1, (2000, 2)),
                            np.zeros(2000)])
    obs, counts = observe(flat, table_z=0.0)
    assert obs is None and counts["object"] == 0 and counts["finite"] == 2000
    # Outside the workspace box nothing counts, however many points.
    far = flat + [1000.0, 0.0, 0.1]
    obs, counts = observe(far, table_z=0.0, workspace=([-0.6] * 3, [0.6] * 3))
    assert obs is None and counts["in_workspace"] == 0


def test_depth_buffer_knows_what_lies_behind_the_seen_surface():
    from partgrasp_drake.plan.observation import DepthBuffer
    # A wall at x = 0 seen from x = 1: points behind it (x < 0) are hidden, in front not.
    g = np.linspace(-0.1, 0.1, 41)
    wall = np.array([[0.0, y, z] for y in g for z in g])
    buf = DepthBuffer(wall, [1.0, 0.0, 0.0])
    q = np.array([[-0.05, 0.0, 0.0], [0.05, 0.0, 0.0], [-0.05, 0.5, 0.0]])
    assert buf.occluded(q).tolist() == [True, False, False]  # the last is beside the wall


def test_contact_alignment_prefers_closing_square_onto_faces(matcher):
    cloud, X_WO = single_view("package://partgrasp_drake/objects/poc/box.sdf")
    obs = observed(cloud)
    pt = matcher._templates[0]
    top = X_WO[2, 3] + 0.06
    square = make_pose([X_WO[0, 3], X_WO[1, 3], top - 0.02], rpy=[np.pi, 0, 0])    # across 5 cm
    skew = make_pose([X_WO[0, 3], X_WO[1, 3], top - 0.02], rpy=[np.pi, 0, 0.6])
    g = DEFAULT_GRIPPER
    _, _, a_square = grasp_contacts(pt, obs, square[:3, :3], square[:3, 3], matcher.config, g)
    _, _, a_skew = grasp_contacts(pt, obs, skew[:3, :3], skew[:3, 3], matcher.config, g)
    assert a_square > 0.9 and a_skew < a_square - 0.1


def test_upright_penalty_follows_the_demonstrated_up(dictionary):
    t = prototype_templates(dictionary)[0]
    cfg = MatchingConfig()
    g = dictionary.grasps[dictionary[0].source_grasp]
    X_WG = g.X_OG  # the object standing upright at the origin: as demonstrated
    tilted = make_pose([0, 0, 0], rpy=[np.pi / 2, 0, 0]) @ X_WG
    assert upright_penalty(t, X_WG[None, :3, :3], cfg)[0] == pytest.approx(0, abs=1e-9)
    assert upright_penalty(t, tilted[None, :3, :3], cfg)[0] == pytest.approx(cfg.upright_weight)


def test_seeds_move_off_the_rims():
    from partgrasp_drake.plan.observation import ObservedCloud, surface_seeds
    g = np.linspace(-0.05, 0.05, 26)
    plate = np.array([[x, y, 0.1] for x in g for y in g])
    obs = ObservedCloud(plate, plate.mean(axis=0), cKDTree(plate))
    raw = surface_seeds(obs, 8, 0.0)
    moved = surface_seeds(obs, 8, 0.025)
    # Farthest-point seeds sit on the plate's rim (5 cm out); shifted ones are inside it.
    assert np.all(np.max(np.abs(plate[raw][:, :2]), axis=1)[:4] > 0.049)
    assert np.all(np.max(np.abs(plate[moved][:, :2]), axis=1) < 0.044)


def test_the_batched_shortlist_score_equals_the_per_template_one():
    """The fast path (all templates at once) against its reference, template by template."""
    from partgrasp_drake.learn.dictionary import PartDictionary
    from partgrasp_drake.plan.observation import surface_seeds
    from partgrasp_drake.plan.scoring import CoarseView, prescore_visible_all

    m = PartMatcher(prototype_templates(PartDictionary.default()), MatchingConfig())
    obs = observed(single_view("package://partgrasp_drake/objects/novel/saucepan.sdf")[0])
    cfg = m.config
    seeds = surface_seeds(obs, cfg.n_seeds, cfg.seed_shift_radius, cfg.seed)
    view, frames = CoarseView(obs, cfg), m._seed_frames(obs, seeds)
    batched = prescore_visible_all(m._stack, view, frames, obs.points[seeds], cfg,
                                   obs.view_points)
    # The stack holds each template's first shortlist_points pre-score points.
    for i, pt in enumerate(m._templates):
        k = min(len(pt.sub_points), cfg.shortlist_points)
        pt.sub_points32, pt.sub_normals32 = pt.sub_points32[:k], pt.sub_normals32[:k]
        ref = REF.prescore_visible(pt, view, *m._hypotheses(frames, obs.points[seeds], pt),
                                   cfg, obs.view_points)
        np.testing.assert_allclose(batched[i], ref, atol=1e-5, err_msg=f"template {i}")
