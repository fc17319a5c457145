"""Depth cameras: the cloud lies on the object's surface, is clean, and noise is seeded."""

import numpy as np
import pytest

from partgrasp_drake.systems.perception import (DepthNoiseConfig, apply_depth_noise,
                                                camera_pose_look_at, clean_cloud,
                                                look_at_camera_config)
from partgrasp_drake.systems.scene import SceneConfig, build_scene, camera_poses, static_models
from partgrasp_drake.world.transforms import invert, transform_points

POC = "package://partgrasp_drake/objects/poc/"


def _box_distance(p, size):
    q = np.abs(p) - np.asarray(size) / 2
    outside = np.linalg.norm(np.maximum(q, 0), axis=1)
    inside = np.minimum(q.max(axis=1), 0)
    return np.abs(outside + inside)


def _cylinder_distance(p, radius, length):
    d = np.column_stack([np.hypot(p[:, 0], p[:, 1]) - radius, np.abs(p[:, 2]) - length / 2])
    return np.abs(np.linalg.norm(np.maximum(d, 0), axis=1) + np.minimum(d.max(axis=1), 0))


TARGET = (0.0, 0.0, 0.05)


def _cloud(model, cameras=None, yaw_deg=30.0, depth_noise=None):
    cfg = SceneConfig()
    cfg.object.model = POC + model
    cfg.object.yaw_deg = yaw_deg
    if cameras is not None:
        cfg.cameras = cameras
    if depth_noise is not None:
        cfg.depth_noise = depth_noise
    scene = build_scene(cfg)
    context = scene.diagram.CreateDefaultContext()
    p_WQ = np.array(scene.point_cloud(context).xyzs().T)  # copy: the port's memory is reused
    return scene, p_WQ


def test_look_at_frame():
    eye, target = np.array([0.5, 0.2, 0.4]), np.array([0.0, 0.0, 0.05])
    X_WC = camera_pose_look_at(eye, target).GetAsMatrix4()
    R = X_WC[:3, :3]
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
    assert np.linalg.det(R) == pytest.approx(1.0)
    np.testing.assert_allclose(R[:, 2], (target - eye) / np.linalg.norm(target - eye))
    assert abs(R[2, 0]) < 1e-12          # image x is horizontal
    assert R[2, 1] < 0                   # image y points down
    np.testing.assert_allclose(X_WC[:3, 3], eye)
    with pytest.raises(ValueError):
        camera_pose_look_at([0, 0, 1], [0, 0, 0])


def test_clean_cloud_drops_invalid_points():
    p_CQ = np.array([[0.0, 0.0, 0.5],        # kept
                     [0.0, 0.0, np.inf],     # no return
                     [np.nan, 0.0, 0.5],
                     [0.0, 0.0, -0.5],       # behind the camera
                     [0.0, 0.0, 0.0],        # at the camera
                     [5.0, 0.0, 0.5]]).T     # outside the box
    X_WC = np.eye(4)
    X_WC[:3, 3] = [0, 0, 1]
    p_WQ = clean_cloud(p_CQ.astype(np.float32), X_WC, (-1, -1, -1), (1, 1, 2), 1e-3)
    np.testing.assert_allclose(p_WQ.T, [[0.0, 0.0, 1.5]])


@pytest.mark.parametrize("model, distance", [
    ("cylinder_medium.sdf", lambda p: _cylinder_distance(p, 0.035, 0.16)),
    ("box.sdf", lambda p: _box_distance(p, (0.05, 0.08, 0.12))),
])
def test_cloud_lies_on_the_object_surface(model, distance):
    scene, p_WQ = _cloud(model)
    assert len(p_WQ) > 2000
    assert np.all(np.isfinite(p_WQ))
    lo, hi = scene.config.perception.crop_min, scene.config.perception.crop_max
    assert np.all((p_WQ >= lo) & (p_WQ <= hi))
    d = distance(transform_points(invert(scene.X_WO), p_WQ))
    assert np.median(d) < 0.002
    assert np.percentile(d, 99) < 0.004


def test_two_cameras_fuse_and_see_both_sides():
    front = look_at_camera_config((0.45, 0.0, 0.45), TARGET, name="front")
    back = look_at_camera_config((-0.45, 0.0, 0.45), TARGET, name="back")
    scene, fused = _cloud("cylinder_medium.sdf", cameras=[front, back], yaw_deg=0.0)
    _, single = _cloud("cylinder_medium.sdf", cameras=[front], yaw_deg=0.0)
    assert len(fused) > 1.6 * len(single)
    side = fused[fused[:, 2] < 0.15]  # below the top cap
    assert side[:, 0].min() < -0.03 and side[:, 0].max() > 0.03  # both halves of the side
    assert np.median(_cylinder_distance(transform_points(invert(scene.X_WO), fused),
                                        0.035, 0.16)) < 0.002


def test_depth_noise_is_seeded():
    depth = np.full((48, 64, 1), 0.6, np.float32)
    depth[:4] = np.inf
    cfg = DepthNoiseConfig(sigma=0.002, dropout=0.1, seed=7)
    a, b = apply_depth_noise(depth, cfg), apply_depth_noise(depth, cfg)
    np.testing.assert_array_equal(a, b)
    c = apply_depth_noise(depth, DepthNoiseConfig(sigma=0.002, dropout=0.1, seed=8))
    assert not np.array_equal(np.nan_to_num(a, posinf=9), np.nan_to_num(c, posinf=9))
    assert np.all(np.isinf(a[:4]))                     # no return stays no return
    dropped = np.isinf(a[4:]).mean()
    assert 0.07 < dropped < 0.13
    kept = a[4:][np.isfinite(a[4:])]
    assert 0.0015 < np.std(kept - 0.6) < 0.0025


def test_noisy_camera_cloud_is_reproducible():
    def noisy(seed):
        noise = DepthNoiseConfig(sigma=0.002, dropout=0.05, seed=seed)
        return _cloud("box.sdf", depth_noise={"camera0": noise})[1]
    a, b, c = noisy(1), noisy(1), noisy(2)
    np.testing.assert_array_equal(a, b)
    assert a.shape != c.shape or not np.array_equal(a, c)
    _, clean = _cloud("box.sdf")
    assert len(a) < len(clean)  # dropout removed points


def test_camera_poses_are_the_sensors_and_the_cloud_is_in_w():
    # A camera whose depth frame is offset in its body (X_BD): the pose of the cloud, and
    # camera_poses, must include it.
    from pydrake.common.schema import Transform
    from pydrake.math import RigidTransform, RollPitchYaw

    cam = look_at_camera_config((0.40, 0.10, 0.45), TARGET, name="offset")
    X_BD = RigidTransform(RollPitchYaw(0.0, 0.0, 0.02), [0.02, 0.0, 0.0])
    cam.X_BD = Transform(X_BD)
    cam.X_PB = Transform(cam.X_PB.GetDeterministicValue() @ X_BD.inverse())  # same view
    scene, p_WQ = _cloud("cylinder_medium.sdf", cameras=[cam])
    (X_WC,) = camera_poses(scene.config)
    sensor = scene.cameras.sensors[0]
    X_WD = sensor.default_X_PB() @ sensor.default_depth_render_camera().core(
        ).sensor_pose_in_camera_body()
    np.testing.assert_array_equal(X_WC.GetAsMatrix4(), X_WD.GetAsMatrix4())
    np.testing.assert_allclose(X_WC.translation(), [0.40, 0.10, 0.45], atol=1e-12)
    d = _cylinder_distance(transform_points(invert(scene.X_WO), p_WQ), 0.035, 0.16)
    assert len(p_WQ) > 2000 and np.median(d) < 0.002


def test_table_and_object_follow_the_table_entry():
    cfg = SceneConfig()
    cfg.cameras = []
    cfg.table.top_z = 0.1
    scene = build_scene(cfg)
    context = scene.plant.CreateDefaultContext()
    ((_, X_WM),) = static_models(cfg)
    (table,) = scene.table
    body = scene.plant.get_body(scene.plant.GetBodyIndices(table)[0])
    np.testing.assert_allclose(body.EvalPoseInWorld(context).GetAsMatrix4(), X_WM, atol=1e-12)
    lowest = scene.X_WO[2, 3] + scene.object_model.lowest_point_z(scene.X_WO[:3, :3])
    assert lowest == pytest.approx(0.1, abs=1e-9)


def test_no_lcm_publisher_is_added():
    scene = build_scene(SceneConfig())
    names = [type(s).__name__ for s in scene.diagram.GetSystems()]
    assert "RgbdSensor" in names
    assert not any("Lcm" in n and "Publisher" in n for n in names), names
    assert not any(n == "LcmInterfaceSystem" for n in names), names
