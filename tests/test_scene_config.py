"""SceneConfig from YAML: valid files load, bad ones fail with a message naming the field."""

import pytest

from partgrasp_drake._config import from_mapping, to_mapping
from partgrasp_drake.errors import ConfigError
from partgrasp_drake.systems.scene import SceneConfig, build_scene, load_scene_config


def test_yaml_round_trip(tmp_path):
    path = tmp_path / "scene.yaml"
    path.write_text("""
plant: {time_step: 0.001}
object: {model: my_objects/thing.sdf, x: 0.01, yaw_deg: 30, rest_rpy_deg: [90, 0, 0]}
sequencer:
  durations: {approach: 0.7}
cameras:
  - {name: front, eye: [0.5, 0, 0.5], noise: {sigma: 0.001, seed: 3}}
  - {name: side, eye: [0, 0.5, 0.5], width: 320, height: 240}
perception: {voxel_size: 0.003}
""")
    cfg = load_scene_config(path)
    assert cfg.plant.time_step == 0.001 and cfg.plant.contact_model == "point"
    assert cfg.object.model == str(tmp_path / "my_objects/thing.sdf")  # relative to the file
    assert cfg.object.rest_rpy_deg == (90.0, 0.0, 0.0)
    assert cfg.sequencer.durations.approach == 0.7 and cfg.sequencer.durations.hold == 1.0
    assert [c.name for c in cfg.cameras] == ["front", "side"]
    assert cfg.cameras[0].noise.seed == 3 and cfg.cameras[1].noise is None
    again = from_mapping(SceneConfig, to_mapping(cfg), "again")
    assert again == cfg


@pytest.mark.parametrize("text, match", [
    ("plant: {time_stp: 0.002}", r"plant: unknown field\(s\) time_stp"),
    ("plant: {time_step: fast}", r"plant.time_step: expected a number, got 'fast'"),
    ("plant: {time_step: 0.5}", r"plant.time_step: expected in \(0, 0.02\]"),
    ("plant: {contact_model: soft}", r"plant.contact_model: expected one of"),
    ("object: {rest_rpy_deg: [1, 2]}", r"object.rest_rpy_deg: expected 3 values, got 2"),
    ("cameras: {name: x}", r"cameras: expected a list"),
    ("cameras: [{fov_y_deg: 200}]", r"cameras\[0\].fov_y_deg: expected in \(0, 180\)"),
    ("cameras: [{noise: {dropout: 1.5}}]", r"cameras\[0\].noise.dropout"),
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
    assert str(path) in str(info.value)


def test_missing_file_and_bad_object_are_clear(tmp_path):
    with pytest.raises(ConfigError, match="file not found"):
        load_scene_config(tmp_path / "nope.yaml")
    from partgrasp_drake.errors import ModelError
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
    from pathlib import Path
    path = Path(__file__).resolve().parents[1] / "examples" / "sim_scene.yaml"
    cfg = load_scene_config(path)
    assert [c.name for c in cfg.cameras] == ["front", "left"]
    assert cfg == from_mapping(SceneConfig, to_mapping(cfg), "again")
