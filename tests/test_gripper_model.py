"""The gripper SDF (models/gripper/wsg50_style.sdf) is the gripper of gripper.py."""

import numpy as np
import pytest
from pydrake.geometry import Box, Sphere
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.systems.framework import DiagramBuilder

from partgrasp_drake import gripper
from partgrasp_drake.models import GRIPPER_URI, add_package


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


@pytest.mark.parametrize("width", [0.0, 0.047, gripper.MAX_OPENING])
def test_collision_geometry_matches_gripper_py(gripper_plant, width):
    _, plant, scene_graph, instance = gripper_plant
    geometry = _collision_geometry(plant, scene_graph, instance, width)

    (palm_shape, X_palm), = geometry["body"]
    palm = gripper.palm_box()
    assert isinstance(palm_shape, Box)
    np.testing.assert_allclose(palm_shape.size(), 2 * palm.half_extents, atol=1e-9)
    np.testing.assert_allclose(X_palm[:3, 3], palm.center, atol=1e-9)
    np.testing.assert_allclose(X_palm[:3, :3], np.eye(3), atol=1e-9)

    expected_boxes = {b.name: b for b in gripper.finger_boxes(width)}
    stud_centres = []
    for name in ("left_finger", "right_finger"):
        boxes = [(s, X) for s, X in geometry[name] if isinstance(s, Box)]
        spheres = [(s, X) for s, X in geometry[name] if isinstance(s, Sphere)]
        assert len(boxes) == 1 and len(boxes) + len(spheres) == len(geometry[name])
        shape, X = boxes[0]
        np.testing.assert_allclose(shape.size(), 2 * expected_boxes[name].half_extents, atol=1e-9)
        np.testing.assert_allclose(X[:3, 3], expected_boxes[name].center, atol=1e-7)
        for s, X in spheres:
            assert s.radius() == pytest.approx(gripper.STUD_RADIUS)
            stud_centres.append(X[:3, 3])
    expected = gripper.stud_centers(width)
    got = np.array(stud_centres)
    assert got.shape == expected.shape
    order = lambda p: np.lexsort(np.round(p, 6).T)  # noqa: E731
    np.testing.assert_allclose(got[order(got)], expected[order(expected)], atol=1e-7)
    # The studs' inner points are the pad surfaces: ``width`` apart.
    inner = np.abs(got[:, 0]) - gripper.STUD_RADIUS
    np.testing.assert_allclose(inner, width / 2, atol=1e-7)


def test_joints_actuators_frame_and_friction(gripper_plant):
    _, plant, scene_graph, instance = gripper_plant
    left = plant.GetJointByName("left_finger_sliding_joint", instance)
    right = plant.GetJointByName("right_finger_sliding_joint", instance)
    half = gripper.MAX_OPENING / 2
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
