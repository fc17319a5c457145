"""Running grasp trials in the simulated world: ``run_trial`` -> ``TrialResult``."""

from .judge import FAILURE_REASONS, TrialCriteria, TrialResult, judge
from .trial import run_trial

__all__ = ["FAILURE_REASONS", "TrialCriteria", "TrialResult", "judge", "run_trial"]
