"""A free-floating gripper: a PD-controlled 6-joint gantry that carries the palm.

There is no arm. Three prismatic joints (x, y, z of W) and three revolute
joints (yaw about z, pitch about y, roll about x, in that order along the
chain) put the gantry's last link at ``X_WG = [RollPitchYaw(roll, pitch, yaw),
p]``; the gripper palm (whose frame is G) is welded to it. The joints are
driven by the plant's own PD-controlled actuators (SAP only), so the gripper
follows a commanded pose stiffly but still yields to contact forces. The chain
is singular where pitch = ±90° (the closing direction x of G vertical): such
poses are reached and held, but roll and yaw are then one degree of freedom
and fast rotations there are poorly tracked; the sequencer only rotates high
above the workspace.
"""

# No ``from __future__ import annotations``: ``GantryConfig`` is loaded by
# ``pydrake.common.yaml.yaml_load_typed``, which needs its field types as real types.

from dataclasses import dataclass

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialVelocity
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import (ModelInstanceIndex, PdControllerGains, PrismaticJoint,
                                    RevoluteJoint, SpatialInertia)
from pydrake.systems.framework import BasicVector, LeafSystem

from ..world.schedule import rpy_dot_from_angular_velocity, rpy_near

#: Gantry joints in chain order; the desired state is [q of these, v of these].
GANTRY_JOINTS = ("gantry_x", "gantry_y", "gantry_z", "gantry_yaw", "gantry_pitch", "gantry_roll")
_AXES = {"gantry_x": (1, 0, 0), "gantry_y": (0, 1, 0), "gantry_z": (0, 0, 1),
         "gantry_yaw": (0, 0, 1), "gantry_pitch": (0, 1, 0), "gantry_roll": (1, 0, 0)}


@dataclass
class GantryConfig:
    """PD gains and effort limits of the gantry joints (SI units: N/m, N·s/m, N·m/rad, ...)."""

    kp_translation: float = 4000.0
    kd_translation: float = 150.0
    kp_rotation: float = 150.0
    kd_rotation: float = 3.0
    force_limit: float = 300.0
    torque_limit: float = 30.0
    #: Mass of each intermediate gantry link; it adds to what the PD loops move.
    link_mass: float = 0.05

    def validate(self, where: str = "gantry") -> None:
        for name in ("kp_translation", "kd_translation", "kp_rotation", "kd_rotation"):
            if not getattr(self, name) >= 0:
                raise ValueError(f"{where}.{name}: expected >= 0, got {getattr(self, name)}")
        for name in ("force_limit", "torque_limit", "link_mass"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{where}.{name}: expected > 0, got {getattr(self, name)}")


def add_gantry(plant: MultibodyPlant, config: GantryConfig,
               name: str = "gantry") -> tuple[ModelInstanceIndex, object]:
    """Adds the gantry to ``plant`` in its own model instance; returns (instance, last body).

    Weld the gripper's G frame to the last body's frame. Gravity is disabled
    for the gantry (the PD loops would otherwise carry a steady-state error).
    """
    instance = plant.AddModelInstance(name)
    parent = plant.world_frame()
    body = None
    for joint_name in GANTRY_JOINTS:
        body = plant.AddRigidBody(f"{joint_name}_link", instance,
                                  SpatialInertia.SolidSphereWithMass(config.link_mass, 0.02))
        axis = np.array(_AXES[joint_name], float)
        if joint_name in ("gantry_x", "gantry_y", "gantry_z"):
            joint = plant.AddJoint(PrismaticJoint(joint_name, parent, body.body_frame(), axis))
            gains, limit = (config.kp_translation, config.kd_translation), config.force_limit
        else:
            joint = plant.AddJoint(RevoluteJoint(joint_name, parent, body.body_frame(), axis))
            gains, limit = (config.kp_rotation, config.kd_rotation), config.torque_limit
        actuator = plant.AddJointActuator(f"{joint_name}_actuator", joint, limit)
        actuator.set_controller_gains(PdControllerGains(p=gains[0], d=gains[1]))
        parent = body.body_frame()
    plant.set_gravity_enabled(instance, False)
    return instance, body


def set_gantry_default_pose(plant: MultibodyPlant, q) -> None:
    """Sets the default positions of the gantry joints to ``q = [x, y, z, roll, pitch, yaw]``."""
    x, y, z, roll, pitch, yaw = (float(v) for v in q)
    values = {"gantry_x": x, "gantry_y": y, "gantry_z": z,
              "gantry_yaw": yaw, "gantry_pitch": pitch, "gantry_roll": roll}
    for joint_name, value in values.items():
        joint = plant.GetJointByName(joint_name)
        if isinstance(joint, PrismaticJoint):
            joint.set_default_translation(value)
        else:
            joint.set_default_angle(value)


def gantry_state_from_pose(X_WG: RigidTransform, V_WG, reference_rpy) -> np.ndarray:
    """Gantry state [q (6), v (6)] in GANTRY_JOINTS order for pose X_WG and spatial velocity V_WG.

    Angles are unwrapped to lie within π of ``reference_rpy`` (roll, pitch,
    yaw); at the gimbal lock roll and yaw are split to stay near it (see
    ``schedule.rpy_near``).
    """
    roll, pitch, yaw = rpy_near(X_WG.rotation().matrix(), reference_rpy)
    p = X_WG.translation()
    if V_WG is None:
        v_lin, rpy_dot = np.zeros(3), np.zeros(3)
    else:
        v_lin = V_WG.translational()
        rpy_dot = rpy_dot_from_angular_velocity((roll, pitch, yaw), V_WG.rotational())
    q = [p[0], p[1], p[2], yaw, pitch, roll]
    v = [v_lin[0], v_lin[1], v_lin[2], rpy_dot[2], rpy_dot[1], rpy_dot[0]]
    return np.array(q + v)


class GantryPoseController(LeafSystem):
    """Turns a commanded gripper pose (and velocity) into the gantry's desired joint state.

    Feed its output to ``plant.get_desired_state_input_port(gantry_instance)``;
    the plant's PD actuators do the rest. The measured gantry state is used to
    unwrap the angles, so a command near ±180° roll does not make the gantry
    spin a full turn.

    .. pydrake_system::

        name: GantryPoseController
        input_ports:
        - X_WG
        - V_WG (optional)
        - gantry_state
        output_ports:
        - desired_state

    ``X_WG`` is a RigidTransform, ``V_WG`` a SpatialVelocity (zero when not
    connected), ``gantry_state`` the 12-vector ``plant.get_state_output_port
    (gantry_instance)``; ``desired_state`` has the same layout.
    """

    def __init__(self):
        super().__init__()
        self._X = self.DeclareAbstractInputPort("X_WG", AbstractValue.Make(RigidTransform()))
        self._V = self.DeclareAbstractInputPort("V_WG", AbstractValue.Make(SpatialVelocity()))
        self._state = self.DeclareVectorInputPort("gantry_state", 12)
        self.DeclareVectorOutputPort("desired_state", 12, self._calc)

    def _calc(self, context, output: BasicVector):
        X_WG = self._X.Eval(context)
        V_WG = self._V.Eval(context) if self._V.HasValue(context) else None
        q_meas = self._state.Eval(context)[:6]
        reference_rpy = np.array([q_meas[5], q_meas[4], q_meas[3]])
        output.SetFromVector(gantry_state_from_pose(X_WG, V_WG, reference_rpy))
