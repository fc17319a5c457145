"""The whole simulated world as one Drake diagram, built from a ``SceneConfig``.

::

    camera(s) -> point cloud -> [snapshot] -> grasp source (planner) --X_WG, grasp_width-->
        GraspSequencer --gantry_desired_state--> plant (gantry PD)
                       --wsg_position--> SchunkWsgPositionController --> plant (fingers)

The plant holds the table (``SceneConfig.table``: its top at ``table.top_z``,
placed as ``scene_config.static_models`` says), one object (placed so that the
lowest point of its collision geometry touches the table top), our gripper
(``models/gripper/wsg50_style.sdf``) welded to a PD gantry (``systems.gantry``) or, with
``robot: arm``, to the flange of our 7-joint arm (``systems.arm``), whose joints follow
the ``ArmGraspSequencer``'s IK trajectories (``arm_desired_state``) with the plant's PD
actuators.
Without a grasp source the grasp comes from a ``ScriptedGrasp`` (``grasp_sources``: a
scripted ``X_OG``, held as context parameters). A ``TrialMonitor`` samples the trial into
a ``VectorLogSink`` (the log is in the context: ``Scene.samples``). ``build_scene``
returns a ``Scene`` handle; the configuration types live in ``scene_config``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from pydrake.math import RigidTransform
from pydrake.geometry import (Meshcat, MeshcatVisualizer, MeshcatVisualizerParams,
                              ProximityProperties, Role, RoleAssign)
from pydrake.manipulation import SchunkWsgPositionController
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlant, CoulombFriction
from pydrake.systems.framework import Diagram, DiagramBuilder, LeafSystem
from pydrake.systems.primitives import VectorLogSink

from ..errors import ConfigError, ModelError
from ..world.gripper import DEFAULT_GRIPPER
from ..world.models import GRIPPER_URI, add_package, add_static_model, resolve_uri
from ..world.objects import ObjectModel, load_object
from ..world.transforms import make_pose
from .arm import ARM_X_FG_XYZ, add_arm, arm_base_pose, arm_kinematics_for
from .arm_monitor import add_arm_monitor
from .arm_sequencer import ArmGraspSequencer
from .gantry import add_gantry, set_gantry_default_pose
from .clutter_monitor import add_clutter_monitor
from .grasp_sources import GraspOkFromStatus, ScriptedGrasp, rigid_transform
from .monitor import Sample, TrialMonitor, add_trial_monitor, samples_from_log
from .perception import CameraRig, add_cameras
from .scene_config import (ObjectConfig, SceneConfig, TableConfig, WsgConfig,  # noqa: F401
                           camera_poses, load_scene_config, static_models)
from .sequencer import GraspSequencer
from .table_contact import add_table_contact


def object_rest_pose(object_model: ObjectModel, x: float, y: float, yaw_deg: float,
                     rest_rpy_deg=(0.0, 0.0, 0.0), table_top_z: float = 0.0) -> np.ndarray:
    """``X_WO`` (4x4) with O over (x, y) and the lowest collision point on the table top."""
    R_rest = make_pose(rpy=np.radians(rest_rpy_deg))[:3, :3]
    R_WO = make_pose(rpy=(0.0, 0.0, math.radians(yaw_deg)))[:3, :3] @ R_rest
    z = table_top_z - object_model.lowest_point_z(R_WO)
    return make_pose((x, y, z), R=R_WO)


def object_config_pose(object_model: ObjectModel, oc: ObjectConfig,
                       table_top_z: float = 0.0) -> np.ndarray:
    """``X_WO`` of an ``ObjectConfig``: at rest (``object_rest_pose``), raised by its
    ``drop_height``."""
    X = object_rest_pose(object_model, oc.x, oc.y, oc.yaw_deg, oc.rest_rpy_deg, table_top_z)
    X[2, 3] += oc.drop_height
    return X


@dataclass
class Scene:
    """Handle to a built scene: the diagram, the plant, named subsystems and model instances."""

    diagram: Diagram
    plant: object
    scene_graph: object
    config: SceneConfig
    object_model: ObjectModel
    X_WO: np.ndarray                  #: initial object pose (4x4)
    X_WG: np.ndarray | None           #: the scripted grasp in W (None with a grasp source)
    grasp_width: float | None
    gripper: object                   #: model instance indices
    gantry: object                    #: None with ``robot: arm``
    object: object
    table: list                       #: the static models' instances
    sequencer: GraspSequencer
    wsg_controller: SchunkWsgPositionController
    monitor: TrialMonitor
    monitor_log: VectorLogSink
    cameras: CameraRig | None = None
    grasp_source: LeafSystem | None = None
    visualizer: MeshcatVisualizer | None = None
    meshcat: Meshcat | None = None
    scripted: ScriptedGrasp | None = None  #: the scripted grasp's source (no grasp source)
    #: Every object's model instance and model: ``object`` first, then ``config.objects``.
    objects: list | None = None
    object_models: list | None = None
    #: With further objects (clutter): a ``ClutterMonitor`` and its log.
    clutter_monitor: LeafSystem | None = None
    clutter_log: VectorLogSink | None = None
    #: With ``robot: arm``: the arm's model instance (``gantry`` is then None) and the log
    #: of its contacts with the objects and the table (``arm_monitor``).
    arm: object = None
    arm_log: VectorLogSink | None = None

    @property
    def object_body(self):
        return self.plant.get_body(self.plant.GetBodyIndices(self.object)[0])

    def object_pose(self, root_context) -> np.ndarray:
        pc = self.plant.GetMyContextFromRoot(root_context)
        return self.plant.EvalBodyPoseInWorld(pc, self.object_body).GetAsMatrix4()

    def samples(self, root_context) -> list[Sample]:
        """The trial monitor's samples so far, from the log in ``root_context``."""
        return samples_from_log(self.monitor_log.FindLog(root_context))

    def point_cloud(self, root_context):
        """The live fused camera cloud in W (a Drake PointCloud)."""
        if self.cameras is None:
            raise ConfigError("scene: no cameras configured")
        return self.cameras.point_cloud_port().Eval(
            self.cameras.processor.GetMyContextFromRoot(root_context))


def _add_object(parser: Parser, plant, scene_graph, config: ObjectConfig):
    try:
        file = resolve_uri(config.model)
    except FileNotFoundError as e:
        raise ModelError(str(e)) from None
    if not file.is_file():
        raise ModelError(f"{config.model}: object model file not found")
    object_model = load_object(file)
    try:
        instances = parser.AddModels(str(file))
    except (RuntimeError, ValueError, SystemExit) as e:  # Drake may raise SystemExit
        raise ModelError(f"{config.model}: Drake could not parse the model: {e}") from None
    if len(instances) != 1:
        raise ModelError(f"{config.model}: expected one model, found {len(instances)}")
    if config.friction is not None:
        set_friction(plant, scene_graph, instances[0], config.friction)
    return instances[0], object_model


def set_finger_friction(plant, scene_graph, instance, mu: float,
                        palm_body: str = DEFAULT_GRIPPER.palm_body) -> None:
    """Sets the Coulomb friction (static = dynamic = ``mu``) of every collision geometry of
    the gripper's bodies but the palm: the fingers and their pads. Before ``Finalize``."""
    set_friction(plant, scene_graph, instance, mu, skip_bodies=(palm_body,))


def set_friction(plant, scene_graph, instance, mu: float, skip_bodies=()) -> None:
    """Sets the Coulomb friction (static = dynamic = ``mu``) of every collision geometry of
    ``instance``'s bodies but those named in ``skip_bodies``. Before ``Finalize``."""
    inspector = scene_graph.model_inspector()
    source_id = plant.get_source_id()
    for index in plant.GetBodyIndices(instance):
        body = plant.get_body(index)
        if body.name() in skip_bodies:
            continue
        for gid in plant.GetCollisionGeometriesForBody(body):
            props = ProximityProperties(inspector.GetProximityProperties(gid))
            props.UpdateProperty("material", "coulomb_friction", CoulombFriction(mu, mu))
            scene_graph.AssignRole(source_id, gid, props, RoleAssign.kReplace)


def _hide_from_cameras(plant, scene_graph, instance) -> None:
    """Removes the perception role from a model instance's geometry.

    The render engine updates the pose of every perception geometry at every
    step, rendered or not; the gripper's 30 visuals cost ~25 % of a trial.
    """
    source_id = plant.get_source_id()
    for index in plant.GetBodyIndices(instance):
        for geometry_id in scene_graph.model_inspector().GetGeometries(
                plant.GetBodyFrameIdOrThrow(index), Role.kPerception):
            scene_graph.RemoveRole(source_id, geometry_id, Role.kPerception)


def build_scene(config: SceneConfig | None = None, *, X_OG=None, grasp_width: float | None = None,
                grasp_source: LeafSystem | None = None, meshcat: Meshcat | None = None,
                give_camera_poses: bool = True) -> Scene:
    """Builds the diagram of one grasp trial.

    The grasp is either scripted, ``X_OG`` (4x4: G in the object frame O) with
    pre-grasp opening ``grasp_width`` (default: fully open), or planned by
    ``grasp_source``: a LeafSystem with an input port ``point_cloud`` (a
    PointCloud in W; it gets the camera snapshot) and output ports ``X_WG``
    and ``grasp_width``, plus optionally ``grasp_ok`` (size 1) or ``status``
    (abstract, see ``GraspOkFromStatus``). A source with a ``camera_poses``
    input gets the cameras' poses (``list[RigidTransform]``) unless
    ``give_camera_poses`` is False (a blind planner). With neither a grasp nor a
    source, the sequencer aborts and the gripper stays home (useful for looking
    through the cameras). ``meshcat`` adds a MeshcatVisualizer.
    """
    config = config or SceneConfig()
    try:
        config.validate()
    except ValueError as e:
        raise ConfigError(str(e)) from None
    if X_OG is not None and grasp_source is not None:
        raise ConfigError("build_scene: give a scripted grasp X_OG or a grasp_source, not both")
    if grasp_source is not None and not config.cameras:
        raise ConfigError("build_scene: a grasp_source needs at least one camera")

    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlant(config.plant, builder)
    parser = Parser(plant)
    add_package(parser)
    parser.SetAutoRenaming(True)
    table = [i for k, (url, X_WM) in enumerate(static_models(config))
             for i in add_static_model(parser, url, X_WM, "table" if k == 0 else f"static_{k}")]
    (gripper,) = parser.AddModels(url=GRIPPER_URI)
    obj, object_model = _add_object(parser, plant, scene_graph, config.object)
    extra = [_add_object(parser, plant, scene_graph, oc) for oc in config.objects]

    if config.cameras and not config.gripper_visible_to_cameras:
        _hide_from_cameras(plant, scene_graph, gripper)
    if config.pad_friction is not None:
        set_finger_friction(plant, scene_graph, gripper, config.pad_friction)

    arm = gantry = None
    if config.robot == "arm":
        arm, flange = add_arm(plant, parser, config.arm, arm_base_pose(config))
        plant.WeldFrames(flange, plant.GetFrameByName("grasp_frame", gripper),
                         RigidTransform(list(ARM_X_FG_XYZ)))
        if config.cameras and not config.gripper_visible_to_cameras:
            _hide_from_cameras(plant, scene_graph, arm)
    else:
        gantry, gantry_end = add_gantry(plant, config.gantry)
        plant.WeldFrames(gantry_end.body_frame(), plant.GetFrameByName("grasp_frame", gripper))
        set_gantry_default_pose(plant, config.sequencer.home_q())
    plant.set_gravity_enabled(gripper, False)
    half_open = DEFAULT_GRIPPER.clip_width(config.sequencer.open_width) / 2
    plant.GetJointByName("left_finger_sliding_joint", gripper).set_default_translation(-half_open)
    plant.GetJointByName("right_finger_sliding_joint", gripper).set_default_translation(half_open)

    oc = config.object
    X_WO = object_config_pose(object_model, oc, config.table.top_z)
    objects = [obj] + [i for i, _ in extra]
    add_table_contact(plant, scene_graph, table[:1], objects, config.table.hydroelastic_modulus)
    bases = []
    for inst, model, c in zip(objects, [object_model] + [m for _, m in extra],
                              [oc, *config.objects]):
        base = plant.get_body(plant.GetBodyIndices(inst)[0])
        plant.SetDefaultFloatingBaseBodyPose(base, rigid_transform(
            object_config_pose(model, c, config.table.top_z)))
        bases.append((base, c.model))
    plant.Finalize()
    for base, model in bases:
        if not base.is_floating_base_body():
            raise ModelError(f"{model}: the object's first link must be free (not welded)")

    # The sequencer's commands are read once per plant step: precomputed on those times.
    if arm is not None:
        # The motion solved to the arm's own (tight) tolerances: see ``ArmConfig``.
        sequencer = builder.AddNamedSystem("grasp_sequencer", ArmGraspSequencer(
            arm_kinematics_for(config, exact=True), config.sequencer,
            move_time=config.arm.move_time,
            waypoint_spacing=config.arm.waypoint_spacing, step=config.plant.time_step))
        builder.Connect(sequencer.GetOutputPort("arm_desired_state"),
                        plant.get_desired_state_input_port(arm))
    else:
        sequencer = builder.AddNamedSystem("grasp_sequencer", GraspSequencer(
            config.sequencer, step=config.plant.time_step))
        # The sequencer's joint trajectory drives the gantry directly (GantryPoseController
        # would turn its pose command back into the same joint state, at a cost every step).
        builder.Connect(sequencer.GetOutputPort("gantry_desired_state"),
                        plant.get_desired_state_input_port(gantry))

    w = config.wsg
    wsg = builder.AddNamedSystem("wsg_controller", SchunkWsgPositionController(
        time_step=w.time_step, kp_command=w.kp_command, kd_command=w.kd_command,
        kp_constraint=w.kp_constraint, kd_constraint=w.kd_constraint,
        default_force_limit=w.force_limit))
    builder.Connect(sequencer.GetOutputPort("wsg_position"), wsg.GetInputPort("desired_position"))
    builder.Connect(plant.get_state_output_port(gripper), wsg.GetInputPort("state"))
    builder.Connect(wsg.GetOutputPort("generalized_force"), plant.get_actuation_input_port(gripper))

    try:
        rig = add_cameras(builder, plant, scene_graph, config.cameras, config.perception,
                          config.depth_noise) if config.cameras else None
    except ValueError as e:
        raise ConfigError(f"scene.{e}") from None

    X_WG, scripted = None, None
    if grasp_source is not None:
        _connect_grasp_source(builder, grasp_source, rig, sequencer, give_camera_poses)
    else:
        if X_OG is not None:
            X_OG = np.asarray(X_OG, float)
            if X_OG.shape != (4, 4):
                raise ConfigError(f"build_scene: X_OG must be a 4x4 pose, got shape {X_OG.shape}")
            X_WG = X_WO @ X_OG
            grasp_width = DEFAULT_GRIPPER.stroke if grasp_width is None else float(grasp_width)
            ok = 1.0
        else:
            ok = 0.0  # nothing to grasp: the sequencer aborts and stays home
        scripted = builder.AddNamedSystem("scripted_grasp", ScriptedGrasp(
            X_WG if X_WG is not None else np.eye(4),
            grasp_width if grasp_width is not None else 0.0, ok))
        for name in ("X_WG", "grasp_width", "grasp_ok"):
            builder.Connect(scripted.GetOutputPort(name), sequencer.GetInputPort(name))
    if rig is not None and sequencer.HasInputPort("point_cloud"):
        # The arm's first move keeps the hand clear of what the planner saw.
        builder.Connect(rig.snapshot_port(), sequencer.GetInputPort("point_cloud"))

    monitor, monitor_log = add_trial_monitor(
        builder, plant, gripper_instance=gripper, object_instance=obj, table_instance=table,
        period=config.monitor_period)
    builder.Connect(sequencer.GetOutputPort("phase"), monitor.GetInputPort("phase"))
    arm_log = None
    if arm is not None:
        _, arm_log = add_arm_monitor(builder, plant, arm_instance=arm, object_instances=objects,
                                     table_instances=table, period=config.monitor_period)
    clutter_monitor = clutter_log = None
    if config.objects:
        clutter_monitor, clutter_log = add_clutter_monitor(
            builder, plant, gripper_instance=gripper, object_instances=objects,
            table_instances=table, period=config.monitor_period)
        builder.Connect(sequencer.GetOutputPort("phase"), clutter_monitor.GetInputPort("phase"))

    visualizer = None
    if meshcat is not None:
        visualizer = MeshcatVisualizer.AddToBuilder(
            builder, scene_graph, meshcat, MeshcatVisualizerParams(role=Role.kIllustration))

    diagram = builder.Build()
    diagram.set_name("partgrasp_scene")
    return Scene(diagram=diagram, plant=plant, scene_graph=scene_graph, config=config,
                 object_model=object_model, X_WO=X_WO, X_WG=X_WG, grasp_width=grasp_width,
                 gripper=gripper, gantry=gantry, object=obj, table=table, sequencer=sequencer,
                 wsg_controller=wsg, monitor=monitor,
                 monitor_log=monitor_log,
                 cameras=rig, grasp_source=grasp_source, visualizer=visualizer, meshcat=meshcat,
                 scripted=scripted, objects=objects,
                 object_models=[object_model] + [m for _, m in extra],
                 clutter_monitor=clutter_monitor, clutter_log=clutter_log, arm=arm,
                 arm_log=arm_log)


def _connect_grasp_source(builder, source: LeafSystem, rig: CameraRig, sequencer,
                          give_camera_poses: bool = True) -> None:
    for name, is_input in (("point_cloud", True), ("X_WG", False), ("grasp_width", False)):
        has = source.HasInputPort(name) if is_input else source.HasOutputPort(name)
        if not has:
            kind = "input" if is_input else "output"
            raise ConfigError(f"grasp source {source.get_name() or type(source).__name__}: "
                              f"has no {kind} port '{name}'")
    builder.AddSystem(source)
    builder.Connect(rig.snapshot_port(), source.GetInputPort("point_cloud"))
    if give_camera_poses and source.HasInputPort("camera_poses"):
        builder.Connect(rig.camera_poses_port(), source.GetInputPort("camera_poses"))
    builder.Connect(source.GetOutputPort("X_WG"), sequencer.GetInputPort("X_WG"))
    builder.Connect(source.GetOutputPort("grasp_width"), sequencer.GetInputPort("grasp_width"))
    if source.HasOutputPort("grasp_ok"):
        builder.Connect(source.GetOutputPort("grasp_ok"), sequencer.GetInputPort("grasp_ok"))
    elif source.HasOutputPort("status"):
        status = source.GetOutputPort("status")
        adapter = builder.AddNamedSystem("grasp_ok_from_status",
                                         GraspOkFromStatus(status.Allocate()))
        builder.Connect(status, adapter.get_input_port())
        builder.Connect(adapter.get_output_port(), sequencer.GetInputPort("grasp_ok"))
