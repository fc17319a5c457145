"""The demonstrations file: parsing and clear errors."""

import numpy as np
import pytest

from partgrasp_drake.learn.demos import load_demos
from partgrasp_drake.errors import DemoFileError


def _valid():
    return {"objects": {"cyl": {"model": "package://partgrasp_drake/objects/poc/cylinder_small.sdf"}},
            "grasps": [{"object": "cyl", "type": "parallel", "width": 0.09,
                        "X_OG": {"translation": [0, 0, 0], "rpy_deg": [90, 0, -90]}}]}


def test_poc_demos_load(poc_demos_path):
    d = load_demos(poc_demos_path)
    assert len(d) == 7 and len(d.objects) == 4
    assert [g.grasp_type for g in d.grasps] == ["cylindrical"] * 3 + ["parallel"] * 3 + ["pinch"]
    g = d.grasps[3]  # side grasp: approach (z_G) along -x_O, fingers closing along y_O
    np.testing.assert_allclose(g.X_OG[:3, 2], [-1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(np.abs(g.X_OG[:3, 0]), [0, 1, 0], atol=1e-12)


def test_relative_model_paths_resolve_against_the_file(tmp_path, write_yaml):
    (tmp_path / "objs").mkdir()
    from partgrasp_drake.world.models import models_dir

    (tmp_path / "objs" / "c.sdf").write_text(
        (models_dir() / "objects/poc/cylinder_small.sdf").read_text())
    data = _valid()
    data["objects"]["cyl"]["model"] = "objs/c.sdf"
    d = load_demos(write_yaml(data, "demos.yaml"))
    assert d.objects["cyl"] == tmp_path / "objs" / "c.sdf"


@pytest.mark.parametrize("mutate, message", [
    (lambda d: d.update(extra=1), r"demos.yaml: unknown field\(s\) extra"),
    (lambda d: d["grasps"][0].update(object="nope"), r"grasps\[0\]\.object: unknown object 'nope'"),
    (lambda d: d["grasps"][0].update(type="power"), r"grasps\[0\]\.type: expected one of"),
    (lambda d: d["grasps"][0].update(width=0.5), r"grasps\[0\]\.width: expected a number in"),
    (lambda d: d["grasps"][0]["X_OG"].update(translation=[0, "a", 0]),
     r"grasps\[0\]\.X_OG\.translation: expected a list of 3 finite numbers"),
    # The README's example message, word for word.
    (lambda d: d["grasps"][0]["X_OG"].update(rpy_deg=[0, 90]),
     r"demos.yaml: grasps\[0\]\.X_OG\.rpy_deg: expected a list of 3 finite numbers, "
     r"got \[0, 90\]$"),
    (lambda d: d["grasps"][0]["X_OG"].update(rpy_deg=[float("nan"), 0, 0]),
     r"X_OG\.rpy_deg: expected a list of 3 finite numbers, got \[nan, 0, 0\]"),
    (lambda d: d["grasps"][0].update(width=float("inf")),
     r"grasps\[0\]\.width: expected a finite number"),
    (lambda d: d["grasps"][0].update(object=["cyl"]),
     r"grasps\[0\]\.object: expected a string, got \['cyl'\]"),
    (lambda d: d["grasps"][0].update(type=["parallel"]), r"grasps\[0\]\.type: expected one of"),
    (lambda d: d["grasps"][0]["X_OG"].update(quat=[1, 0, 0, 0]),
     r"X_OG: unknown field\(s\) quat"),
    (lambda d: d["grasps"][0].pop("X_OG"), r"grasps\[0\]: missing field\(s\) X_OG"),
    (lambda d: d["objects"]["cyl"].update(model=""),
     r"objects\.cyl\.model: expected a non-empty string"),
    (lambda d: d.update(grasps={"object": "cyl"}), r"demos.yaml: grasps: expected a list"),
    (lambda d: d["objects"]["cyl"].update(model="nowhere.sdf"), r"objects\.cyl\.model: model file .* not found"),
    (lambda d: d["objects"]["cyl"].update(model="package://drake_models/x.sdf"), r"objects\.cyl\.model: .*offline"),
    (lambda d: d.update(grasps=[]), r"grasps: expected a non-empty list"),
])
def test_bad_demos_name_file_entry_and_field(write_yaml, mutate, message):
    data = _valid()
    mutate(data)
    path = write_yaml(data, "demos.yaml")
    with pytest.raises(DemoFileError, match=message) as e:
        load_demos(path)
    assert str(e.value).startswith(f"{path}: ") and "\n" not in str(e.value)


def test_not_yaml_is_one_line_with_the_position_and_missing_file(tmp_path, write_yaml):
    path = write_yaml("objects: {a: 1}\ngrasps: [unclosed\n", "demos.yaml")
    with pytest.raises(DemoFileError, match=r"demos.yaml: not valid YAML: line 3, column 1: "
                                            r"expected ',' or '\]'") as e:
        load_demos(path)
    assert "\n" not in str(e.value)
    with pytest.raises(DemoFileError, match="file not found"):
        load_demos(tmp_path / "nothing.yaml")
