"""The fast paths of the ranked default plan against their references, to the last bit:
the batched features (``grasp_features_batch``) against ``grasp_features``, the ranker's
stage against ranking those, the filter's bracketed counts against ``check_reference``
(points on the boxes' faces included), the refine geometry and the features on the points
near the gripper (``contacts.near_indices``) against all the points, and the antipodal
search in two passes against ``kernels.antipodal_pairs``."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import partgrasp_drake.plan.contacts as C
import partgrasp_drake.plan.kernels as K
import partgrasp_drake.plan.kernels.pairs as KA
from partgrasp_drake.plan import filter_counts as FC
from partgrasp_drake.plan.config import PlannerConfig
from partgrasp_drake.plan.filtering import GraspFilter
from partgrasp_drake.plan.grasp_features import (FEATURE_NAMES, grasp_features,
                                                 grasp_features_batch)
from partgrasp_drake.plan.pipeline import GraspPlanner
from partgrasp_drake.plan.ranker import GraspRanker
from partgrasp_drake.plan.ranked_stages import PredictedRank
from partgrasp_drake.plan.unseen import unseen_points
from partgrasp_drake.world.gripper import DEFAULT_GRIPPER

from conftest import CAMERA, observed, single_view

OBJECTS = ["poc/cylinder_medium", "novel/wine_bottle", "novel/table_lamp", "novel/kettle"]


def _url(name):
    return f"package://partgrasp_drake/objects/{name}.sdf"


@pytest.fixture(scope="module")
def ranked_states():
    """Each object's state as the ranker's stage sees it (filtered, refined grasps)."""
    seen = []

    class Capture(PredictedRank):
        def run(self, state):
            seen.append(state)
            return super().run(state)

    config = PlannerConfig.default(view_points=(tuple(CAMERA),))
    planner = GraspPlanner(None, config)
    planner.stages = [Capture(s.ranker, s.keep) if isinstance(s, PredictedRank) else s
                      for s in planner.stages]
    for name in OBJECTS:
        planner.run(single_view(_url(name))[0])
    return seen


def _reference(state):
    return np.array([[grasp_features(state, k)[n] for n in FEATURE_NAMES]
                     for k in state.accepted])


def test_batched_features_equal_the_reference(ranked_states):
    rows = 0
    for state in ranked_states:
        ref = _reference(state)
        np.testing.assert_array_equal(grasp_features_batch(state, state.accepted), ref)
        rows += len(ref)
        # ... and without the unseen guess, and for no grasp at all.
        bare = state.but(target=type(state.target)(state.target.obs, state.target.obstacles))
        np.testing.assert_array_equal(grasp_features_batch(bare, state.accepted),
                                      _reference(bare))
        assert grasp_features_batch(state, ()).shape == (0, len(FEATURE_NAMES))
    angle = FEATURE_NAMES.index("contact_angle_deg")
    assert rows > 60 and np.isfinite(ref[:, angle]).any()  # compared on real grasps


def test_the_ranker_stage_ranks_as_the_reference_features_say(ranked_states):
    # A ranker fitted with its columns in another order (the stage maps them by name).
    rng = np.random.default_rng(3)
    names = FEATURE_NAMES[::-1]
    X = np.vstack([_reference(s) for s in ranked_states])
    T = np.repeat(np.nan_to_num(X, nan=0.0), 5, axis=0)
    T = T + rng.normal(scale=1e-3, size=T.shape)
    y = T[:, FEATURE_NAMES.index("seen_between")] > np.median(T[:, FEATURE_NAMES.index(
        "seen_between")])
    ranker = GraspRanker(max_iter=30).fit(T[:, ::-1], y, feature_names=names)
    for state in ranked_states:
        out = PredictedRank(ranker, keep=5).run(state)
        p = ranker.predict_proba([grasp_features(state, k) for k in state.accepted])[:, 1]
        order = sorted(range(len(p)), key=lambda i: (-p[i], i))[:5]
        assert [k.X_WG.tobytes() for k in out.accepted] == \
            [state.accepted[i].X_WG.tobytes() for i in order]
        assert [k.predicted_success for k in out.accepted] == [float(p[i]) for i in order]


def _poses(obs, n, rng):
    """Random grasp poses around and inside the object, with openings."""
    out = []
    for _ in range(n):
        X = np.eye(4)
        X[:3, :3] = Rotation.random(random_state=rng.integers(1 << 30)).as_matrix()
        X[:3, 3] = obs.points[rng.integers(len(obs.points))] + rng.normal(0, 0.02, 3)
        out.append((X, float(rng.uniform(0.02, DEFAULT_GRIPPER.stroke))))
    return out


@pytest.fixture(scope="module")
def observations():
    out = []
    for name in OBJECTS:
        obs = observed(single_view(_url(name))[0])
        out.append((obs, unseen_points(obs)))
    return out


def test_filter_checks_equal_the_reference(observations):
    rng = np.random.default_rng(5)
    reasons = set()
    for obs, unseen in observations:
        for f in (GraspFilter(table_z=0.0), GraspFilter()):
            for X, w in _poses(obs, 60, rng):
                got = f.check(X, w, obs.points, unseen)
                assert got == f.check_reference(X, w, obs.points, unseen)
                reasons.add(got)
    assert {None, "collision_at_grasp", "too_few_points_between_pads",
            "collision_with_unseen"} <= reasons


def test_filter_checks_ask_the_reference_for_points_on_a_face(observations):
    """A point exactly on a box's face: the bracketed count cannot say, the reference does."""
    obs, unseen = observations[0]
    f = GraspFilter()
    unsure = 0
    for X, w in _poses(obs, 40, np.random.default_rng(7)):
        half = DEFAULT_GRIPPER.closing_region(w).half_extents
        # Points on the closing region's faces, in W, added to the object's.
        face = np.array([[half[0], 0.0, 0.0], [-half[0], 0.0, 0.0], [0.0, half[1], 0.0]])
        p = np.vstack([obs.points, face @ X[:3, :3].T + X[:3, 3]])
        sh = f._shapes_at(w)
        counts = FC.PosedCounts(sh, X, p, f.motion.pregrasp_distance, 0.0, 2)
        lo, hi = counts.points(3)
        unsure += lo != hi
        assert f.check(X, w, p, unseen) == f.check_reference(X, w, p, unseen)
    assert unsure > 0


def test_near_indices_hold_every_point_in_the_box_and_their_rows(observations):
    rng = np.random.default_rng(9)
    for obs, _ in observations:
        p = obs.points
        for X, w in _poses(obs, 20, rng):
            R, t = X[:3, :3], X[:3, 3]
            center, half = rng.normal(0, 0.01, 3), rng.uniform(0.005, 0.05, 3)
            idx = C.near_indices(p, R, t, center, half)
            full = (p - t) @ R
            inside = np.flatnonzero(np.all(np.abs(full - center) <= half, axis=1))
            assert set(inside) <= set(idx) and len(idx) != 1
            assert np.all(np.diff(idx) > 0)
            if C.subset_rows_exact():
                np.testing.assert_array_equal((p[idx] - t) @ R, full[idx])


def test_refine_geometry_and_features_equal_all_the_points(observations, ranked_states,
                                                            monkeypatch):
    """``centred_opening``, ``fits_between``, ``widest_section_drop`` and the features on
    the points near the gripper against the same on every point (``near_indices``
    returning all of them: the definitions as they were)."""
    rng = np.random.default_rng(11)
    cases = [(np.vstack([obs.points, u]), X, w)
             for obs, u in observations for X, w in _poses(obs, 40, rng)]
    # Level closing lines too (the widest section is looked for only then).
    for body, X, w in cases[::2]:
        X[:3, :3] = Rotation.from_euler("xz", [np.pi, rng.uniform(0, 2 * np.pi)]).as_matrix()

    def run():
        return ([C.centred_opening(b, X, w, DEFAULT_GRIPPER, 0.01, 0.01) for b, X, w in cases],
                [C.fits_between(b, X) for b, X, w in cases],
                [C.widest_section_drop(b, X, w) for b, X, w in cases],
                [grasp_features_batch(s, s.accepted) for s in ranked_states])

    fast = run()
    monkeypatch.setattr(C, "near_indices", lambda p, *a: np.arange(len(np.reshape(p, (-1, 3)))))
    monkeypatch.setattr("partgrasp_drake.plan.grasp_features.near_indices", C.near_indices)
    slow = run()
    assert fast[:3] == slow[:3]
    for a, b in zip(fast[3], slow[3]):
        np.testing.assert_array_equal(a, b)
    assert sum(d > 0 for d in fast[2]) > 3 and sum(c is not None for c in fast[0]) > 10


def test_antipodal_search_in_two_passes_equals_one(observations):
    rng = np.random.default_rng(13)
    found = 0
    for obs, _ in observations:
        pts = np.ascontiguousarray(obs.points, float)
        nrm = obs.local_frames()[0]
        idx = rng.choice(len(pts), min(300, len(pts)), replace=False)
        for radius, span, cos_max in ((0.07, 0.01, np.cos(np.radians(25))),
                                      (0.03, 0.0, np.cos(np.radians(60)))):
            ref = K.antipodal_pairs(pts, nrm, idx, radius, span, cos_max)
            rows = KA.first_contacts(pts, nrm[idx], idx, radius, span, cos_max)
            got = KA.best_partners(*rows, nrm, cos_max)
            for a, b in zip(got, ref):
                np.testing.assert_array_equal(a, b)
            # The normals the antipodal generator estimates are those of local_frames.
            read = np.unique(rows[1])
            np.testing.assert_array_equal(obs.normals_at(read), nrm[read])
            found += int((ref[0] >= 0).sum())
    assert found > 100
