"""What puts a grasp first or last, whichever generator proposed it (pure numpy): the
preferences added to every rank key (``RankingConfig``) and what makes a grasp poor, so
that geometric grasps join in and it goes behind them (``FallbackConfig``)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .generators import LEARNED, METHODS


@dataclass
class FallbackConfig:
    """Geometric grasps for when the parts do not fit (the ``rules`` preset).

    These thresholds decided among the generators' grasps before the learned ranking; they
    were chosen on the outcomes of what is now the test set, so they are kept only as
    ``PlannerConfig.rules()`` for the comparison (``docs/validation.md``).
    The default planner (``ranked_stages``) reads none of them."""

    #: Generators added when the best accepted part grasp fits worse than ``max_score``,
    #: or has gravity's lever arm about its closing line longer than ``max_lever_arm``,
    #: or none is accepted. ``max_score`` is calibrated on the training library's 81
    #: objects (hard protocol, 3 trials each): 220, 224, 224 and 225 of 243 lifted at 0.3,
    #: 0.25, 0.2 and 0.15, a plateau whose middle is taken.
    methods: tuple[str, ...] = ("antipodal", "top-down", "edge-pinch", "bar-pinch")
    max_score: float = 0.2
    max_lever_arm: float = 0.05
    #: ... or closes along a line tilted from level by an angle in this band (degrees;
    #: None: any tilt). Walls, rims, posts and handles present vertical or level surfaces;
    #: a closing line outside the friction cone of both (atan(0.5) = 27 deg at pad
    #: friction 0.5) slides off either.
    oblique_band_deg: tuple[float, float] | None = (25.0, 65.0)
    #: Their own ranking keys are scaled by this behind ``max_score``; any grasp (part or
    #: geometric) that fits worse than ``max_score``, levers longer than
    #: ``max_lever_arm`` or closes obliquely is ranked behind all those that do not.
    weight: float = 0.5
    #: When every grasp that passes the filter is poor (or none passes), the grasps that
    #: are not poor and were refused only for the guessed unseen space go first (their
    #: centring and lowering see the observed points alone). The guess is deliberately
    #: generous ("as deep as it is wide"): it fills the gap behind a thin handle seen
    #: from the side, and a grasp known to be poor is the worse bet. A single object
    #: only, without the contact judgement: not in clutter, where the unseen space
    #: stands for the neighbours' hidden sides too.
    second_look: bool = True
    #: Added to a poor grasp's rank key when geometric grasps join in (1.0 puts it behind
    #: every grasp that is not), and ``oblique_penalty`` more when it closes obliquely:
    #: the poor are not equally poor (an oblique closing line slides at any lever).
    poor_penalty: float = 1.0
    oblique_penalty: float = 1.0

    def oblique(self, k) -> bool:
        """Whether candidate ``k`` closes along a line tilted into ``oblique_band_deg``."""
        if self.oblique_band_deg is None:
            return False
        tilt = np.degrees(np.arcsin(min(1.0, abs(float(np.asarray(k.X_WG)[2, 0])))))
        return self.oblique_band_deg[0] < tilt < self.oblique_band_deg[1]

    def poor(self, k) -> bool:
        """Whether candidate ``k`` fits badly, levers too long or closes obliquely. A
        grasp with no fit cost (``score`` None: a geometric generator's) is judged by its
        lever and tilt alone."""
        fits_badly = k.score is not None and k.score > self.max_score
        return fits_badly or k.lever_arm > self.max_lever_arm or self.oblique(k)

    def penalty(self, k) -> float:
        """What is added to ``k``'s rank key when geometric grasps join in."""
        if not self.poor(k):
            return 0.0
        return self.poor_penalty + (self.oblique_penalty if self.oblique(k) else 0.0)

    def validate(self, where: str = "fallback") -> None:
        bad = [m for m in self.methods if m in LEARNED or m not in METHODS]
        if bad:
            geometric = ", ".join(m for m in METHODS if m not in LEARNED)
            raise ValueError(f"{where}.methods: expected geometric methods ({geometric}), "
                             f"got {bad}")
        if not self.max_lever_arm > 0:
            raise ValueError(f"{where}.max_lever_arm: expected > 0 m, got {self.max_lever_arm}")
        for name in ("poor_penalty", "oblique_penalty"):
            v = getattr(self, name)
            if not v >= 0:
                raise ValueError(f"{where}.{name}: expected >= 0, got {v}")
        band = self.oblique_band_deg
        if band is not None and not (len(band) == 2 and 0 <= band[0] <= band[1] <= 90):
            raise ValueError(f"{where}.oblique_band_deg: expected [low, high] degrees with "
                             f"0 <= low <= high <= 90, got {band}")


@dataclass
class RankingConfig:
    """Preferences added to every candidate's rank key, whichever generator proposed it."""

    #: Added per 10 cm of gravity's lever arm about the closing line (from the grasp to
    #: the centre of mass estimated from the observed and the guessed unseen points):
    #: pads at low friction let a long lever twist the object out of the hand.
    torque_weight: float = 0.1
    #: ... per this length of lever arm (m).
    lever_unit: float = 0.1

    def validate(self, where: str = "ranking") -> None:
        if not self.torque_weight >= 0:
            raise ValueError(f"{where}.torque_weight: expected >= 0, got {self.torque_weight}")
        if not self.lever_unit > 0:
            raise ValueError(f"{where}.lever_unit: expected > 0 m, got {self.lever_unit}")
