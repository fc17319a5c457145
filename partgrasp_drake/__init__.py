"""partgrasp_drake: grasp novel objects by the parts they share with demonstrated ones.

Learn a small dictionary of grasp-predicting object parts from a handful of
demonstrated grasps (Detry et al., "Generalizing Grasps Across Partly Similar
Objects"), then grasp never-seen objects from one simulated depth snapshot in
Drake.

    from partgrasp_drake import PartDictionaryLearner, PartDictionary
    dictionary = PartDictionaryLearner(random_state=0).fit("demos.yaml").dictionary_
    dictionary.save("dict.npz")

Layers, each importing only those before it: ``world`` (objects, gripper, frames, motion),
``learn`` (demonstrations to dictionary), ``plan`` (cloud to ranked grasps, pure numpy),
``systems`` (Drake systems and diagram builders), ``sim`` (trials and evaluation), ``cli``.
"""

from ._version import __version__
from .errors import PartGraspError
from .learn.demos import Demonstrations, GraspExample, load_demos
from .learn.dictionary import PartDictionary, Prototype
from .learn.learning import PartDictionaryLearner

# Imported on first use: the planner's modules compile kernels and the Drake system
# imports pydrake, neither of which learning needs.
_LAZY = {"PartGraspPlanner": ".systems.planner", "GraspPlanner": ".plan.pipeline",
         "PlannerConfig": ".plan.config", "PlannerStatus": ".plan.config",
         "GraspCandidate": ".plan.candidates", "GraspRanker": ".plan.ranker"}


def __getattr__(name):
    if name in _LAZY:
        from importlib import import_module
        return getattr(import_module(_LAZY[name], __name__), name)
    raise AttributeError(f"module 'partgrasp_drake' has no attribute {name!r}")


__all__ = ["Demonstrations", "GraspCandidate", "GraspExample", "GraspPlanner", "GraspRanker",
           "PartDictionary", "PartDictionaryLearner", "PartGraspError", "PartGraspPlanner",
           "PlannerConfig", "PlannerStatus", "Prototype", "load_demos", "__version__"]
