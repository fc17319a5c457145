"""Depth cameras and the point cloud they see, in the world frame W.

Each camera is a Drake ``CameraConfig`` added with ``ApplyCameraConfig`` (an
``RgbdSensor`` rendered by ``RenderEngineVtk``, headless, and no LCM publisher),
optionally followed by ``DepthNoise`` (``depth_noise``: our ``DepthNoiseConfig``, per
camera name), then ``DepthImageToPointCloud`` (points in the camera's depth frame D).
``PointCloudProcessor`` removes the invalid points
(non-finite, or at non-positive depth: ``DepthImageToPointCloud`` passes
negative depths through as points behind the camera), moves the rest to W,
crops them to a workspace box and fuses all cameras into one cloud.

Only the depth image is rendered unless something asks for the colour image
(``RgbdSensor`` renders lazily, per output): colour would dominate the render
cost. Camera frame convention (Drake's): +z forward along the optical axis,
+x right, +y down in the image.
"""

# No ``from __future__ import annotations``: the config dataclasses here are loaded by
# ``pydrake.common.yaml.yaml_load_typed``, which needs their field types as real types.

from dataclasses import dataclass, field

import numpy as np
from pydrake.common.schema import Transform
from pydrake.common.value import AbstractValue
from pydrake.geometry import MakeRenderEngineVtk, RenderEngineVtkParams, SceneGraph
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.perception import BaseField, DepthImageToPointCloud, Fields, PointCloud
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.systems.lcm import ApplyLcmBusConfig
from pydrake.systems.primitives import ZeroOrderHold
from pydrake.systems.sensors import ApplyCameraConfig, CameraConfig, PixelType

# The noise has its own module; ``apply_depth_noise`` is importable from here too.
from .depth_noise import DepthNoise, DepthNoiseConfig, apply_depth_noise  # noqa: F401

FovDegrees = CameraConfig.FovDegrees
# A periodic event that should fire once: at its offset, then never again.
_NEVER_AGAIN = 1e9
#: ``look_at_camera_config``'s ranges (metres), for a table-top scene seen from under a
#: metre away: rendering clipped to [near, far], depth returned within [near, far].
TABLE_TOP_CLIPPING = (0.05, 3.0)
TABLE_TOP_DEPTH_RANGE = (0.1, 2.0)


@dataclass
class PerceptionConfig:
    """How the cameras' clouds are cleaned and fused, and when the snapshot is taken."""

    #: Workspace box in W (metres); points outside are dropped. The default keeps
    #: everything from 5 mm above the table top (z = 0) to 40 cm, within 30 cm of
    #: the workspace centre; the gripper's home pose lies above it.
    crop_min: list[float] = field(default_factory=lambda: [-0.3, -0.3, 0.005])
    crop_max: list[float] = field(default_factory=lambda: [0.3, 0.3, 0.40])
    #: Points closer to the camera than this (along its optical axis) are invalid.
    min_depth: float = 1e-3
    #: Voxel size (m) for down-sampling the fused cloud; 0 keeps every point.
    voxel_size: float = 0.0
    #: The cloud a grasp planner sees is sampled (and held) once, at this time.
    snapshot_time: float = 0.05

    def validate(self, where: str = "perception") -> None:
        for name in ("crop_min", "crop_max"):
            if len(getattr(self, name)) != 3:
                raise ValueError(f"{where}.{name}: expected 3 values, got "
                                 f"{len(getattr(self, name))}")
        if not np.all(np.less(self.crop_min, self.crop_max)):
            raise ValueError(f"{where}.crop_min/crop_max: expected min < max on every axis")
        for name in ("min_depth", "voxel_size"):
            if not getattr(self, name) >= 0:
                raise ValueError(f"{where}.{name}: expected >= 0 m, got {getattr(self, name)}")
        if not self.snapshot_time >= 0:
            raise ValueError(f"{where}.snapshot_time: expected >= 0 s, got {self.snapshot_time}")


def camera_pose_look_at(eye, target, up=(0.0, 0.0, 1.0)) -> RigidTransform:
    """``X_WC`` of a camera at ``eye`` looking at ``target``, image "up" towards ``up``.

    Drake's camera frame: z along the optical axis, x right, y down.
    """
    eye, target, up = (np.asarray(v, float) for v in (eye, target, up))
    z = target - eye
    z /= np.linalg.norm(z)
    x = np.cross(z, up)  # right = forward x up
    if np.linalg.norm(x) < 1e-9:
        raise ValueError("camera_pose_look_at: the view direction is parallel to 'up'")
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    return RigidTransform(RotationMatrix(np.column_stack([x, y, z])), eye)


def look_at_camera_config(eye, target, *, name: str = "camera0", width: int = 640,
                          height: int = 480, fov_y_deg: float = 45.0,
                          up=(0.0, 0.0, 1.0)) -> CameraConfig:
    """A Drake ``CameraConfig`` of a depth camera at ``eye`` looking at ``target`` (in W).

    The default is our scene's camera when given eye (0.45, 0, 0.45) and target
    (0, 0, 0.05). Only the depth image is used (``rgb=False``); clipping and depth
    ranges suit a table-top scene (``TABLE_TOP_CLIPPING``, ``TABLE_TOP_DEPTH_RANGE``:
    depth 0.1 to 2 m).
    """
    X_WC = camera_pose_look_at(eye, target, up)
    (near, far), (z_near, z_far) = TABLE_TOP_CLIPPING, TABLE_TOP_DEPTH_RANGE
    return CameraConfig(name=name, width=int(width), height=int(height),
                        focal=FovDegrees(y=float(fov_y_deg)), clipping_near=near,
                        clipping_far=far, z_near=z_near, z_far=z_far, X_PB=Transform(X_WC),
                        rgb=False, depth=True)


def camera_pose(config: CameraConfig) -> RigidTransform:
    """``X_WC`` of the depth image's frame: the camera body in W times ``X_BD``.

    The cloud of ``DepthImageToPointCloud`` is in this frame. The camera must be
    fixed in the world (``X_PB.base_frame`` unset or ``world``) and deterministic.
    """
    return config.X_PB.GetDeterministicValue() @ config.X_BD.GetDeterministicValue()


_WORLD_FRAMES = (None, "", "world", "WorldBody")


def validate_camera_config(config: CameraConfig, where: str) -> None:
    """Raises ``ValueError`` naming the field when a camera cannot be used by our scene."""
    if not config.name:
        raise ValueError(f"{where}.name: expected a non-empty name")
    if not (config.width > 0 and config.height > 0):
        raise ValueError(f"{where}.width/height: expected positive pixel counts, got "
                         f"{config.width} x {config.height}")
    if isinstance(config.focal, FovDegrees):
        for axis in ("x", "y"):
            v = getattr(config.focal, axis)
            if v is not None and not 0 < v < 180:
                raise ValueError(f"{where}.focal.{axis}: expected a field of view in (0, 180) "
                                 f"degrees, got {v}")
    elif not all(v is None or v > 0 for v in (config.focal.x, config.focal.y)):
        raise ValueError(f"{where}.focal: expected positive focal lengths (pixels)")
    if not 0 < config.clipping_near < config.clipping_far:
        raise ValueError(f"{where}.clipping_near/far: expected 0 < near < far")
    if not 0 < config.z_near < config.z_far:
        raise ValueError(f"{where}.z_near/z_far: expected 0 < near < far (the depth range)")
    for name in ("X_PB", "X_BD"):
        X = getattr(config, name)
        if not X.IsDeterministic():
            raise ValueError(f"{where}.{name}: expected a fixed pose, not a random one")
        allowed = _WORLD_FRAMES if name == "X_PB" else (None, "")  # X_BD is relative to B
        if X.base_frame not in allowed:
            raise ValueError(f"{where}.{name}.base_frame: cameras are fixed in the world; "
                             f"got {X.base_frame!r}")
        if not np.all(np.isfinite(X.GetDeterministicValue().GetAsMatrix4())):
            raise ValueError(f"{where}.{name}: expected a finite pose")



def clean_cloud(p_CQ: np.ndarray, X_WC: np.ndarray, crop_min, crop_max,
                min_depth: float) -> np.ndarray:
    """Points (3, N) in camera frame C -> valid, cropped points (3, M) in W (pure numpy).

    Drops points that are non-finite, at depth <= ``min_depth`` (behind or at
    the camera) or outside the box [crop_min, crop_max] of W.
    """
    p = np.asarray(p_CQ)
    if p.dtype not in (np.float32, np.float64):
        p = p.astype(np.float64)
    # Select in the cloud's own precision (float32 from the camera: twice as fast)...
    R, t = X_WC[:3, :3].astype(p.dtype), X_WC[:3, 3:4].astype(p.dtype)
    lo, hi = np.asarray(crop_min, p.dtype), np.asarray(crop_max, p.dtype)
    with np.errstate(invalid="ignore"):  # inf pixels give nan here; nan fails every test below
        p_WQ = R @ p
        p_WQ += t
        keep = p[2] > min_depth
        for i in range(3):
            keep &= (p_WQ[i] >= lo[i]) & (p_WQ[i] <= hi[i])
    # ... then transform the few points kept in double precision.
    q = p[:, np.flatnonzero(keep)].astype(np.float64)
    p_WQ = X_WC[:3, :3] @ q + X_WC[:3, 3:4]
    return p_WQ[:, np.all(np.isfinite(p_WQ), axis=0)]  # in case the box is unbounded


class PointCloudProcessor(LeafSystem):
    """Cleans, transforms, crops and fuses the clouds of several cameras into one cloud in W.

    .. pydrake_system::

        name: PointCloudProcessor
        input_ports:
        - camera0_point_cloud
        - camera0_X_WC
        - ...
        - camera{N-1}_point_cloud
        - camera{N-1}_X_WC
        output_ports:
        - point_cloud

    ``camera{i}_point_cloud`` is a PointCloud in the depth frame D of camera i
    (the output of ``DepthImageToPointCloud`` without a camera pose),
    ``camera{i}_X_WC`` the pose of that camera's body B
    (``RgbdSensor.body_pose_in_world``); ``X_BD`` (one per camera, default
    identity) places D in B. ``point_cloud`` is
    xyz-only, in W; it never holds a non-finite point.
    """

    def __init__(self, num_cameras: int, config: PerceptionConfig, X_BD=None):
        super().__init__()
        config.validate()
        self._config = config
        # Depth image frame D in the camera body B: the cloud is in D, the pose input is B's.
        self._X_BD = [np.asarray(X.GetAsMatrix4() if hasattr(X, "GetAsMatrix4") else X, float)
                      for X in (X_BD or [np.eye(4)] * num_cameras)]
        if len(self._X_BD) != num_cameras:
            raise ValueError("PointCloudProcessor: expected one X_BD per camera")
        self._clouds, self._poses = [], []
        for i in range(num_cameras):
            self._clouds.append(self.DeclareAbstractInputPort(
                f"camera{i}_point_cloud", AbstractValue.Make(PointCloud(0))))
            self._poses.append(self.DeclareAbstractInputPort(
                f"camera{i}_X_WC", AbstractValue.Make(RigidTransform())))
        self.DeclareAbstractOutputPort("point_cloud", lambda: AbstractValue.Make(PointCloud(0)),
                                       self._calc)

    def _calc(self, context, output):
        c = self._config
        parts = [clean_cloud(cloud.Eval(context).xyzs(), pose.Eval(context).GetAsMatrix4() @ X_BD,
                             c.crop_min, c.crop_max, c.min_depth)
                 for cloud, pose, X_BD in zip(self._clouds, self._poses, self._X_BD)]
        p_WQ = np.hstack(parts) if parts else np.zeros((3, 0))
        cloud = PointCloud(p_WQ.shape[1], Fields(BaseField.kXYZs))
        cloud.mutable_xyzs()[:] = p_WQ
        if c.voxel_size > 0 and cloud.size() > 0:
            cloud = cloud.VoxelizedDownSample(c.voxel_size)
        output.set_value(cloud)


def camera_poses_model() -> AbstractValue:
    """The value type of ``camera_poses`` ports: ``list[RigidTransform]``, as Drake binds
    ``std::vector<RigidTransform>`` (an empty Python list would make another type)."""
    return AbstractValue.Make([RigidTransform()])


class CameraPoseList(LeafSystem):
    """Collects camera poses into the ``list[RigidTransform]`` a planner's ``camera_poses`` takes.

    .. pydrake_system::

        name: CameraPoseList
        input_ports:
        - X_WC0
        - ...
        - X_WC{N-1}
        output_ports:
        - camera_poses

    Connect each ``X_WC{i}`` to a camera's pose, e.g. ``RgbdSensor``'s
    ``body_pose_in_world`` output; ``X_BC`` (optional, one per camera) is the
    fixed pose of the camera frame in that body (a ``CameraConfig``'s ``X_BD``).
    """

    def __init__(self, num_cameras: int, X_BC: list | None = None):
        super().__init__()
        self._X_BC = [RigidTransform(X) for X in (X_BC or [RigidTransform()] * num_cameras)]
        if len(self._X_BC) != num_cameras:
            raise ValueError(f"CameraPoseList: {num_cameras} cameras but {len(self._X_BC)} X_BC")
        self._poses = [self.DeclareAbstractInputPort(f"X_WC{i}",
                                                     AbstractValue.Make(RigidTransform()))
                       for i in range(num_cameras)]
        self.DeclareAbstractOutputPort("camera_poses", camera_poses_model, self._calc)

    def _calc(self, context, output):
        output.set_value([p.Eval(context) @ X for p, X in zip(self._poses, self._X_BC)])


@dataclass
class CameraRig:
    """The systems of ``add_cameras``."""

    sensors: list = field(default_factory=list)
    noises: list = field(default_factory=list)
    to_clouds: list = field(default_factory=list)
    processor: PointCloudProcessor | None = None
    snapshot: ZeroOrderHold | None = None
    poses: CameraPoseList | None = None

    def camera_poses_port(self):
        """``list[RigidTransform]``: each camera's pose X_WC (its depth frame)."""
        return self.poses.get_output_port()

    def point_cloud_port(self):
        """The live fused cloud in W (renders whenever evaluated in a changed context)."""
        return self.processor.get_output_port()

    def snapshot_port(self):
        """The fused cloud sampled once at ``snapshot_time`` and held (empty before)."""
        return self.snapshot.get_output_port()


def add_cameras(builder: DiagramBuilder, plant, scene_graph: SceneGraph,
                cameras: list[CameraConfig], perception: PerceptionConfig,
                depth_noise: dict[str, DepthNoiseConfig] | None = None) -> CameraRig:
    """Adds the cameras, their cloud conversion, the fusion and the snapshot to ``builder``.

    Each camera goes through ``ApplyCameraConfig``. Its LCM bus is a null bus
    (``ApplyLcmBusConfig`` with no parameters), so no image publisher is added
    and the sensor renders only when the cloud is asked for. A camera whose
    renderer does not exist yet gets a headless ``RenderEngineVtk``.
    """
    depth_noise = depth_noise or {}
    rig = CameraRig()
    buses = ApplyLcmBusConfig({c.lcm_bus: None for c in cameras}, builder)
    processor = builder.AddNamedSystem("point_cloud_processor", PointCloudProcessor(
        len(cameras), perception, [c.X_BD.GetDeterministicValue() for c in cameras]))
    rig.poses = builder.AddNamedSystem("camera_poses", CameraPoseList(
        len(cameras), [c.X_BD.GetDeterministicValue() for c in cameras]))
    for i, cam in enumerate(cameras):
        validate_camera_config(cam, f"cameras[{i}]")
        if not scene_graph.HasRenderer(cam.renderer_name) and cam.renderer_class in (
                "", "RenderEngineVtk"):
            scene_graph.AddRenderer(cam.renderer_name,
                                    MakeRenderEngineVtk(RenderEngineVtkParams()))
        try:
            ApplyCameraConfig(config=cam, builder=builder, lcm_buses=buses, plant=plant,
                              scene_graph=scene_graph)
        except (RuntimeError, ValueError, SystemExit) as e:  # Drake's checks may SystemExit
            raise ValueError(f"cameras[{i}]: Drake refused the camera: "
                             f"{str(e).strip().splitlines()[0]}") from None
        sensor = builder.GetSubsystemByName(f"rgbd_sensor_{cam.name}")
        depth_camera = sensor.default_depth_render_camera()
        depth_port = sensor.depth_image_32F_output_port()
        noise = None
        cfg = depth_noise.get(cam.name)
        if cfg is not None and (cfg.sigma > 0 or cfg.dropout > 0):
            noise = builder.AddNamedSystem(
                f"{cam.name}_depth_noise", DepthNoise(cam.width, cam.height, cfg))
            builder.Connect(depth_port, noise.get_input_port())
            depth_port = noise.get_output_port()
        to_cloud = builder.AddNamedSystem(
            f"{cam.name}_to_cloud",
            DepthImageToPointCloud(depth_camera.core().intrinsics(), PixelType.kDepth32F))
        builder.Connect(depth_port, to_cloud.depth_image_input_port())
        builder.Connect(to_cloud.point_cloud_output_port(),
                        processor.GetInputPort(f"camera{i}_point_cloud"))
        builder.Connect(sensor.body_pose_in_world_output_port(),
                        processor.GetInputPort(f"camera{i}_X_WC"))
        builder.Connect(sensor.body_pose_in_world_output_port(), rig.poses.get_input_port(i))
        rig.sensors.append(sensor)
        rig.noises.append(noise)
        rig.to_clouds.append(to_cloud)
    rig.processor = processor
    rig.snapshot = builder.AddNamedSystem(
        "point_cloud_snapshot",
        ZeroOrderHold(_NEVER_AGAIN, AbstractValue.Make(PointCloud(0)), perception.snapshot_time))
    builder.Connect(processor.get_output_port(), rig.snapshot.get_input_port())
    return rig
