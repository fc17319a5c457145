"""_config.from_mapping, the one typed loader of user files: field-named one-line errors."""

from dataclasses import dataclass, field
from typing import Literal

import pytest

from partgrasp_drake._config import NonEmptyStr, Numbers, Vector3, from_mapping, to_mapping
from partgrasp_drake.errors import ConfigError, DemoFileError


@dataclass
class Inner:
    kind: Literal["a", "b"]
    size: float = 1.0


@dataclass
class Outer:
    name: NonEmptyStr
    position: Vector3 = (0.0, 0.0, 0.0)
    quat: Numbers(4) = (1.0, 0.0, 0.0, 0.0)
    parts: dict[str, Inner] = field(default_factory=dict)
    tags: list[str] = field(default_factory=list)
    by_kind: dict[Literal["x", "y"], int] = field(default_factory=dict)


def test_a_valid_mapping_fills_the_dataclass_and_round_trips():
    data = {"name": "n", "position": [1, 2, 3], "parts": {"p": {"kind": "a", "size": 2}},
            "tags": ["t"], "by_kind": {"x": 1}}
    o = from_mapping(Outer, data, file="f.yaml")
    assert o.position == (1.0, 2.0, 3.0) and isinstance(o.position[0], float)
    assert o.parts == {"p": Inner("a", 2.0)} and o.quat == (1.0, 0.0, 0.0, 0.0)
    assert from_mapping(Outer, to_mapping(o)) == o


@pytest.mark.parametrize("data, message", [
    ({"name": "n", "position": [0, float("nan"), 0]},
     r"f.yaml: position: expected a list of 3 finite numbers, got \[0, nan, 0\]$"),
    ({"name": "n", "position": [0, 0]}, r"position: expected a list of 3 finite numbers"),
    ({"name": "n", "position": "0 0 0"}, r"position: expected a list of 3 finite numbers"),
    ({"name": "n", "quat": [1, 0, 0, True]}, r"quat: expected a list of 4 finite numbers"),
    ({"name": "n", "parts": {"p": {"kind": "a", "size": float("inf")}}},
     r"parts.p.size: expected a finite number, got inf"),
    ({"name": "n", "parts": {"p": {"kind": "c"}}}, r"parts.p.kind: expected one of \['a', 'b'\]"),
    ({"name": "n", "parts": {"p": {"kind": ["a"]}}}, r"parts.p.kind: expected one of"),
    ({"name": "n", "parts": {"p": {}}}, r"parts.p: missing field\(s\) kind"),
    ({"name": "n", "parts": {1: {"kind": "a"}}}, r"parts: expected string keys, got 1"),
    ({"name": "n", "by_kind": {"z": 1}}, r"by_kind: unknown key 'z'; expected one of \['x', 'y'\]"),
    ({"name": ["n"]}, r"f.yaml: name: expected a string, got \['n'\]"),
    ({"name": ""}, r"name: expected a non-empty string"),
    ({"name": "n", "tags": ["a", ["b"]]}, r"tags\[1\]: expected a string"),
    ({}, r"f.yaml: missing field\(s\) name"),
    ({"name": "n", "colour": 1}, r"f.yaml: unknown field\(s\) colour"),
    ([1, 2], r"f.yaml: expected a mapping of Outer fields, got list"),
])
def test_bad_values_are_named_in_one_line(data, message):
    with pytest.raises(DemoFileError, match=message) as e:
        from_mapping(Outer, data, file="f.yaml", error=DemoFileError)
    assert "\n" not in str(e.value)


def test_without_a_file_the_path_is_the_prefix_and_the_error_is_config_error():
    with pytest.raises(ConfigError, match=r"^scene.parts.p.kind: expected one of"):
        from_mapping(Outer, {"name": "n", "parts": {"p": {"kind": 3}}}, "scene")
