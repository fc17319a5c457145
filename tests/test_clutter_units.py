"""Clutter pieces without a grasp simulation: layouts, segmentation, the attempt judge,
the resume bookkeeping and the summary."""

import math
from dataclasses import replace

import numpy as np
import pytest

from partgrasp_drake.errors import ConfigError
from partgrasp_drake.world.objects import load_object
from partgrasp_drake.world.object_sets import load_objects_file
from partgrasp_drake.world.schedule import Phase
from partgrasp_drake.plan.segmentation import SegmentationConfig, clearances, segment_labels
from partgrasp_drake.sim import clutter_scenes as C
from partgrasp_drake.sim.clutter import judge_attempt
from partgrasp_drake.sim.clutter_eval import complete_scenes, summarize_clutter
from partgrasp_drake.systems.clutter_monitor import ClutterSample
from partgrasp_drake.world.transforms import make_pose

from conftest import ROOT

CLUTTER_OBJECTS = ROOT / "examples" / "clutter" / "objects.yaml"


def _models(names):
    objs = {o.name: o for o in load_objects_file(CLUTTER_OBJECTS)}
    return [(load_object(objs[n].model), make_pose(rpy=np.radians(objs[n].rest_rpy_deg))[:3, :3])
            for n in names]


def _boxes(models, poses):
    out = []
    for (m, _), X in zip(models, poses):
        p, _ = m.sample_surface()
        q = p @ X[:3, :3].T + X[:3, 3]
        out.append((q[:, :2].min(axis=0), q[:, :2].max(axis=0), q[:, 2].min()))
    return out


def test_packed_objects_stand_apart_inside_the_area_on_the_table():
    models = _models(["thermos", "hex_tin", "spice_jar", "union_b", "goblet"])
    for seed in range(5):
        poses = C.packed_poses(models, np.random.default_rng(seed))
        assert poses is not None
        boxes = _boxes(models, poses)
        for i, (lo, hi, z) in enumerate(boxes):
            assert np.all(lo >= -C.AREA_HALF - 1e-3) and np.all(hi <= C.AREA_HALF + 1e-3)
            assert abs(z) < 2e-3  # resting on the table top
            gaps = [C._box_gap((lo, hi), (b[0], b[1])) for j, b in enumerate(boxes) if j != i]
            assert min(gaps) >= C.GAP_RANGE[0] - 1e-3  # no overlap, at least 5 mm apart
        # Upright: every object keeps its rest orientation up to a yaw.
        for X, (_, R_rest) in zip(poses, models):
            assert abs((X[:3, :3] @ R_rest.T)[2, 2] - 1.0) < 1e-9


def test_each_packed_object_has_a_neighbour_within_the_gap_range():
    models = _models(["tumbler", "blob_tall", "union_c", "pepper_grinder"])
    poses = C.packed_poses(models, np.random.default_rng(3))
    boxes = _boxes(models, poses)
    for i in range(1, len(boxes)):  # each placed one touches the pack within 30 mm
        gaps = [C._box_gap(boxes[i][:2], boxes[j][:2]) for j in range(i)]
        assert min(gaps) <= C.GAP_RANGE[1] + 1e-3


def test_layout_draws_are_functions_of_the_seed():
    models = _models(["thermos", "hex_tin", "union_b"])
    a = C.packed_poses(models, np.random.default_rng(7))
    b = C.packed_poses(models, np.random.default_rng(7))
    c = C.packed_poses(models, np.random.default_rng(8))
    assert all(np.array_equal(x, y) for x, y in zip(a, b))
    assert not all(np.allclose(x, y) for x, y in zip(a, c))
    assert C.scene_seed(0, "pile", 3) == C.scene_seed(0, "pile", 3) != C.scene_seed(1, "pile", 3)


def test_pile_drops_are_random_rotations_from_20_to_30_cm():
    (m, _), = _models(["gable_carton"])
    rng = np.random.default_rng(0)
    lows = []
    for _ in range(50):
        X = C.drop_pose(m, rng)
        R = X[:3, :3]
        assert np.allclose(R @ R.T, np.eye(3), atol=1e-9) and np.linalg.det(R) > 0
        lows.append(X[2, 3] + m.lowest_point_z(R))  # the lowest point's height
    assert min(lows) >= 0.20 - 1e-6 and max(lows) <= 0.30 + 1e-6


def test_bad_layout_and_too_many_objects_are_named():
    objs = load_objects_file(CLUTTER_OBJECTS)
    with pytest.raises(ConfigError, match="--layout"):
        C.draw_scene(objs, "heap", 2, 0, 0)
    with pytest.raises(ConfigError, match="--objects-per-scene"):
        C.draw_scene(objs, "packed", len(objs) + 1, 0, 0)


def _blob(centre, r=0.02, seed=0):
    """A cube of points on a 5 mm grid (like voxel-averaged surface), jittered by 0.5 mm."""
    g = np.arange(-r, r + 1e-9, 0.005)
    p = np.stack(np.meshgrid(g, g, g), axis=-1).reshape(-1, 3)
    return np.asarray(centre) + p + np.random.default_rng(seed).uniform(-5e-4, 5e-4, p.shape)


def test_segments_split_apart_objects_and_merge_touching_ones():
    a, b, c = _blob([0, 0, 0.05]), _blob([0.10, 0, 0.05], seed=1), _blob([0.13, 0, 0.05], seed=2)
    p, n = np.concatenate([a, b]), len(a)
    labels = segment_labels(p, SegmentationConfig().radius)
    assert len(set(labels[:n])) == 1 and len(set(labels[n:])) == 1
    assert labels[0] != labels[n]
    merged = segment_labels(np.concatenate([b, c]), SegmentationConfig().radius)
    assert len(set(merged)) == 1  # b and c overlap: one segment


def test_clearance_is_the_gap_to_the_nearest_other_segment():
    a, b, far = _blob([0, 0, 0.05]), _blob([0.07, 0, 0.05], seed=1), _blob([0.4, 0, 0.05], seed=2)
    p, n = np.concatenate([a, b, far]), len(a)
    labels = segment_labels(p, 0.009)
    ids = [labels[0], labels[n], labels[2 * n]]
    clear = clearances(p, labels, ids)
    assert clear[2] > 0.25 and abs(clear[0] - clear[1]) < 1e-12
    assert 0.02 < clear[0] < 0.04


def _sample(t, phase, p, touch=None, table=False):
    p = np.asarray(p, float)
    touch = np.zeros((len(p), 3), bool) if touch is None else np.asarray(touch, bool)
    return ClutterSample(t, int(phase), p, touch, table)


def _attempt(lift_object=1, lift=0.15, hold_touch=True, touch_table=False, present=None):
    """A synthetic attempt on two objects: object ``lift_object`` taken and raised."""
    p0 = np.array([[0.0, 0.0, 0.05], [0.1, 0.0, 0.05]])
    both = np.zeros((2, 3), bool)
    both[lift_object, :2] = True
    up = p0.copy()
    up[lift_object, 2] += lift
    s = [_sample(0.05, Phase.WAIT, p0), _sample(0.2, Phase.TO_SAFE_HEIGHT, p0),
         _sample(1.5, Phase.APPROACH, p0, table=touch_table),
         _sample(1.8, Phase.CLOSE, p0, both), _sample(2.3, Phase.LIFT, up, both)]
    s += [_sample(2.5 + 0.1 * i, Phase.HOLD, up, both if hold_touch or i < 3 else None)
          for i in range(8)]
    X_WG = make_pose(p0[lift_object])
    return judge_attempt(s, X_WG, present)


def test_the_judge_names_the_object_lifted_and_held():
    r = _attempt(lift_object=1)
    assert r.success and r.grasped == 1 and r.target == 1 and abs(r.lift_height - 0.15) < 1e-9
    r = _attempt(lift_object=0)
    assert r.success and r.grasped == 0


@pytest.mark.parametrize("kw, reason", [({"lift": 0.05}, "slipped"),
                                        ({"hold_touch": False}, "dropped"),
                                        ({"touch_table": True}, "collision_with_table")])
def test_the_judge_failures(kw, reason):
    r = _attempt(**kw)
    assert not r.success and r.failure_reason == reason


def test_an_aborted_attempt_is_no_grasp_and_parked_objects_are_not_taken():
    p0 = np.array([[0.0, 0.0, 0.05], [10.0, 0.0, -2.0]])
    s = [_sample(0.05, Phase.WAIT, p0), _sample(0.2, Phase.ABORTED, p0)]
    assert judge_attempt(s, None).failure_reason == "no_grasp"
    # A parked object between the pads (it cannot be) does not count as taken.
    r = _attempt(lift_object=1, present=[True, False])
    assert not r.success and r.failure_reason == "missed"


def _rows(scene, outcomes, placed=3):
    rows = [{"scene": scene, "attempt": i, "success": ok,
             "failure_reason": None if ok else "missed",
             "planning_ms": 10.0 * (i + 1)} for i, ok in enumerate(outcomes)]
    rows[-1].update(scene_end="clear", objects_placed=placed,
                    objects_removed=sum(outcomes), fell_off=[], redraws=1, redraw_reasons=["x"])
    return rows


def test_complete_scenes_drop_cut_blocks_and_keep_reruns():
    cut = _rows(1, [True, True])[:1]          # killed after attempt 0
    records = _rows(0, [True, False, True]) + cut + _rows(1, [True, True, True])
    done = complete_scenes(records)
    assert sorted(done) == [0, 1] and len(done[1]) == 3
    assert complete_scenes(_rows(2, [True])[:0] + cut) == {}


def test_summary_rates_and_intervals():
    ended = _rows(2, [True, False])
    ended[-1]["failure_reason"] = "no_grasp"  # the planner found nothing: not an attempt
    s = summarize_clutter({0: _rows(0, [True, False, True]), 1: _rows(1, [True, True, True]),
                           2: ended}, "part", "packed")
    assert s["attempts"] == 7 and s["successes"] == 6 and s["no_grasp"] == 1
    assert s["failures"] == {"missed": 1} and s["scenes"] == 3 and s["objects"] == 9
    assert math.isclose(s["declutter_rate"], 6 / 9)
    s = summarize_clutter({0: _rows(0, [True, False, True]), 1: _rows(1, [True, True, True])},
                          "part", "packed")
    assert s["attempts"] == 6 and s["successes"] == 5 and s["scenes"] == 2 and s["objects"] == 6
    assert math.isclose(s["grasp_success_rate"], 5 / 6)
    assert math.isclose(s["declutter_rate"], 5 / 6)
    lo, hi = s["grasp_success_rate_wilson_95"]
    assert lo < 5 / 6 < hi and s["redraws"] == 2 and s["planning_ms_median"] == 20.0


def _cylinder(x, y, r=0.03, h=0.12, step=0.004):
    """Surface points of an upright cylinder on the table (side and top)."""
    a = np.arange(0, 2 * np.pi, step / r)
    z = np.arange(step, h, step)
    side = np.stack([x + r * np.cos(a)[:, None] + 0 * z, y + r * np.sin(a)[:, None] + 0 * z,
                     0 * a[:, None] + z], axis=-1).reshape(-1, 3)
    g = np.arange(-r, r, step)
    top = np.array([(x + u, y + v, h) for u in g for v in g if u * u + v * v < r * r])
    return np.concatenate([side, top])


def _clutter_planner(enabled=True):
    from partgrasp_drake.plan.config import PlannerConfig
    from partgrasp_drake.plan.pipeline import GraspPlanner

    c = PlannerConfig.rules(method="antipodal", view_points=((0.6, 0.0, 0.5),))
    c.segmentation.enabled = enabled
    c.filtering.check_unseen = False  # full surfaces here: nothing is hidden
    return GraspPlanner(None, c)


def test_the_planner_takes_the_most_isolated_object_and_avoids_its_neighbours():
    near_a, near_b = _cylinder(0.0, 0.0), _cylinder(0.075, 0.0)   # 1.5 cm apart
    alone = _cylinder(-0.2, 0.15)
    cloud = np.concatenate([near_a, near_b, alone])
    planner = _clutter_planner()
    cands, status = planner.plan(cloud)
    assert status.code == "planned" and status.n_segments == 3
    p = cands[0].X_WG[:3, 3]
    assert np.linalg.norm(p[:2] - [-0.2, 0.15]) < 0.04  # on the isolated cylinder
    # Without it, the grasp goes on one of the pair, and the gripper stays off the other.
    cands, status = planner.plan(np.concatenate([near_a, near_b]))
    assert status.code == "planned" and status.n_segments == 2
    for c in cands:
        assert planner.filter.check(c.X_WG, c.width, np.concatenate([near_a, near_b])) is None


def test_a_failed_grasp_sends_its_object_to_the_back():
    near_a, alone = _cylinder(0.0, 0.0), _cylinder(-0.2, 0.15)
    planner = _clutter_planner()
    cloud = np.concatenate([near_a, alone])
    first, _ = planner.plan(cloud)
    where = first[0].X_WG[:3, 3]
    again, _ = planner.plan(cloud, avoid=[where])
    assert np.linalg.norm(again[0].X_WG[:3, 3][:2] - where[:2]) > 0.1  # the other cylinder


@pytest.mark.sim
def test_a_drawn_pile_is_settled_on_the_table_and_the_same_for_the_same_seed():
    objs = load_objects_file(CLUTTER_OBJECTS)
    a, settler = C.draw_scene(objs, "pile", 2, 5, 0)
    b, _ = C.draw_scene(objs, "pile", 2, 5, 0)
    assert [o.name for o in a.objects] == [o.name for o in b.objects]
    assert all(np.array_equal(x, y) for x, y in zip(a.X_WO, b.X_WO))
    assert a.redraws == len(a.notes) and all(C.on_table(x) for x in a.X_WO)
    # At rest: left alone again, nothing moves (more than the settle test's own tolerance).
    again, settled, t = settler.settle(a.X_WO, [True, True], max_time=0.5)
    assert settled and t <= 0.3
    for x, y in zip(a.X_WO, again):
        assert np.linalg.norm(x[:3, 3] - y[:3, 3]) < 3 * C.REST_MOVE


def _lying_cylinder(r=0.035, length=0.2, step=0.004):
    """The upper half of a cylinder lying along y on the table (what a camera above sees)."""
    a = np.arange(0.0, np.pi + 1e-9, step / r)
    y = np.arange(-length / 2, length / 2, step)
    p = np.stack([np.repeat(r * np.cos(a), len(y)), np.tile(y, len(a)),
                  np.repeat(r + r * np.sin(a), len(y))], axis=1)
    from partgrasp_drake.plan.observation import ObservedCloud
    return ObservedCloud.from_points(p, [(0.0, 0.0, 1.0)], 0.0)


def _top_down(z, x=0.0):
    """G pointing down at height z, closing along x of W."""
    return make_pose((x, 0.0, z), rpy=(np.pi, 0.0, 0.0))


def test_contacts_high_on_a_lying_cylinder_tilt_and_at_its_axis_do_not():
    from partgrasp_drake.plan.contacts import contact_angle

    obs = _lying_cylinder()
    high = contact_angle(obs, _top_down(0.07), 0.09)   # G 3.5 cm above the axis
    level = contact_angle(obs, _top_down(0.05), 0.09)  # the pads reach down to the axis
    assert high > 40 and level < 25


def test_pad_coverage_is_small_at_an_edge_and_full_across_a_body():
    from partgrasp_drake.plan.contacts import pad_coverage

    obs = _lying_cylinder()
    assert pad_coverage(obs, _top_down(0.05), 0.09) > 0.9
    assert pad_coverage(obs, _top_down(0.075), 0.09) < 0.5   # pads mostly above its top
    assert pad_coverage(obs, _top_down(0.05, x=0.3), 0.09) == 0.0  # nothing between


def test_the_part_planner_also_leaves_a_failed_object_for_last():
    from partgrasp_drake.plan.config import PlannerConfig
    from partgrasp_drake.plan.pipeline import GraspPlanner

    c = PlannerConfig.rules(method="part", view_points=((0.6, 0.0, 0.5),))
    c.segmentation.enabled = True
    planner = GraspPlanner(None, c)
    cloud = np.concatenate([_cylinder(0.0, 0.0), _cylinder(-0.2, 0.15)])
    first, status = planner.plan(cloud)
    assert status.code == "planned" and status.n_segments == 2
    where = first[0].X_WG[:3, 3]
    again, status = planner.plan(cloud, avoid=[where])
    assert status.code == "planned"
    assert np.linalg.norm(again[0].X_WG[:3, 3][:2] - where[:2]) > 0.1


def _box_seen_from_the_side(step=0.003):
    """The top (z = 0.08) and the +x face (x = 0.03) of a 6 x 10 x 8 cm box: what a camera
    at +x, above, sees of it (its -x face is hidden)."""
    from partgrasp_drake.plan.observation import ObservedCloud

    xs = np.arange(-0.03, 0.03 + 1e-9, step)
    ys = np.arange(-0.05, 0.05 + 1e-9, step)
    zs = np.arange(0.0, 0.08, step)
    top = np.array([(x, y, 0.08) for x in xs for y in ys])
    side = np.array([(0.03, y, z) for y in ys for z in zs])
    return ObservedCloud.from_points(np.vstack([top, side]), [(0.6, 0.0, 0.5)], 0.0)


def test_a_top_face_seen_edge_on_is_not_taken_for_a_pads_contact():
    from partgrasp_drake.plan.contacts import contact_angle

    obs = _box_seen_from_the_side()
    # Closing across the box, pads 5.5-8.5 cm up: on the hidden side the outermost points
    # seen are the top face's edge (normals up, 90 deg from the closing line); the pad will
    # press the hidden -x face, not them. The seen +x face is square to the closing line.
    assert contact_angle(obs, _top_down(0.07), 0.09) < 5
    # Yawed 20 deg, the seen face is 20 deg off the closing line.
    assert abs(contact_angle(obs, _yawed(_top_down(0.07), 20), 0.11) - 20) < 2
    # Only the middle of the top face between the pads: nothing faces them, it cannot say.
    assert contact_angle(obs, _top_down(0.094), 0.04) is None


def _yawed(X, deg):
    from partgrasp_drake.world.transforms import make_pose

    return make_pose((0.0, 0.0, 0.0), rpy=(0.0, 0.0, np.radians(deg))) @ X


def test_grasps_whose_contacts_hold_go_first_then_those_it_cannot_judge():
    from partgrasp_drake.plan.candidates import GraspCandidate
    from partgrasp_drake.plan.config import PlannerConfig, PlannerStatus
    from partgrasp_drake.plan.filtering import FilterResult
    from partgrasp_drake.plan.object_stages import holding_first, holds
    from partgrasp_drake.plan.pipeline import GraspPlanner, PlanContext
    from partgrasp_drake.plan.state import PlanState, Target

    c = PlannerConfig.rules(method="part", view_points=((0.6, 0.0, 0.5),))
    c.filtering.max_contact_angle_deg = 10.0
    c.filtering.max_lowering = 0.0
    planner = GraspPlanner(None, c)
    # The collision filter's verdict aside (the top-only grasp would put its fingertips
    # into the box): only the contacts' order is tested here.
    planner.filter.filter = lambda cands, *args: FilterResult(list(cands), [], {})
    obs = _box_seen_from_the_side()
    # Ranked: closing 20 deg off the box's faces (beyond the limit), then over the middle
    # of the top only, then square across the box.
    k = {"oblique": GraspCandidate(_yawed(_top_down(0.07), 20), 0.11, 0, 0.1, 0.1),
         "unknown": GraspCandidate(_top_down(0.094), 0.04, 0, 0.1, 0.2),
         "holds": GraspCandidate(_top_down(0.07), 0.09, 0, 0.1, 0.3)}
    # No obstacles but the box (what the pads close on) and no unseen space.
    state = PlanState(PlanContext(planner), PlannerStatus("planned", ""),
                      target=Target(obs, np.zeros((0, 3))), candidates=tuple(k.values()))
    assert [holds(state, k[n]) for n in ("holds", "unknown", "oblique")] == [0, 1, 2]
    got, first = holding_first(state)
    assert [g.rank_key for g in got.accepted] == [0.3, 0.2, 0.1] and first == 0


def test_when_no_part_grasp_can_hold_the_geometric_grasps_join_in():
    from partgrasp_drake.plan.candidates import GraspCandidate
    from partgrasp_drake.plan.filtering import FilterResult
    from partgrasp_drake.plan.config import PlannerConfig
    from partgrasp_drake.plan.object_stages import Propose
    from partgrasp_drake.plan.pipeline import GraspPlanner, stages_for

    c = PlannerConfig.rules(method="part", view_points=((0.6, 0.0, 0.5),))
    c.filtering.max_contact_angle_deg = 10.0
    c.filtering.max_lowering = 0.0
    c.filtering.check_unseen = False
    planner = GraspPlanner(None, c)
    planner.filter.filter = lambda cands, *args: FilterResult(list(cands), [], {})
    box = _box_seen_from_the_side().points
    # A well-fitting part grasp whose pads would slide (20 deg off the faces), and a
    # geometric grasp square across the box.
    oblique = GraspCandidate(_yawed(_top_down(0.07), 20), 0.11, 0, 0.05, 0.05, method="part")
    square = GraspCandidate(_top_down(0.07), 0.09, -1, 0.0, 0.1, method="top-down")
    scripted = [Propose("part", generator=lambda obs: [oblique]),
                Propose("top-down", fallback=True, generator=lambda obs: [square])]
    planner.stages = stages_for(c, scripted)
    got, status = planner.plan(box)
    assert status.code == "planned" and got[0].method == "top-down"
    assert [k.method for k in got] == ["top-down", "part"]
    # Part grasps that can hold keep their place ahead of the geometric ones.
    level = replace(oblique, X_WG=_top_down(0.07, x=0.001))
    planner.stages = stages_for(c, [Propose("part", generator=lambda obs: [level])]
                                + scripted[1:])
    got, _ = planner.plan(box)
    assert [k.method for k in got] == ["part"]
