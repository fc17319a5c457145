"""Our arm (``models/arm/iiwa14_style.sdf``, the kinematics of a KUKA LBR iiwa 14) in a
scene: adding it to a plant with its PD actuators, and the facts a planner must agree on
with it (``reachability_for``: the ``ReachabilityConfig`` of the scene's arm).

The gripper is welded to the arm's ``flange`` with G ``ARM_X_FG`` out along the flange's
z: the palm's back face (122 mm behind G, ``models/gripper/wsg50_style.sdf``) on the
flange, x of G along x of the flange.
"""

from __future__ import annotations

import numpy as np

from ..reach.config import ReachabilityConfig
from ..world.transforms import make_pose, rpy_from_rotation
from .arm_config import ArmConfig
from .scene_config import SceneConfig, table_pose

#: The arm's joints in chain order; its state is [q of these, v of these].
ARM_JOINTS = tuple(f"iiwa_joint_{k}" for k in range(1, 8))
#: The end-effector frame of our arm, and G in it.
ARM_EE_FRAME = "flange"
ARM_X_FG_XYZ = (0.0, 0.0, 0.122)


def arm_base_pose(scene_config: SceneConfig) -> np.ndarray:
    """``X_WB`` (4x4) of the arm's base: ``arm.base_xyz``/``base_rpy_deg`` in the table's
    frame (its top surface)."""
    a = scene_config.arm
    return table_pose(scene_config) @ make_pose(a.base_xyz, rpy=np.radians(a.base_rpy_deg))


def add_arm(plant, parser, config: ArmConfig, X_WB, name: str = "arm"):
    """Adds the arm with its base welded at ``X_WB`` (4x4), its actuators' PD gains set
    from ``config`` and gravity off for its links (exact gravity compensation); returns
    (model instance, the flange frame). Before ``Finalize``; SAP honours the gains."""
    from pydrake.math import RigidTransform
    from pydrake.multibody.tree import JointActuatorIndex, PdControllerGains

    from ..errors import ModelError

    try:
        (instance,) = parser.AddModels(url=config.model) if "://" in config.model \
            else parser.AddModels(config.model)
    except (RuntimeError, ValueError, SystemExit) as e:  # Drake may raise SystemExit
        raise ModelError(f"scene.arm.model: {config.model}: Drake could not parse it: "
                         f"{e}") from None
    plant.RenameModelInstance(instance, name)
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("iiwa_link_0", instance),
                     RigidTransform(np.asarray(X_WB, float)))
    actuators = {}
    for i in range(plant.num_actuators()):
        a = plant.get_joint_actuator(JointActuatorIndex(i))
        actuators[a.joint().index()] = a
    for k, joint_name in enumerate(ARM_JOINTS):
        joint = plant.GetJointByName(joint_name, instance)
        joint.set_default_angle(np.radians(config.home_q_deg[k]))
        if joint.index() not in actuators:
            raise ModelError(f"scene.arm.model: {config.model}: {joint_name} has no actuator")
        actuators[joint.index()].set_controller_gains(
            PdControllerGains(p=config.kp[k], d=config.kd[k]))
    plant.set_gravity_enabled(instance, False)
    return instance, plant.GetFrameByName(ARM_EE_FRAME, instance)


def reachability_for(scene_config: SceneConfig) -> ReachabilityConfig:
    """The ``ReachabilityConfig`` of the scene's arm: our model, its base and home, the
    straight moves at its sequencer's waypoint spacing."""
    X = arm_base_pose(scene_config)
    return ReachabilityConfig(
        model=scene_config.arm.model, base_frame="iiwa_link_0",
        base_xyz=tuple(float(v) for v in X[:3, 3]),
        base_rpy_deg=tuple(float(v) for v in np.degrees(rpy_from_rotation(X[:3, :3]))),
        end_effector_frame=ARM_EE_FRAME, X_EG_xyz=ARM_X_FG_XYZ,
        home_q_deg=tuple(float(v) for v in scene_config.arm.home_q_deg),
        line_spacing=float(scene_config.arm.waypoint_spacing))


def arm_kinematics_for(scene_config: SceneConfig, reachability: ReachabilityConfig | None = None,
                       exact: bool = False):
    """An ``ArmKinematics`` of the scene's arm among its static models (``reachability``:
    its settings; default ``reachability_for(scene_config)``). ``exact``: its solutions
    tightened to ``scene_config.arm``'s tolerances (the motion the arm executes)."""
    from ..reach.ik import ArmKinematics
    from .scene_config import static_models

    arm = scene_config.arm
    return ArmKinematics(reachability or reachability_for(scene_config),
                         static_models=static_models(scene_config),
                         table_z=scene_config.table.top_z,
                         exact=(arm.position_tolerance, arm.orientation_tolerance_deg)
                         if exact else None)
