"""The whole loop, headless: camera -> cloud -> planner -> sequencer -> gripper."""

import json
import subprocess
import sys

import pytest

from partgrasp_drake.cli import main
from partgrasp_drake.plan.generators import METHODS

from conftest import ROOT

LAMP = "package://partgrasp_drake/objects/novel/table_lamp.sdf"


@pytest.fixture(scope="module")
def dict_path(poc_learner, tmp_path_factory):
    return poc_learner.dictionary_.save(tmp_path_factory.mktemp("d") / "poc.npz")


@pytest.mark.sim
def test_a_novel_object_is_lifted_from_one_snapshot(capsys):
    # The lamp's shade is 20 cm wide and its base 18 cm: only the pole can be grasped.
    assert main(["simulate", "--object", LAMP, "--object-pose", "0.01 -0.02 40"]) == 0
    record = json.loads(capsys.readouterr().out)
    assert record["success"], record
    assert record["lift_height"] > 0.10
    assert record["plan"]["code"] == "planned" and record["plan"]["planner"] == "part"
    # The camera's pose reached the planner through its camera_poses port.
    assert record["plan"]["view_source"] == "camera_poses"
    best = record["plan"]["best"]
    # The default ranker chose it among every generator's grasps, and says how likely.
    assert record["plan"]["chosen_method"] == best["method"] in METHODS
    assert 0.0 < best["predicted_success"] <= 1.0
    # The grasp is on the pole: below the shade, above the base.
    z = best["X_WG"][2][3]
    assert 0.05 < z < 0.17


@pytest.mark.sim
def test_evaluate_writes_lines_resumes_and_summarizes(dict_path, tmp_path, capsys):
    objects = tmp_path / "objects.yaml"
    objects.write_text(
        "objects:\n"
        "  - {name: can, model: package://partgrasp_drake/objects/novel/thermos.sdf, "
        "group: easy}\n"
        f"  - {{name: lamp, model: {LAMP}, group: hard}}\n")
    out, summary = tmp_path / "r.jsonl", tmp_path / "s.json"
    args = ["evaluate", "--objects", str(objects), "--trials-per-object", "1", "--planner",
            "centroid", "--output", str(out), "--summary-json", str(summary)]
    assert main(args) == 0
    lines = [json.loads(x) for x in out.read_text().splitlines()]
    assert [(r["object"], r["trial"]) for r in lines] == [("can", 0), ("lamp", 0)]
    for key in ("object", "trial", "seed", "planner", "X_WO", "X_WG", "prototype", "score",
                "planning_ms", "success", "failure_reason"):
        assert key in lines[0]
    s = json.loads(summary.read_text())
    for key in ("success_rate", "trials", "successes", "planning_ms_median", "per_object"):
        assert key in s
    assert s["trials"] == 2 and set(s["per_object"]) == {"can", "lamp"}
    assert s["per_object"]["lamp"]["successes"] == 0   # the centroid grasp hits the shade
    text = capsys.readouterr().out
    assert "[hard]" in text and "ALL" in text
    # Without --resume an existing results file is refused; with it nothing is re-run.
    r = subprocess.run([sys.executable, "-m", "partgrasp_drake.cli", *args],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "--resume" in r.stderr
    before = out.read_text()
    assert main(args + ["--resume"]) == 0
    assert out.read_text() == before


@pytest.mark.sim
def test_the_planner_works_in_another_diagram(dict_path):
    r = subprocess.run([sys.executable, str(ROOT / "examples" / "planner_in_your_diagram.py"),
                        str(dict_path), "--check"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "status: planned" in r.stdout
