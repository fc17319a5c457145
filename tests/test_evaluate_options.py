"""Planner options of an evaluation: nested overrides, named errors."""

import pytest

from partgrasp_drake.errors import ConfigError
from partgrasp_drake.plan.config import PlannerConfig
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


def test_a_run_with_other_planner_defaults_does_not_resume_a_results_file(tmp_path,
                                                                          monkeypatch):
    """The run header names the planner's effective configuration: a file made before a
    default changed is refused, not continued with trials planned another way."""
    from partgrasp_drake.plan.ranking import FallbackConfig
    from partgrasp_drake.sim.evaluate import config_digests
    from partgrasp_drake.sim.results import ResultsFile

    before = config_digests("part")
    assert config_digests("part") == before  # deterministic
    assert config_digests("part", {"max_candidates": 2}) != before
    assert config_digests("antipodal") != before
    path = tmp_path / "r.jsonl"
    sink = ResultsFile(path, {"command": "evaluate", **before})
    sink.append({"object": "o", "trial": 0, "success": True})
    sink.close()
    import partgrasp_drake.systems.planner as P
    made = P.planner_config_for

    def with_other_default(*args, **kw):  # as if FallbackConfig's default had changed
        config = made(*args, **kw)
        config.fallback = FallbackConfig(max_score=FallbackConfig().max_score + 0.1)
        return config
    monkeypatch.setattr(P, "planner_config_for", with_other_default)
    after = config_digests("part")
    assert after["planner_config_sha256"] != before["planner_config_sha256"]
    assert after["scene_config_sha256"] == before["scene_config_sha256"]
    with pytest.raises(ConfigError, match="planner_config_sha256"):
        ResultsFile(path, {"command": "evaluate", **after}, resume=True)
    assert len(ResultsFile(path, {"command": "evaluate", **before}, resume=True).records) == 1
