"""The gripper SDF (models/gripper/wsg50_style.sdf) is the gripper of gripper.py, and
``GripperModel.from_sdf`` reads a gripper's numbers from its SDF."""

import dataclasses
import re
from pathlib import Path

import numpy as np
import pytest
from pydrake.geometry import Box, Sphere
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.systems.framework import DiagramBuilder

from partgrasp_drake.errors import ModelError
from partgrasp_drake.world.gripper import DEFAULT_GRIPPER, MAX_OPENING, GripperModel
from partgrasp_drake.world.models import GRIPPER_URI, add_package, models_dir, resolve_uri

OUR_SDF = models_dir() / "gripper" / "wsg50_style.sdf"
#: Our pads' studs (only the SDF has them): radius, rows (y) x columns (z).
STUD_RADIUS = 0.0025
STUD_GRID_YZ = (3, 4)


def stud_centers(width: float, gripper: GripperModel = DEFAULT_GRIPPER) -> np.ndarray:
    """Centres (N, 3) in G of our pads' studs of both fingers at opening ``width``."""
    width = gripper.check_width(width)
    ny, nz = STUD_GRID_YZ
    ys = np.linspace(-gripper.pad_width_y / 2 + STUD_RADIUS,
                     gripper.pad_width_y / 2 - STUD_RADIUS, ny)
    zs = np.linspace(-gripper.pad_length_z / 2 + STUD_RADIUS,
                     gripper.pad_length_z / 2 - STUD_RADIUS, nz)
    yy, zz = np.meshgrid(ys, zs, indexing="ij")
    x = width / 2 + STUD_RADIUS
    return np.vstack([np.column_stack([np.full(yy.size, s * x), yy.ravel(), zz.ravel()])
                      for s in (-1.0, 1.0)])


@pytest.fixture(scope="module")
def gripper_plant():
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.002)
    parser = Parser(plant)
    add_package(parser)
    (instance,) = parser.AddModels(url=GRIPPER_URI)
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("grasp_frame", instance))
    plant.Finalize()
    diagram = builder.Build()
    return diagram, plant, scene_graph, instance


def _collision_geometry(plant, scene_graph, instance, width):
    """{body name: [(shape, X_GS 4x4)]} with the fingers opened to ``width``."""
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, instance, [-width / 2, width / 2])
    inspector = scene_graph.model_inspector()
    out = {}
    for name in ("body", "left_finger", "right_finger"):
        body = plant.GetBodyByName(name, instance)
        X_GB = plant.EvalBodyPoseInWorld(context, body)  # G is welded to W
        out[name] = [(inspector.GetShape(g), (X_GB @ inspector.GetPoseInFrame(g)).GetAsMatrix4())
                     for g in plant.GetCollisionGeometriesForBody(body)]
    return out


@pytest.mark.parametrize("width", [0.0, 0.047, MAX_OPENING])
def test_collision_geometry_matches_gripper_py(gripper_plant, width):
    _, plant, scene_graph, instance = gripper_plant
    geometry = _collision_geometry(plant, scene_graph, instance, width)

    (palm_shape, X_palm), = geometry["body"]
    palm = DEFAULT_GRIPPER.palm_box()
    assert isinstance(palm_shape, Box)
    np.testing.assert_allclose(palm_shape.size(), 2 * palm.half_extents, atol=1e-9)
    np.testing.assert_allclose(X_palm[:3, 3], palm.center, atol=1e-9)
    np.testing.assert_allclose(X_palm[:3, :3], np.eye(3), atol=1e-9)

    expected_boxes = {b.name: b for b in DEFAULT_GRIPPER.finger_boxes(width)}
    stud_centres = []
    for name in ("left_finger", "right_finger"):
        boxes = [(s, X) for s, X in geometry[name] if isinstance(s, Box)]
        spheres = [(s, X) for s, X in geometry[name] if isinstance(s, Sphere)]
        assert len(boxes) == 1 and len(boxes) + len(spheres) == len(geometry[name])
        shape, X = boxes[0]
        np.testing.assert_allclose(shape.size(), 2 * expected_boxes[name].half_extents, atol=1e-9)
        np.testing.assert_allclose(X[:3, 3], expected_boxes[name].center, atol=1e-7)
        for s, X in spheres:
            assert s.radius() == pytest.approx(STUD_RADIUS)
            stud_centres.append(X[:3, 3])
    expected = stud_centers(width)
    got = np.array(stud_centres)
    assert got.shape == expected.shape
    order = lambda p: np.lexsort(np.round(p, 6).T)  # noqa: E731
    np.testing.assert_allclose(got[order(got)], expected[order(expected)], atol=1e-7)
    # The studs' inner points are the pad surfaces: ``width`` apart.
    inner = np.abs(got[:, 0]) - STUD_RADIUS
    np.testing.assert_allclose(inner, width / 2, atol=1e-7)


def test_joints_actuators_frame_and_friction(gripper_plant):
    _, plant, scene_graph, instance = gripper_plant
    left = plant.GetJointByName("left_finger_sliding_joint", instance)
    right = plant.GetJointByName("right_finger_sliding_joint", instance)
    half = MAX_OPENING / 2
    np.testing.assert_allclose([left.position_lower_limits()[0], left.position_upper_limits()[0]],
                               [-half, 0.0])
    np.testing.assert_allclose([right.position_lower_limits()[0],
                                right.position_upper_limits()[0]], [0.0, half])
    # State order [q0, q1] is what SchunkWsgPositionController expects.
    assert left.position_start() < right.position_start()
    actuators = [plant.get_joint_actuator(i) for i in plant.GetJointActuatorIndices(instance)]
    assert [a.joint().name() for a in actuators] == [left.name(), right.name()]
    assert all(a.effort_limit() == pytest.approx(80.0) for a in actuators)
    X_BG = plant.GetFrameByName("grasp_frame", instance).GetFixedPoseInBodyFrame()
    np.testing.assert_allclose(X_BG.GetAsMatrix4(), np.eye(4))
    inspector = scene_graph.model_inspector()
    for name, mu in (("left_finger", 1.0), ("right_finger", 1.0), ("body", 0.5)):
        for g in plant.GetCollisionGeometriesForBody(plant.GetBodyByName(name, instance)):
            friction = inspector.GetProximityProperties(g).GetProperty("material",
                                                                       "coulomb_friction")
            assert friction.static_friction() == pytest.approx(mu)
    # Fingers never collide with each other (the joint limits keep them apart).
    left_ids = plant.GetCollisionGeometriesForBody(plant.GetBodyByName("left_finger", instance))
    right_ids = plant.GetCollisionGeometriesForBody(plant.GetBodyByName("right_finger", instance))
    assert all(inspector.CollisionFiltered(a, b) for a in left_ids for b in right_ids)


# --- GripperModel.from_sdf -------------------------------------------------------------------

LENGTHS = [f.name for f in dataclasses.fields(GripperModel)
           if f.name not in ("model", "palm_body", "left_joint", "right_joint", "grasp_frame",
                             "pad_friction")]


def _assert_model(got: GripperModel, expected: GripperModel):
    for name in LENGTHS:
        np.testing.assert_allclose(getattr(got, name), getattr(expected, name), atol=1e-9,
                                   err_msg=name)
    for name in ("palm_body", "left_joint", "right_joint", "grasp_frame"):
        assert getattr(got, name) == getattr(expected, name), name


def test_from_sdf_of_our_gripper_is_the_default_gripper():
    by_path = GripperModel.from_sdf(OUR_SDF)
    _assert_model(by_path, DEFAULT_GRIPPER)
    # The same file, spelt as a path rather than as our package URL.
    assert Path(by_path.model).resolve() == resolve_uri(DEFAULT_GRIPPER.model).resolve()
    # The SDF sets the fingers' friction (1.0); the default model leaves it unknown.
    assert by_path.pad_friction == 1.0 and DEFAULT_GRIPPER.pad_friction is None
    assert GripperModel.from_sdf(GRIPPER_URI) == dataclasses.replace(DEFAULT_GRIPPER,
                                                                      pad_friction=1.0)


def test_from_sdf_reads_the_least_finger_friction_and_not_the_palms(tmp_path):
    text = OUR_SDF.read_text()
    # The left finger's box and first stud at 0.6 (what slides first); the palm's 0.5 is
    # not a pad's.
    worn = text.replace("<drake:mu_dynamic>1.0</drake:mu_dynamic>",
                        "<drake:mu_dynamic>0.6</drake:mu_dynamic>", 2)
    assert GripperModel.from_sdf(_write_sdf(tmp_path, worn)).pad_friction == 0.6
    assert "<drake:mu_dynamic>0.5</drake:mu_dynamic>" in text  # the palm's


def test_pad_friction_is_checked_and_assumed_when_unknown():
    from partgrasp_drake.world.gripper import ASSUMED_PAD_FRICTION

    assert DEFAULT_GRIPPER.assumed_pad_friction() == ASSUMED_PAD_FRICTION == 0.5
    assert GripperModel(pad_friction=0.8).assumed_pad_friction() == 0.8
    for bad in (0.0, -1.0, float("nan"), "high"):
        with pytest.raises(ValueError, match="hand.pad_friction: expected a positive number"):
            GripperModel(pad_friction=bad).validate("hand")


def _edit(text, *subs):
    for old, new in subs:
        assert old in text or re.search(old, text, re.S), old
        text = re.sub(old, new, text, flags=re.S)
    return text


def _write_sdf(tmp_path, text, name="g.sdf"):
    path = tmp_path / name
    path.write_text(text)
    return path


# An 80 mm stroke and 10 x 30 x 100 mm fingers (inner faces still 1.5 mm behind the studs).
NARROW = [(r"<lower>-0\.055</lower>", "<lower>-0.04</lower>"),
          (r"<upper>0\.055</upper>", "<upper>0.04</upper>"),
          (r"0\.014 0\.022 0\.08", "0.010 0.030 0.10"),
          (r"-0\.0085 0 -0\.022", "-0.0065 0 -0.03"),
          (r"0\.0085 0 -0\.022", "0.0065 0 -0.03")]
STUDS = r'<collision name="stud_\d+">.*?</collision>'


def test_from_sdf_reads_another_stroke_and_finger_size(tmp_path):
    path = _write_sdf(tmp_path, _edit(OUR_SDF.read_text(), *NARROW))
    got = GripperModel.from_sdf(path)
    expected = dataclasses.replace(DEFAULT_GRIPPER, stroke=0.08, finger_thickness_x=0.010,
                                   finger_depth_y=0.030, finger_base_z=-0.08, tip_z=0.02)
    _assert_model(got, expected)
    assert got.model == str(path)
    # The fingers at the new stroke sit where the SDF puts them.
    right = got.finger_boxes(0.08)[1]
    np.testing.assert_allclose(right.center, [0.04 + 0.0015 + 0.005, 0, -0.03], atol=1e-9)


def test_from_sdf_of_fingers_without_studs_has_no_inset(tmp_path):
    # Without studs the box's inner face is the pad: move it onto the pad plane.
    text = _edit(OUR_SDF.read_text(), *NARROW[:3], (STUDS, ""),
                 (r"-0\.0085 0 -0\.022", "-0.005 0 -0.03"), (r"0\.0085 0 -0\.022", "0.005 0 -0.03"))
    got = GripperModel.from_sdf(_write_sdf(tmp_path, text))
    assert got.pad_inset == pytest.approx(0.0, abs=1e-12)
    assert (got.pad_width_y, got.pad_length_z) == pytest.approx((0.030, 0.10), abs=1e-9)


def test_named_joints_and_palm_are_honoured_and_checked():
    g = GripperModel.from_sdf(OUR_SDF, palm_body="body", left_joint="left_finger_sliding_joint",
                              right_joint="right_finger_sliding_joint")
    _assert_model(g, DEFAULT_GRIPPER)
    with pytest.raises(ModelError, match="no joint named 'thumb'"):
        GripperModel.from_sdf(OUR_SDF, left_joint="thumb")
    with pytest.raises(ModelError, match="palm body 'hand'"):
        GripperModel.from_sdf(OUR_SDF, palm_body="hand")


@pytest.mark.parametrize("subs, frame, message", [
    ([], "nope", r"no frame named 'nope'"),
    ([(r'name="right_finger_sliding_joint" type="prismatic"',
       'name="right_finger_sliding_joint" type="revolute"')], "grasp_frame",
     r"expected two prismatic finger joints, found 1 \(left_finger_sliding_joint\)"),
    ([(r'<collision name="palm_collision">.*?</collision>', "")], "grasp_frame",
     r"no box collision geometry on palm body 'body'"),
    ([(r'<collision name="finger_collision">.*?</collision>', "")], "grasp_frame",
     r"no box collision geometry on finger body"),
    ([(r"<upper>0\.055</upper>", "<upper>0.05</upper>")], "grasp_frame",
     r"asymmetric fingers: .* opens to -0.055 m but .* to 0.05 m"),
    ([(r"(?<!-)0\.0085 0 -0\.022 0 0 0</pose>\s*<geometry><box><size>0\.014 0\.022 0\.08",
       "0.0085 0 -0.022 0 0 0</pose><geometry><box><size>0.014 0.022 0.09")], "grasp_frame",
     r"asymmetric fingers: left_finger and right_finger differ in base_z, tip_z"),
])
def test_bad_gripper_models_give_one_line_model_errors(tmp_path, subs, frame, message):
    path = _write_sdf(tmp_path, _edit(OUR_SDF.read_text(), *subs))
    with pytest.raises(ModelError, match=message) as info:
        GripperModel.from_sdf(path, frame)
    assert str(path) in str(info.value) and "\n" not in str(info.value)


def test_missing_and_unparsable_files(tmp_path):
    with pytest.raises(ModelError, match="missing.sdf: file not found"):
        GripperModel.from_sdf(tmp_path / "missing.sdf")
    with pytest.raises(ModelError, match="file not found"):
        GripperModel.from_sdf("package://partgrasp_drake/gripper/none.sdf")
    broken = _write_sdf(tmp_path, "<sdf version='1.9'><model name='x'><link name='a'>",
                        "broken.sdf")
    with pytest.raises(ModelError, match="broken.sdf: not a model Drake can load") as info:
        GripperModel.from_sdf(broken)
    assert "\n" not in str(info.value)
