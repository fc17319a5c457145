"""A parallel gripper's geometry in the gripper frame G: ``GripperModel``.

This is the pure-numpy description that learning, matching, filtering and
the scene check read. The default is our Schunk-WSG-50-style gripper
(``models/gripper/wsg50_style.sdf``; a test builds it with ``from_sdf`` and
gets exactly these numbers); ``GripperModel.from_sdf`` reads a user's own
gripper from its collision boxes.

Frame G (the SDF's ``grasp_frame``): origin midway between the two finger
pads, at the centre of their contact area; x along the finger closing
direction, z the approach direction (palm -> object), y = z × x.
``width`` is the distance between the pads' contact surfaces.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

#: Our gripper's URI (package://partgrasp_drake/...); the Drake model of the default GripperModel.
DEFAULT_GRIPPER_URI = "package://partgrasp_drake/gripper/wsg50_style.sdf"
#: The pad friction a grasp-success model assumes when the gripper's is not known
#: (``GripperModel.pad_friction`` None): worn rubber, on the low side of the experience's
#: 0.3-1.0. Chosen on the validation experience: a model told the friction, given 0.4 or
#: 0.5 for unknown pads, scored log loss 0.370 / 0.374 there (0.406 with 0.65 or 0.8; a
#: model never told it 0.380), and ranking high-friction pads as if worn lost no picks.
ASSUMED_PAD_FRICTION = 0.5


@dataclass(frozen=True)
class Box:
    """An axis-aligned box in G: ``center`` and ``half_extents`` (both (3,) arrays)."""

    name: str
    center: np.ndarray
    half_extents: np.ndarray

    def contains(self, p_GQ: np.ndarray, margin: float = 0.0) -> np.ndarray:
        """Boolean mask of the points (N, 3) inside the box grown by ``margin``."""
        d = np.abs(np.asarray(p_GQ) - self.center)
        return np.all(d <= self.half_extents + margin, axis=1)

    def corners(self) -> np.ndarray:
        """The 8 corners (8, 3)."""
        signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
        return self.center + signs * self.half_extents


@dataclass(frozen=True)
class GripperModel:
    """A parallel-jaw gripper as boxes in G (metres).

    The palm is one box; the two fingers are mirror-image boxes (in x) that
    run along z from ``finger_base_z`` to the tips at ``tip_z``, their inner
    faces ``pad_inset`` outside the pad contact surfaces (our pads are studs
    standing out of the finger face), which are ``width`` apart.
    """

    #: Largest opening between the pads (the WSG 50's stroke).
    stroke: float = 0.110
    #: Pad contact area, extent along z and along y (centred on G).
    pad_length_z: float = 0.030
    pad_width_y: float = 0.020
    #: Finger boxes: thickness along x, depth along y, z of the base (palm face) and the tip.
    finger_thickness_x: float = 0.014
    finger_depth_y: float = 0.022
    finger_base_z: float = -0.062
    tip_z: float = 0.018
    #: Distance from a pad's contact surface out to its finger box's inner face.
    pad_inset: float = 0.0015
    #: Palm box: centre (in G) and size.
    palm_center: tuple[float, float, float] = (0.0, 0.0, -0.092)
    palm_size: tuple[float, float, float] = (0.146, 0.050, 0.060)
    #: The Drake model (SDF/URDF URL or path) of this gripper, for the scene check, and the
    #: names in it: the palm body, the finger joints (q = -width/2 and +width/2), G's frame.
    model: str = DEFAULT_GRIPPER_URI
    palm_body: str = "body"
    left_joint: str = "left_finger_sliding_joint"
    right_joint: str = "right_finger_sliding_joint"
    grasp_frame: str = "grasp_frame"
    #: Coulomb friction of the pads against the objects; None: not known (a grasp-success
    #: model then assumes ``ASSUMED_PAD_FRICTION``). A tilted contact holds only inside the
    #: friction cone, so the ranker reads it. ``from_sdf`` takes it from the fingers'
    #: collision geometry; ``planner_config_for`` from the scene.
    pad_friction: float | None = None

    def validate(self, where: str = "gripper") -> None:
        """Raises ``ValueError`` naming the field when a value is out of range."""
        for name in ("stroke", "pad_length_z", "pad_width_y", "finger_thickness_x",
                     "finger_depth_y"):
            v = getattr(self, name)
            if not (np.isfinite(v) and v > 0):
                raise ValueError(f"{where}.{name}: expected a positive length, got {v}")
        if not self.finger_base_z < self.tip_z:
            raise ValueError(f"{where}.finger_base_z/tip_z: expected base below tip, got "
                             f"{self.finger_base_z} and {self.tip_z}")
        if not (np.isfinite(self.pad_inset) and self.pad_inset >= 0):
            raise ValueError(f"{where}.pad_inset: expected >= 0 m, got {self.pad_inset}")
        if not all(np.isfinite(v) and v > 0 for v in self.palm_size):
            raise ValueError(f"{where}.palm_size: expected 3 positive lengths")
        if self.pad_friction is not None and not (
                isinstance(self.pad_friction, (int, float)) and np.isfinite(self.pad_friction)
                and self.pad_friction > 0):
            raise ValueError(f"{where}.pad_friction: expected a positive number or None, got "
                             f"{self.pad_friction!r}")

    def assumed_pad_friction(self) -> float:
        """``pad_friction``, or ``ASSUMED_PAD_FRICTION`` when it is not known."""
        return ASSUMED_PAD_FRICTION if self.pad_friction is None else float(self.pad_friction)

    # -- geometry at an opening ---------------------------------------------------------------
    def check_width(self, width: float) -> float:
        width = float(width)
        if not (0.0 <= width <= self.stroke + 1e-9):
            raise ValueError(f"gripper width {width:.4f} m is outside [0, {self.stroke}] m")
        return width

    def clip_width(self, width: float) -> float:
        """``width`` limited to what the gripper can open: [0, stroke]."""
        return float(min(max(float(width), 0.0), self.stroke))

    def palm_box(self) -> Box:
        return Box("palm", np.asarray(self.palm_center, float),
                   np.asarray(self.palm_size, float) / 2)

    def finger_boxes(self, width: float) -> list[Box]:
        """The two finger boxes at opening ``width``."""
        width = self.check_width(width)
        half_len = (self.tip_z - self.finger_base_z) / 2
        zc = (self.tip_z + self.finger_base_z) / 2
        xc = width / 2 + self.pad_inset + self.finger_thickness_x / 2
        he = np.array([self.finger_thickness_x / 2, self.finger_depth_y / 2, half_len])
        return [Box("left_finger", np.array([-xc, 0.0, zc]), he),
                Box("right_finger", np.array([xc, 0.0, zc]), he)]

    def boxes(self, width: float) -> list[Box]:
        """Palm and finger boxes at opening ``width``: the solid part of the gripper."""
        return [self.palm_box(), *self.finger_boxes(width)]

    def closing_region(self, width: float) -> Box:
        """The space swept by the pads as they close from ``width``: what ends up grasped."""
        width = self.check_width(width)
        return Box("closing_region", np.zeros(3),
                   np.array([width / 2, self.pad_width_y / 2, self.pad_length_z / 2]))

    def finger_samples(self, width: float, step: float = 0.006) -> np.ndarray:
        """Points (N, 3) filling both finger boxes at opening ``width`` (to the mm), in G."""
        return _finger_samples(self, int(round(width * 1000)), step)

    # -- from a Drake model ---------------------------------------------------------------------
    @classmethod
    def from_sdf(cls, path, grasp_frame: str = "grasp_frame", *, palm_body: str | None = None,
                 left_joint: str | None = None, right_joint: str | None = None
                 ) -> "GripperModel":
        """The model of a gripper from its SDF/URDF (a file or a package:// URL): its two
        prismatic finger joints (or the named ones), their parent body the palm, the collision
        boxes in ``grasp_frame`` (G), the pads' friction (the least dynamic friction on the
        fingers' collision geometry, as Drake simulates it: its default 1.0 where the model
        sets none). Raises ``ModelError`` naming the file when it is not such a gripper
        (see ``gripper_sdf``)."""
        from ..errors import ModelError
        from .gripper_sdf import gripper_from_sdf

        model = cls(**gripper_from_sdf(path, grasp_frame, palm_body=palm_body,
                                       left_joint=left_joint, right_joint=right_joint))
        try:
            model.validate(str(path))
        except ValueError as e:
            raise ModelError(str(e)) from None
        return model


@lru_cache(maxsize=512)
def _finger_samples(gripper: GripperModel, width_mm: int, step: float) -> np.ndarray:
    out = []
    for b in gripper.finger_boxes(min(width_mm / 1000, gripper.stroke)):
        axes = [np.linspace(c - h, c + h, max(2, int(np.ceil(2 * h / step)) + 1))
                for c, h in zip(b.center, b.half_extents)]
        out.append(np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3))
    pts = np.vstack(out)
    pts.setflags(write=False)
    return pts


#: Our WSG-50-style gripper (models/gripper/wsg50_style.sdf).
DEFAULT_GRIPPER = GripperModel()
#: Its stroke: the widest demonstrated opening our training data may ask for.
MAX_OPENING = DEFAULT_GRIPPER.stroke
