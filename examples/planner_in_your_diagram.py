#!/usr/bin/env python3
"""PartGraspPlanner in your own Drake diagram.

A diagram unlike partgrasp_drake's own scene: a table whose top is 0.75 m
high, a canister built from Drake shapes right here (in no training file),
two depth cameras whose clouds are fused with ``pydrake.perception.Concatenate``,
and the planner reading the fused cloud and the cameras' poses (from the
sensors' ``body_pose_in_world`` ports). Nothing from partgrasp_drake is used
but the planner system, its camera-pose collector and a dictionary file; the
planner is told only the table's height.

    partgrasp learn examples/poc/demos.yaml -o dict.npz
    python examples/planner_in_your_diagram.py dict.npz

Prints the planner's status and its best grasp X_WG (the gripper frame G in
the world: origin between the finger pads, x closing, z approach).
"""

from __future__ import annotations

import argparse
import sys

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.geometry import (Box, ClippingRange, Cylinder, DepthRange, DepthRenderCamera,
                              MakeRenderEngineVtk, RenderCameraCore, RenderEngineVtkParams)
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph, CoulombFriction
from pydrake.multibody.tree import SpatialInertia, UnitInertia
from pydrake.perception import BaseField, Concatenate, DepthImageToPointCloud, PointCloud
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.systems.sensors import CameraInfo, PixelType, RgbdSensor

from partgrasp_drake import PartGraspPlanner
from partgrasp_drake.systems.planner import CameraPoseList, PlannerConfig

TABLE_TOP = 0.75
CAMERAS = [((0.55, 0.25, 1.20), (0.0, 0.0, TABLE_TOP + 0.07)),
           ((-0.30, 0.50, 1.15), (0.0, 0.0, TABLE_TOP + 0.07))]


def look_at(eye, target) -> RigidTransform:
    """Pose of a camera at ``eye`` looking at ``target`` (camera z forward, y down)."""
    eye, target = np.asarray(eye, float), np.asarray(target, float)
    z = target - eye
    z /= np.linalg.norm(z)
    x = np.cross(z, [0.0, 0.0, 1.0])
    x /= np.linalg.norm(x)
    return RigidTransform(RotationMatrix(np.column_stack([x, np.cross(z, x), z])), eye)


class FuseClouds(LeafSystem):
    """Concatenates N point clouds (all in the world frame) into one."""

    def __init__(self, n: int):
        super().__init__()
        self._ins = [self.DeclareAbstractInputPort(f"cloud{i}", AbstractValue.Make(PointCloud(0)))
                     for i in range(n)]
        self.DeclareAbstractOutputPort("point_cloud", lambda: AbstractValue.Make(PointCloud(0)),
                                       self._calc)

    def _calc(self, context, output):
        output.set_value(Concatenate([p.Eval(context) for p in self._ins]))


def build(dictionary_path):
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.001)
    scene_graph.AddRenderer("vtk", MakeRenderEngineVtk(RenderEngineVtkParams()))
    friction = CoulombFriction(0.8, 0.8)

    # The table: a slab on the world body.
    X_table = RigidTransform([0, 0, TABLE_TOP - 0.02])
    plant.RegisterCollisionGeometry(plant.world_body(), X_table, Box(1.2, 0.8, 0.04), "table",
                                    friction)
    plant.RegisterVisualGeometry(plant.world_body(), X_table, Box(1.2, 0.8, 0.04), "table",
                                 [0.6, 0.5, 0.4, 1])

    # A canister: a 14 cm body of radius 3.4 cm with a slightly wider 2 cm lid.
    inertia = SpatialInertia(0.3, np.zeros(3), UnitInertia.SolidCylinder(0.035, 0.16, [0, 0, 1]))
    canister = plant.AddRigidBody("canister", inertia)
    for name, r, h, z in (("body", 0.034, 0.14, 0.07), ("lid", 0.037, 0.02, 0.15)):
        X = RigidTransform([0, 0, z])
        plant.RegisterCollisionGeometry(canister, X, Cylinder(r, h), name, friction)
        plant.RegisterVisualGeometry(canister, X, Cylinder(r, h), name, [0.2, 0.5, 0.8, 1])
    plant.Finalize()
    plant.SetDefaultFloatingBaseBodyPose(canister, RigidTransform([0.03, -0.02, TABLE_TOP]))

    # Two depth cameras, each cloud in the world frame, fused.
    info = CameraInfo(640, 480, np.radians(45))
    core = RenderCameraCore("vtk", info, ClippingRange(0.05, 3.0), RigidTransform())
    fuse = builder.AddSystem(FuseClouds(len(CAMERAS)))
    poses = builder.AddSystem(CameraPoseList(len(CAMERAS)))
    for i, (eye, target) in enumerate(CAMERAS):
        sensor = builder.AddSystem(RgbdSensor(
            scene_graph.world_frame_id(), look_at(eye, target),
            DepthRenderCamera(core, DepthRange(0.1, 2.5)), show_window=False))
        builder.Connect(scene_graph.get_query_output_port(), sensor.query_object_input_port())
        to_cloud = builder.AddSystem(DepthImageToPointCloud(info, PixelType.kDepth32F,
                                                            fields=BaseField.kXYZs))
        builder.Connect(sensor.depth_image_32F_output_port(),
                        to_cloud.depth_image_input_port())
        builder.Connect(sensor.body_pose_in_world_output_port(),
                        to_cloud.camera_pose_input_port())
        builder.Connect(to_cloud.point_cloud_output_port(), fuse.get_input_port(i))
        builder.Connect(sensor.body_pose_in_world_output_port(), poses.get_input_port(i))

    # The planner: the table's height is all it needs to be told; the cameras' poses come
    # through its camera_poses port.
    planner = builder.AddSystem(PartGraspPlanner(dictionary_path, PlannerConfig(table_z=TABLE_TOP)))
    builder.Connect(fuse.GetOutputPort("point_cloud"), planner.GetInputPort("point_cloud"))
    builder.Connect(poses.get_output_port(), planner.GetInputPort("camera_poses"))
    return builder.Build(), planner


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("dictionary", help="a part dictionary (.npz) from `partgrasp learn`")
    ap.add_argument("--check", action="store_true",
                    help="exit non-zero unless a grasp around the canister is planned")
    args = ap.parse_args(argv)
    diagram, planner = build(args.dictionary)
    context = diagram.CreateDefaultContext()
    pctx = planner.GetMyContextFromRoot(context)
    status = planner.GetOutputPort("status").Eval(pctx)
    X_WG = planner.GetOutputPort("X_WG").Eval(pctx)
    width = planner.GetOutputPort("grasp_width").Eval(pctx)[0]
    candidates = planner.GetOutputPort("grasp_candidates").Eval(pctx)
    print(f"status: {status.code} ({status.message}), {status.n_points} object points, "
          f"cameras from {status.view_source}, {status.planning_ms:.0f} ms; "
          f"rejected: {status.rejections}")
    if candidates:
        p = X_WG.translation()
        best = candidates[0]
        fit = "no fit cost" if best.score is None else f"fit cost {best.score:.3f}"
        print(f"best grasp: {best.method}, prototype {best.prototype}, {fit}, "
              f"opening {width * 1000:.0f} mm")
        print(f"  G at {np.round(p, 3)} m, approach z_G = "
              f"{np.round(X_WG.rotation().matrix()[:, 2], 2)}")
    if args.check:
        ok = (status.code == "planned"
              and np.linalg.norm(X_WG.translation()[:2] - [0.03, -0.02]) < 0.03
              and TABLE_TOP < X_WG.translation()[2] < TABLE_TOP + 0.17)
        return 0 if ok else 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
