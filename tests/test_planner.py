"""PartGraspPlanner as a Drake system: ports, caching, camera poses, the gripper, bad input."""

import json

import numpy as np
import pytest
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.perception import PointCloud
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantValueSource

from partgrasp_drake import PartGraspPlanner
from partgrasp_drake.errors import ConfigError
from partgrasp_drake.world.gripper import GripperModel
from partgrasp_drake.plan.pipeline import GraspPlanner
from partgrasp_drake.plan.ranking import FallbackConfig
from partgrasp_drake.systems.planner import (INVALID_INPUT, NO_GRASP, PLANNED, CameraPoseList,
                                             PlannerConfig, planner_config_from_mapping)

from conftest import CAMERA, single_view

CYLINDER = "package://partgrasp_drake/objects/poc/cylinder_medium.sdf"
BOX = "package://partgrasp_drake/objects/poc/box.sdf"


def drake_cloud(points):
    pc = PointCloud(len(points))
    if len(points):
        pc.mutable_xyzs()[:] = np.asarray(points, np.float32).T
    return pc


def camera_pose(eye=CAMERA) -> RigidTransform:
    return RigidTransform(np.asarray(eye, float))  # only the position matters to the planner



def scripted(planner, part, fallbacks=()):
    """``planner`` proposing ``part``'s grasps and, as its geometric fallbacks, those of
    ``fallbacks`` (callables ``ObservedCloud -> list[GraspCandidate]``)."""
    from partgrasp_drake.plan.object_stages import Propose
    from partgrasp_drake.plan.pipeline import stages_for

    planner.stages = stages_for(planner.config, [Propose(planner.config.method, generator=part)]
                                + [Propose(f"scripted-{i}", fallback=True, generator=g)
                                   for i, g in enumerate(fallbacks)])
    return planner


@pytest.fixture(scope="module")
def planner(poc_learner):
    return PartGraspPlanner(poc_learner.dictionary_, PlannerConfig.rules(view_points=(tuple(CAMERA),)))


def _diagram(planner, cloud, camera_poses=None, via_collector=False):
    builder = DiagramBuilder()
    source = builder.AddSystem(ConstantValueSource(AbstractValue.Make(drake_cloud(cloud))))
    system = builder.AddSystem(planner.clone())
    builder.Connect(source.get_output_port(), system.GetInputPort("point_cloud"))
    if camera_poses is not None:
        if via_collector:  # the way an RgbdSensor's body_pose_in_world would be wired
            collect = builder.AddSystem(CameraPoseList(len(camera_poses)))
            for i, X in enumerate(camera_poses):
                pose = builder.AddSystem(ConstantValueSource(AbstractValue.Make(X)))
                builder.Connect(pose.get_output_port(), collect.GetInputPort(f"X_WC{i}"))
            builder.Connect(collect.get_output_port(), system.GetInputPort("camera_poses"))
        else:
            poses = builder.AddSystem(ConstantValueSource(AbstractValue.Make(list(camera_poses))))
            builder.Connect(poses.get_output_port(), system.GetInputPort("camera_poses"))
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    return diagram, system, system.GetMyContextFromRoot(context), source, context


def test_ports_are_those_of_the_docstring(planner):
    doc = PartGraspPlanner.__doc__
    assert ".. pydrake_system::" in doc
    names_in = [planner.get_input_port(i).get_name() for i in range(planner.num_input_ports())]
    names_out = [planner.get_output_port(i).get_name() for i in range(planner.num_output_ports())]
    assert names_in == ["point_cloud", "camera_poses"]
    assert names_out == ["X_WG", "grasp_width", "grasp_candidates", "status"]
    for n in names_in + names_out:
        assert f"- {n}" in doc


def test_plans_a_grasp_on_a_cylinder(planner):
    cloud, X_WO = single_view(CYLINDER)
    _, system, ctx, _, _ = _diagram(planner, cloud)
    status = system.GetOutputPort("status").Eval(ctx)
    cands = system.GetOutputPort("grasp_candidates").Eval(ctx)
    X_WG = system.GetOutputPort("X_WG").Eval(ctx)
    width = system.GetOutputPort("grasp_width").Eval(ctx)[0]
    assert status.code == PLANNED and 1 <= len(cands) <= planner.config.max_candidates
    assert isinstance(X_WG, RigidTransform)
    np.testing.assert_allclose(X_WG.GetAsMatrix4(), cands[0].X_WG)
    assert width == cands[0].width and 0.07 < width <= 0.11
    assert np.linalg.norm(X_WG.translation()[:2] - X_WO[:2, 3]) < 0.015
    # The status describes the observation, and is JSON-ready.
    assert status.planning_ms > 0 and status.n_points > 100
    assert status.n_input == len(cloud) and status.n_object_points <= len(cloud)
    assert status.view_source == "config" and status.chosen_method == "part"
    lo, hi = np.array(status.bounds_min), np.array(status.bounds_max)
    assert np.all(lo >= cloud.min(axis=0) - 1e-9) and np.all(hi <= cloud.max(axis=0) + 1e-9)
    assert json.loads(json.dumps(status.to_dict()))["bounds_max"] == pytest.approx(list(hi))


def test_plans_once_per_cloud(poc_learner):
    cloud, _ = single_view(BOX)
    inner = GraspPlanner(poc_learner.dictionary_, PlannerConfig.rules(view_points=(tuple(CAMERA),)))
    calls = []
    original = inner.generator_for("part")
    scripted(inner, lambda obs: calls.append(1) or original(obs))
    system = PartGraspPlanner(_planner=inner)
    ctx = system.CreateDefaultContext()
    system.GetInputPort("point_cloud").FixValue(ctx, drake_cloud(cloud))
    for _ in range(3):
        system.GetOutputPort("X_WG").Eval(ctx)
        system.GetOutputPort("status").Eval(ctx)
        ctx.SetTime(ctx.get_time() + 0.01)  # time passing does not replan
    assert len(calls) == 1
    # A new cloud is a new plan.
    moved = cloud + [0.02, 0, 0]
    system.GetInputPort("point_cloud").FixValue(ctx, drake_cloud(moved))
    X2 = system.GetOutputPort("X_WG").Eval(ctx)
    lo, hi = moved.min(axis=0), moved.max(axis=0)
    assert len(calls) == 2
    assert np.all((X2.translation()[:2] > lo[:2]) & (X2.translation()[:2] < hi[:2]))
    # So is a new camera pose.
    system.GetInputPort("camera_poses").FixValue(ctx, [camera_pose()])
    assert system.GetOutputPort("status").Eval(ctx).view_source == "camera_poses"
    assert len(calls) == 3


@pytest.mark.parametrize("via_collector", [False, True], ids=["constant_list", "collector"])
def test_camera_poses_port_is_what_visibility_uses(poc_learner, via_collector):
    """The camera pose through the port gives the plan the same pose in the config gives,
    and overrides the config."""
    d = poc_learner.dictionary_
    cloud, _ = single_view(CYLINDER)
    told = PartGraspPlanner(d, PlannerConfig.rules(view_points=(tuple(CAMERA),)))
    wrong = PartGraspPlanner(d, PlannerConfig.rules(view_points=((-0.45, 0.0, 0.45),)))
    # Parts alone for the fit costs compared below (geometric grasps, score 0, would join
    # in ahead of a poor fit).
    no_guess = PlannerConfig.rules(fallback=FallbackConfig(methods=()))
    no_guess.unseen.guess_view_when_blind = False
    blind = PartGraspPlanner(d, no_guess)
    guessing = PartGraspPlanner(d, PlannerConfig.rules(fallback=FallbackConfig(methods=())))
    _, s_told, c_told, _, _ = _diagram(told, cloud)
    _, s_port, c_port, _, _ = _diagram(wrong, cloud, [camera_pose()], via_collector)
    _, s_blind, c_blind, _, _ = _diagram(blind, cloud)
    _, s_guess, c_guess, _, _ = _diagram(guessing, cloud)
    a = s_told.GetOutputPort("grasp_candidates").Eval(c_told)
    b = s_port.GetOutputPort("grasp_candidates").Eval(c_port)
    assert s_port.GetOutputPort("status").Eval(c_port).view_source == "camera_poses"
    assert s_blind.GetOutputPort("status").Eval(c_blind).view_source == "none"
    assert s_guess.GetOutputPort("status").Eval(c_guess).view_source == "estimated"
    assert [c.prototype for c in a] == [c.prototype for c in b]
    np.testing.assert_allclose(a[0].X_WG, b[0].X_WG, atol=1e-12)
    # Blind, the unseen back counts against every part: the fit costs more ...
    c = s_blind.GetOutputPort("grasp_candidates").Eval(c_blind)
    assert c and c[0].score > a[0].score
    # ... unless the camera is guessed from the cloud: then it fits about as if told.
    g = s_guess.GetOutputPort("grasp_candidates").Eval(c_guess)
    assert g and g[0].score < c[0].score


def test_a_smaller_gripper_never_opens_wider_than_its_stroke(poc_learner):
    small = GripperModel(stroke=0.08)
    for method in ("part", "whole-object", "antipodal", "centroid"):
        p = PartGraspPlanner(poc_learner.dictionary_,
                             PlannerConfig.rules(method=method, gripper=small,
                                           view_points=(tuple(CAMERA),)))
        for uri in (CYLINDER, BOX, "package://partgrasp_drake/objects/poc/cylinder_large.sdf"):
            cands, status = p.plan(single_view(uri)[0])
            assert all(0 < c.width <= 0.08 + 1e-12 for c in cands), (method, uri)


@pytest.mark.parametrize("cloud, code, words", [
    (np.zeros((0, 3)), INVALID_INPUT, "empty"),
    (np.full((300, 3), np.nan), INVALID_INPUT, "NaN"),
    (np.random.default_rng(0).normal(size=(12, 3)) * 0.01 + [0, 0, 0.1], NO_GRASP, "only 12"),
    (np.column_stack([np.random.default_rng(0).uniform(-0.1, 0.1, (3000, 2)), np.zeros(3000)]),
     NO_GRASP, "above the table"),
    (single_view(CYLINDER)[0] + [1000.0, 0.0, 0.0], NO_GRASP, "outside the workspace"),
], ids=["empty", "nan", "few", "table", "1km"])
def test_bad_clouds_give_a_status_not_an_exception(planner, cloud, code, words):
    _, system, ctx, _, _ = _diagram(planner, cloud)
    status = system.GetOutputPort("status").Eval(ctx)
    assert status.code == code and words in status.message
    assert system.GetOutputPort("grasp_width").Eval(ctx)[0] == 0.0
    assert system.GetOutputPort("grasp_candidates").Eval(ctx) == []
    np.testing.assert_array_equal(system.GetOutputPort("X_WG").Eval(ctx).GetAsMatrix4(), np.eye(4))


def test_points_outside_the_workspace_are_ignored(planner):
    cloud, _ = single_view(CYLINDER)
    stray = np.vstack([cloud, [[1000.0, 0.0, 0.1]], np.full((5, 3), np.inf)])
    a, sa = planner.plan(cloud)
    b, sb = planner.plan(stray)
    assert sb.code == PLANNED and sb.n_object_points == sa.n_object_points
    np.testing.assert_allclose(a[0].X_WG, b[0].X_WG)


def test_an_exception_while_planning_becomes_a_status(poc_learner):
    inner = GraspPlanner(poc_learner.dictionary_, PlannerConfig.rules())
    scripted(inner, lambda obs: 1 / 0)
    cands, status = PartGraspPlanner(_planner=inner).plan(single_view(BOX)[0])
    assert cands == [] and status.code == INVALID_INPUT and "planning failed" in status.message


def test_config_from_mapping_names_bad_fields():
    c = planner_config_from_mapping({"method": "antipodal", "max_candidates": 3,
                                     "view_points": [[1, 2, 3]], "matching": {"n_seeds": 8},
                                     "gripper": {"stroke": 0.08}})
    assert c.method == "antipodal" and c.view_points == ((1.0, 2.0, 3.0),)
    assert c.gripper.stroke == 0.08 and c.gripper.tip_z == GripperModel().tip_z
    with pytest.raises(ConfigError, match=r"planner.method: expected one of"):
        planner_config_from_mapping({"method": "magic"})
    with pytest.raises(ConfigError, match=r"planner.matching: unknown field\(s\) n_seed"):
        planner_config_from_mapping({"matching": {"n_seed": 3}})
    with pytest.raises(ConfigError, match=r"planner.max_candidates"):
        planner_config_from_mapping({"max_candidates": 0})
    with pytest.raises(ConfigError, match=r"planner.gripper.stroke"):
        planner_config_from_mapping({"gripper": {"stroke": -1.0}})


def test_planner_config_for_a_scene_takes_every_fact_from_it():
    from partgrasp_drake.systems.scene_config import (SceneConfig, camera_poses,
                                                      look_at_camera_config, static_models)
    from partgrasp_drake.systems.planner import planner_config_for

    scene = SceneConfig()
    scene.table.top_z = 0.2
    scene.sequencer.safe_height = 0.55
    scene.cameras = [look_at_camera_config([0.1, -0.6, 0.7], [0, 0, 0.25], name="side")]
    c = planner_config_for(scene, "antipodal")
    assert c.method == "antipodal" and c.table_z == 0.2
    assert c.motion.safe_height == 0.55 and c.motion is scene.sequencer
    np.testing.assert_allclose(c.view_points, [camera_poses(scene)[0].translation()])
    ((url, X_WM),) = static_models(scene)
    (m,) = c.static_models
    assert m.model == url
    np.testing.assert_allclose(m.X_WM(), X_WM, atol=1e-12)
    # The workspace follows the table.
    lo, hi = c.workspace.box(c.table_z)
    assert lo[2] < 0.2 < hi[2]
    # The pads' friction: the scene's when it sets one, else what our gripper's model sets.
    assert c.gripper.pad_friction == 1.0
    scene.pad_friction = 0.45
    assert planner_config_for(scene).gripper.pad_friction == 0.45


def test_geometric_grasps_stand_in_when_no_part_fits_well(poc_learner):
    from partgrasp_drake.plan.ranking import FallbackConfig

    cloud = single_view(BOX)[0]
    d = poc_learner.dictionary_
    views = (tuple(CAMERA),)
    parts_only = PartGraspPlanner(d, PlannerConfig.rules(view_points=views,
                                                   fallback=FallbackConfig(methods=())))
    strict = PartGraspPlanner(d, PlannerConfig.rules(view_points=views,
                                               fallback=FallbackConfig(max_score=0.0)))
    lenient = PartGraspPlanner(d, PlannerConfig.rules(view_points=views,
                                                fallback=FallbackConfig(max_score=10.0)))
    a, sa = parts_only.plan(cloud)
    b, sb = strict.plan(cloud)    # every part fit is "bad": geometric grasps go first
    c, sc = lenient.plan(cloud)   # every part fit is "good": nothing changes
    assert sa.chosen_method == "part" and sc.chosen_method == "part"
    assert sb.chosen_method in FallbackConfig().methods and sb.code == PLANNED
    np.testing.assert_array_equal(a[0].X_WG, c[0].X_WG)
    assert sb.n_candidates > sa.n_candidates
    with pytest.raises(ConfigError, match="fallback.methods"):
        PlannerConfig.rules(fallback=FallbackConfig(methods=("part",))).validate()


def test_a_part_grasp_levering_the_object_about_the_pads_lets_geometric_grasps_in(poc_learner):
    """A good fit whose closing line passes 10 cm from the centre of mass (pads at low
    friction let the object turn out of the hand) ranks behind a geometric grasp without
    that lever, unless the lever allowed is longer."""
    from dataclasses import replace

    from partgrasp_drake.plan.candidates import GraspCandidate
    from partgrasp_drake.plan.filtering import FilterResult
    from partgrasp_drake.plan.ranking import FallbackConfig

    cloud = single_view(BOX)[0]

    def planner(fallback):
        p = GraspPlanner(poc_learner.dictionary_,
                         PlannerConfig.rules(view_points=(tuple(CAMERA),), fallback=fallback))
        p.filter.filter = lambda cands, pts, k, unseen=None: FilterResult(list(cands[:k]), [])
        return p

    def candidate(com, x_axis, offset, method, score):
        X = np.eye(4)
        X[:3, 0] = x_axis
        X[:3, 2] = [0.0, 0.0, -1.0] if abs(x_axis[2]) < 0.5 else [1.0, 0.0, 0.0]
        X[:3, 1] = np.cross(X[:3, 2], X[:3, 0])
        X[:3, 3] = com + offset
        return GraspCandidate(X, 0.05, 0 if method == "part" else -1, score, score,
                              method=method)

    for fallback, expected in ((FallbackConfig(), "edge-pinch"),
                               (FallbackConfig(max_lever_arm=0.2), "part")):
        p = planner(fallback)
        obs, _ = p.observe(cloud)
        com = obs.points.mean(axis=0)  # about the planner's estimate (unseen space aside)
        scripted(p, lambda o: [candidate(com, [1.0, 0, 0], [0, 0.10, 0], "part", 0.1)], [lambda o: [candidate(com, [0, 0, 1.0], [0, 0.10, 0], "edge-pinch",
                                            0.0)]])
        cands, status = p.plan(cloud)
        assert status.chosen_method == expected, status
        lever = {c.method: c.lever_arm for c in cands}
        assert lever["part"] == pytest.approx(0.10, abs=0.03)
        # Not poor, the part grasp keeps the geometric ones out altogether.
        assert ("edge-pinch" in lever) == (expected == "edge-pinch")
        assert lever.get("edge-pinch", 0.0) < 1e-9


def test_grasps_above_a_low_blobs_widest_section_are_lowered_as_far_as_the_tips_allow():
    from partgrasp_drake.learn.dictionary import DEFAULT_DICTIONARY, PartDictionary
    from partgrasp_drake.plan.filtering import FilterConfig

    blob = "package://partgrasp_drake/objects/novel/blob_slab.sdf"
    cloud = single_view(blob)[0]
    views = (tuple(CAMERA),)
    d = PartDictionary.load(DEFAULT_DICTIONARY)  # its blob grasps sit high (the PoC's do not)
    lowering = PartGraspPlanner(d, PlannerConfig.rules(view_points=views))
    kept = PartGraspPlanner(d, PlannerConfig.rules(view_points=views,
                                             filtering=FilterConfig(max_lowering=0.0)))
    a, sa = lowering.plan(cloud)
    b, sb = kept.plan(cloud)
    assert sa.code == sb.code == PLANNED and len(a) == len(b)
    assert any(k.lowered > 0.002 for k in a) and all(k.lowered == 0.0 for k in b)
    filt = lowering._planner.filter
    for ka, kb in zip(a, b):   # the same grasps, in the same order, some moved down
        assert ka.prototype == kb.prototype and ka.rank_key == kb.rank_key
        np.testing.assert_allclose(ka.X_WG[:3, :3], kb.X_WG[:3, :3])
        np.testing.assert_allclose(ka.X_WG[:3, 3], kb.X_WG[:3, 3] - [0, 0, ka.lowered],
                                   atol=1e-12)
        assert filt.tip_height(ka.X_WG, ka.width) >= FilterConfig().tip_clearance
    # A straight-sided body is not lowered.
    cyl, _ = lowering.plan(single_view("package://partgrasp_drake/objects/poc/"
                                       "cylinder_medium.sdf")[0])
    assert cyl and all(k.lowered == 0.0 for k in cyl)


@pytest.mark.parametrize("tilt_deg, band, expected", [
    (45.0, (25.0, 65.0), "top-down"),   # oblique: the level geometric grasp goes first
    (10.0, (25.0, 65.0), "part"),       # near level: the part grasp stays first
    (80.0, (25.0, 65.0), "part"),       # near vertical (an edge pinch): stays first
    (45.0, None, "part")])              # no band: tilt does not matter
def test_a_part_grasp_closing_obliquely_lets_level_grasps_in(poc_learner, tilt_deg, band,
                                                              expected):
    from partgrasp_drake.plan.candidates import GraspCandidate
    from partgrasp_drake.plan.filtering import FilterResult
    from partgrasp_drake.plan.ranking import FallbackConfig
    from partgrasp_drake.world.transforms import make_pose

    cloud = single_view(BOX)[0]
    p = GraspPlanner(poc_learner.dictionary_,
                     PlannerConfig.rules(view_points=(tuple(CAMERA),),
                                   fallback=FallbackConfig(oblique_band_deg=band)))
    p.filter.filter = lambda cands, pts, k, unseen=None: FilterResult(list(cands[:k]), [])
    obs, _ = p.observe(cloud)
    com = obs.points.mean(axis=0)
    # Both above the centre of mass: no lever arm either way.
    tilted = make_pose(com, rpy=(np.pi, np.radians(tilt_deg), 0.0))
    level = make_pose(com, rpy=(np.pi, 0.0, 0.0))
    scripted(p, lambda o: [GraspCandidate(tilted, 0.05, 0, 0.1, 0.1, method="part")], [lambda o: [GraspCandidate(level, 0.05, -1, 0.0, 0.0, method="top-down")]])
    cands, status = p.plan(cloud)
    assert status.chosen_method == expected, status
    # The level grasp is only asked for when the part grasp is poor.
    assert ("top-down" in [c.method for c in cands]) == (expected == "top-down")


@pytest.mark.parametrize("oblique_penalty, expected", [(1.0, "top-down"), (0.0, "part")])
def test_among_poor_grasps_one_closing_obliquely_goes_behind_one_poor_for_its_lever(
        poc_learner, oblique_penalty, expected):
    """Both poor: a part grasp tilted 45 deg (fit 0.1) and a level geometric grasp whose
    closing line passes 8 cm from the centre of mass. The oblique one goes last unless
    its extra penalty is 0 (then its better rank key wins, as before)."""
    from partgrasp_drake.plan.candidates import GraspCandidate
    from partgrasp_drake.plan.filtering import FilterResult
    from partgrasp_drake.plan.ranking import FallbackConfig
    from partgrasp_drake.world.transforms import make_pose

    cloud = single_view(BOX)[0]
    fb = FallbackConfig(oblique_penalty=oblique_penalty)
    p = GraspPlanner(poc_learner.dictionary_,
                     PlannerConfig.rules(view_points=(tuple(CAMERA),), fallback=fb))
    p.filter.filter = lambda cands, pts, k, unseen=None: FilterResult(list(cands[:k]), [])
    obs, _ = p.observe(cloud)
    com = obs.points.mean(axis=0)
    tilted = make_pose(com, rpy=(np.pi, np.radians(45.0), 0.0))
    levered = make_pose(com + [0.0, 0.08, 0.0], rpy=(np.pi, 0.0, 0.0))  # closing along x
    scripted(p, lambda o: [GraspCandidate(tilted, 0.05, 0, 0.1, 0.1, method="part")], [lambda o: [GraspCandidate(levered, 0.05, -1, 0.0, 0.0,
                                             method="top-down")]])
    cands, status = p.plan(cloud)
    assert status.chosen_method == expected, status
    assert all(fb.poor(k) for k in cands) and {k.method for k in cands} == {"part",
                                                                             "top-down"}
    top = next(k for k in cands if k.method == "top-down")
    assert top.lever_arm > fb.max_lever_arm and not fb.oblique(top)


def test_the_oblique_band_is_validated():
    from partgrasp_drake.plan.ranking import FallbackConfig

    with pytest.raises(ConfigError, match="fallback.oblique_band_deg"):
        PlannerConfig.rules(fallback=FallbackConfig(oblique_band_deg=(70.0, 20.0))).validate()
    for name in ("poor_penalty", "oblique_penalty"):
        with pytest.raises(ConfigError, match=rf"fallback\.{name}: expected >= 0"):
            PlannerConfig.rules(fallback=FallbackConfig(**{name: -1.0})).validate()


def test_an_accepted_grasp_is_centred_on_the_body_seen_and_guessed_between_its_fingers():
    """A side grasp across the box's depth (5 cm along the camera's line of sight), set
    1.5 cm toward the seen face: the planner moves it back toward the middle of the seen
    face and the space guessed behind it (by at most ``max_centring``); not when off."""
    from partgrasp_drake.plan.candidates import GraspCandidate
    from partgrasp_drake.learn.dictionary import DEFAULT_DICTIONARY, PartDictionary
    from partgrasp_drake.plan.filtering import FilterConfig

    d = PartDictionary.load(DEFAULT_DICTIONARY)
    cloud = single_view(BOX)[0]        # the +x face and the top of a 5 x 8 x 12 cm box
    X = np.eye(4)
    X[:3, 0], X[:3, 2] = [1.0, 0, 0], [0, 1.0, 0]    # closing along x, approaching along +y
    X[:3, 1] = np.cross(X[:3, 2], X[:3, 0])
    X[:3, 3] = [0.015, 0.0, 0.06]
    got = {}
    for clearance in (0.01, None):
        p = GraspPlanner(d, PlannerConfig.rules(view_points=(tuple(CAMERA),),
                                          filtering=FilterConfig(centring_clearance=clearance)))
        scripted(p, lambda o: [GraspCandidate(X, 0.09, 0, 0.1, 0.1, method="part")], [])
        cands, status = p.plan(cloud)
        assert status.code == PLANNED and len(cands) == 1
        got[clearance] = cands[0]
    moved, kept = got[0.01], got[None]
    np.testing.assert_allclose(kept.X_WG, X)
    assert kept.centred == 0.0 and kept.width == 0.09
    assert moved.centred == pytest.approx(-0.01)     # toward the middle, bounded
    np.testing.assert_allclose(moved.X_WG[:3, 3], X[:3, 3] + [-0.01, 0, 0], atol=1e-12)
    np.testing.assert_allclose(moved.X_WG[:3, :3], X[:3, :3])
    assert moved.width >= 0.09


@pytest.mark.parametrize("second_look, judged, expected", [
    (True, False, "bar-pinch"), (False, False, "part"),
    (True, True, "part")])      # contacts judged (clutter's options): no second look
def test_when_every_grasp_that_passes_is_poor_those_refused_for_the_unseen_guess_go_first(
        poc_learner, second_look, judged, expected):
    """A poor part grasp (fit 0.35) passes; a geometric grasp is found only on the seen
    points (like a bar pinch whose slot beside a handle the unseen guess fills) and
    collides only with that guess. With the second look it goes first, marked."""
    from partgrasp_drake.plan.candidates import GraspCandidate
    from partgrasp_drake.plan.filtering import FilterConfig, FilterResult
    from partgrasp_drake.plan.ranking import FallbackConfig

    cloud = single_view(BOX)[0]
    p = GraspPlanner(poc_learner.dictionary_,
                     PlannerConfig.rules(view_points=(tuple(CAMERA),),
                                   fallback=FallbackConfig(second_look=second_look),
                                   filtering=FilterConfig(
                                       max_contact_angle_deg=25.0 if judged else None)))
    X = np.eye(4)
    X[:3, :3] = np.diag([1.0, -1.0, -1.0])     # top-down
    X[:3, 3] = [0.0, 0.0, 0.1]
    seen_unseen = []

    def filt(cands, pts, k, unseen=None):       # the geometric grasp hits the guess only
        return FilterResult([c for c in cands if unseen is None or c.method == "part"][:k],
                            [])

    def slot_finder(obs):
        seen_unseen.append(len(obs.unseen))
        return [] if len(obs.unseen) else [GraspCandidate(X, 0.05, -1, 0.0, 0.0,
                                                          method="bar-pinch")]

    p.filter.filter = filt
    scripted(p, lambda o: [GraspCandidate(X, 0.08, 0, 0.35, 0.35, method="part")], [slot_finder])
    cands, status = p.plan(cloud)
    assert status.code == PLANNED and status.chosen_method == expected
    assert cands[0].unseen_ignored == (expected == "bar-pinch")
    assert all(not k.unseen_ignored for k in cands if k.method == "part")
    # The generators saw the guess first; the second look asked them again without it.
    assert seen_unseen[0] > 0 and (0 in seen_unseen) == (expected == "bar-pinch")


@pytest.mark.parametrize("vertical", [False, True])
def test_the_second_look_keeps_out_grasps_whose_seen_body_fills_the_opening(poc_learner,
                                                                            vertical):
    """As above, but the grasp found on the seen points alone either closes across the
    box's 5 cm side from above (room for the fingers: it goes first) or closes vertically
    across its 12 cm height from the side (the seen face reaches both ends of the stroke:
    the body goes on out of sight, so the poor part grasp stays first)."""
    from partgrasp_drake.plan.candidates import GraspCandidate
    from partgrasp_drake.plan.contacts import fits_between
    from partgrasp_drake.plan.filtering import FilterResult

    cloud = single_view(BOX)[0]
    p = GraspPlanner(poc_learner.dictionary_, PlannerConfig.rules(view_points=(tuple(CAMERA),)))
    X = np.eye(4)
    if vertical:    # closing along z of W, approaching along -x of W (toward the seen face)
        X[:3, 0], X[:3, 1], X[:3, 2] = [0, 0, 1.0], [0, 1.0, 0], [-1.0, 0, 0]
        X[:3, 3] = [0.0, 0.0, 0.06]
    else:           # top-down, closing along x of W
        X[:3, :3] = np.diag([1.0, -1.0, -1.0])
        X[:3, 3] = [0.0, 0.0, 0.1]
    obs, _ = p.observe(cloud)
    assert fits_between(obs.points, X, p.config.gripper) == (not vertical)
    p.filter.filter = lambda cands, pts, k, unseen=None: FilterResult(
        [c for c in cands if unseen is None or c.method == "part"][:k], [])
    scripted(p, lambda o: [GraspCandidate(X, 0.08, 0, 0.35, 0.35, method="part")], [lambda o: [] if len(o.unseen) else [
        GraspCandidate(X, 0.05 if not vertical else 0.11, -1, 0.0, 0.0, method="bar-pinch")]])
    cands, status = p.plan(cloud)
    assert status.code == PLANNED
    assert status.chosen_method == ("part" if vertical else "bar-pinch")
    assert any(k.unseen_ignored for k in cands) == (not vertical)


def test_centring_falls_back_to_opening_alone_then_to_the_grasp_as_planned():
    """Where the moved grasp fails the filter, it is opened where it is; where that fails
    too, it stays as planned."""
    from partgrasp_drake.plan.candidates import GraspCandidate
    from partgrasp_drake.learn.dictionary import DEFAULT_DICTIONARY, PartDictionary
    from partgrasp_drake.plan.object_stages import centred
    from partgrasp_drake.plan.pipeline import PlanContext
    from partgrasp_drake.plan.config import PlannerStatus
    from partgrasp_drake.plan.state import PlanState, Target

    p = GraspPlanner(PartDictionary.load(DEFAULT_DICTIONARY), PlannerConfig.rules())
    X = np.eye(4)
    X[:3, 0], X[:3, 2] = [1.0, 0, 0], [0, 1.0, 0]    # closing along x of W, approach +y
    X[:3, 1] = np.cross(X[:3, 2], X[:3, 0])
    X[:3, 3] = [0.0, 0.0, 0.05]
    g = np.mgrid[-0.05:0.03:0.003, -0.02:0.02:0.003, 0.04:0.06:0.003].reshape(3, -1).T
    k = GraspCandidate(X, 0.07, 0, 0.1, 0.1, method="part")
    for passes, moved, opened in ((lambda X, w: True, True, True),
                                  (lambda X, w: abs(X[0, 3]) < 1e-12, False, True),
                                  (lambda X, w: False, False, False)):
        p.filter.check = lambda X, w, obstacles, unseen=None, f=passes: None if f(X, w) \
            else "collision_at_grasp"
        state = PlanState(PlanContext(p), PlannerStatus(PLANNED, ""), target=Target(None, g))
        got = centred(state, k, g, None)
        assert (got.centred != 0.0) == moved and (got.width > k.width) == opened
        if moved:
            assert got.centred == pytest.approx(-0.01)
            np.testing.assert_allclose(got.X_WG[:3, 3], [-0.01, 0.0, 0.05])
        elif opened:   # opened where it is, for the far end (5 cm) and 1 cm: the stroke
            np.testing.assert_array_equal(got.X_WG, X)
            assert got.width == pytest.approx(min(p.config.gripper.stroke, 0.12))
        else:
            assert got is k


@pytest.mark.parametrize("field, value", [
    ("margin", -0.001), ("max_unseen_in_gripper", -1), ("max_lowering", -0.01),
    ("centring_clearance", -0.01), ("max_centring", float("nan")),
    ("max_contact_angle_deg", 0.0), ("max_contact_angle_deg", 120.0),
    ("min_pad_coverage", 1.5)])
def test_a_filter_value_out_of_range_is_a_config_error_naming_it(field, value):
    from partgrasp_drake.plan.filtering import FilterConfig

    PlannerConfig.rules(filtering=FilterConfig(centring_clearance=None)).validate()  # None: off
    with pytest.raises(ConfigError, match=rf"^planner\.filtering\.{field}: expected"):
        PlannerConfig.rules(filtering=FilterConfig(**{field: value})).validate()


def test_a_grasp_proposed_with_and_without_the_unseen_guess_is_listed_once(poc_learner):
    """The second look asks the geometric generators again; a grasp they propose both
    times (the guess did not matter to them) is one candidate, not two."""
    from partgrasp_drake.plan.candidates import GraspCandidate
    from partgrasp_drake.plan.filtering import FilterResult

    p = GraspPlanner(poc_learner.dictionary_, PlannerConfig.rules(view_points=(tuple(CAMERA),)))
    X = np.eye(4)
    X[:3, :3] = np.diag([1.0, -1.0, -1.0])
    X[:3, 3] = [0.0, 0.0, 0.1]
    p.filter.filter = lambda cands, pts, k, unseen=None: FilterResult(
        [c for c in cands if unseen is None or c.method == "part"][:k], [])
    scripted(p, lambda o: [GraspCandidate(X, 0.08, 0, 0.35, 0.35, method="part")], [lambda o: [GraspCandidate(X, 0.05, -1, 0.0, 0.0, method="top-down")]])
    cands, status = p.plan(single_view(BOX)[0])
    assert status.chosen_method == "top-down" and cands[0].unseen_ignored
    assert [k.method for k in cands] == ["top-down", "part"]
