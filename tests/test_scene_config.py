"""SceneConfig from YAML: valid files load, bad ones fail with a message naming the field."""

from pathlib import Path

import numpy as np
import pytest
from pydrake.multibody.plant import MultibodyPlantConfig
from pydrake.systems.sensors import CameraConfig

from partgrasp_drake.errors import ConfigError, ModelError
from partgrasp_drake.systems.perception import camera_pose_look_at, look_at_camera_config
from partgrasp_drake.systems.scene import build_scene
from partgrasp_drake.systems.scene_config import (SceneConfig, camera_poses, dump_scene_config,
                                                  load_scene_config, scene_config_from_yaml,
                                                  static_models)


def test_yaml_round_trip(tmp_path):
    path = tmp_path / "scene.yaml"
    path.write_text("""
plant: {time_step: 0.001}
table: {model: my_table.sdf, top_z: 0.1}
object: {model: my_objects/thing.sdf, x: 0.01, yaw_deg: 30, rest_rpy_deg: [90, 0, 0]}
sequencer:
  durations: {approach: 0.7}
cameras:
  - {name: front, X_PB: {translation: [0.5, 0, 0.5], rotation: !Rpy {deg: [-135, 0, 90]}},
     focal: !FovDegrees {y: 40}}
  - {name: side, width: 320, height: 240,
     X_PB: {translation: [0, 0.5, 0.5], rotation: !Rpy {deg: [-135, 0, 180]}}}
depth_noise:
  front: {sigma: 0.001, seed: 3}
perception: {voxel_size: 0.003}
""")
    cfg = load_scene_config(path)
    assert isinstance(cfg.plant, MultibodyPlantConfig) and isinstance(cfg.cameras[0], CameraConfig)
    # Fields not in the file keep our defaults, not Drake's.
    assert cfg.plant.time_step == 0.001 and cfg.plant.contact_model == "hydroelastic_with_fallback"
    assert cfg.plant.discrete_contact_approximation == "sap"
    assert cfg.object.model == str(tmp_path / "my_objects/thing.sdf")  # relative to the file
    assert cfg.table.model == str(tmp_path / "my_table.sdf") and cfg.table.top_z == 0.1
    assert cfg.object.rest_rpy_deg == [90.0, 0.0, 0.0]
    assert cfg.sequencer.durations.approach == 0.7 and cfg.sequencer.durations.hold == 1.0
    assert [c.name for c in cfg.cameras] == ["front", "side"]
    assert cfg.cameras[0].focal.y == 40.0
    assert cfg.depth_noise["front"].seed == 3 and "side" not in cfg.depth_noise
    text = dump_scene_config(cfg)
    assert dump_scene_config(scene_config_from_yaml(text)) == text


@pytest.mark.parametrize("text, match", [
    ("plant: {time_stp: 0.002}", r"plant: unknown field\(s\) time_stp"),
    ("plant: {time_step: fast}", r"plant.time_step: expected a number, got 'fast'"),
    ("plant: {time_step: 0.5}", r"plant.time_step: expected in \(0, 0.02\]"),
    ("plant: {contact_model: soft}", r"plant.contact_model: expected one of"),
    ("plant: {discrete_contact_approximation: tamsi}", r"discrete_contact_approximation: "
                                                       r"expected one of .*TAMSI"),
    ("plant: 3", r"plant: expected a mapping of MultibodyPlantConfig fields"),
    ("table: {top_z: high}", r"table.top_z: expected a number"),
    ("object: {rest_rpy_deg: [1, 2]}", r"object.rest_rpy_deg: expected 3 values, got 2"),
    ("object: {friction: -0.2}", r"object.friction: expected a positive number or null"),
    ("cameras: {name: x}", r"cameras: expected a list"),
    ("cameras: [{fov_y_deg: 45}]", r"cameras\[0\]: unknown field\(s\) fov_y_deg"),
    ("cameras: [{focal: !FovDegrees {y: 200}}]", r"cameras\[0\].focal.y: expected a field of "
                                                 r"view in \(0, 180\)"),
    ("cameras: [{focal: !Wide {y: 2}}]", r"cameras\[0\].focal: unknown tag !Wide"),
    ("cameras: [{width: wide}]", r"cameras\[0\].width: expected an integer, got 'wide'"),
    ("cameras: [{X_PB: {translation: [0, 0]}}]", r"cameras\[0\].X_PB.translation: wrong number"),
    ("cameras: [{X_PB: {base_frame: gripper}}]", r"cameras\[0\].X_PB.base_frame"),
    ("cameras: [{name: a}, {name: a}]", r"cameras: camera names must be unique"),
    ("depth_noise: {camera0: {dropout: 1.5}}", r"depth_noise.camera0.dropout"),
    ("depth_noise: {nobody: {sigma: 0.1}}", r"depth_noise.nobody: no camera of that name"),
    ("sequencer: {durations: {hold: -1}}", r"sequencer.durations.hold: expected > 0"),
    ("sequencer: {use_gripper_symmetry: 1}", r"use_gripper_symmetry: expected true or false"),
    ("perception: {snapshot_time: 0.5}", r"snapshot_time .* must come before"),
    ("- 1\n- 2", r"expected a mapping of SceneConfig fields"),
    ("plant: [", r"not valid YAML"),
])
def test_bad_yaml_names_the_field(tmp_path, text, match):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError, match=match) as info:
        load_scene_config(path)
    message = str(info.value)
    assert message.startswith(f"{path}: scene") and "\n" not in message


def test_missing_file_and_bad_object_are_clear(tmp_path):
    with pytest.raises(ConfigError, match="file not found"):
        load_scene_config(tmp_path / "nope.yaml")
    cfg = SceneConfig()
    cfg.object.model = str(tmp_path / "missing.sdf")
    with pytest.raises(ModelError, match="missing.sdf"):
        build_scene(cfg)
    bad = tmp_path / "broken.sdf"
    bad.write_text("<sdf version='1.9'><model name='x'><link name='a'>")
    cfg.object.model = str(bad)
    with pytest.raises(ModelError, match="broken.sdf"):
        build_scene(cfg)


def test_example_scene_file_loads():
    path = Path(__file__).resolve().parents[1] / "examples" / "sim_scene.yaml"
    cfg = load_scene_config(path)
    assert [c.name for c in cfg.cameras] == ["front", "left"]
    assert set(cfg.depth_noise) == {"front"}
    # The example's front camera is the one the look-at helper makes.
    np.testing.assert_allclose(camera_poses(cfg)[0].GetAsMatrix4(),
                               camera_pose_look_at((0.45, 0, 0.45), (0, 0, 0.05)).GetAsMatrix4(),
                               atol=1e-9)


def test_look_at_camera_config_is_the_default_camera():
    cam = look_at_camera_config((0.45, 0.0, 0.45), (0.0, 0.0, 0.05), name="camera0")
    assert (cam.width, cam.height, cam.focal.y, cam.name) == (640, 480, 45.0, "camera0")
    assert cam.depth and not cam.rgb
    assert dump_scene_config(SceneConfig(cameras=[cam])) == dump_scene_config(SceneConfig())
    X_WC = camera_poses(SceneConfig())[0].GetAsMatrix4()
    np.testing.assert_allclose(X_WC[:3, 3], [0.45, 0.0, 0.45])
    view = np.array([0.0, 0.0, 0.05]) - X_WC[:3, 3]
    np.testing.assert_allclose(X_WC[:3, 2], view / np.linalg.norm(view), atol=1e-12)


def test_static_models_is_the_table():
    cfg = SceneConfig()
    cfg.table.top_z = 0.2
    ((url, X_WM),) = static_models(cfg)
    assert url == cfg.table.model and url.endswith("scene/table.sdf")
    expected = np.eye(4)
    expected[2, 3] = 0.2
    np.testing.assert_array_equal(X_WM, expected)


def test_several_objects_load_relative_to_the_file_and_are_checked(tmp_path):
    path = tmp_path / "scene.yaml"
    path.write_text("objects:\n  - {model: a.sdf, x: 0.1, drop_height: 0.2}\n"
                    "  - {model: package://partgrasp_drake/objects/poc/box.sdf}\n")
    c = load_scene_config(path)
    assert [o.model for o in c.objects] == [str(tmp_path / "a.sdf"),
                                            "package://partgrasp_drake/objects/poc/box.sdf"]
    assert c.objects[0].x == 0.1 and c.objects[0].drop_height == 0.2
    path.write_text("objects:\n  - {model: a.sdf}\n  - {model: b.sdf, drop_height: -1}\n")
    with pytest.raises(ConfigError, match=r"scene\.objects\[1\]\.drop_height"):
        load_scene_config(path)
    path.write_text("objects:\n  - {model: a.sdf, colour: red}\n")
    with pytest.raises(ConfigError, match=r"objects\[0\]: unknown field"):
        load_scene_config(path)


def test_a_scene_of_several_objects_has_each_where_its_config_says():
    c = SceneConfig()
    c.object.x = -0.1
    c.objects = [type(c.object)(model="package://partgrasp_drake/objects/poc/box.sdf", x=0.1,
                                y=0.05, drop_height=0.2)]
    scene = build_scene(c)
    context = scene.diagram.CreateDefaultContext()
    pc = scene.plant.GetMyContextFromRoot(context)
    p = [scene.plant.EvalBodyPoseInWorld(pc, scene.plant.get_body(
        scene.plant.GetBodyIndices(i)[0])).translation() for i in scene.objects]
    assert len(p) == 2 and scene.clutter_monitor is not None
    assert np.allclose(p[0][:2], [-0.1, 0.0]) and np.allclose(p[1][:2], [0.1, 0.05])
    box = scene.object_models[1]
    lowest = p[1][2] + box.lowest_point_z(np.eye(3))
    assert abs(lowest - 0.2) < 1e-9  # dropped from 20 cm above the table top


def test_the_objects_friction_replaces_its_models_on_all_its_geometry():
    def frictions(config):
        scene = build_scene(config)
        inspector = scene.scene_graph.model_inspector()
        out = set()
        for b in scene.plant.GetBodyIndices(scene.object):
            for g in scene.plant.GetCollisionGeometriesForBody(scene.plant.get_body(b)):
                f = inspector.GetProximityProperties(g).GetProperty("material",
                                                                    "coulomb_friction")
                out.add((f.static_friction(), f.dynamic_friction()))
        return out

    c = SceneConfig()
    assert frictions(c) == {(0.8, 0.8)}  # the model's own
    c.object.friction = 0.35
    assert frictions(c) == {(0.35, 0.35)}
