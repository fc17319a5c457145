"""The typed description of our simulated world (``SceneConfig``) and the facts read from it.

A scene file is YAML with the fields of ``SceneConfig`` (all optional), loaded by
``load_scene_config`` with ``pydrake.common.yaml.yaml_load_typed``. The plant is a
Drake ``MultibodyPlantConfig`` and every camera a Drake ``CameraConfig``; our own
options sit beside them (``depth_noise`` per camera name, the table, the object).

``camera_poses`` and ``static_models`` give what a planner must agree on with the
built scene: where the cameras are and which static models (the table) stand where.

``SceneConfig.validate`` checks each field, then the whole (``scene_checks``): times
bounded, cameras above the table looking at the object, objects on the workspace. YAML
aliases are bounded before Drake's loader expands them (``_io.check_yaml``).
"""

# No ``from __future__ import annotations``: yaml_load_typed reads the field types.

import dataclasses
import math
import types
import typing
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from pydrake.common.yaml import yaml_dump_typed, yaml_load, yaml_load_typed
from pydrake.math import RigidTransform
from pydrake.multibody.plant import MultibodyPlantConfig
from pydrake.systems.sensors import CameraConfig

from .._config import name_list, printable, shown
from .._io import check_yaml
from ..errors import ConfigError
from ..world.models import TABLE_MODULUS, TABLE_URI
from ..world.schedule import SequencerConfig
from .arm_config import ROBOTS, ArmConfig  # noqa: F401 (ArmConfig: a field type)
from .gantry import GantryConfig
from .perception import (DepthNoiseConfig, PerceptionConfig, camera_pose, look_at_camera_config,
                         validate_camera_config)
from .scene_checks import check_geometry, check_times

_CONTACT_MODELS = ("point", "hydroelastic", "hydroelastic_with_fallback")
_APPROXIMATIONS = ("sap", "similar", "lagged")  # those that honour actuator PD gains


def default_plant_config() -> MultibodyPlantConfig:
    """Our plant: 2 ms steps (point contact with SAP lifts every PoC object; 10 ms lets
    grasps fail), point contact but where both geometries are hydroelastic (only the
    objects on the table: ``systems.table_contact``), SAP (TAMSI ignores the gantry's PD
    gains), output ports computed from the current state rather than sampled at each step
    (``use_sampled_output_ports=False``): the plant then steps with a discrete update
    instead of an unrestricted one, which spares about a tenth of a trial's time with the
    same outcomes (docs/performance.md)."""
    return MultibodyPlantConfig(time_step=0.002, contact_model="hydroelastic_with_fallback",
                                discrete_contact_approximation="sap",
                                penetration_allowance=0.001,
                                use_sampled_output_ports=False)


def validate_plant_config(config: MultibodyPlantConfig, where: str = "plant") -> None:
    """Raises ``ValueError`` naming the field for a plant our scene cannot run on."""
    if not 0 < config.time_step <= 0.02:
        raise ValueError(f"{where}.time_step: expected in (0, 0.02] s, got {config.time_step}")
    if config.contact_model not in _CONTACT_MODELS:
        raise ValueError(f"{where}.contact_model: expected one of {_CONTACT_MODELS}, "
                         f"got {shown(config.contact_model)}")
    if config.discrete_contact_approximation not in _APPROXIMATIONS:
        raise ValueError(f"{where}.discrete_contact_approximation: expected one of "
                         f"{_APPROXIMATIONS} (TAMSI ignores the gantry's PD gains), got "
                         f"{shown(config.discrete_contact_approximation)}")
    if not config.penetration_allowance > 0:
        raise ValueError(f"{where}.penetration_allowance: expected > 0 m")


def default_cameras() -> list[CameraConfig]:
    """Our default camera: 640x480, 45° vertical field of view, at (0.45, 0, 0.45) m
    looking at (0, 0, 0.05) m."""
    return [look_at_camera_config((0.45, 0.0, 0.45), (0.0, 0.0, 0.05), name="camera0")]


@dataclass
class TableConfig:
    """The static table: its model (top surface at z = 0 of the model frame, and static, like
    ``models/scene/table.sdf``), the world height of its top, and the modulus (Pa) of its
    compliant hydroelastic contact with the objects (``systems.table_contact``: objects rest
    on a patch instead of creeping on one point; None: point contact)."""

    model: str = TABLE_URI
    top_z: float = 0.0
    hydroelastic_modulus: float | None = TABLE_MODULUS

    def validate(self, where: str = "table") -> None:
        m = self.hydroelastic_modulus
        if m is not None and not (math.isfinite(m) and m > 0):
            raise ValueError(f"{where}.hydroelastic_modulus: expected a positive number (Pa) "
                             f"or null, got {m}")


@dataclass
class ObjectConfig:
    """The object and where it rests: (x, y) on the table, yaw about the vertical, in degrees,
    on top of its resting orientation ``rest_rpy_deg`` (roll, pitch, yaw of O in W), its
    lowest point ``drop_height`` above the table top (0: resting on it; more: dropped).
    ``friction``: the Coulomb friction (static = dynamic) of all its collision geometry, in
    place of the model's (None: keep the model's); Drake combines it with the pads' as
    ``2ab/(a+b)``."""

    model: str = "package://partgrasp_drake/objects/poc/cylinder_medium.sdf"
    x: float = 0.0
    y: float = 0.0
    yaw_deg: float = 0.0
    rest_rpy_deg: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    drop_height: float = 0.0
    friction: float | None = None

    def validate(self, where: str = "object") -> None:
        if self.friction is not None and not (math.isfinite(self.friction)
                                              and self.friction > 0):
            raise ValueError(f"{where}.friction: expected a positive number or null, "
                             f"got {self.friction}")
        if len(self.rest_rpy_deg) != 3:
            raise ValueError(f"{where}.rest_rpy_deg: expected 3 values, got "
                             f"{len(self.rest_rpy_deg)}")
        if not (math.isfinite(self.drop_height) and 0 <= self.drop_height <= 1.0):
            raise ValueError(f"{where}.drop_height: expected metres in [0, 1], "
                             f"got {self.drop_height}")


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

    plant: MultibodyPlantConfig = field(default_factory=default_plant_config)
    table: TableConfig = field(default_factory=TableConfig)
    object: ObjectConfig = field(default_factory=ObjectConfig)
    #: Further objects on the table (clutter), beside ``object``.
    objects: list[ObjectConfig] = field(default_factory=list)
    gantry: GantryConfig = field(default_factory=GantryConfig)
    #: What carries the gripper: ``gantry`` (a floating gripper, ``gantry``) or ``arm``
    #: (a 7-joint arm, ``arm``).
    robot: str = "gantry"
    arm: ArmConfig = field(default_factory=ArmConfig)
    wsg: WsgConfig = field(default_factory=WsgConfig)
    sequencer: SequencerConfig = field(default_factory=SequencerConfig)
    cameras: list[CameraConfig] = field(default_factory=default_cameras)
    #: Depth noise and dropout per camera name (cameras not named here are noise-free).
    depth_noise: dict[str, DepthNoiseConfig] = field(default_factory=dict)
    perception: PerceptionConfig = field(default_factory=PerceptionConfig)
    #: The gripper is out of view when the snapshot is taken; rendering it costs
    #: time at every step (see ``scene._hide_from_cameras``).
    gripper_visible_to_cameras: bool = False
    #: Friction coefficient (static = dynamic) of the gripper's finger geometry (pads and
    #: fingers); None keeps the gripper model's own (1.0 for ours).
    pad_friction: float | None = None
    #: Period (s) at which the trial monitor samples poses and contacts (100 Hz: a
    #: push on the approach shows as displacement even between samples).
    monitor_period: float = 0.01

    def validate(self, where: str = "scene") -> None:
        """Raises ``ValueError`` naming the field when a value is out of range."""
        validate_plant_config(self.plant, f"{where}.plant")
        self.table.validate(f"{where}.table")
        self.object.validate(f"{where}.object")
        for i, o in enumerate(self.objects):
            o.validate(f"{where}.objects[{i}]")
        self.gantry.validate(f"{where}.gantry")
        if self.robot not in ROBOTS:
            raise ValueError(f"{where}.robot: expected one of {list(ROBOTS)}, "
                             f"got {shown(self.robot)}")
        self.arm.validate(f"{where}.arm")
        self.wsg.validate(f"{where}.wsg")
        self.sequencer.validate(f"{where}.sequencer")
        self.perception.validate(f"{where}.perception")
        for i, cam in enumerate(self.cameras):
            validate_camera_config(cam, f"{where}.cameras[{i}]")
        names = [c.name for c in self.cameras]
        if len(set(names)) != len(names):
            raise ValueError(f"{where}.cameras: camera names must be unique, got {names}")
        for name, noise in self.depth_noise.items():
            if name not in names:
                raise ValueError(f"{where}.depth_noise.{printable(name)}: no camera of that name "
                                 f"(cameras: {names})")
            noise.validate(f"{where}.depth_noise.{printable(name)}")
        if self.pad_friction is not None and not (math.isfinite(self.pad_friction)
                                                  and self.pad_friction > 0):
            raise ValueError(f"{where}.pad_friction: expected a positive number, "
                             f"got {self.pad_friction}")
        if self.cameras and not self.perception.snapshot_time < self.sequencer.latch_time:
            raise ValueError(f"{where}: perception.snapshot_time "
                             f"({self.perception.snapshot_time} s) must come before "
                             f"sequencer.latch_time ({self.sequencer.latch_time} s)")
        if not 0 < self.monitor_period <= 0.05:
            raise ValueError(f"{where}.monitor_period: expected in (0, 0.05] s, "
                             f"got {self.monitor_period:g}")
        check_times(self, where)      # bounded in time and memory
        check_geometry(self, where)   # the cameras see the object on the table


# --- facts of a scene, for whoever must agree with the built diagram ---------------------------

def camera_poses(scene_config: SceneConfig) -> list[RigidTransform]:
    """``X_WC`` of each camera's depth frame, in ``scene_config.cameras`` order: the pose
    the built ``RgbdSensor`` renders from (``X_PB * X_BD``; cameras are fixed in W)."""
    return [camera_pose(c) for c in scene_config.cameras]


def table_pose(scene_config: SceneConfig) -> np.ndarray:
    """``X_WM`` (4x4) of the table model: its top surface at ``table.top_z``."""
    X = np.eye(4)
    X[2, 3] = scene_config.table.top_z
    return X


def static_models(scene_config: SceneConfig) -> list[tuple[str, np.ndarray]]:
    """The static scene as (model URL or path, 4x4 ``X_WM``) pairs: today, the table."""
    return [(scene_config.table.model, table_pose(scene_config))]


# --- loading -----------------------------------------------------------------------------------

def load_scene_config(path: str | Path) -> SceneConfig:
    """Reads a scene YAML file (the fields of ``SceneConfig``; all optional).

    Relative ``object.model`` and ``table.model`` paths are taken relative to the
    file's folder. Bad input raises a one-line ``ConfigError`` naming the file and
    the field.
    """
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"{path}: file not found")
    try:
        text = path.read_text()
    except UnicodeDecodeError as e:
        raise ConfigError(f"{path}: not a text file ({e.reason} at byte {e.start})") from None
    except OSError as e:
        raise ConfigError(f"{path}: cannot read the file: {e.strerror}") from None
    return scene_config_from_yaml(text, f"{path}: scene", path.parent)


def scene_config_from_yaml(text: str, where: str = "scene",
                           base_dir: Path | None = None) -> SceneConfig:
    """A ``SceneConfig`` from YAML text (see ``load_scene_config``)."""
    check_yaml(text, where, ConfigError)  # aliases bounded before Drake's loader expands them
    try:
        raw = yaml_load(data=text)
    except Exception as e:  # noqa: BLE001 - the YAML parser's errors have many types
        raise ConfigError(f"{where}: not valid YAML: {_first_line(e)}") from None
    if raw is None:
        config = SceneConfig()
    else:
        # Drake's loader does the loading; this walk only finds the field at fault first,
        # since Drake's messages do not say where in the document the problem is.
        _check(SceneConfig, raw, where)
        try:
            config = yaml_load_typed(schema=SceneConfig, data=text, defaults=SceneConfig())
        except Exception as e:  # noqa: BLE001 - wrap whatever Drake raises in one line
            raise ConfigError(f"{where}: {_first_line(e)}") from None
    if base_dir is not None:
        for part in (config.object, *config.objects, config.table):
            if not part.model.startswith("package://") and not Path(
                    part.model).expanduser().is_absolute():
                part.model = str(Path(base_dir) / part.model)
    try:
        config.validate(where)
    except ValueError as e:
        raise ConfigError(str(e)) from None
    return config


def dump_scene_config(config: SceneConfig) -> str:
    """The YAML text of a ``SceneConfig`` (``load_scene_config`` reads it back)."""
    return yaml_dump_typed(config)


def _first_line(e: BaseException) -> str:
    lines = [x.strip() for x in str(e).strip().splitlines() if x.strip()]
    line = lines[0] if lines else type(e).__name__
    return line if len(line) <= 200 else line[:197] + "..."


def _fields(schema) -> dict | None:
    if dataclasses.is_dataclass(schema):
        return typing.get_type_hints(schema)
    fields = getattr(schema, "__fields__", None)  # Drake's DefAttributesUsingSerialize
    return None if fields is None else {f.name: f.type for f in fields}


def _check(schema, value, where: str) -> None:
    """Raises ``ConfigError`` at the first field of raw YAML data ``value`` that cannot be
    loaded as ``schema`` (unknown field, wrong kind or type of value)."""
    origin, args = typing.get_origin(schema), typing.get_args(schema)
    if origin in (typing.Union, types.UnionType):
        options = [a for a in args if a is not type(None)]
        if value is None and len(options) < len(args):
            return
        if isinstance(value, dict) and "_tag" in value:
            tag = str(value["_tag"]).lstrip("!")
            chosen = [a for a in options if getattr(a, "__name__", "") == tag]
            if not chosen:
                options_named = [getattr(a, "__name__", str(a)) for a in options]
                raise ConfigError(f"{where}: unknown tag !{printable(tag)} (expected one of "
                                  f"{options_named})")
            return _check(chosen[0], {k: v for k, v in value.items() if k != "_tag"}, where)
        return _check(options[0], value, where)
    if origin is list:
        if not isinstance(value, list):
            raise ConfigError(f"{where}: expected a list, got {shown(value)}")
        for i, v in enumerate(value):
            _check(args[0], v, f"{where}[{i}]")
        return
    if origin is dict:
        if not isinstance(value, dict):
            raise ConfigError(f"{where}: expected a mapping, got {shown(value)}")
        for k, v in value.items():
            _check(args[1], v, f"{where}.{printable(k)}")
        return
    if schema is np.ndarray:
        if not (isinstance(value, list) and all(
                isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)):
            raise ConfigError(f"{where}: expected a list of numbers, got {shown(value)}")
        return
    if schema in (bool, int, float, str):
        _check_scalar(schema, value, where)
        return
    fields = _fields(schema)
    if fields is None:
        return  # a type Drake handles itself (e.g. Path); its errors are wrapped above
    if not isinstance(value, dict):
        raise ConfigError(f"{where}: expected a mapping of {schema.__name__} fields, "
                          f"got {type(value).__name__}")
    unknown = sorted(set(map(str, value)) - set(fields) - {"_tag"})
    if unknown:
        raise ConfigError(f"{where}: unknown field(s) {name_list(unknown)} "
                          f"(expected some of: {', '.join(fields)})")
    for name, v in value.items():
        if name == "_tag":
            continue
        _check(fields[name], v, f"{where}.{name}")
        if (isinstance(v, list) and not dataclasses.is_dataclass(schema)
                and all(isinstance(x, (int, float)) for x in v)):
            try:  # a bound C++ field knows its size (e.g. a translation has 3 values)
                setattr(schema(), name, np.array(v, float))
            except Exception:  # noqa: BLE001 - pybind11 raises TypeError or ValueError
                raise ConfigError(f"{where}.{name}: wrong number of values, "
                                  f"got {shown(v)}") from None


def _check_scalar(tp, value, where: str) -> None:
    ok = {bool: lambda v: isinstance(v, bool),
          int: lambda v: (isinstance(v, int) and not isinstance(v, bool))
          or (isinstance(v, float) and v.is_integer()),
          float: lambda v: (isinstance(v, (int, float)) and not isinstance(v, bool)
                            and _is_number(str(v)))
          or (isinstance(v, str) and _is_number(v)),  # YAML 1.1 reads 1e-3 as a string
          str: lambda v: isinstance(v, str)}[tp]
    if not ok(value):
        what = {bool: "true or false", int: "an integer", float: "a number", str: "a string"}
        if tp is float and isinstance(value, (int, float)) and not isinstance(value, bool):
            what[float] = "a finite number"
        raise ConfigError(f"{where}: expected {what[tp]}, got {shown(value)}")


def _is_number(text: str) -> bool:
    try:
        return math.isfinite(float(text))
    except ValueError:
        return False
