"""Evaluation bookkeeping: seeds, results file, summary (no simulation).

The objects file is tested in test_object_sets.py."""

import json

import pytest

from partgrasp_drake.errors import ConfigError
from partgrasp_drake.sim.evaluate import (format_summary, read_results,
                                          summarize, trial_placement, trial_seed,
                                          wilson_interval)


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
