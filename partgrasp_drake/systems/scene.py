"""The whole simulated world as one Drake diagram, built from a typed ``SceneConfig``.

::

    camera(s) -> point cloud -> [snapshot] -> grasp source (planner) --X_WG, grasp_width-->
        GraspSequencer --X_WG_command, V_WG_command--> GantryPoseController --> plant (gantry PD)
                       --wsg_position--> SchunkWsgPositionController --> plant (fingers)

The plant holds the table (top surface at ``TABLE_TOP_Z``), one object (placed
so that the lowest point of its collision geometry touches the table top),
our gripper (``models/gripper/wsg50_style.sdf``) welded to a PD gantry
(``systems.gantry``). Without a grasp source the grasp comes from constant
sources (a scripted ``X_OG``). ``build_scene`` returns a ``Scene`` handle.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.geometry import Meshcat, MeshcatVisualizer, MeshcatVisualizerParams, Role
from pydrake.manipulation import SchunkWsgPositionController
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
from pydrake.systems.framework import BasicVector, Diagram, DiagramBuilder, LeafSystem
from pydrake.systems.primitives import ConstantValueSource, ConstantVectorSource

from .._config import from_mapping
from .._io import load_yaml
from ..errors import ConfigError, ModelError
from ..gripper import MAX_OPENING
from ..models import GRIPPER_URI, TABLE_URI, add_package, resolve_uri
from ..objects import ObjectModel, load_object
from ..schedule import SequencerConfig
from ..transforms import make_pose
from .gantry import GantryConfig, GantryPoseController, add_gantry, set_gantry_default_pose
from .monitor import TrialMonitor
from .perception import CameraConfig, CameraRig, PerceptionConfig, add_cameras
from .sequencer import GraspSequencer

#: World height of the table's top surface (models/scene/table.sdf).
TABLE_TOP_Z = 0.0
#: Centre of the workspace on the table, where objects are placed by default.
WORKSPACE_CENTER = (0.0, 0.0, TABLE_TOP_Z)

_CONTACT_MODELS = ("point", "hydroelastic", "hydroelastic_with_fallback")
_APPROXIMATIONS = ("sap", "similar", "lagged")  # those that honour actuator PD gains


@dataclass
class PlantConfig:
    """The MultibodyPlant's discretization and contact model."""

    #: 2 ms: point contact with SAP lifts every PoC object; 10 ms lets grasps fail.
    time_step: float = 0.002
    contact_model: str = "point"
    #: SAP (or its "similar"/"lagged" variants): TAMSI ignores the gantry's PD gains.
    discrete_contact_approximation: str = "sap"
    penetration_allowance: float = 0.001

    def validate(self, where: str = "plant") -> None:
        if not 0 < self.time_step <= 0.02:
            raise ValueError(f"{where}.time_step: expected in (0, 0.02] s, got {self.time_step}")
        if self.contact_model not in _CONTACT_MODELS:
            raise ValueError(f"{where}.contact_model: expected one of {_CONTACT_MODELS}, "
                             f"got {self.contact_model!r}")
        if self.discrete_contact_approximation not in _APPROXIMATIONS:
            raise ValueError(f"{where}.discrete_contact_approximation: expected one of "
                             f"{_APPROXIMATIONS}, got {self.discrete_contact_approximation!r}")
        if not self.penetration_allowance > 0:
            raise ValueError(f"{where}.penetration_allowance: expected > 0 m")


@dataclass
class ObjectConfig:
    """The object and where it rests: (x, y) on the table, yaw about the vertical, in degrees,
    on top of its resting orientation ``rest_rpy_deg`` (roll, pitch, yaw of O in W)."""

    model: str = "package://partgrasp_drake/objects/poc/cylinder_medium.sdf"
    x: float = 0.0
    y: float = 0.0
    yaw_deg: float = 0.0
    rest_rpy_deg: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass
class WsgConfig:
    """``SchunkWsgPositionController`` parameters (force limit in N, per finger pair)."""

    force_limit: float = 40.0
    time_step: float = 0.002
    kp_command: float = 200.0
    kd_command: float = 5.0
    kp_constraint: float = 2000.0
    kd_constraint: float = 5.0

    def validate(self, where: str = "wsg") -> None:
        if not self.force_limit > 0:
            raise ValueError(f"{where}.force_limit: expected > 0 N, got {self.force_limit}")
        if not self.time_step > 0:
            raise ValueError(f"{where}.time_step: expected > 0 s, got {self.time_step}")


@dataclass
class SceneConfig:
    """Everything ``build_scene`` needs. Load from YAML with ``load_scene_config``."""

    plant: PlantConfig = field(default_factory=PlantConfig)
    object: ObjectConfig = field(default_factory=ObjectConfig)
    gantry: GantryConfig = field(default_factory=GantryConfig)
    wsg: WsgConfig = field(default_factory=WsgConfig)
    sequencer: SequencerConfig = field(default_factory=SequencerConfig)
    cameras: list[CameraConfig] = field(default_factory=lambda: [CameraConfig()])
    perception: PerceptionConfig = field(default_factory=PerceptionConfig)
    #: The gripper is out of view when the snapshot is taken; rendering it costs
    #: time at every step (see ``_hide_from_cameras``).
    gripper_visible_to_cameras: bool = False
    #: Period (s) at which the trial monitor samples poses and contacts (100 Hz: a
    #: push on the approach shows as displacement even between samples).
    monitor_period: float = 0.01

    def validate(self, where: str = "scene") -> None:
        self.plant.validate(f"{where}.plant")
        self.gantry.validate(f"{where}.gantry")
        self.wsg.validate(f"{where}.wsg")
        self.sequencer.validate(f"{where}.sequencer")
        self.perception.validate(f"{where}.perception")
        for i, cam in enumerate(self.cameras):
            cam.validate(f"{where}.cameras[{i}]")
        names = [c.name for c in self.cameras]
        if len(set(names)) != len(names):
            raise ValueError(f"{where}.cameras: camera names must be unique, got {names}")
        if self.cameras and not self.perception.snapshot_time < self.sequencer.latch_time:
            raise ValueError(f"{where}: perception.snapshot_time "
                             f"({self.perception.snapshot_time} s) must come before "
                             f"sequencer.latch_time ({self.sequencer.latch_time} s)")
        if not 0 < self.monitor_period <= 0.05:
            raise ValueError(f"{where}.monitor_period: expected in (0, 0.05] s")


def scene_config_from_mapping(data, where: str = "scene",
                              base_dir: Path | None = None) -> SceneConfig:
    """A ``SceneConfig`` from a mapping; a relative ``object.model`` is taken from ``base_dir``."""
    config = from_mapping(SceneConfig, data, where)
    if base_dir is not None:
        model = config.object.model
        if not model.startswith("package://") and not Path(model).expanduser().is_absolute():
            config.object.model = str(Path(base_dir) / model)
    return config


def load_scene_config(path: str | Path) -> SceneConfig:
    """Reads a scene YAML file (the fields of ``SceneConfig``; all optional).

    A relative ``object.model`` is taken relative to the file's folder.
    """
    return scene_config_from_mapping(load_yaml(path, ConfigError), f"{path}: scene",
                                     Path(path).parent)


def object_rest_pose(object_model: ObjectModel, x: float, y: float, yaw_deg: float,
                     rest_rpy_deg=(0.0, 0.0, 0.0), table_top_z: float = TABLE_TOP_Z) -> np.ndarray:
    """``X_WO`` (4x4) with O over (x, y) and the lowest collision point on the table top."""
    R_rest = make_pose(rpy=np.radians(rest_rpy_deg))[:3, :3]
    R_WO = make_pose(rpy=(0.0, 0.0, math.radians(yaw_deg)))[:3, :3] @ R_rest
    z = table_top_z - object_model.lowest_point_z(R_WO)
    return make_pose((x, y, z), R=R_WO)


def _rigid_transform(X: np.ndarray) -> RigidTransform:
    X = np.asarray(X, float)
    return RigidTransform(RotationMatrix(X[:3, :3]), X[:3, 3])


class GraspOkFromStatus(LeafSystem):
    """Turns a planner's abstract ``status`` output into ``grasp_ok`` (1.0 when planned).

    .. pydrake_system::

        name: GraspOkFromStatus
        input_ports:
        - status
        output_ports:
        - grasp_ok

    A status counts as planned when it is truthy for ``is_planned`` (default:
    the value itself, or its ``code``/``name``/``status`` attribute, equals
    ``"planned"``, or it is a true bool or a number >= 0.5).
    """

    def __init__(self, status_model: AbstractValue, is_planned=None):
        super().__init__()
        self._is_planned = is_planned or status_is_planned
        self._in = self.DeclareAbstractInputPort("status", status_model)
        self.DeclareVectorOutputPort("grasp_ok", 1, self._calc)

    def _calc(self, context, output: BasicVector):
        output.SetAtIndex(0, 1.0 if self._is_planned(self._in.Eval(context)) else 0.0)


def status_is_planned(status) -> bool:
    """Whether a planner status means "a grasp was planned" (see ``GraspOkFromStatus``)."""
    for attr in ("code", "name", "status"):
        if hasattr(status, attr) and not isinstance(status, (str, bytes)):
            status = getattr(status, attr)
            break
    if isinstance(status, str):
        return status.lower() == "planned"
    if isinstance(status, (bool, int, float, np.floating, np.integer)):
        return float(status) >= 0.5
    return False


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
    gantry: object
    object: object
    table: object
    sequencer: GraspSequencer
    gantry_controller: GantryPoseController
    wsg_controller: SchunkWsgPositionController
    monitor: TrialMonitor
    cameras: CameraRig | None = None
    grasp_source: LeafSystem | None = None
    visualizer: MeshcatVisualizer | None = None
    meshcat: Meshcat | None = None

    @property
    def object_body(self):
        return self.plant.get_body(self.plant.GetBodyIndices(self.object)[0])

    def object_pose(self, root_context) -> np.ndarray:
        pc = self.plant.GetMyContextFromRoot(root_context)
        return self.plant.EvalBodyPoseInWorld(pc, self.object_body).GetAsMatrix4()

    def gripper_pose(self, root_context) -> np.ndarray:
        """X_WG of the gripper frame G (the SDF's grasp_frame)."""
        pc = self.plant.GetMyContextFromRoot(root_context)
        frame = self.plant.GetFrameByName("grasp_frame", self.gripper)
        return frame.CalcPoseInWorld(pc).GetAsMatrix4()

    def point_cloud(self, root_context):
        """The live fused camera cloud in W (a Drake PointCloud)."""
        if self.cameras is None:
            raise ConfigError("scene: no cameras configured")
        return self.cameras.point_cloud_port().Eval(
            self.cameras.processor.GetMyContextFromRoot(root_context))


def _add_object(parser: Parser, plant, config: ObjectConfig):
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
    return instances[0], object_model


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
                grasp_source: LeafSystem | None = None, meshcat: Meshcat | None = None) -> Scene:
    """Builds the diagram of one grasp trial.

    The grasp is either scripted, ``X_OG`` (4x4: G in the object frame O) with
    pre-grasp opening ``grasp_width`` (default: fully open), or planned by
    ``grasp_source``: a LeafSystem with an input port ``point_cloud`` (a
    PointCloud in W; it gets the camera snapshot) and output ports ``X_WG``
    and ``grasp_width``, plus optionally ``grasp_ok`` (size 1) or ``status``
    (abstract, see ``GraspOkFromStatus``). With neither, the sequencer aborts
    and the gripper stays home (useful for looking through the cameras).
    ``meshcat`` adds a MeshcatVisualizer.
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
    pc = config.plant
    plant, scene_graph = AddMultibodyPlant(
        MultibodyPlantConfig(time_step=pc.time_step, contact_model=pc.contact_model,
                             discrete_contact_approximation=pc.discrete_contact_approximation,
                             penetration_allowance=pc.penetration_allowance), builder)
    parser = Parser(plant)
    add_package(parser)
    parser.SetAutoRenaming(True)
    (table,) = parser.AddModels(url=TABLE_URI)
    (gripper,) = parser.AddModels(url=GRIPPER_URI)
    obj, object_model = _add_object(parser, plant, config.object)

    if config.cameras and not config.gripper_visible_to_cameras:
        _hide_from_cameras(plant, scene_graph, gripper)

    gantry, gantry_end = add_gantry(plant, config.gantry)
    plant.WeldFrames(gantry_end.body_frame(), plant.GetFrameByName("grasp_frame", gripper))
    plant.set_gravity_enabled(gripper, False)
    set_gantry_default_pose(plant, config.sequencer.home_q())
    half_open = min(config.sequencer.open_width, MAX_OPENING) / 2
    plant.GetJointByName("left_finger_sliding_joint", gripper).set_default_translation(-half_open)
    plant.GetJointByName("right_finger_sliding_joint", gripper).set_default_translation(half_open)

    oc = config.object
    X_WO = object_rest_pose(object_model, oc.x, oc.y, oc.yaw_deg, oc.rest_rpy_deg)
    base = plant.get_body(plant.GetBodyIndices(obj)[0])
    plant.SetDefaultFloatingBaseBodyPose(base, _rigid_transform(X_WO))
    plant.Finalize()
    if not base.is_floating_base_body():
        raise ModelError(f"{oc.model}: the object's first link must be free (not welded)")

    sequencer = builder.AddNamedSystem("grasp_sequencer", GraspSequencer(config.sequencer))
    gantry_controller = builder.AddNamedSystem("gantry_controller", GantryPoseController())
    builder.Connect(sequencer.GetOutputPort("X_WG_command"), gantry_controller.GetInputPort("X_WG"))
    builder.Connect(sequencer.GetOutputPort("V_WG_command"), gantry_controller.GetInputPort("V_WG"))
    builder.Connect(plant.get_state_output_port(gantry), gantry_controller.GetInputPort("gantry_state"))
    builder.Connect(gantry_controller.get_output_port(), plant.get_desired_state_input_port(gantry))

    w = config.wsg
    wsg = builder.AddNamedSystem("wsg_controller", SchunkWsgPositionController(
        time_step=w.time_step, kp_command=w.kp_command, kd_command=w.kd_command,
        kp_constraint=w.kp_constraint, kd_constraint=w.kd_constraint,
        default_force_limit=w.force_limit))
    builder.Connect(sequencer.GetOutputPort("wsg_position"), wsg.GetInputPort("desired_position"))
    builder.Connect(plant.get_state_output_port(gripper), wsg.GetInputPort("state"))
    builder.Connect(wsg.GetOutputPort("generalized_force"), plant.get_actuation_input_port(gripper))

    rig = add_cameras(builder, scene_graph, config.cameras, config.perception) \
        if config.cameras else None

    X_WG = None
    if grasp_source is not None:
        _connect_grasp_source(builder, grasp_source, rig, sequencer)
    else:
        if X_OG is not None:
            X_OG = np.asarray(X_OG, float)
            if X_OG.shape != (4, 4):
                raise ConfigError(f"build_scene: X_OG must be a 4x4 pose, got shape {X_OG.shape}")
            X_WG = X_WO @ X_OG
            grasp_width = MAX_OPENING if grasp_width is None else float(grasp_width)
            ok = 1.0
        else:
            ok = 0.0  # nothing to grasp: the sequencer aborts and stays home
        X_src = builder.AddNamedSystem("scripted_X_WG", ConstantValueSource(
            AbstractValue.Make(_rigid_transform(X_WG if X_WG is not None else np.eye(4)))))
        w_src = builder.AddNamedSystem("scripted_grasp_width", ConstantVectorSource(
            [grasp_width if grasp_width is not None else 0.0]))
        ok_src = builder.AddNamedSystem("scripted_grasp_ok", ConstantVectorSource([ok]))
        builder.Connect(X_src.get_output_port(), sequencer.GetInputPort("X_WG"))
        builder.Connect(w_src.get_output_port(), sequencer.GetInputPort("grasp_width"))
        builder.Connect(ok_src.get_output_port(), sequencer.GetInputPort("grasp_ok"))

    monitor = builder.AddNamedSystem("trial_monitor", TrialMonitor(
        plant, gripper_instance=gripper, object_instance=obj, table_instance=table,
        period=config.monitor_period))
    builder.Connect(plant.get_body_poses_output_port(), monitor.GetInputPort("body_poses"))
    builder.Connect(plant.get_contact_results_output_port(), monitor.GetInputPort("contact_results"))
    builder.Connect(plant.get_state_output_port(gripper), monitor.GetInputPort("gripper_state"))
    builder.Connect(sequencer.GetOutputPort("phase"), monitor.GetInputPort("phase"))

    visualizer = None
    if meshcat is not None:
        visualizer = MeshcatVisualizer.AddToBuilder(
            builder, scene_graph, meshcat, MeshcatVisualizerParams(role=Role.kIllustration))

    diagram = builder.Build()
    diagram.set_name("partgrasp_scene")
    return Scene(diagram=diagram, plant=plant, scene_graph=scene_graph, config=config,
                 object_model=object_model, X_WO=X_WO, X_WG=X_WG, grasp_width=grasp_width,
                 gripper=gripper, gantry=gantry, object=obj, table=table, sequencer=sequencer,
                 gantry_controller=gantry_controller, wsg_controller=wsg, monitor=monitor,
                 cameras=rig, grasp_source=grasp_source, visualizer=visualizer, meshcat=meshcat)


def _connect_grasp_source(builder, source: LeafSystem, rig: CameraRig, sequencer) -> None:
    for name, is_input in (("point_cloud", True), ("X_WG", False), ("grasp_width", False)):
        has = source.HasInputPort(name) if is_input else source.HasOutputPort(name)
        if not has:
            kind = "input" if is_input else "output"
            raise ConfigError(f"grasp source {source.get_name() or type(source).__name__}: "
                              f"has no {kind} port '{name}'")
    builder.AddSystem(source)
    builder.Connect(rig.snapshot_port(), source.GetInputPort("point_cloud"))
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
