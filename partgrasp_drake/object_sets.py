"""The objects file of an evaluation: which objects to grasp, how they rest, their group.

.. code-block:: yaml

    objects:
      - name: mug
        model: objects/mug.sdf        # relative to this file, or package://
        rest_rpy_deg: [90, 0, 0]      # optional: its resting orientation on the table
        group: handles                # optional: for per-group success rates

``load_objects_file(path)`` validates everything through ``_config.from_mapping``
and raises ``ConfigError`` naming the file, the entry and the field at fault.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

from ._config import NonEmptyStr, Vector3, from_mapping
from ._io import load_yaml
from .errors import ConfigError
from .models import resolve_uri


@dataclass(frozen=True)
class EvalObject:
    name: NonEmptyStr
    model: NonEmptyStr   # as written in the file; the resolved file path once loaded
    rest_rpy_deg: Vector3 = (0.0, 0.0, 0.0)
    group: str = ""


@dataclass(frozen=True)
class _ObjectsFile:
    objects: list[EvalObject]


def load_objects_file(path) -> list[EvalObject]:
    """Reads OBJECTS.yaml (``objects:`` list of name, model, rest_rpy_deg?, group?)."""
    path = Path(path)
    spec = from_mapping(_ObjectsFile, load_yaml(path, ConfigError), file=str(path))
    if not spec.objects:
        raise ConfigError(f"{path}: objects: expected a non-empty list")
    out, names = [], set()
    for i, obj in enumerate(spec.objects):
        where = f"{path}: objects[{i}]"
        if obj.name in names:
            raise ConfigError(f"{where}.name: duplicate object name {obj.name!r}")
        names.add(obj.name)
        try:
            model = resolve_uri(obj.model, path.parent)
        except FileNotFoundError as err:
            raise ConfigError(f"{where}.model: {err}") from None
        if not model.is_file():
            raise ConfigError(f"{where}.model: model file {model} not found")
        out.append(dataclasses.replace(obj, model=str(model)))
    return out
