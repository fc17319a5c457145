#!/usr/bin/env python3
"""The planner in a diagram with a 7-joint arm: camera on a stand, loop closed, headless.

    camera on a stand -> DepthImageToPointCloud -> PartGraspPlanner (reachability on)
        --X_WG, grasp_width, status--> ArmGraspSequencer --arm_desired_state--> arm (PD)
    the camera's cloud --point_cloud--^                  --wsg_position--> WSG controller

The diagram is built here, piece by piece: a table, an object resting on it, our
iiwa-14-style arm (``models/arm/``) bolted beside the table with our WSG-style gripper on
its flange, and one depth camera on a post at the far side. The planner is told the
table, the camera and the robot as a user would describe their own
(``ReachabilityConfig``: the model URL, where its base is, its end-effector frame and G in
it); it keeps only the grasps the arm reaches without collision, and the sequencer
drives the arm's joints through IK keyframes (pre-grasp, grasp, lift). The arm and the
gripper are hidden from the camera (the snapshot is of the object).

    python examples/planner_with_an_arm.py \
        [--object package://partgrasp_drake/objects/novel/kettle.sdf]

Prints the plan's status, the stages' times and whether the object was lifted.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np
from pydrake.geometry import (Box, ClippingRange, DepthRange, DepthRenderCamera,
                              MakeRenderEngineVtk, RenderCameraCore, RenderEngineVtkParams,
                              Role)
from pydrake.manipulation import SchunkWsgPositionController
from pydrake.math import RigidTransform
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import (AddMultibodyPlant, CoulombFriction,
                                     MultibodyPlantConfig)
from pydrake.perception import BaseField, DepthImageToPointCloud
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.sensors import CameraInfo, PixelType, RgbdSensor

from partgrasp_drake import PartGraspPlanner
from partgrasp_drake.plan.config import StaticModel
from partgrasp_drake.reach import ReachabilityConfig
from partgrasp_drake.reach.ik import ArmKinematics
from partgrasp_drake.systems.arm import add_arm
from partgrasp_drake.systems.arm_sequencer import ArmGraspSequencer
from partgrasp_drake.systems.grasp_sources import GraspOkFromStatus
from partgrasp_drake.systems.perception import camera_pose_look_at
from partgrasp_drake.systems.planner import CameraPoseList, PlannerConfig
from partgrasp_drake.systems.scene import object_rest_pose
from partgrasp_drake.systems.scene_config import ArmConfig
from partgrasp_drake.world.models import (ARM_URI, GRIPPER_URI, TABLE_URI, add_package,
                                          add_static_model)
from partgrasp_drake.world.objects import load_object
from partgrasp_drake.world.schedule import SequencerConfig
from partgrasp_drake.world.transforms import make_pose

#: The arm's base beside the table's -y edge, facing +y; the camera post at the +x side.
X_WB = make_pose((0.0, -0.62, 0.0), rpy=np.radians([0, 0, 90]))
HOME_DEG = (0.0, -5.0, 0.0, -95.0, 0.0, 90.0, 0.0)
CAMERA_EYE, CAMERA_AIM = (0.62, 0.0, 0.50), (0.0, 0.0, 0.05)


def hide_from_camera(plant, scene_graph, instance) -> None:
    """Removes the perception role of a model instance's geometry: the camera sees through
    it (the arm and gripper are out of the way when the snapshot is taken)."""
    inspector = scene_graph.model_inspector()
    for body in plant.GetBodyIndices(instance):
        for gid in inspector.GetGeometries(plant.GetBodyFrameIdOrThrow(body),
                                           Role.kPerception):
            scene_graph.RemoveRole(plant.get_source_id(), gid, Role.kPerception)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--object", default="package://partgrasp_drake/objects/novel/thermos.sdf")
    args = ap.parse_args()

    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlant(MultibodyPlantConfig(
        time_step=0.002, discrete_contact_approximation="sap"), builder)  # SAP: PD gains
    scene_graph.AddRenderer("vtk", MakeRenderEngineVtk(RenderEngineVtkParams()))
    parser = Parser(plant)
    add_package(parser)
    add_static_model(parser, TABLE_URI, np.eye(4), "table")  # 1 m square, top at z = 0
    # The camera's post: a 4 cm square column from the floor (0.75 m below) to the camera.
    post = RigidTransform([CAMERA_EYE[0] + 0.03, 0.0, (CAMERA_EYE[2] - 0.80) / 2])
    shape = Box(0.04, 0.04, CAMERA_EYE[2] + 0.75)
    plant.RegisterVisualGeometry(plant.world_body(), post, shape, "camera_post",
                                 [0.3, 0.3, 0.3, 1.0])
    plant.RegisterCollisionGeometry(plant.world_body(), post, shape, "camera_post",
                                    CoulombFriction(0.5, 0.5))
    arm_config = ArmConfig(home_q_deg=list(HOME_DEG))
    arm, flange = add_arm(plant, parser, arm_config, X_WB)
    (gripper,) = parser.AddModels(url=GRIPPER_URI)
    X_FG = RigidTransform([0.0, 0.0, 0.122])  # G 122 mm out of the flange (the palm's depth)
    plant.WeldFrames(flange, plant.GetFrameByName("grasp_frame", gripper), X_FG)
    plant.set_gravity_enabled(gripper, False)  # compensated, as the arm's own links
    for joint, q in (("left_finger_sliding_joint", -0.055), ("right_finger_sliding_joint", 0.055)):
        plant.GetJointByName(joint, gripper).set_default_translation(q)
    (obj,) = parser.AddModels(url=args.object)
    model = load_object(args.object)
    body = plant.get_body(plant.GetBodyIndices(obj)[0])
    X_WO = object_rest_pose(model, 0.0, 0.02, 30.0)
    plant.SetDefaultFloatingBaseBodyPose(body, RigidTransform(X_WO))
    for instance in (arm, gripper):
        hide_from_camera(plant, scene_graph, instance)
    plant.Finalize()

    # The camera on its post, and its cloud in W.
    X_WC = camera_pose_look_at(CAMERA_EYE, CAMERA_AIM)
    info = CameraInfo(640, 480, np.radians(45))
    core = RenderCameraCore("vtk", info, ClippingRange(0.05, 3.0), RigidTransform())
    camera = builder.AddSystem(RgbdSensor(scene_graph.world_frame_id(), X_WC,
                                          DepthRenderCamera(core, DepthRange(0.1, 2.0)),
                                          show_window=False))
    builder.Connect(scene_graph.get_query_output_port(), camera.query_object_input_port())
    to_cloud = builder.AddSystem(DepthImageToPointCloud(info, PixelType.kDepth32F,
                                                        fields=BaseField.kXYZs))
    builder.Connect(camera.depth_image_32F_output_port(), to_cloud.depth_image_input_port())
    builder.Connect(camera.body_pose_in_world_output_port(), to_cloud.camera_pose_input_port())

    # The robot, as the planner is told it (any arm: a model URL, base, end effector, X_EG).
    robot = ReachabilityConfig(model=ARM_URI, base_frame="iiwa_link_0",
                               base_xyz=(0.0, -0.62, 0.0), base_rpy_deg=(0.0, 0.0, 90.0),
                               end_effector_frame="flange", X_EG_xyz=(0.0, 0.0, 0.122),
                               home_q_deg=HOME_DEG)
    motion = SequencerConfig()
    config = PlannerConfig.default(table_z=0.0, motion=motion,
                                   static_models=[StaticModel(TABLE_URI)], reachability=robot)
    planner = builder.AddSystem(PartGraspPlanner(None, config))
    poses = builder.AddSystem(CameraPoseList(1))
    builder.Connect(to_cloud.point_cloud_output_port(), planner.GetInputPort("point_cloud"))
    builder.Connect(camera.body_pose_in_world_output_port(), poses.get_input_port(0))
    builder.Connect(poses.get_output_port(), planner.GetInputPort("camera_poses"))

    # The sequencer plans the arm's joint trajectories by IK when it latches the grasp.
    # The executed motion puts G within 0.1 mm and 0.05 degrees of the grasp (``exact``).
    kinematics = ArmKinematics(robot, static_models=[(TABLE_URI, np.eye(4))], table_z=0.0,
                               exact=(1e-4, 0.05))
    sequencer = builder.AddSystem(ArmGraspSequencer(kinematics, motion, move_time=2.0,
                                                    step=0.002))
    builder.Connect(planner.GetOutputPort("X_WG"), sequencer.GetInputPort("X_WG"))
    builder.Connect(planner.GetOutputPort("grasp_width"), sequencer.GetInputPort("grasp_width"))
    ok = builder.AddSystem(GraspOkFromStatus(planner.GetOutputPort("status").Allocate()))
    builder.Connect(planner.GetOutputPort("status"), ok.get_input_port())
    builder.Connect(ok.get_output_port(), sequencer.GetInputPort("grasp_ok"))
    # Its first move keeps the open hand clear of what the camera sees (optional input).
    builder.Connect(to_cloud.point_cloud_output_port(), sequencer.GetInputPort("point_cloud"))
    builder.Connect(sequencer.GetOutputPort("arm_desired_state"),
                    plant.get_desired_state_input_port(arm))
    wsg = builder.AddSystem(SchunkWsgPositionController(time_step=0.002,
                                                        default_force_limit=40.0))
    builder.Connect(sequencer.GetOutputPort("wsg_position"), wsg.GetInputPort("desired_position"))
    builder.Connect(plant.get_state_output_port(gripper), wsg.GetInputPort("state"))
    builder.Connect(wsg.GetOutputPort("generalized_force"),
                    plant.get_actuation_input_port(gripper))
    diagram = builder.Build()

    simulator = Simulator(diagram)
    simulator.AdvanceTo(sequencer.config.end_time())
    context = simulator.get_context()
    status = planner.GetOutputPort("status").Eval(planner.GetMyContextFromRoot(context))
    print(status.code, status.message, f"{status.planning_ms:.0f} ms;",
          "rejections:", status.rejections)
    print("stages:", ", ".join(f"{r.name} {r.ms:.0f} ms" for r in status.stages))
    z = plant.EvalBodyPoseInWorld(plant.GetMyContextFromRoot(context), body).translation()[2]
    lift = z - X_WO[2, 3]
    print(f"object raised {lift * 100:.1f} cm: {'lifted' if lift > 0.10 else 'not lifted'}")
    return 0 if lift > 0.10 else 1


if __name__ == "__main__":
    sys.exit(main())
