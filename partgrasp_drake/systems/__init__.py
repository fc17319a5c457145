"""Drake systems of partgrasp_drake's simulated world, and the builder of its diagram.

- ``scene.build_scene(SceneConfig, ...)`` -> ``Scene``: the whole world as one diagram
  (table, object, gripper on a PD gantry, WSG controller, sequencer, cameras, monitor).
- ``GraspSequencer``: executes one grasp (``X_WG``, ``grasp_width``) through its phases.
- ``ArmGraspSequencer``, ``add_arm``, ``ArmConfig``: the same with ``robot: arm``, our
  7-joint arm's joints following IK trajectories (``arm``, ``arm_motion``).
- ``GantryPoseController``: commanded gripper pose -> the gantry's desired joint state.
- ``PointCloudProcessor``, ``DepthNoise``, ``add_cameras``: depth cameras -> a cloud in W.
- ``TrialMonitor``: samples poses and contacts for judging a trial.
- ``PartGraspPlanner`` (``planner``): point cloud -> ranked, collision-free grasps.
"""

from .arm import add_arm, arm_kinematics_for, reachability_for
from .arm_sequencer import ArmGraspSequencer
from .gantry import GantryConfig, GantryPoseController, add_gantry
from .monitor import Sample, TrialMonitor
from .perception import (DepthNoise, DepthNoiseConfig, PerceptionConfig, PointCloudProcessor,
                         add_cameras, camera_pose_look_at, look_at_camera_config)
from .scene import GraspOkFromStatus, Scene, build_scene, object_rest_pose
from .scene_config import (ArmConfig, ObjectConfig, SceneConfig, TableConfig, WsgConfig,
                           camera_poses, load_scene_config, static_models)
from .planner import PartGraspPlanner, PlannerConfig, PlannerStatus
from .sequencer import GraspSequencer

__all__ = ["GantryConfig", "GantryPoseController", "add_gantry", "Sample", "TrialMonitor",
           "DepthNoise", "DepthNoiseConfig", "PerceptionConfig", "PointCloudProcessor",
           "add_cameras", "camera_pose_look_at", "look_at_camera_config", "GraspOkFromStatus",
           "ObjectConfig", "Scene", "SceneConfig", "TableConfig", "WsgConfig", "build_scene",
           "camera_poses", "load_scene_config", "object_rest_pose", "static_models",
           "GraspSequencer", "PartGraspPlanner", "PlannerConfig", "PlannerStatus",
           "ArmConfig", "ArmGraspSequencer", "add_arm", "arm_kinematics_for",
           "reachability_for"]
