"""Evaluation bookkeeping: objects file, seeds, results file, summary (no simulation)."""

import json

import pytest
import yaml

from partgrasp_drake.errors import ConfigError
from partgrasp_drake.sim.evaluate import (format_summary, load_objects_file, read_results,
                                          summarize, trial_placement, trial_seed,
                                          wilson_interval)


def _objects(tmp_path, entries):
    p = tmp_path / "objects.yaml"
    p.write_text(yaml.safe_dump({"objects": entries}))
    return p


def test_objects_file(tmp_path):
    objs = load_objects_file(_objects(tmp_path, [
        {"name": "a", "model": "package://partgrasp_drake/objects/poc/box.sdf", "group": "easy"},
        {"name": "b", "model": "package://partgrasp_drake/objects/poc/cylinder_small.sdf",
         "rest_rpy_deg": [90, 0, 0]}]))
    assert [o.name for o in objs] == ["a", "b"] and objs[1].rest_rpy_deg == (90.0, 0.0, 0.0)
    assert objs[0].group == "easy" and objs[1].group == ""


@pytest.mark.parametrize("entries, message", [
    ([{"name": "a"}], r"objects\[0\]\.model: expected a string"),
    ([{"name": "a", "model": "nope.sdf"}], r"objects\[0\]\.model: model file .* not found"),
    ([{"name": "a", "model": "package://partgrasp_drake/objects/poc/box.sdf", "pose": 1}],
     r"unknown key\(s\) \['pose'\]"),
    ([{"name": "a", "model": "package://partgrasp_drake/objects/poc/box.sdf",
       "rest_rpy_deg": [1, 2]}], r"rest_rpy_deg: expected a list of 3 numbers"),
    ([{"name": "a", "model": "package://partgrasp_drake/objects/poc/box.sdf"}] * 2,
     r"objects\[1\]\.name: duplicate"),
    ([], "non-empty list"),
])
def test_bad_objects_file(tmp_path, entries, message):
    with pytest.raises(ConfigError, match=message):
        load_objects_file(_objects(tmp_path, entries))


def test_trial_seeds_and_placements_are_reproducible_and_in_range():
    s = trial_seed(0, "mug", 3)
    assert s == trial_seed(0, "mug", 3) != trial_seed(0, "mug", 4) != trial_seed(1, "mug", 3)
    xs = [trial_placement(trial_seed(0, "mug", t)) for t in range(200)]
    assert all(abs(x) <= 0.04 and abs(y) <= 0.04 and 0 <= yaw < 360 for x, y, yaw in xs)
    assert max(yaw for _, _, yaw in xs) > 300 and min(yaw for _, _, yaw in xs) < 60


def test_wilson_interval():
    lo, hi = wilson_interval(8, 10)
    assert lo == pytest.approx(0.490, abs=1e-3) and hi == pytest.approx(0.943, abs=1e-3)
    assert wilson_interval(0, 10)[0] == pytest.approx(0) and wilson_interval(10, 10)[1] == pytest.approx(1)
    assert wilson_interval(0, 0) == (0.0, 1.0)


def test_results_file_with_a_torn_last_line(tmp_path):
    p = tmp_path / "r.jsonl"
    rows = [{"object": "a", "trial": i, "success": i % 2 == 0} for i in range(3)]
    p.write_text("".join(json.dumps(r) + "\n" for r in rows) + '{"object": "a", "tr')
    assert read_results(p) == rows
    p.write_text('{"object": 1}\nnot json\n{"object": 2}\n')
    with pytest.raises(ConfigError, match=r"r.jsonl:2: not a JSON line"):
        read_results(p)


def test_summary_per_object_and_group():
    rows = ([{"object": "a", "group": "easy", "trial": i, "success": True, "planning_ms": 10.0,
              "failure_reason": None} for i in range(4)]
            + [{"object": "b", "group": "hard", "trial": i, "success": i == 0,
                "planning_ms": 30.0, "failure_reason": None if i == 0 else "missed"}
               for i in range(4)])
    s = summarize(rows, "part")
    assert (s["trials"], s["successes"], s["success_rate"]) == (8, 5, 5 / 8)
    assert s["planning_ms_median"] == 20.0
    assert s["per_object"]["b"]["failures"] == {"missed": 3}
    assert s["per_group"]["easy"]["success_rate"] == 1.0
    assert s["per_group"]["hard"]["successes"] == 1
    text = format_summary(s)
    assert "[hard]" in text and "ALL" in text and "5/8" in text
