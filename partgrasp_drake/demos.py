"""The demonstrations file: objects, and grasps demonstrated on them.

.. code-block:: yaml

    objects:
      cyl_small: {model: objects/cylinder_small.sdf}   # relative to this file, or package://
    grasps:
      - object: cyl_small
        type: cylindrical        # cylindrical | parallel | pinch (selects the ROI set)
        X_OG: {translation: [0.0, 0.0, 0.06], rpy_deg: [0, 90, 0]}   # G in object frame O
        width: 0.08              # finger opening at preshape, metres (optional)

``load_demos(path)`` validates everything it reads and raises ``DemoFileError``
naming the file, the entry and the field at fault.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ._io import load_yaml
from .errors import DemoFileError
from .gripper import MAX_OPENING
from .models import resolve_uri
from .transforms import make_pose

GRASP_TYPES = ("cylindrical", "parallel", "pinch")


@dataclass(frozen=True)
class GraspExample:
    """One demonstrated grasp: gripper pose ``X_OG`` in the object frame, type, opening."""

    object: str
    grasp_type: str
    X_OG: np.ndarray
    width: float | None = None  # None: the ROI config's default width for the type


@dataclass(frozen=True)
class Demonstrations:
    """Objects (name -> model file) and the grasps demonstrated on them."""

    objects: dict[str, Path]
    grasps: list[GraspExample]
    source: Path | None = None

    def __len__(self) -> int:
        return len(self.grasps)


def _fail(where: str, msg: str):
    raise DemoFileError(f"{where}: {msg}")


def _check_keys(where, entry, required, optional=()):
    if not isinstance(entry, dict):
        _fail(where, f"expected a mapping, got {type(entry).__name__}")
    unknown = set(entry) - set(required) - set(optional)
    if unknown:
        _fail(where, f"unknown key(s) {sorted(unknown)}; expected "
              f"{sorted(set(required) | set(optional))}")
    missing = [k for k in required if k not in entry]
    if missing:
        _fail(where, f"missing key(s) {missing}")


def _vector3(where, value) -> np.ndarray:
    if (not isinstance(value, (list, tuple)) or len(value) != 3
            or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)
            or not all(math.isfinite(v) for v in value)):
        _fail(where, f"expected a list of 3 finite numbers, got {value!r}")
    return np.asarray(value, dtype=float)


def parse_pose(where: str, entry) -> np.ndarray:
    """``{translation: [x, y, z], rpy_deg: [r, p, y]}`` -> 4x4 pose (rpy_deg optional)."""
    _check_keys(where, entry, ["translation"], ["rpy_deg"])
    p = _vector3(f"{where}.translation", entry["translation"])
    rpy = _vector3(f"{where}.rpy_deg", entry.get("rpy_deg", [0, 0, 0]))
    return make_pose(p, np.radians(rpy))


def parse_demos(data, source: str | Path = "<demos>", base_dir: Path | None = None
                ) -> Demonstrations:
    """Validates the parsed YAML of a demonstrations file (see module docstring)."""
    src = str(source)
    _check_keys(src, data, ["objects", "grasps"])
    objects_in = data["objects"]
    if not isinstance(objects_in, dict) or not objects_in:
        _fail(f"{src}: objects", "expected a non-empty mapping of name -> {model: PATH}")
    objects: dict[str, Path] = {}
    for name, entry in objects_in.items():
        where = f"{src}: objects.{name}"
        _check_keys(where, entry, ["model"])
        if not isinstance(entry["model"], str):
            _fail(f"{where}.model", f"expected a file path or package:// URI, got {entry['model']!r}")
        try:
            path = resolve_uri(entry["model"], base_dir)
        except FileNotFoundError as e:
            _fail(f"{where}.model", str(e))
        if not path.is_file():
            _fail(f"{where}.model", f"model file {path} not found")
        objects[str(name)] = path
    grasps_in = data["grasps"]
    if not isinstance(grasps_in, list) or not grasps_in:
        _fail(f"{src}: grasps", "expected a non-empty list of grasps")
    grasps = []
    for i, entry in enumerate(grasps_in):
        where = f"{src}: grasps[{i}]"
        _check_keys(where, entry, ["object", "type", "X_OG"], ["width"])
        if entry["object"] not in objects:
            _fail(f"{where}.object", f"unknown object {entry['object']!r}; "
                  f"the objects section defines {sorted(objects)}")
        if entry["type"] not in GRASP_TYPES:
            _fail(f"{where}.type", f"expected one of {list(GRASP_TYPES)}, got {entry['type']!r}")
        width = entry.get("width")
        if width is not None:
            if (not isinstance(width, (int, float)) or isinstance(width, bool)
                    or not 0 < width <= MAX_OPENING):
                _fail(f"{where}.width", f"expected a number in (0, {MAX_OPENING}] metres "
                      f"(the gripper's opening), got {width!r}")
            width = float(width)
        grasps.append(GraspExample(entry["object"], entry["type"],
                                   parse_pose(f"{where}.X_OG", entry["X_OG"]), width))
    return Demonstrations(objects, grasps, Path(source) if base_dir else None)


def load_demos(path: str | Path) -> Demonstrations:
    """Reads and validates a demonstrations YAML file; model paths resolve relative to it."""
    path = Path(path)
    data = load_yaml(path, DemoFileError)
    return parse_demos(data, path, base_dir=path.parent)
