"""Geometry of our Schunk-WSG-50-style parallel gripper, in the gripper frame G.

This is the pure-numpy description used by learning, matching and filtering;
``models/gripper/wsg50_style.sdf`` is the same gripper for Drake, and a test
checks that the two agree.

Frame G (the SDF's ``grasp_frame``): origin midway between the two finger
pads, at the centre of their contact area; x along the finger closing
direction, z the approach direction (palm -> object), y = z × x.
``width`` is the distance between the pads' contact surfaces.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Largest opening between the pads (the WSG 50 stroke), metres.
MAX_OPENING = 0.110
#: Pad contact area (the finger studs), extent along z and along y, metres.
PAD_LENGTH_Z = 0.030
PAD_WIDTH_Y = 0.020
#: Pads are studded with small spheres: a grid of rows (y) by columns (z).
STUD_RADIUS = 0.0025
STUD_PROTRUSION = 0.0015  # how far the studs stand out of the finger's inner face
STUD_GRID_YZ = (3, 4)
#: Finger boxes: thickness along x, depth along y; they run from the palm face to the tip.
FINGER_THICKNESS_X = 0.014
FINGER_DEPTH_Y = 0.022
FINGER_TIP_Z = 0.018
#: Palm box (the gripper body), its face toward the object at PALM_FACE_Z.
PALM_FACE_Z = -0.062
PALM_SIZE = (0.146, 0.050, 0.060)
#: Pre-grasp stand-off used by the sequencer and the approach-sweep filter.
PREGRASP_DISTANCE = 0.10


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


def check_width(width: float) -> float:
    width = float(width)
    if not (0.0 <= width <= MAX_OPENING + 1e-9):
        raise ValueError(f"gripper width {width:.4f} m is outside [0, {MAX_OPENING}] m")
    return width


def finger_boxes(width: float) -> list[Box]:
    """The two finger boxes at opening ``width`` (without the studs)."""
    width = check_width(width)
    half_len = (FINGER_TIP_Z - PALM_FACE_Z) / 2
    zc = (FINGER_TIP_Z + PALM_FACE_Z) / 2
    xc = width / 2 + STUD_PROTRUSION + FINGER_THICKNESS_X / 2
    he = np.array([FINGER_THICKNESS_X / 2, FINGER_DEPTH_Y / 2, half_len])
    return [Box("left_finger", np.array([-xc, 0.0, zc]), he),
            Box("right_finger", np.array([xc, 0.0, zc]), he)]


def palm_box() -> Box:
    sx, sy, sz = PALM_SIZE
    return Box("palm", np.array([0.0, 0.0, PALM_FACE_Z - sz / 2]),
               np.array([sx / 2, sy / 2, sz / 2]))


def gripper_boxes(width: float) -> list[Box]:
    """Palm and finger boxes at opening ``width``: the solid part of the gripper."""
    return [palm_box(), *finger_boxes(width)]


def closing_region(width: float) -> Box:
    """The space swept by the pads as they close from ``width``: what ends up grasped."""
    width = check_width(width)
    return Box("closing_region", np.zeros(3),
               np.array([width / 2, PAD_WIDTH_Y / 2, PAD_LENGTH_Z / 2]))


def stud_centers(width: float) -> np.ndarray:
    """Centres (N, 3) in G of the pad studs of both fingers at opening ``width``."""
    width = check_width(width)
    ny, nz = STUD_GRID_YZ
    ys = np.linspace(-PAD_WIDTH_Y / 2 + STUD_RADIUS, PAD_WIDTH_Y / 2 - STUD_RADIUS, ny)
    zs = np.linspace(-PAD_LENGTH_Z / 2 + STUD_RADIUS, PAD_LENGTH_Z / 2 - STUD_RADIUS, nz)
    yy, zz = np.meshgrid(ys, zs, indexing="ij")
    x = width / 2 + STUD_RADIUS
    pts = []
    for sign in (-1.0, 1.0):
        pts.append(np.column_stack([np.full(yy.size, sign * x), yy.ravel(), zz.ravel()]))
    return np.vstack(pts)
