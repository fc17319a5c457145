"""The compiled planning kernels against the numpy code they replaced (plan_reference.py,
the code of d6ef519), on random inputs and on clouds of the proof-of-concept objects.

Where the kernels do the same arithmetic in the same order the results are
equal to the last bit; where sums run in another order (the pre-score's
float32 sums, the exact score's sums, Kabsch's) they agree to rounding.
"""

import numpy as np
import pytest
from numba import njit
from scipy.spatial import cKDTree

import plan_reference as REF
import partgrasp_drake.plan.kernels as K
import partgrasp_drake.plan.kernels.grid as KG
from partgrasp_drake.plan.filtering import FilterConfig, GraspFilter, _count_in_boxes
from partgrasp_drake.world.gripper import DEFAULT_GRIPPER
from partgrasp_drake.plan.matching import MatchingConfig, PartMatcher
from partgrasp_drake.plan.observation import (DistanceGrid, ObservationConfig, ObservedCloud,
                                              PointGrid, crop_and_voxelize,
                                              farthest_point_seeds, observe, remove_large_planes,
                                              surface_seeds, voxel_downsample)
from partgrasp_drake.plan.scoring import (CoarseView, collision_free, grasp_contacts,
                                          observation_args, prescore, prescore_visible_all,
                                          score_pose)
from partgrasp_drake.plan.templates import prototype_templates
from partgrasp_drake.plan.unseen import unseen_points

from conftest import CAMERA, single_view

OBJECTS = ["poc/cylinder_medium", "poc/box", "novel/table_lamp", "novel/saucepan"]
WORKSPACE = (np.full(3, -0.6), np.full(3, 0.6))


def _model(name):
    return f"package://partgrasp_drake/objects/{name}.sdf"


def _raw_cloud(rng, n=20000):
    """A messy raw cloud: an object, a table, NaN and infinite points, far points."""
    obj = rng.normal([0.0, 0.0, 0.08], [0.04, 0.03, 0.05], (n, 3))
    table = np.column_stack([rng.uniform(-0.3, 0.3, (n // 2, 2)), rng.normal(0, 0.002, n // 2)])
    bad = np.array([[np.nan, 0, 0], [0, np.inf, 0], [-np.inf, 1, 2], [5.0, 0, 0], [0, 0, -3]])
    p = np.vstack([obj, table, bad])
    return p[rng.permutation(len(p))]


@pytest.fixture(scope="module")
def clouds():
    return {name: single_view(_model(name))[0] for name in OBJECTS}


@pytest.fixture(scope="module")
def observations(clouds):
    return {name: (observe(c, table_z=0.0, view_points=CAMERA[None])[0],
                   REF.observe(c, table_z=0.0, view_points=CAMERA[None])[0])
            for name, c in clouds.items()}


@njit
def nearest_within(sp, lo, cell, dims, starts, order, emin, dlow, queries, r):
    """(distances, indices) of each query's nearest grid point closer than r (inf, -1:
    none), as ``cKDTree.query(queries, distance_upper_bound=r)`` gives them."""
    n = queries.shape[0]
    d = np.full(n, np.inf)
    idx = np.full(n, -1, np.int64)
    nomask = np.zeros(1, np.bool_)
    for q in range(n):
        d2, s = KG.nearest(sp, lo, cell, dims, starts, emin, dlow, queries[q, 0],
                           queries[q, 1], queries[q, 2], r, nomask, False)
        if s >= 0:
            d[q] = np.sqrt(d2)
            idx[q] = order[s]
    return d, idx


def refine_icp(pt, obs, R, t, config):
    """The compiled ICP of one template from (R, t), as ``PartMatcher`` runs it for many
    (``K.refine_templates``): the observed points within the ROI's reach (grown by
    ``icp_reach_margin``) of its centre, correspondences closer than T both ways."""
    T = float(config.T)
    c, he = np.asarray(pt.roi.center, float), np.asarray(pt.roi.half_extents, float) + T
    reach = float(np.linalg.norm(he) + config.icp_reach_margin)
    _, views, grid, _ = observation_args(obs, T)
    return K.refine_icp(np.ascontiguousarray(R, float), np.ascontiguousarray(t, float),
                        c, he, reach, *pt.point_grid(T).args(), pt.icp_points, pt.icp_normals,
                        views, *grid, T, int(config.icp_iterations), float(config.icp_tolerance))


# --- observation -----------------------------------------------------------------------------

@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_crop_and_voxelize_equals_crop_then_voxel_downsample(dtype):
    rng = np.random.default_rng(1)
    for trial in range(6):
        p = _raw_cloud(rng).astype(dtype)
        box = (None, None) if trial == 0 else WORKSPACE
        table = None if trial == 1 else 0.0
        v, counts, n = crop_and_voxelize(p, *box, table, 0.006, 0.005)
        q, ref_counts = REF.crop_points(p, *box, table, 0.006)
        assert counts == ref_counts and n == ref_counts["object"]
        np.testing.assert_array_equal(v, REF.voxel_downsample(q, 0.005))


def test_crop_and_voxelize_falls_back_far_from_the_origin():
    """Cell indices of 2**20 and more (points kilometres away, no workspace): numpy's code."""
    p = np.array([[1e4, 0, 0.1], [1e4, 0.001, 0.1], [0.01, 0.02, 0.03], [0.011, 0.02, 0.031]])
    v, counts, _ = crop_and_voxelize(p, None, None, 0.0, 0.006, 0.005)
    q, ref_counts = REF.crop_points(p, None, None, 0.0, 0.006)
    assert counts == ref_counts
    np.testing.assert_array_equal(v, REF.voxel_downsample(q, 0.005))


def test_voxel_downsample_equals_the_reference():
    rng = np.random.default_rng(2)
    for h in (0.003, 0.005, 0.008):
        p = rng.normal(0, 0.05, (5000, 3)) - [0.3, -0.2, 0.1]
        np.testing.assert_array_equal(voxel_downsample(p, h), REF.voxel_downsample(p, h))


def test_outlier_counts_equal_the_kd_tree_ball_counts():
    rng = np.random.default_rng(3)
    p = np.vstack([rng.normal(0, 0.02, (3000, 3)), rng.uniform(-0.3, 0.3, (200, 3))])
    np.testing.assert_array_equal(
        K.count_within(p, 0.012), cKDTree(p).query_ball_point(p, 0.012, return_length=True))


def test_remove_large_planes_equals_the_reference():
    rng = np.random.default_rng(4)
    cfg = ObservationConfig()
    for _ in range(4):
        wall = np.column_stack([np.full(3000, -0.3) + rng.normal(0, 0.001, 3000),
                                rng.uniform(-0.4, 0.4, 3000), rng.uniform(0, 0.5, 3000)])
        obj = rng.normal([0, 0, 0.1], 0.03, (1500, 3))
        p = np.vstack([wall, obj])[rng.permutation(4500)]
        a, na = remove_large_planes(p, cfg)
        b, nb = REF.remove_large_planes(p, cfg)
        assert na == nb > 0
        np.testing.assert_array_equal(a, b)


def test_observe_equals_the_reference(clouds):
    rng = np.random.default_rng(5)
    inputs = list(clouds.values()) + [_raw_cloud(rng).astype(np.float32) for _ in range(2)]
    for p in inputs:
        for views in (CAMERA[None], np.zeros((0, 3)), np.array([CAMERA, [-0.4, 0.3, 0.5]])):
            a, ca = observe(p, table_z=0.0, workspace=WORKSPACE, view_points=views)
            b, cb = REF.observe(p, table_z=0.0, workspace=WORKSPACE, view_points=views)
            assert ca == cb
            np.testing.assert_array_equal(a.points, b.points)
            assert a.n_raw == b.n_raw and len(a.buffers) == len(b.buffers)
            for x, y in zip(a.buffers, b.buffers):
                # The compiled kernel may fuse a multiply-add where numpy rounds twice
                # (CPU-dependent): the buffer's origin agrees to an ulp, its cells exactly.
                np.testing.assert_allclose(x.lo, y.lo, rtol=1e-15, atol=0)
                assert x.shape == y.shape
                np.testing.assert_array_equal(x.buffer, y.buffer)


def test_seeds_equal_the_reference(observations):
    cfg = MatchingConfig()
    for obs, ref in observations.values():
        for start in (0, 7):
            np.testing.assert_array_equal(farthest_point_seeds(obs.points, 16, start),
                                          REF.farthest_point_seeds(ref.points, 16, start))
            np.testing.assert_array_equal(surface_seeds(obs, 16, cfg.seed_shift_radius, start),
                                          REF.surface_seeds(ref, 16, cfg.seed_shift_radius, start))


def test_local_frames_and_normals_equal_the_reference(observations):
    rng = np.random.default_rng(6)
    for obs, ref in observations.values():
        idx = rng.choice(len(obs.points), 40, replace=False)
        n, t = obs.local_frames(idx)            # compiled (few points)
        rn, rt = REF.local_frames(ref, idx)
        np.testing.assert_array_equal(n, rn)
        np.testing.assert_array_equal(t, rt)
        np.testing.assert_array_equal(obs.normals_at(idx[::-1]), rn[::-1])
        # all points: the numpy code, on the lazily built KD-tree
        np.testing.assert_array_equal(obs.local_frames()[0], REF.local_frames(ref)[0])


def test_depth_buffers_and_hidden_fractions_equal_the_reference(observations):
    rng = np.random.default_rng(7)
    for obs, ref in observations.values():
        for _ in range(10):
            q = obs.centroid + rng.normal(0, 0.05, (300, 3))
            np.testing.assert_array_equal(obs.occluded(q), REF.occluded(ref, q))
            R = np.linalg.qr(rng.normal(size=(3, 3)))[0]
            s = rng.normal(0, 0.04, (200, 3))
            t = obs.centroid + rng.normal(0, 0.02, 3)
            assert obs.hidden_fraction(s, R, t) == REF.occluded(ref, s @ R.T + t).mean()


def test_occluded_equals_the_depth_buffers(observations):
    rng = np.random.default_rng(12)
    for obs, _ in observations.values():
        two = ObservedCloud.from_points(obs.points, [CAMERA, [-0.3, 0.3, 0.5]], obs.table_z)
        q = obs.centroid + rng.normal(0, 0.08, (4000, 3))
        for o in (obs, two):
            m = o.buffers[0].occluded(q)
            for b in o.buffers[1:]:
                m &= b.occluded(q)
            assert 0 < m.sum() < len(q)
            np.testing.assert_array_equal(o.occluded(q), m)
            np.testing.assert_array_equal(o.occluded(q.reshape(40, 100, 3)), m.reshape(40, 100))


def test_truncated_edt_equals_scipys(observations):
    for obs, _ in observations.values():
        for T, h in ((0.02, 0.005), (0.02, 0.004), (0.015, 0.007)):
            a = DistanceGrid.from_edt(obs.points, T, h)
            b = REF.distance_grid_from_edt(obs.points, T, h)
            np.testing.assert_array_equal(a.dims, b.dims)
            np.testing.assert_array_equal(a.values, b.values)


def test_unseen_space_kernels_equal_the_reference():
    # Sums in another order: covariances to rounding; the depths' square root magnifies
    # the rounding of a spread near 0 (a line of points), still far below the 1 cm steps.
    rng = np.random.default_rng(11)
    a = rng.uniform(0, 2 * np.pi, 1500)
    p = np.column_stack([0.05 * np.cos(a), 0.05 * np.sin(a), rng.uniform(0, 0.2, 1500)])
    p = np.vstack([p, rng.normal(0, 0.1, (300, 3)), [[1.0, 1.0, 1.0]]])  # strays, a loner
    cov = K.neighbourhood_covariances(p, 0.055)
    ref = REF.neighbourhood_covariances(p, 0.055)
    np.testing.assert_allclose(cov, ref, rtol=0, atol=1e-15)
    for v in (CAMERA, np.array([0.0, 0.0, 1.0]), np.array([0.3, -0.2, 0.05])):
        ray, depth = K.shadow_depths(p, cov, v, 0.12)
        r_ray, r_depth = REF.shadow_depths(p, ref, v, 0.12)
        np.testing.assert_array_equal(ray, r_ray)
        np.testing.assert_allclose(depth, r_depth, rtol=0, atol=1e-7)


def test_unseen_points_equal_the_reference(observations):
    for obs, _ in observations.values():
        blind = ObservedCloud.from_points(obs.points, (), obs.table_z)
        two = ObservedCloud.from_points(obs.points, [CAMERA, [-0.3, 0.3, 0.5]], obs.table_z)
        for o in (obs, two):
            u = unseen_points(o)
            assert len(u)
            np.testing.assert_array_equal(u, REF.unseen_points(o))
        # Blind, the guessed camera comes from normals of the covariances: to rounding.
        u, ref = unseen_points(blind), REF.unseen_points(blind)
        assert len(u) and u.shape == ref.shape
        np.testing.assert_allclose(u, ref, rtol=0, atol=1e-12)


def test_point_grid_nearest_equals_the_kd_tree():
    rng = np.random.default_rng(8)
    a = rng.uniform(0, np.pi, 2000)
    p = np.column_stack([0.04 * np.cos(a), 0.04 * np.sin(a), rng.uniform(-0.05, 0.05, 2000)])
    q = p[rng.integers(0, 2000, 3000)] + rng.normal(0, 0.01, (3000, 3))
    q = np.vstack([q, [[1.0, 1.0, 1.0], [0.0, 0.0, 0.0], [-0.05, 0.0, 0.0]]])
    ref_d, ref_i = cKDTree(p).query(q, distance_upper_bound=0.02)
    for bounds in (False, True):
        for cpp in (0.5, 1.0, 4.0):
            g = PointGrid(p, 0.02, bounds=bounds, cells_per_point=cpp)
            d, i = nearest_within(*g.args(), q, 0.02)
            np.testing.assert_array_equal(d, ref_d)
            hit = np.isfinite(ref_d)
            np.testing.assert_array_equal(i[hit], ref_i[hit])
            assert np.all(i[~hit] == -1)


def test_sorted_neighbourhoods_equal_the_reference(observations):
    cfg = MatchingConfig()
    for obs, _ in observations.values():
        view = CoarseView(obs, cfg)
        ref = REF.CoarseView(obs, cfg)
        np.testing.assert_array_equal(view.points, ref.points)
        np.testing.assert_array_equal(view.grid.values, ref.grid.values)
        centres = obs.points[::max(1, len(obs.points) // 16)][:16]
        for radius in (0.05, 0.12):
            a, b = view.sorted_neighbourhoods(centres, radius), ref.sorted_neighbourhoods(centres,
                                                                                        radius)
            np.testing.assert_array_equal(a.idx, b.idx)
            np.testing.assert_array_equal(a.dist, b.dist)


# --- scoring and refinement -------------------------------------------------------------------

def _hypotheses(m, obs):
    cfg = m.config
    seeds = surface_seeds(obs, cfg.n_seeds, cfg.seed_shift_radius, cfg.seed)
    frames = m._seed_frames(obs, seeds)
    return seeds, frames, obs.points[seeds]


def test_prescores_equal_the_reference(matcher, observations):
    m, cfg = matcher, matcher.config
    for obs, ref in observations.values():
        seeds, frames, sp = _hypotheses(m, obs)
        view, rview = CoarseView(obs, cfg), REF.CoarseView(ref, cfg)
        near = view.sorted_neighbourhoods(sp, m._max_reach)
        for pt in m._templates:
            Rs, ts = m._hypotheses(frames, sp, pt)
            nb = REF.within(near, pt.reach)
            a = prescore(pt, view, Rs, ts, cfg, obs.view_points, nb, m.gripper)
            b = REF.prescore(pt, rview, Rs, ts, cfg, ref.view_points, np.tile(nb, (4, 1)),
                             m.gripper)
            np.testing.assert_allclose(a, b, rtol=0, atol=2e-6)
            order = np.argsort(a, kind="stable")[:20]
            for table_z in (0.0, None):
                np.testing.assert_array_equal(
                    collision_free(view.points, Rs[order], ts[order], pt.template.width, cfg,
                                   m.gripper, table_z, 0.1),
                    REF.collision_free(view.points, Rs[order], ts[order], pt.template.width, cfg,
                                       m.gripper, table_z, 0.1))
        a = prescore_visible_all(m._stack, view, frames, sp, cfg, obs.view_points)
        b = REF.prescore_visible_all(m._stack, rview, frames, sp, cfg, ref.view_points)
        np.testing.assert_allclose(a, b, rtol=0, atol=2e-6)


def _poses_near(obs, m, rng, n=6):
    """Hypotheses of the matcher, and random poses around them."""
    seeds, frames, sp = _hypotheses(m, obs)
    for pt in m._templates:
        Rs, ts = m._hypotheses(frames, sp, pt)
        for h in rng.choice(len(Rs), n, replace=False):
            dR = np.linalg.qr(np.eye(3) + rng.normal(0, 0.05, (3, 3)))[0]
            dR *= np.sign(np.diag(dR))
            yield pt, Rs[h] @ dR, ts[h] + rng.normal(0, 0.005, 3)


def test_exact_scores_contacts_and_icp_equal_the_reference(matcher, observations):
    rng = np.random.default_rng(9)
    m, cfg, g = matcher, matcher.config, matcher.gripper
    for obs, ref in observations.values():
        for pt, R, t in _poses_near(obs, m, rng):
            for width in (None, 0.02):
                a = score_pose(pt, obs, R, t, cfg, g, width=width)
                b = REF.score_pose(pt, ref, R, t, cfg, g, width=width)
                assert (a.n_obs, a.n_vis) == (b.n_obs, b.n_vis)
                assert a.cost == pytest.approx(b.cost, rel=1e-12, abs=1e-12)
            ca, cb = grasp_contacts(pt, obs, R, t, cfg, g), REF.grasp_contacts(pt, ref, R, t, cfg, g)
            # p_G is computed by BLAS in the reference: clearances agree to rounding.
            assert ca == pytest.approx(cb, rel=1e-12, abs=1e-12)
            Ra, ta = refine_icp(pt, obs, R, t, cfg)
            Rb, tb = REF.refine_icp(pt, ref, R, t, cfg)
            np.testing.assert_allclose(Ra, Rb, rtol=0, atol=1e-10)
            np.testing.assert_allclose(ta, tb, rtol=0, atol=1e-10)


def test_matching_equals_the_reference(poc_learner, observations):
    from partgrasp_drake.learn.dictionary import PartDictionary
    for d in (poc_learner.dictionary_, PartDictionary.default()):
        m = PartMatcher(prototype_templates(d), MatchingConfig())
        r = REF.ReferenceMatcher(prototype_templates(d), MatchingConfig())
        for name, (obs, ref) in observations.items():
            a, b = m.match(obs), r.match(ref)
            assert [c.prototype for c in a] == [c.prototype for c in b], name
            for x, y in zip(a, b):
                np.testing.assert_allclose(x.X_WG, y.X_WG, rtol=0, atol=1e-9)
                assert x.width == pytest.approx(y.width, abs=1e-12)
                assert x.rank_key == pytest.approx(y.rank_key, abs=1e-6)
                assert x.score == pytest.approx(y.score, abs=1e-6)
                assert (x.n_observed, x.n_visible) == (y.n_observed, y.n_visible)


# --- filtering ---------------------------------------------------------------------------------

def test_filter_point_counts_equal_the_masks():
    rng = np.random.default_rng(10)
    boxes = DEFAULT_GRIPPER.boxes(0.06)
    p = rng.normal(0, 0.06, (5000, 3))
    for margin in (0.0, 0.003):
        ref = np.zeros(len(p), bool)
        for b in boxes:
            ref |= b.contains(p, margin)
        assert _count_in_boxes(p, boxes, margin) == ref.sum()
        for d, length in (([0, 0, -1], 0.1), (rng.normal(size=3), 0.3), ([0, 1e-13, 1], 0.2)):
            ref = np.zeros(len(p), bool)
            for b in boxes:
                ref |= REF.swept_box_mask(p, b, d, length, margin)
            assert _count_in_boxes(p, boxes, margin, d, length) == ref.sum()


def test_filter_checks_equal_the_reference(observations):
    rng = np.random.default_rng(11)
    f = GraspFilter(FilterConfig())
    reasons = set()
    for obs, _ in observations.values():
        for _ in range(60):
            R = np.linalg.qr(rng.normal(size=(3, 3)))[0]
            R *= np.sign(np.linalg.det(R))
            X = np.eye(4)
            X[:3, :3], X[:3, 3] = R, obs.centroid + rng.normal(0, 0.04, 3)
            width = rng.uniform(0.01, 0.11)
            reason = f.check(X, width, obs.points)
            assert reason == REF.check(f, X, width, obs.points)
            reasons.add(reason)
    assert len(reasons) >= 3  # the random poses reach several of the checks


def test_filter_checks_with_table_and_unseen_space_equal_the_reference(observations):
    rng = np.random.default_rng(13)
    f = GraspFilter(FilterConfig(), table_z=0.0)
    reasons = set()
    for obs, _ in observations.values():
        u = unseen_points(obs)
        for _ in range(80):
            R = np.linalg.qr(rng.normal(size=(3, 3)))[0]
            R *= np.sign(np.linalg.det(R))
            X = np.eye(4)
            X[:3, :3], X[:3, 3] = R, obs.centroid + rng.normal(0, 0.06, 3)
            width = rng.uniform(0.01, 0.11)
            reason = f.check(X, width, obs.points, u)
            assert reason == REF.check_unseen(f, X, width, obs.points, u)
            reasons.add(reason)
    assert {"fingertips_at_table", "collision_with_unseen"} <= reasons


@pytest.mark.parametrize("with_table_model", [False, True])
def test_scene_check_skips_only_poses_that_clear_the_scene(with_table_model):
    """StaticScene.collides answers far poses from bounding spheres: as Drake's query does."""
    from partgrasp_drake.plan.filtering import StaticScene
    from partgrasp_drake.world.models import TABLE_URI
    from partgrasp_drake.world.transforms import make_pose

    models = [(TABLE_URI, make_pose([0.0, 0.0, 0.0]))] if with_table_model else []
    scene = StaticScene(models=models)
    bounds = scene._bounds
    assert bounds is not None
    rng = np.random.default_rng(12)
    skipped = 0
    for _ in range(400):
        R = np.linalg.qr(rng.normal(size=(3, 3)))[0]
        R *= np.sign(np.linalg.det(R))
        X = np.eye(4)
        X[:3, :3], X[:3, 3] = R, rng.uniform(-0.3, 0.3, 3) * [1, 1, 0.5] + [0, 0, 0.1]
        width = rng.uniform(0, 0.11)
        scene._bounds = bounds
        fast = scene.collides(X, width)
        skipped += scene._clear(X, width)
        scene._bounds = None          # Drake's query only
        assert fast == scene.collides(X, width)
    scene._bounds = bounds
    assert 50 < skipped < 400


def test_lever_arms_equal_the_cross_product():
    from partgrasp_drake.plan.contacts import lever_arm, lever_arms

    rng = np.random.default_rng(14)
    X = np.tile(np.eye(4), (200, 1, 1))
    X[:, :3, :3] = np.linalg.qr(rng.normal(size=(200, 3, 3)))[0]
    X[:, :3, 3] = rng.normal(0, 0.1, (200, 3))
    com = rng.normal(0, 0.1, 3)
    ref = [abs(np.dot(np.cross(com - x[:3, 3], [0.0, 0.0, 1.0]), x[:3, 0])) for x in X]
    np.testing.assert_allclose(lever_arms(X, com), ref, rtol=1e-12, atol=1e-15)
    assert lever_arm(X[0], com) == lever_arms(X[:1], com)[0]
