"""Every setting of the matcher, the geometric generators, the unseen-space guess and the
segmentation is checked: the defaults pass, and a bad value raises a ValueError whose
message starts ``{where}.{field}: expected ..., got ...``."""

import dataclasses
import re

import numpy as np
import pytest

from partgrasp_drake.errors import ConfigError
from partgrasp_drake.plan.config import planner_config_from_mapping
from partgrasp_drake.plan.generators.common import BaselineConfig
from partgrasp_drake.plan.matching import MatchingConfig
from partgrasp_drake.plan.segmentation import SegmentationConfig
from partgrasp_drake.plan.unseen import UnseenConfig

#: Each config, the name it goes by in a ``PlannerConfig``.
CONFIGS = {MatchingConfig: "matching", BaselineConfig: "baselines", UnseenConfig: "unseen",
           SegmentationConfig: "segmentation"}


def _raises_naming(config, where, field):
    with pytest.raises(ValueError) as e:
        config.validate(where)
    assert re.match(rf"{re.escape(where)}\.{field}: expected .+, got ", str(e.value)), e.value


@pytest.mark.parametrize("cls", list(CONFIGS), ids=lambda c: c.__name__)
def test_the_defaults_validate(cls):
    cls().validate(CONFIGS[cls])
    cls().validate()  # the default ``where``


@pytest.mark.parametrize("cls, field", [(cls, f.name) for cls in CONFIGS
                                        for f in dataclasses.fields(cls)],
                         ids=lambda v: v if isinstance(v, str) else v.__name__)
def test_every_field_rejects_a_value_of_the_wrong_type(cls, field):
    """Every field is checked (a string is never a valid number, flag or list of numbers,
    nor one of an enumeration's values)."""
    _raises_naming(cls(**{field: "x"}), f"planner.{CONFIGS[cls]}", field)


@pytest.mark.parametrize("cls, field, value", [
    (MatchingConfig, "T", 0.0),
    (MatchingConfig, "grid_size", -0.004),
    (MatchingConfig, "clearance", 0.0),            # the clearance deficit divides by it
    (MatchingConfig, "anchor_axis_tolerance", -0.01),
    (MatchingConfig, "n_seeds", 0),
    (MatchingConfig, "n_icp_points", 2.5),
    (MatchingConfig, "max_refine_per_template", 0),
    (MatchingConfig, "n_alternatives", -1),
    (MatchingConfig, "seed", -1),
    (MatchingConfig, "n_refine", True),            # a bool is not a count
    (MatchingConfig, "collision_weight", float("nan")),
    (MatchingConfig, "occlusion_weight", -0.5),
    (MatchingConfig, "adapt_width", 1),
    (MatchingConfig, "polish_turns_deg", (15.0, 200.0)),
    (MatchingConfig, "polish_slides", (0.03, 0.015)),  # tried in order, nearest first
    (MatchingConfig, "polish_slides", (0.0, 0.03)),
    (MatchingConfig, "dissimilarity", "spin"),
    (MatchingConfig, "descriptor_weight", 1.5),
    (BaselineConfig, "antipodal_samples", 0),
    (BaselineConfig, "antipodal_max_angle_deg", 0.0),
    (BaselineConfig, "antipodal_max_angle_deg", 91.0),
    (BaselineConfig, "antipodal_n_best", 0),       # 0 would keep every grasp
    (BaselineConfig, "dedupe_cos", 1.1),
    (BaselineConfig, "min_approach_sin", -0.2),
    (BaselineConfig, "centroid_depth", -0.01),
    (BaselineConfig, "centroid_weight", float("inf")),
    (BaselineConfig, "topdown_positions", True),
    (BaselineConfig, "topdown_slice", 0.0),
    (BaselineConfig, "topdown_min_points", 0),
    (BaselineConfig, "edge_radius", 0.0),
    (BaselineConfig, "edge_max_hidden_below", -0.1),
    (BaselineConfig, "bar_yaws", 0),
    (BaselineConfig, "bar_bin", -0.002),
    (BaselineConfig, "bar_rows_per_finger", 0),
    (BaselineConfig, "bar_tip_clearance", -0.001),
    (BaselineConfig, "seed", -3),
    (UnseenConfig, "voxel_size", 0.0),
    (UnseenConfig, "radius", -0.05),
    (UnseenConfig, "max_depth", float("inf")),
    (UnseenConfig, "blind_distance", 0.0),
    (UnseenConfig, "blind_min_elevation_deg", 95.0),
    (UnseenConfig, "guess_view_when_blind", 0),
    (SegmentationConfig, "enabled", "yes"),
    (SegmentationConfig, "radius", 0.0),
    (SegmentationConfig, "min_points", 2),
    (SegmentationConfig, "max_segments", 0),
    (SegmentationConfig, "avoid_radius", -0.03),
], ids=lambda v: v.__name__ if isinstance(v, type) else repr(v))
def test_a_value_out_of_range_is_named(cls, field, value):
    _raises_naming(cls(**{field: value}), CONFIGS[cls], field)


@pytest.mark.parametrize("cls, values", [
    (MatchingConfig, {"n_refine": 0, "n_polish": 0, "n_alternatives": 0, "icp_iterations": 0,
                      "polish_turns_deg": (), "polish_slides": [0.01, 0.02],
                      "seed": np.int64(3), "T": np.float32(0.02), "centroid_weight": 0,
                      "dissimilarity": "fpfh", "descriptor_weight": 1}),
    (BaselineConfig, {"antipodal_max_angle_deg": 90, "dedupe_cos": 0.0, "min_approach_sin": 1,
                      "centroid_depth": 0.0, "edge_max_hidden_below": 1.0, "seed": 7}),
    (UnseenConfig, {"blind_min_elevation_deg": -90.0, "guess_view_when_blind": False}),
    (SegmentationConfig, {"enabled": True, "min_points": 3, "avoid_radius": 0.0}),
], ids=lambda v: v.__name__ if isinstance(v, type) else "")
def test_values_at_the_ends_of_their_ranges_are_accepted(cls, values):
    cls(**values).validate()


@pytest.mark.parametrize("section, field, value", [
    ("matching", "n_seeds", 0), ("baselines", "bar_yaws", 0),
    ("unseen", "blind_min_elevation_deg", 120.0), ("segmentation", "avoid_radius", -1.0)])
def test_a_planner_file_names_the_bad_setting(section, field, value):
    with pytest.raises(ConfigError, match=rf"^planner\.{section}\.{field}: expected "):
        planner_config_from_mapping({section: {field: value}})
