"""The objects file of an evaluation (object_sets.py): parsing and one-line errors."""

import numpy as np
import pytest

from partgrasp_drake.errors import ConfigError
from partgrasp_drake.world.models import resolve_uri
from partgrasp_drake.world.object_sets import load_objects_file

BOX = "package://partgrasp_drake/objects/poc/box.sdf"


def test_objects_file(write_yaml):
    objs = load_objects_file(write_yaml({"objects": [
        {"name": "a", "model": BOX, "group": "easy"},
        {"name": "b", "model": "package://partgrasp_drake/objects/poc/cylinder_small.sdf",
         "rest_rpy_deg": [90, 0, 0]}]}, "objects.yaml"))
    assert [o.name for o in objs] == ["a", "b"] and objs[1].rest_rpy_deg == (90.0, 0.0, 0.0)
    assert objs[0].group == "easy" and objs[1].group == ""
    assert objs[0].model == str(resolve_uri(BOX))  # resolved, for the simulation workers


def test_relative_models_resolve_against_the_file(write_yaml, tmp_path):
    (tmp_path / "box.sdf").write_text(resolve_uri(BOX).read_text())
    (obj,) = load_objects_file(write_yaml({"objects": [{"name": "a", "model": "box.sdf"}]}))
    assert obj.model == str(tmp_path / "box.sdf")


@pytest.mark.parametrize("entries, message", [
    ([{"name": "a"}], r"objects\[0\]: missing field\(s\) model"),
    ([{"name": "a", "model": "nope.sdf"}], r"objects\[0\]\.model: model file .* not found"),
    ([{"name": "a", "model": BOX, "pose": 1}], r"objects\[0\]: unknown field\(s\) pose"),
    ([{"name": "a", "model": BOX, "rest_rpy_deg": [1, 2]}],
     r"objects\[0\]\.rest_rpy_deg: expected a list of 3 finite numbers, got \[1, 2\]"),
    ([{"name": "a", "model": BOX, "rest_rpy_deg": [float("inf"), 0, 0]}],
     r"objects\[0\]\.rest_rpy_deg: expected a list of 3 finite numbers"),
    ([{"name": ["a", "b"], "model": BOX}], r"objects\[0\]\.name: expected a string, got \["),
    ([{"name": "", "model": BOX}], r"objects\[0\]\.name: expected a non-empty string"),
    ([{"name": "a", "model": BOX, "group": ["x"]}], r"objects\[0\]\.group: expected a string"),
    ([{"name": "a", "model": BOX}] * 2, r"objects\[1\]\.name: duplicate"),
    ([], "objects: expected a non-empty list"),
    ({"name": "a"}, r"objects: expected a list, got"),
])
def test_bad_objects_file(write_yaml, entries, message):
    path = write_yaml({"objects": entries}, "objects.yaml")
    with pytest.raises(ConfigError, match=message) as e:
        load_objects_file(path)
    assert str(e.value).startswith(f"{path}: ") and "\n" not in str(e.value)


def test_rest_rpy_nan_written_as_yaml(write_yaml):
    path = write_yaml(f"objects:\n  - {{name: a, model: '{BOX}', rest_rpy_deg: [.nan, 0, 0]}}\n")
    with pytest.raises(ConfigError, match=r"objects\[0\]\.rest_rpy_deg: expected a list of 3 "
                                          r"finite numbers, got \[nan, 0, 0\]"):
        load_objects_file(path)


CEILING = {"xyz": [0.05, 0, 0.02], "rpy_deg": [180, 0, 90], "width": 0.06}


def test_ceiling_loads(write_yaml):
    from partgrasp_drake.world.object_sets import Ceiling
    from partgrasp_drake.world.transforms import make_pose

    a, b = load_objects_file(write_yaml({"objects": [
        {"name": "a", "model": BOX, "ceiling": CEILING}, {"name": "b", "model": BOX}]}))
    assert a.ceiling == Ceiling((0.05, 0.0, 0.02), (180.0, 0.0, 90.0), 0.06)
    assert b.ceiling is None
    assert (a.ceiling.X_OG() == make_pose((0.05, 0, 0.02), rpy=np.radians([180, 0, 90]))).all()


@pytest.mark.parametrize("ceiling, message", [
    ({**CEILING, "xyz": [0.05, 0]},
     r"objects\[0\]\.ceiling\.xyz: expected a list of 3 finite numbers, got \[0\.05, 0\]"),
    ({**CEILING, "rpy_deg": [180, 0, 90, 0]},
     r"objects\[0\]\.ceiling\.rpy_deg: expected a list of 3 finite numbers"),
    ({**CEILING, "xyz": [float("nan"), 0, 0]},
     r"objects\[0\]\.ceiling\.xyz: expected a list of 3 finite numbers, got \[nan, 0, 0\]"),
    ({**CEILING, "rpy_deg": [float("inf"), 0, 0]},
     r"objects\[0\]\.ceiling\.rpy_deg: expected a list of 3 finite numbers"),
    ({**CEILING, "width": 0.2},
     r"objects\[0\]\.ceiling\.width: expected an opening in \(0, 0\.11\] m, got 0\.2"),
    ({**CEILING, "width": 0}, r"objects\[0\]\.ceiling\.width: expected an opening in \(0, "),
    ({**CEILING, "width": -0.01}, r"objects\[0\]\.ceiling\.width: expected an opening"),
    ({**CEILING, "width": float("inf")},
     r"objects\[0\]\.ceiling\.width: expected a finite number, got inf"),
    ({**CEILING, "width": "wide"}, r"objects\[0\]\.ceiling\.width: expected a number, got 'wide'"),
    ({"xyz": [0, 0, 0], "rpy_deg": [0, 0, 0]}, r"objects\[0\]\.ceiling: missing field\(s\) width"),
    ({**CEILING, "depth": 1}, r"objects\[0\]\.ceiling: unknown field\(s\) depth"),
    ([0.05, 0, 0.02], r"objects\[0\]\.ceiling: expected a mapping of Ceiling fields, got list"),
])
def test_bad_ceiling(write_yaml, ceiling, message):
    path = write_yaml({"objects": [{"name": "a", "model": BOX, "ceiling": ceiling}]},
                      "objects.yaml")
    with pytest.raises(ConfigError, match=message) as e:
        load_objects_file(path)
    assert str(e.value).startswith(f"{path}: ") and "\n" not in str(e.value)
