"""Which grasp generator a planner ``method`` uses: the registry.

Every generator is a callable ``ObservedCloud -> list[GraspCandidate]``
(ranked, best first), built once per planner:

=================  ======================================================================
``part``           the dictionary's prototypes fitted by ``matching.PartMatcher`` (the method)
``per-example``    every training candidate as a template (no clustering: the paper's [15, 37])
``whole-object``   each demonstrated grasp's whole object as a template (Fig. 1's far end)
``antipodal``      ``antipodal.antipodal_grasps``: opposing normals, no learning
``centroid``       ``centroid.centroid_grasps``: top-down at the bounding box's centre
``top-down``       ``top_down.topdown_grasps``: top-down across the minor axis, along the major
``edge-pinch``     ``edge_pinch.edge_pinch_grasps``: thin horizontal parts pinched vertically
``bar-pinch``      ``bar_pinch.bar_pinch_grasps``: top-down across narrow raised features
``box``            ``box.box_grasps``: top-down across the box, wide open, several heights
=================  ======================================================================

The geometric generators share their configuration (``common.BaselineConfig``) and
helpers (``common``).
"""

from __future__ import annotations

from functools import partial

from .antipodal import antipodal_grasps
from .bar_pinch import bar_pinch_grasps
from .box import box_grasps
from .centroid import centroid_grasps
from .common import BaselineConfig
from .edge_pinch import edge_pinch_grasps
from .top_down import topdown_grasps
from ...world.gripper import DEFAULT_GRIPPER, GripperModel
from ..matching import MatchingConfig, PartMatcher
from ...world.schedule import SequencerConfig
from ..templates import per_example_templates, prototype_templates, whole_object_templates

_TEMPLATES = {"part": prototype_templates, "per-example": per_example_templates,
              "whole-object": whole_object_templates}
_GEOMETRIC = {"antipodal": antipodal_grasps, "centroid": centroid_grasps,
              "top-down": topdown_grasps, "edge-pinch": edge_pinch_grasps,
              "bar-pinch": bar_pinch_grasps, "box": box_grasps}
METHODS = ("part", "antipodal", "whole-object", "per-example", "centroid", "top-down",
           "edge-pinch", "bar-pinch", "box")
#: The methods that need a dictionary.
LEARNED = tuple(_TEMPLATES)


def make_generator(method: str, dictionary=None, matching: MatchingConfig | None = None,
                   baselines: BaselineConfig | None = None,
                   gripper: GripperModel = DEFAULT_GRIPPER,
                   pregrasp_distance: float = SequencerConfig.pregrasp_distance):
    """The generator for ``method``: a callable ``ObservedCloud -> list[GraspCandidate]``."""
    if method not in METHODS:
        raise ValueError(f"planner must be one of {list(METHODS)}, got {method!r}")
    if method in _TEMPLATES:
        if dictionary is None:
            raise ValueError(f"the {method!r} planner needs a dictionary")
        return PartMatcher(_TEMPLATES[method](dictionary), matching or MatchingConfig(),
                           gripper, pregrasp_distance, method).match
    return partial(_GEOMETRIC[method], config=baselines or BaselineConfig(), gripper=gripper)
