"""The objects file of an evaluation: which objects to grasp, how they rest, their group.

.. code-block:: yaml

    objects:
      - name: mug
        model: objects/mug.sdf        # relative to this file, or package://
        rest_rpy_deg: [90, 0, 0]      # optional: its resting orientation on the table
        group: handles                # optional: for per-group success rates
        place: [0.0, 0.15, 90]        # optional: x, y (m), yaw (deg) it rests at (default
                                      #   the table centre, any yaw)
        ceiling:                      # optional: a hand-designed grasp that lifts it
          xyz: [0.05, 0, 0.02]        #   G in the object frame O (metres)
          rpy_deg: [180, 0, 90]       #   Drake roll-pitch-yaw of G in O (degrees)
          width: 0.06                 #   pre-grasp opening (metres, at most the stroke)

``load_objects_file(path)`` validates everything through ``_config.from_mapping``
and raises ``ConfigError`` naming the file, the entry and the field at fault; each model
is loaded (``objects.load_object``), so that a model Drake cannot read, without collision
geometry or of several bodies is named by its entry (``objects[2].model: ...``).

``ceiling`` records the best a scripted grasp does on the object: the pose ``X_OG`` of
the gripper frame G (see ``gripper``) in the object frame O and the opening, as
``examples/novel/check_ceilings.py`` simulates it. Evaluation does not use it.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path

from .._config import NonEmptyStr, Vector3, from_mapping, shown
from .._io import load_yaml
from ..errors import ConfigError, ModelError
from .gripper import DEFAULT_GRIPPER
from .models import resolve_uri
from .objects import load_object
from .transforms import make_pose


@dataclass(frozen=True)
class Ceiling:
    """A hand-designed grasp of an object: G in O (``xyz`` metres, ``rpy_deg`` Drake
    roll-pitch-yaw in degrees) and the pre-grasp opening ``width`` (metres)."""

    xyz: Vector3
    rpy_deg: Vector3
    width: float

    def validate(self, where: str = "ceiling") -> None:
        stroke = DEFAULT_GRIPPER.stroke
        if not 0.0 < self.width <= stroke + 1e-9:
            raise ValueError(f"{where}.width: expected an opening in (0, {stroke}] m, "
                             f"got {self.width}")

    def X_OG(self):
        """The grasp pose as a 4x4 array."""
        return make_pose(self.xyz, rpy=[math.radians(a) for a in self.rpy_deg])


@dataclass(frozen=True)
class EvalObject:
    name: NonEmptyStr
    model: NonEmptyStr   # as written in the file; the resolved file path once loaded
    rest_rpy_deg: Vector3 = (0.0, 0.0, 0.0)
    group: str = ""
    ceiling: Ceiling | None = None
    #: Where the object rests: (x, y, yaw_deg) in W (metres, degrees), around which an
    #: evaluation draws its placement (±4 cm, and ±15° of yaw); None: the table's centre,
    #: at any yaw (e.g. ``examples/reach/objects.yaml`` puts objects at the arm's limits).
    place: Vector3 | None = None


@dataclass(frozen=True)
class _ObjectsFile:
    objects: list[EvalObject]


def load_objects_file(path) -> list[EvalObject]:
    """Reads OBJECTS.yaml (``objects:`` list of name, model, rest_rpy_deg?, group?,
    ceiling?)."""
    path = Path(path)
    spec = from_mapping(_ObjectsFile, load_yaml(path, ConfigError), file=str(path))
    if not spec.objects:
        raise ConfigError(f"{path}: objects: expected a non-empty list")
    out, names = [], set()
    for i, obj in enumerate(spec.objects):
        where = f"{path}: objects[{i}]"
        if obj.name in names:
            raise ConfigError(f"{where}.name: duplicate object name {shown(obj.name)}")
        names.add(obj.name)
        try:
            model = resolve_uri(obj.model, path.parent)
        except FileNotFoundError as err:
            raise ConfigError(f"{where}.model: {err}") from None
        if not model.is_file():
            raise ConfigError(f"{where}.model: model file {model} not found")
        try:  # every command reads the model: its errors are named here, by entry
            load_object(model, obj.name)
        except ModelError as err:
            raise ConfigError(f"{where}.model: {err}") from None
        out.append(dataclasses.replace(obj, model=str(model)))
    return out
