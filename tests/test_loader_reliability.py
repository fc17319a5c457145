"""Issue 27: hostile or impossible input files get one line naming the file and the field.

1. "Billion laughs": nested YAML aliases in an objects, demonstrations or scene file
   (400 bytes, 10^9 values once expanded) are refused at once; long values are cut in
   messages.
2. Scene times: every duration and period bounded (a 1e9 s hold, a 1 ns monitor period).
3. Impossible scenes: cameras under or below the table, looking away, 179.9 degrees of view,
   10^9 pixels; an object off the workspace.
4. An object model of two links not joined to each other is refused at load.
5. A model's error names the entry of the objects or demonstrations file that named it.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from partgrasp_drake.errors import ConfigError, DemoFileError, ModelError
from partgrasp_drake.learn.demos import load_demos
from partgrasp_drake.systems.scene_config import SceneConfig, load_scene_config
from partgrasp_drake.world.models import models_dir
from partgrasp_drake.world.object_sets import load_objects_file
from partgrasp_drake.world.objects import load_object

BOX = "package://partgrasp_drake/objects/poc/box.sdf"
CYLINDER = "package://partgrasp_drake/objects/poc/cylinder_small.sdf"


def laughs(width: int = 9, depth: int = 9) -> str:
    """A YAML flow list of ``depth`` items, each anchored and a list of ``width`` aliases of
    the one before: about 400 bytes, ``width ** depth`` values once expanded."""
    names = "abcdefghijklmnopqrstuvwxyz"
    items = [f"&{names[0]} [" + ", ".join(["lol"] * width) + "]"]
    for k in range(1, depth):
        items.append(f"&{names[k]} [" + ", ".join([f"*{names[k - 1]}"] * width) + "]")
    return "[" + ", ".join(items) + "]"


def one_line_error(excinfo, path) -> str:
    msg = str(excinfo.value)
    assert msg.startswith(f"{path}: "), msg
    assert "\n" not in msg and "\r" not in msg and len(msg) < 500, msg
    return msg


# --- 1. billion laughs --------------------------------------------------------------------------

# Run in a child process with its memory and time bounded: before the fix each of these grew
# to gigabytes (the loader formatted, or walked, the expanded value) and never answered.
_CHILD = textwrap.dedent("""
    import json, resource, signal, sys
    from partgrasp_drake.learn.demos import load_demos
    from partgrasp_drake.systems.scene_config import load_scene_config
    from partgrasp_drake.world.object_sets import load_objects_file
    from partgrasp_drake.errors import PartGraspError

    def timeout(*_):
        raise TimeoutError("no answer in 20 s")

    size = int(open("/proc/self/status").read().split("VmSize:")[1].split()[0]) * 1024
    resource.setrlimit(resource.RLIMIT_AS, (size + (1 << 30), resource.RLIM_INFINITY))
    signal.signal(signal.SIGALRM, timeout)
    loaders = {"objects": load_objects_file, "demos": load_demos, "scene": load_scene_config}
    out = []
    for kind, path in json.loads(sys.argv[1]):
        signal.alarm(20)
        try:
            loaders[kind](path)
            out.append(["loaded", ""])
        except BaseException as e:  # MemoryError, TimeoutError: what the issue saw
            out.append([type(e).__name__, str(e)[:300]])
        signal.alarm(0)
    print(json.dumps(out))
""")


def _lol_files(tmp_path) -> list[tuple[str, Path]]:
    lol = laughs()
    files = {
        "objects_rpy.yaml": ("objects", f"objects: [{{name: a, model: '{BOX}', "
                                        f"rest_rpy_deg: {lol}}}]\n"),
        "objects_group.yaml": ("objects", f"objects: [{{name: a, model: '{BOX}', "
                                          f"group: {lol}}}]\n"),
        "demos.yaml": ("demos", f"objects: {{box: {{model: '{BOX}'}}}}\n"
                                "grasps: [{object: box, type: parallel, "
                                f"X_OG: {{translation: {lol}}}}}]\n"),
        "scene.yaml": ("scene", f"table: {{top_z: {lol}}}\n"),
    }
    out = []
    for name, (kind, body) in files.items():
        path = tmp_path / name
        path.write_text(body)
        out.append((kind, path))
    return out


def test_billion_laughs_are_refused_at_once_in_every_file(tmp_path):
    files = _lol_files(tmp_path)
    assert all(len(p.read_bytes()) < 700 for _, p in files)
    r = subprocess.run([sys.executable, "-c", _CHILD,
                        json.dumps([[k, str(p)] for k, p in files])],
                       capture_output=True, text=True, timeout=120,
                       env={**os.environ, "PYTHONHASHSEED": "0"})
    assert r.returncode == 0, r.stderr[-2000:]
    results = json.loads(r.stdout.strip().splitlines()[-1])
    for (kind, path), (error, msg) in zip(files, results):
        assert error == ("DemoFileError" if kind == "demos" else "ConfigError"), (path, msg)
        assert msg.startswith(f"{path}: ") and "\n" not in msg and len(msg) < 300, msg
        assert "YAML aliases" in msg and "more than 10000" in msg, msg


def test_aliases_within_the_bound_still_load(write_yaml):
    path = write_yaml(f"rest: &r [90, 0, 0]\nobjects:\n  - {{name: a, model: '{BOX}', "
                      f"rest_rpy_deg: *r}}\n  - {{name: b, model: '{BOX}', rest_rpy_deg: *r}}\n",
                      "objects.yaml")
    with pytest.raises(ConfigError, match=r"unknown field\(s\) rest"):
        load_objects_file(path)  # the anchor's key itself is not a field
    path.write_text(f"objects:\n  - {{name: a, model: '{BOX}', rest_rpy_deg: &r [90, 0, 0]}}\n"
                    f"  - {{name: b, model: '{BOX}', rest_rpy_deg: *r}}\n")
    a, b = load_objects_file(path)
    assert a.rest_rpy_deg == b.rest_rpy_deg == (90.0, 0.0, 0.0)


def test_a_recursive_alias_is_one_line(write_yaml):
    path = write_yaml(f"objects: [{{name: a, model: '{BOX}', rest_rpy_deg: &x [*x]}}]\n")
    with pytest.raises(ConfigError, match="recursive YAML alias") as e:
        load_objects_file(path)
    one_line_error(e, path)
    scene = write_yaml("objects: &x [*x]\n", "scene.yaml")
    with pytest.raises(ConfigError, match="recursive YAML alias") as e:
        load_scene_config(scene)
    one_line_error(e, scene)


@pytest.mark.parametrize("field", ["rest_rpy_deg", "name"])
def test_long_values_are_cut_in_messages(write_yaml, field):
    entry = {"name": "a", "model": BOX, field: list(range(5_000))}
    path = write_yaml({"objects": [entry]}, "objects.yaml")
    with pytest.raises(ConfigError, match=rf"objects\[0\]\.{field}: expected") as e:
        load_objects_file(path)
    msg = one_line_error(e, path)
    assert len(msg.split(", got ", 1)[1]) <= 80, msg


def test_long_values_are_cut_in_scene_messages(write_yaml):
    path = write_yaml({"plant": {"time_step": list(range(5_000))}}, "scene.yaml")
    with pytest.raises(ConfigError, match=r"plant\.time_step: expected a number") as e:
        load_scene_config(path)
    assert len(one_line_error(e, path).split(", got ", 1)[1]) <= 80


# --- 2. times of the scene ---------------------------------------------------------------------

@pytest.mark.parametrize("text, field", [
    ("sequencer: {durations: {hold: 1e9}}", r"sequencer\.durations\.hold: expected in \(0, 60\]"),
    ("sequencer: {durations: {to_safe_height: 61}}", r"sequencer\.durations\.to_safe_height"),
    ("sequencer: {latch_time: 1e9}", r"sequencer\.latch_time: expected in \[0, 60\]"),
    ("monitor_period: 1e-9", r"monitor_period: expected at least 0\.0001 s"),
    ("plant: {time_step: 1e-9}", r"plant\.time_step: expected at least 0\.0001 s"),
    ("wsg: {time_step: 1e-9}", r"wsg\.time_step: expected in \[0\.0001, 0\.05\]"),
    ("wsg: {time_step: 1e9}", r"wsg\.time_step: expected in"),
    ("cameras: [{fps: 1e9}]", r"cameras\[0\]\.fps: expected in \(0, 1000\] Hz"),
    ("cameras: [{capture_offset: 1e9}]", r"cameras\[0\]\.capture_offset: expected in \[0, 60\]"),
    ("cameras: [{output_delay: 0.001, fps: 900}]\nsequencer: {durations: {hold: 20}}",
     r"cameras\[0\]\.fps: an asynchronous camera"),
    ("plant: {time_step: 0.0001}\nsequencer: {durations: {hold: 30}}",
     r"sequencer\.durations: the trial lasts 32\.55 s, 325500 steps"),
    ("monitor_period: 0.0001\nsequencer: {durations: {hold: 30}}",
     r"monitor_period: 325500 samples"),
])
def test_every_duration_and_period_is_bounded(write_yaml, text, field):
    path = write_yaml(text, "scene.yaml")
    with pytest.raises(ConfigError, match=field) as e:
        load_scene_config(path)
    one_line_error(e, path)


def test_the_bounds_accept_the_ends_of_their_ranges(write_yaml):
    cfg = load_scene_config(write_yaml(
        "plant: {time_step: 0.0001}\nmonitor_period: 0.0001\nwsg: {time_step: 0.0001}\n"
        "sequencer: {durations: {hold: 6}}\n", "scene.yaml"))
    assert cfg.sequencer.durations.hold == 6.0
    c = SceneConfig()
    c.sequencer.durations.hold = 60.0
    c.validate()


# --- 3. impossible scenes ----------------------------------------------------------------------

LOOK_DOWN = "rotation: !Rpy {deg: [-135, 0, 90]}"


@pytest.mark.parametrize("text, field", [
    ("table: {top_z: 1.0}", r"cameras\[0\]\.X_PB\.translation: the camera \(z 0\.45 m\) is not "
                            r"above the table top \(table\.top_z 1 m\)"),
    (f"cameras: [{{X_PB: {{translation: [0.45, 0, -0.4], {LOOK_DOWN}}}}}]",
     r"cameras\[0\]\.X_PB\.translation: the camera \(z -0\.4 m\) is not above"),
    ("cameras: [{X_PB: {translation: [0.45, 0, 0.45]}}]",  # looking up
     r"cameras\[0\]\.X_PB\.rotation: the camera looks away from the object's place"),
    ("cameras: [{X_PB: {translation: [0.45, 0, 0.45], rotation: !Rpy {deg: [-135, 0, 170]}}}]",
     r"cameras\[0\]\.X_PB\.rotation: the object's place on the table .* out of the camera's "
     r"view"),
    ("cameras: [{focal: !FovDegrees {y: 179.9}}]",
     r"cameras\[0\]\.focal\.y: expected a field of view in \(0, 150\] degrees, got 179\.9"),
    ("cameras: [{focal: !FovDegrees {x: 151}}]", r"cameras\[0\]\.focal\.x: expected"),
    ("cameras: [{focal: !FocalLength {x: 10, y: 10}}]",
     r"cameras\[0\]\.focal: a field of view of 176\.4 degrees along x"),
    ("cameras: [{width: 40000, height: 25000}]",  # 10^9 pixels
     r"cameras\[0\]\.width: expected at most 4096 pixels, got 40000"),
    ("cameras: [{height: 1000000000}]", r"cameras\[0\]\.height: expected at most 4096"),
    ("object: {x: 1e9}", r"object\.x: expected a place in the workspace, x in \[-0\.3, 0\.3\] m"),
    ("objects: [{y: -0.5}]", r"objects\[0\]\.y: expected a place in the workspace"),
    ("perception: {crop_max: [0.3, 0.3, 0.01]}", r"perception\.crop_min/crop_max: the workspace "
                                                 r"\(z from 0\.005 to 0\.01 m\) must hold"),
    ("cameras: []\ntable: {top_z: 0.6}", r"sequencer\.home_xyz: the gripper's home \(z 0\.45 m\) "
                                         r"is not above the table top"),
])
def test_impossible_scenes_are_configuration_errors(write_yaml, text, field):
    path = write_yaml(text, "scene.yaml")
    with pytest.raises(ConfigError, match=field) as e:
        load_scene_config(path)
    one_line_error(e, path)


def test_a_scene_built_from_python_is_checked_too():
    from partgrasp_drake.systems.scene import build_scene

    c = SceneConfig()
    c.object.x = 1e9
    with pytest.raises(ConfigError, match=r"^scene\.object\.x: expected a place"):
        build_scene(c)


def test_the_example_and_default_scenes_pass():
    SceneConfig().validate()
    load_scene_config(Path(__file__).resolve().parents[1] / "examples" / "sim_scene.yaml")


# --- 4. one body per object model --------------------------------------------------------------

def _link(name, pose="0 0 0 0 0 0", geometry=True):
    collision = ("<collision name='c'><geometry><box><size>0.04 0.04 0.04</size></box>"
                 "</geometry></collision>") if geometry else ""
    return (f"<link name='{name}'><pose>{pose}</pose><inertial><mass>0.1</mass></inertial>"
            f"{collision}</link>")


def _write(path, text):
    path.write_text(text)
    return path


def _model(path, body, name="m"):
    path.write_text(f"<?xml version='1.0'?><sdf version='1.9'><model name='{name}'>{body}"
                    "</model></sdf>")
    return path


def test_a_model_of_two_unjoined_links_is_refused(tmp_path):
    path = _model(tmp_path / "two.sdf", _link("a") + _link("b", "0.1 0 0 0 0 0"))
    with pytest.raises(ModelError, match=r"2 bodies not joined to each other \('a', 'b'\)") as e:
        load_object(path)
    one_line_error(e, path)


@pytest.mark.parametrize("joint", ["fixed", "revolute"])
def test_links_joined_to_each_other_are_one_object(tmp_path, joint):
    axis = "<axis><xyz>0 0 1</xyz></axis>" if joint == "revolute" else ""
    path = _model(tmp_path / "joined.sdf", _link("a") + _link("b", "0.1 0 0 0 0 0")
                  + f"<joint name='j' type='{joint}'><parent>a</parent><child>b</child>{axis}"
                    "</joint>")
    m = load_object(path)
    assert len(m.shapes) == 2 and np.allclose(m.shapes[1].X_OS[:3, 3], [0.1, 0, 0])


def test_every_command_gets_the_refusal(tmp_path, write_yaml):
    from partgrasp_drake.systems.scene import build_scene

    path = _model(tmp_path / "two.sdf", _link("a") + _link("b", "0.1 0 0 0 0 0"))
    objects = write_yaml({"objects": [{"name": "x", "model": "two.sdf"}]}, "objects.yaml")
    with pytest.raises(ConfigError, match=r"objects\[0\]\.model: .*two\.sdf: 2 bodies") as e:
        load_objects_file(objects)
    one_line_error(e, objects)
    c = SceneConfig()
    c.object.model = str(path)
    with pytest.raises(ModelError, match="2 bodies not joined"):
        build_scene(c)


# --- 5. model errors name the entry ------------------------------------------------------------

@pytest.fixture
def bad_models(tmp_path):
    """Models with no collision geometry, malformed XML, a missing mesh, two bodies."""
    (tmp_path / "m").mkdir()
    mesh = ("<collision name='c'><geometry><mesh><uri>gone.obj</uri></mesh></geometry>"
            "</collision>")
    return {
        "no collision geometry": _model(tmp_path / "m" / "empty.sdf", _link("a", geometry=False)),
        "Drake could not parse": _write(tmp_path / "m" / "broken.sdf",
                                        "<sdf version='1.9'><model name='x'><link"),
        "gone.obj": _model(tmp_path / "m" / "mesh.sdf",
                           f"<link name='a'><inertial><mass>0.1</mass></inertial>{mesh}</link>"),
        "2 bodies": _model(tmp_path / "m" / "two.sdf", _link("a") + _link("b", "0.1 0 0 0 0 0")),
    }


@pytest.mark.parametrize("problem", ["no collision geometry", "Drake could not parse",
                                     "gone.obj", "2 bodies"])
def test_model_errors_name_the_objects_file_entry(write_yaml, bad_models, problem):
    bad = bad_models[problem]
    path = write_yaml({"objects": [{"name": "a", "model": BOX}, {"name": "b", "model": BOX},
                                   {"name": "c", "model": f"m/{bad.name}"}]}, "O.yaml")
    with pytest.raises(ConfigError) as e:
        load_objects_file(path)
    msg = one_line_error(e, path)
    assert msg.startswith(f"{path}: objects[2].model: ") and problem in msg and bad.name in msg


@pytest.mark.parametrize("problem", ["no collision geometry", "Drake could not parse",
                                     "gone.obj", "2 bodies"])
def test_model_errors_name_the_demonstrations_entry(write_yaml, bad_models, problem):
    bad = bad_models[problem]
    path = write_yaml({"objects": {"cyl": {"model": CYLINDER}, "mug": {"model": f"m/{bad.name}"}},
                       "grasps": [{"object": "cyl", "type": "parallel",
                                   "X_OG": {"translation": [0, 0, 0.05]}}]}, "D.yaml")
    with pytest.raises(DemoFileError) as e:
        load_demos(path)
    msg = one_line_error(e, path)
    assert msg.startswith(f"{path}: objects.mug.model: ") and problem in msg and bad.name in msg


def test_a_model_is_read_again_when_it_or_its_mesh_changes(tmp_path):
    src = models_dir() / "objects" / "novel"
    for name in ("wine_bottle.sdf", "wine_bottle__shoulder.obj"):
        (tmp_path / name).write_bytes((src / name).read_bytes())
    sdf, mesh = tmp_path / "wine_bottle.sdf", tmp_path / "wine_bottle__shoulder.obj"
    first = load_object(sdf)
    again = load_object(sdf, "other")
    assert again is not first and again.name == "other" and again.shapes == first.shapes
    lines = mesh.read_text().splitlines()
    i = next(k for k, line in enumerate(lines) if line.startswith("v "))
    x, y, z = map(float, lines[i].split()[1:4])
    lines[i] = f"v {x + 0.01} {y} {z}"
    mesh.write_text("\n".join(lines) + "\n")
    st = mesh.stat()
    os.utime(mesh, ns=(st.st_atime_ns, st.st_mtime_ns + 10 ** 9))
    moved = load_object(sdf)
    assert moved.area() != first.area()
    sdf.write_text(sdf.read_text().replace("<link", "<link name='extra'><inertial><mass>0.1"
                                           "</mass></inertial></link><link", 1))
    with pytest.raises(ModelError, match=r"2 bodies not joined"):
        load_object(sdf)
