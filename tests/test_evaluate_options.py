"""Planner options of an evaluation: nested overrides, named errors."""

import pytest

from partgrasp_drake.errors import ConfigError
from partgrasp_drake.planning import PlannerConfig
from partgrasp_drake.sim.evaluate import apply_options, make_planner


def test_options_set_nested_fields_and_leave_the_rest():
    c = apply_options(PlannerConfig(), {"matching": {"dissimilarity": "fpfh"},
                                        "max_candidates": 3})
    assert c.matching.dissimilarity == "fpfh" and c.max_candidates == 3
    assert c.matching.T == PlannerConfig().matching.T


@pytest.mark.parametrize("options, field", [({"matchin": 1}, "planner.matchin"),
                                            ({"matching": {"dissim": "x"}},
                                             "planner.matching.dissim")])
def test_an_unknown_option_names_its_field(options, field):
    with pytest.raises(ConfigError, match=field.replace(".", r"\.")):
        apply_options(PlannerConfig(), options)


def test_the_evaluation_planner_gets_the_options():
    p = make_planner(None, "antipodal", options={"max_candidates": 2})
    assert p.config.max_candidates == 2
