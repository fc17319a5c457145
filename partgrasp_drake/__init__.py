"""partgrasp_drake: grasp novel objects by the parts they share with demonstrated ones.

Learn a small dictionary of grasp-predicting object parts from a handful of
demonstrated grasps (Detry et al., "Generalizing Grasps Across Partly Similar
Objects"), then grasp never-seen objects from one simulated depth snapshot in
Drake.

    from partgrasp_drake import PartDictionaryLearner, PartDictionary
    dictionary = PartDictionaryLearner(random_state=0).fit("demos.yaml").dictionary_
    dictionary.save("dict.npz")
"""

from ._version import __version__
from .demos import Demonstrations, GraspExample, load_demos
from .dictionary import PartDictionary, Prototype
from .learning import PartDictionaryLearner
from .errors import PartGraspError


def __getattr__(name):
    # The planner is a Drake system: import pydrake only when it is asked for.
    if name == "PartGraspPlanner":
        from .systems.planner import PartGraspPlanner
        return PartGraspPlanner
    raise AttributeError(f"module 'partgrasp_drake' has no attribute {name!r}")


__all__ = ["PartDictionary", "PartDictionaryLearner", "PartGraspPlanner", "Prototype",
           "Demonstrations",
           "GraspExample", "load_demos", "PartGraspError", "__version__"]
