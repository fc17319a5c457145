"""Learning as one call: fit a dictionary, save it, optionally draw its figures.

``partgrasp learn`` and ``partgrasp demo`` both use ``learn_dictionary``;
library users who want the estimator itself use ``PartDictionaryLearner``.
"""

from __future__ import annotations

from pathlib import Path

from sklearn.utils._param_validation import InvalidParameterError

from .dictionary import PartDictionaryLearner
from .errors import ConfigError, PartGraspError


def learn_dictionary(demos_path, output, clusters="auto", figures=None, seed=0, rois=None,
                     spacing=0.004, distance="auto"):
    """Fits on ``demos_path``, saves to ``output``; returns the learner and the figure paths.

    Bad parameters and data that cannot be clustered raise ``ConfigError``
    (one line), so that callers such as the CLI need to catch only
    ``PartGraspError``.
    """
    learner = PartDictionaryLearner(rois=rois, spacing=spacing, n_clusters=clusters,
                                    distance=distance, random_state=seed)
    try:
        learner.fit(demos_path)
    except InvalidParameterError as e:
        raise ConfigError(str(e)) from None
    except ValueError as e:
        if isinstance(e, PartGraspError):
            raise
        raise ConfigError(f"{demos_path}: {e}") from None
    dictionary = learner.dictionary_
    dictionary.save(output)
    written: list[Path] = []
    if figures:
        # matplotlib only when figures are asked for.
        from .figures import write_learning_figures

        written = write_learning_figures(dictionary, figures)
    return learner, written
