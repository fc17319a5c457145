"""``partgrasp evaluate-clutter`` and ``demo --clutter``: bad input, resume, one tiny run.

The simulation test clears one scene of 2 objects (about 20 s)."""

import json

import pytest

from partgrasp_drake.cli import main

from conftest import ROOT

OBJECTS = ROOT / "examples" / "clutter" / "objects.yaml"


def _run(capsys, *argv):
    code = main(["evaluate-clutter", *map(str, argv)])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("argv, words", [
    (["--objects", "missing.yaml", "--layout", "pile", "--scenes", 1, "--objects-per-scene", 2],
     "missing.yaml"),
    (["--objects", OBJECTS, "--layout", "pile", "--scenes", 0, "--objects-per-scene", 2],
     "--scenes: expected >= 1"),
    (["--objects", OBJECTS, "--layout", "pile", "--scenes", 1, "--objects-per-scene", 99],
     "--objects-per-scene"),
    (["--objects", OBJECTS, "--layout", "pile", "--scenes", 1, "--objects-per-scene", 2,
      "--pad-friction", -1], "--pad-friction"),
    (["--objects", OBJECTS, "--layout", "pile", "--scenes", 1, "--objects-per-scene", 2,
      "--dictionary", "nope.npz"], "nope.npz"),
])
def test_bad_input_is_one_line_naming_the_culprit(capsys, argv, words):
    code, _, err = _run(capsys, *argv)
    assert code == 2 and words in err and len(err.strip().splitlines()) == 1
    assert "Traceback" not in err


def test_an_unknown_layout_is_refused_by_the_parser(capsys):
    with pytest.raises(SystemExit) as e:
        main(["evaluate-clutter", "--objects", str(OBJECTS), "--layout", "heap", "--scenes",
              "1", "--objects-per-scene", "2"])
    assert e.value.code == 2 and "heap" in capsys.readouterr().err


def test_an_objects_file_with_a_bad_field_is_named(capsys, write_yaml):
    bad = write_yaml({"objects": [{"name": "a", "model": "x.sdf", "rest_rpy_deg": [0, 0]}]})
    code, _, err = _run(capsys, "--objects", bad, "--layout", "packed", "--scenes", 1,
                        "--objects-per-scene", 1)
    assert code == 2 and "objects[0].rest_rpy_deg" in err


def test_resume_refuses_a_file_of_another_run(capsys, tmp_path):
    out = tmp_path / "r.jsonl"
    record = {"scene": 0, "attempt": 0, "success": True, "scene_end": "clear",
              "run": {"command": "evaluate-clutter", "seed": 1, "layout": "pile"}}
    out.write_text(json.dumps(record) + "\n")
    code, _, err = _run(capsys, "--objects", OBJECTS, "--layout", "pile", "--scenes", 1,
                        "--objects-per-scene", 2, "--method", "antipodal", "--output", out,
                        "--resume")
    assert code == 2 and "made with other parameters" in err and "seed 1 here vs 0" in err
    code, _, err = _run(capsys, "--objects", OBJECTS, "--layout", "pile", "--scenes", 1,
                        "--objects-per-scene", 2, "--output", out)
    assert code == 2 and "pass --resume" in err


@pytest.mark.sim
@pytest.mark.slow
def test_one_small_scene_end_to_end_and_resumed(capsys, tmp_path):
    out, summary = tmp_path / "r.jsonl", tmp_path / "s.json"
    argv = ["--objects", OBJECTS, "--layout", "packed", "--scenes", 1, "--objects-per-scene", 2,
            "--method", "antipodal", "--seed", 0, "--output", out, "--summary-json", summary,
            "--no-progress"]
    code, text, _ = _run(capsys, *argv)
    assert code == 0 and "grasp success" in text
    rows = [json.loads(line) for line in out.read_text().splitlines()]
    s = json.loads(summary.read_text())
    for key in ("grasp_success_rate", "declutter_rate", "attempts", "scenes", "objects",
                "planning_ms_median", "grasp_success_rate_wilson_95", "declutter_rate_wilson_95"):
        assert key in s
    executed = [r for r in rows if r["failure_reason"] != "no_grasp"]
    assert s["attempts"] == len(executed) and s["no_grasp"] == len(rows) - len(executed)
    assert s["scenes"] == 1 and s["objects"] == 2
    assert s["successes"] == sum(r["success"] for r in rows)
    assert s["objects_removed"] == rows[-1]["objects_removed"] <= 2
    assert [r["attempt"] for r in rows] == list(range(len(rows)))
    for r in rows:
        assert {"scene", "attempt", "object", "success", "failure_reason",
                "planning_ms"} <= set(r)
        assert r["success"] == (r["failure_reason"] is None)
        assert r["object"] is None or r["object"] in rows[-1]["scene_objects"]
    assert rows[-1]["scene_end"] in ("clear", "two_failures", "no_grasp", "attempt_limit")
    assert any(r["failure_reason"] != "no_grasp" for r in rows)  # a grasp was executed
    # A lifted object leaves the table: the next attempt sees one object fewer.
    fell_before = 0
    for a, b in zip(rows, rows[1:]):
        gone = int(a["success"]) + len(a["fell_off"]) - fell_before
        assert b["objects_left"] == a["objects_left"] - gone
        fell_before = len(a["fell_off"])
    lo, hi = s["grasp_success_rate_wilson_95"]
    assert lo <= s["grasp_success_rate"] <= hi
    # Resumed: the scene is complete, nothing runs again and the summary is the same.
    before = out.read_text()
    code, _, _ = _run(capsys, *argv, "--resume")
    assert code == 0 and out.read_text() == before
    assert json.loads(summary.read_text())["attempts"] == s["attempts"]


@pytest.mark.sim
@pytest.mark.slow
def test_the_clutter_demo_records_every_attempt_in_one_replay(tmp_path):
    import re

    from partgrasp_drake.sim.clutter_demo import run_clutter_demo

    text = run_clutter_demo(tmp_path, OBJECTS, "packed", k=2, seed=1, method="antipodal")
    rows = json.loads((tmp_path / "clutter.json").read_text())
    html = (tmp_path / "clutter.html").read_text()
    assert "set_animation" in html and len(rows) >= 1
    seconds = float(re.search(r"\(([0-9.]+) s of simulation", text).group(1))
    # Attempts follow each other in the replay: a full attempt lasts the sequencer's end time
    # (3.55 s), an aborted 0.1 s.
    from partgrasp_drake.world.schedule import SequencerConfig

    full = sum(1 for r in rows if r["failure_reason"] != "no_grasp")
    assert seconds >= SequencerConfig().end_time() * full
    assert f"removed {rows[-1]['objects_removed']}/2" in text
