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
naming the file, the entry and the field at fault; each model is loaded
(``world.objects.load_object``), so that its errors name the entry
(``objects.mug.model: ...``).
"""

from __future__ import annotations

import os
import typing
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np
import yaml

from .._config import NonEmptyStr, Vector3, from_mapping, name_list, printable, shown
from .._io import load_yaml
from ..errors import DemoFileError, ModelError
from ..world.gripper import MAX_OPENING
from ..world.models import PACKAGE_PREFIX, models_dir, resolve_uri
from ..world.objects import load_object
from ..world.transforms import make_pose, rpy_from_rotation

GraspType = Literal["cylindrical", "parallel", "pinch"]
GRASP_TYPES = typing.get_args(GraspType)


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


# The file's layout; ``from_mapping`` checks it field by field, the rest is checked below.
@dataclass(frozen=True)
class _Pose:
    translation: Vector3
    rpy_deg: Vector3 = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class _ObjectEntry:
    model: NonEmptyStr


@dataclass(frozen=True)
class _GraspEntry:
    object: NonEmptyStr
    type: GraspType
    X_OG: _Pose
    width: float | None = None


@dataclass(frozen=True)
class _DemosFile:
    objects: dict[str, _ObjectEntry]
    grasps: list[_GraspEntry]


def _fail(where: str, msg: str):
    raise DemoFileError(f"{where}: {msg}")


def parse_demos(data, source: str | Path = "<demos>", base_dir: Path | None = None
                ) -> Demonstrations:
    """Validates the parsed YAML of a demonstrations file (see module docstring)."""
    src = str(source)
    spec = from_mapping(_DemosFile, data, file=src, error=DemoFileError)
    if not spec.objects:
        _fail(f"{src}: objects", "expected a non-empty mapping of name -> {model: PATH}")
    objects: dict[str, Path] = {}
    for name, entry in spec.objects.items():
        where = f"{src}: objects.{printable(name)}.model"
        try:
            path = resolve_uri(entry.model, base_dir)
        except FileNotFoundError as e:
            _fail(where, str(e))
        if not path.is_file():
            _fail(where, f"model file {path} not found")
        try:  # learning reads the model: its errors are named here, by entry
            load_object(path, name)
        except ModelError as e:
            _fail(where, str(e))
        objects[name] = path
    if not spec.grasps:
        _fail(f"{src}: grasps", "expected a non-empty list of grasps")
    grasps = []
    for i, g in enumerate(spec.grasps):
        where = f"{src}: grasps[{i}]"
        if g.object not in objects:
            _fail(f"{where}.object", f"unknown object {shown(g.object)}; "
                  f"the objects section defines {name_list(sorted(objects))}")
        if g.width is not None and not 0 < g.width <= MAX_OPENING:
            _fail(f"{where}.width", f"expected a number in (0, {MAX_OPENING}] metres "
                  f"(the gripper's opening), got {g.width:g}")
        X_OG = make_pose(np.asarray(g.X_OG.translation), np.radians(g.X_OG.rpy_deg))
        grasps.append(GraspExample(g.object, g.type, X_OG, g.width))
    return Demonstrations(objects, grasps, Path(source) if base_dir else None)


def load_demos(path: str | Path) -> Demonstrations:
    """Reads and validates a demonstrations YAML file; model paths resolve relative to it."""
    path = Path(path)
    data = load_yaml(path, DemoFileError)
    return parse_demos(data, path, base_dir=path.parent)


def dump_demos(demos: Demonstrations, base_dir: str | Path, header: str = "") -> str:
    """The YAML text of ``demos`` in the format ``load_demos`` reads.

    Model files inside our package are written as ``package://partgrasp_drake/...``;
    others relative to ``base_dir`` (the folder the file will be written to). ``X_OG``
    is written as a translation and Drake roll-pitch-yaw in degrees (17 digits: it
    reads back to within 1e-15).
    """
    root = models_dir().resolve()

    def model_ref(path: Path) -> str:
        p = Path(path).resolve()
        if p.is_relative_to(root):
            return PACKAGE_PREFIX + p.relative_to(root).as_posix()
        return os.path.relpath(p, Path(base_dir).resolve())

    data = {"objects": {name: {"model": model_ref(path)} for name, path in demos.objects.items()},
            "grasps": []}
    for g in demos.grasps:
        entry = {"object": g.object, "type": g.grasp_type,
                 "X_OG": {"translation": [float(v) for v in g.X_OG[:3, 3]],
                          "rpy_deg": [float(v) for v in np.degrees(
                              rpy_from_rotation(g.X_OG[:3, :3]))]}}
        if g.width is not None:
            entry["width"] = float(g.width)
        data["grasps"].append(entry)
    text = yaml.safe_dump(data, sort_keys=False, default_flow_style=None, width=100)
    comment = "".join(f"# {line}\n" for line in header.splitlines()) if header else ""
    return comment + text
