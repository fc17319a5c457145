"""Running grasp trials in the simulated world: ``run_trial`` -> ``TrialResult``."""

from .trial import FAILURE_REASONS, TrialCriteria, TrialResult, judge, run_trial

__all__ = ["FAILURE_REASONS", "TrialCriteria", "TrialResult", "judge", "run_trial"]
