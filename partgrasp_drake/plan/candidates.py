"""What every grasp generator returns: ``GraspCandidate``.

A candidate is a gripper pose ``X_WG`` (G in the world, see ``gripper``), the
opening to command, and how it was found and ranked. The part planner
(``matching``) and the baselines (``baselines``) produce them; the collision
filter (``filtering``) keeps or rejects them; ``generators`` says which
generator a planner ``method`` uses.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np


@dataclass(frozen=True)
class GraspCandidate:
    """A grasp hypothesis: where to put the gripper, how wide to open it, how good it is."""

    X_WG: np.ndarray
    #: The opening to command: an executor opens the gripper to exactly this (metres).
    width: float
    #: Template index: a prototype (part), candidate (per-example) or grasp (whole-object);
    #: -1 for geometric generators.
    prototype: int
    #: Fit cost: mean truncated cost per point, 0 (perfect) .. ~1 (the learned methods;
    #: ``antipodal``: its pair's cost); None for generators that fit nothing (centroid,
    #: top-down, edge-pinch, bar-pinch). Rules reading it say what None means to them.
    score: float | None
    rank_key: float       # score plus preferences; candidates are sorted by it
    n_observed: int = 0   # observed points inside the ROI
    n_visible: int = 0    # template points the camera could see
    clearance: float = 0.0  # free space beside the grasped surface, per side (m)
    distance_to_centroid: float = 0.0
    #: The generator that proposed it (a planner method name).
    method: str = ""
    #: Gravity's lever arm about the closing line (m): the horizontal distance, across
    #: the closing direction, from the grasp to the estimated centre of mass.
    lever_arm: float = 0.0
    #: How far (m) the planner lowered it toward the widest section under its pads.
    lowered: float = 0.0
    #: How far (m) the planner moved it along its closing line to centre the fingers on
    #: the body seen and guessed between them (``contacts.centred_opening``).
    centred: float = 0.0
    #: Accepted only without the guessed unseen space (``FallbackConfig.second_look``):
    #: every grasp that passed with it was poor.
    unseen_ignored: bool = False
    #: The grasp-success model's probability that it lifts and holds the object
    #: (``ranked_stages.PredictedRank``); None: not predicted.
    predicted_success: float | None = None

    def to_dict(self) -> dict:
        """Every field, JSON-ready (``X_WG`` as nested lists)."""
        out = {f.name: getattr(self, f.name) for f in fields(self)}
        out["X_WG"] = np.asarray(self.X_WG).tolist()
        return out
