"""Rejecting grasps that collide, or that would close on too little.

A candidate ``X_WG`` with opening ``width`` is executed as (``schedule``): turn
at the safe height above the pre-grasp, go straight down to the pre-grasp
(``pregrasp_distance`` back along -z of G), approach along +z of G, close.
The safe height and pre-grasp distance are the executor's
(``schedule.SequencerConfig``), the gripper a ``gripper.GripperModel``.
``GraspFilter.check`` rejects it, with one reason, when

- ``width_out_of_range``: the opening is outside (0, the gripper's stroke];
- ``collision_at_grasp``: observed points lie inside the palm or fingers at the grasp;
- ``collision_on_approach``: ... inside the volume they sweep from the pre-grasp;
- ``collision_on_descent``: ... inside the volume they sweep coming down to the pre-grasp;
- ``fingertips_at_table``: the lowest point of the fingers (their real tips, from the
  gripper model's boxes) would be less than ``tip_clearance`` above the table top at
  the grasp (a grasp that starts pressed into the table drags along it);
- ``collision_with_unseen``: more than ``max_unseen_in_gripper`` of the points standing
  for space no camera saw behind the object (``unseen.unseen_points``) lie inside
  the palm or fingers at the grasp or along the approach: the hidden part of a body
  seen from one side is, roughly, as deep as it looks wide;
- ``too_few_points_between_pads``: the pads would close on fewer than
  ``min_points_between_pads`` observed points;
- ``collision_with_scene``: the gripper's collision geometry (its Drake
  model: for ours palm, fingers, studs), queried with Drake's SceneGraph,
  comes within ``margin`` of the known static scene (the table model, or
  anything else given) at the grasp, along the approach or at the top of the
  descent.

Observed-point tests are exact box tests in G on the gripper model's boxes
(for ours, a test keeps them identical to the SDF); swept volumes are boxes
swept along a line, tested exactly with slab intervals.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field, replace

import numpy as np

from ..world.gripper import DEFAULT_GRIPPER, GripperModel
from ..world.schedule import SequencerConfig
from .filter_counts import (UNSURE, ExactCounts, PosedCounts, Shapes, _count_in_boxes,  # noqa: F401
                            approach_steps, shapes_at)
from .static_scene import StaticScene  # noqa: F401  (re-exported: the filter's scene check)


@dataclass
class FilterConfig:
    #: Observed points closer than this to the solid gripper count as a collision.
    margin: float = 0.003
    #: A few stray points (depth noise) inside the gripper are tolerated.
    max_points_in_gripper: int = 2
    min_points_between_pads: int = 10
    #: Poses sampled along the approach for the static-scene query (grasp and pre-grasp
    #: included).
    approach_samples: int = 3
    #: A candidate rejected for a collision is retried shifted by these offsets (in G,
    #: metres; tried in order): along y (the fingers' depth), x (closing) and back along -z.
    #: The first collision-free shift is kept. Empty: no repair.
    repair_offsets: tuple[tuple[float, float, float], ...] = (
        (0, 0.006, 0), (0, -0.006, 0), (0.005, 0, 0), (-0.005, 0, 0), (0, 0, -0.006),
        (0, 0.012, 0), (0, -0.012, 0), (0.01, 0, 0), (-0.01, 0, 0), (0, 0, -0.012),
        (0, 0.018, 0), (0, -0.018, 0))
    #: Only the best ranked this many candidates are repaired (each repair costs checks).
    max_repairs: int = 8
    #: The fingers' lowest point stays this far above the table top at the grasp.
    tip_clearance: float = 0.004
    #: Check the gripper against the guessed unseen space behind the object.
    check_unseen: bool = True
    #: Unseen-space points tolerated inside the gripper (the guess is coarse, 1 cm).
    max_unseen_in_gripper: int = 2
    #: Grasps whose pads would touch surfaces tilted more than this from the closing
    #: direction (``contacts.contact_angle``, degrees) go behind those that do not; None:
    #: not checked (the single-object protocol, whose objects stand upright).
    max_contact_angle_deg: float | None = None
    #: ... and so do grasps whose pads would have observed points over less than this
    #: fraction of their length (``contacts.pad_coverage``; None: not checked).
    min_pad_coverage: float | None = None
    #: Accepted grasps whose pads would touch the object above its widest section (along
    #: the closing line, seen and unseen points: ``contacts.widest_section_drop``) are
    #: lowered toward it, by at most this much (m), as far as the fingertips' clearance
    #: and the checks allow. 0: not lowered.
    max_lowering: float = 0.025
    #: Accepted grasps are moved along their closing line (by at most ``max_centring``, m)
    #: and opened (up to the stroke) so that both fingers pass this far clear of the
    #: body seen and guessed between them (``contacts.centred_opening``), as far as the
    #: checks allow; before any lowering. None: not.
    centring_clearance: float | None = 0.01
    max_centring: float = 0.01

    def validate(self, where: str = "filtering") -> None:
        """Raises ValueError naming the field when a value is out of range."""
        for name in ("margin", "max_points_in_gripper", "min_points_between_pads",
                     "max_repairs", "tip_clearance", "max_unseen_in_gripper",
                     "max_lowering", "max_centring", "centring_clearance"):
            v = getattr(self, name)
            if v is not None and not v >= 0:
                raise ValueError(f"{where}.{name}: expected >= 0, got {v}")
        a, c = self.max_contact_angle_deg, self.min_pad_coverage
        if a is not None and not 0 < a <= 90:
            raise ValueError(f"{where}.max_contact_angle_deg: expected in (0, 90] degrees or "
                             f"null, got {a}")
        if c is not None and not 0 <= c <= 1:
            raise ValueError(f"{where}.min_pad_coverage: expected in [0, 1] or null, got {c}")


@dataclass
class FilterResult:
    accepted: list
    rejected: list               # (candidate, reason)
    counts: dict = field(default_factory=dict)  # reason -> number rejected


class GraspFilter:
    """Checks candidates against the observed cloud and the static scene (see module doc).

    ``motion`` is the executor's ``SequencerConfig`` (safe height, pre-grasp distance).
    """

    def __init__(self, config: FilterConfig | None = None, scene: StaticScene | None = None,
                 gripper: GripperModel = DEFAULT_GRIPPER,
                 motion: SequencerConfig | None = None, table_z: float | None = None):
        self.config = config or FilterConfig()
        self.scene, self.gripper = scene, gripper
        self.motion = motion or SequencerConfig()
        self.table_z = table_z
        self._shapes = {}

    def _shapes_at(self, width: float) -> Shapes:
        """The gripper at ``width`` as the checks read it, cached (``filter_counts``)."""
        return shapes_at(self.__dict__.setdefault("_shapes", {}), self.gripper, width,
                         self.config.margin)

    def tip_height(self, X_WG, width: float) -> float:
        """World height of the gripper's lowest point (palm or finger box corner) at X_WG."""
        X_WG = np.asarray(X_WG, float)
        corners = self._shapes_at(width).corners
        return float((corners @ X_WG[:3, :3].T + X_WG[:3, 3])[:, 2].min())

    def check(self, X_WG, width: float, p_W: np.ndarray, p_unseen=None) -> str | None:
        """The reason to reject the grasp, or None if it passes. ``p_unseen`` (M, 3):
        points standing for unseen space (``unseen.unseen_points``), if any.

        The verdict of ``check_reference``, from compiled counts that move the points into
        G themselves (``kernels.posed``): they round that move differently from numpy, so
        each count is bracketed (``filter_counts``) and a check that a point within
        ``filter_counts.TOL`` of a box face could decide is made again by the reference."""
        X_WG = np.asarray(X_WG, float)
        verdict = self._verdict(X_WG, width, p_W, p_unseen, PosedCounts)
        if verdict is UNSURE:
            verdict = self._verdict(X_WG, width, p_W, p_unseen, ExactCounts)
        return verdict

    def check_reference(self, X_WG, width: float, p_W: np.ndarray, p_unseen=None):
        """``check``'s verdict with every point moved into G by numpy, as the counts are
        defined (``tests/test_fast_ranked_plan.py`` compares the two)."""
        return self._verdict(np.asarray(X_WG, float), width, p_W, p_unseen, ExactCounts)

    def _verdict(self, X_WG, width, p_W, p_unseen, counter):
        """The first reason to reject (see the module doc) or None, from ``counter``'s
        (at least, at most) counts; ``UNSURE`` when a bracket straddles a limit."""
        cfg, g = self.config, self.gripper
        pregrasp, safe_height = self.motion.pregrasp_distance, self.motion.safe_height
        if not 0 < width <= g.stroke + 1e-9:
            return "width_out_of_range"
        R, t = X_WG[:3, :3], X_WG[:3, 3]
        if self.table_z is not None and \
                self.tip_height(X_WG, width) < self.table_z + cfg.tip_clearance:
            return "fingertips_at_table"
        pre = X_WG.copy()
        pre[:3, 3] = t - pregrasp * R[:, 2]
        drop = safe_height - pre[2, 3]
        most = cfg.max_points_in_gripper
        counts = counter(self._shapes_at(width), X_WG, p_W, pregrasp, drop, most)
        # In the gripper at the grasp, swept back to the pre-grasp (-z of G), swept from the
        # pre-grasp up to the safe height (when below it).
        for k, reason in enumerate(("collision_at_grasp", "collision_on_approach",
                                    "collision_on_descent")):
            if k == 2 and not drop > 0:
                break
            lo, hi = counts.points(k)
            if lo > most:
                return reason
            if hi > most:
                return UNSURE
        if cfg.check_unseen and p_unseen is not None and len(p_unseen):
            # In any box at the grasp or swept back to the pre-grasp (no margin).
            lo, hi = counts.unseen(p_unseen)
            if lo > cfg.max_unseen_in_gripper:
                return "collision_with_unseen"
            if hi > cfg.max_unseen_in_gripper:
                return UNSURE
        lo, hi = counts.points(3)
        if hi < cfg.min_points_between_pads:
            return "too_few_points_between_pads"
        if lo < cfg.min_points_between_pads:
            return UNSURE
        return self._scene_reason(X_WG, width, pre, drop)

    def _scene_reason(self, X_WG, width, pre, drop):
        """``collision_with_scene`` when the gripper meets the static scene along the
        approach or at the top of the descent (Drake's queries), else None."""
        if self.scene is None:
            return None
        pregrasp, safe_height = self.motion.pregrasp_distance, self.motion.safe_height
        R, t = X_WG[:3, :3], X_WG[:3, 3]
        poses = [X_WG.copy() for _ in approach_steps(max(2, self.config.approach_samples))]
        for X, s in zip(poses, approach_steps(len(poses))):
            X[:3, 3] = t - s * pregrasp * R[:, 2]
        if drop > 0:  # and the top of the descent
            poses.append(pre.copy())
            poses[-1][2, 3] = safe_height
        # Far from the scene at every pose (what each ``collides`` would find first)?
        all_clear = getattr(self.scene, "all_clear", None)
        if all_clear is not None and all_clear(poses, width):
            return None
        for X in poses:
            if self.scene.collides(X, width):
                return "collision_with_scene"
        return None

    def repair(self, X_WG, width, p_W, p_unseen=None, reason: str | None = None):
        """The first of ``repair_offsets`` that makes the grasp pass, as a new X_WG, or None.

        Fingertips at the table are first lifted straight back along -z of G just
        enough to clear it (when the approach points down at all).
        """
        X_WG = np.asarray(X_WG, float)
        offsets = [np.asarray(o, float) for o in self.config.repair_offsets]
        if reason == "fingertips_at_table" and self.table_z is not None and X_WG[2, 2] < -0.1:
            deficit = self.table_z + self.config.tip_clearance - self.tip_height(X_WG, width)
            back = (deficit + 1e-4) / -X_WG[2, 2]  # metres back along -z of G
            offsets.insert(0, np.array([0.0, 0.0, -back]))
        for offset in offsets:
            X = X_WG.copy()
            X[:3, 3] = X_WG[:3, 3] + X_WG[:3, :3] @ offset
            if self.check(X, width, p_W, p_unseen) is None:
                return X
        return None

    def filter(self, candidates, p_W, max_accepted: int | None = None,
               p_unseen=None) -> FilterResult:
        """Checks candidates in rank order; stops after ``max_accepted`` pass. ``p_unseen``:
        points standing for unseen space (see ``check``).

        A candidate rejected for a collision (or for closing on too little) among the
        first ``max_repairs`` is shifted slightly (``repair``) and kept if that clears it.
        """
        accepted, rejected = [], []
        repairable = {"collision_at_grasp", "collision_on_approach", "collision_on_descent",
                      "collision_with_scene", "too_few_points_between_pads",
                      "fingertips_at_table", "collision_with_unseen"}
        for i, c in enumerate(candidates):
            if max_accepted is not None and len(accepted) >= max_accepted:
                break
            reason = self.check(c.X_WG, c.width, p_W, p_unseen)
            if reason in repairable and i < self.config.max_repairs:
                X = self.repair(c.X_WG, c.width, p_W, p_unseen, reason)
                if X is not None:
                    accepted.append(replace(c, X_WG=X))
                    continue
            if reason is None:
                accepted.append(c)
            else:
                rejected.append((c, reason))
        return FilterResult(accepted, rejected, dict(Counter(r for _, r in rejected)))
